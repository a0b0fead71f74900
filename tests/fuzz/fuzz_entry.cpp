#include "fuzz_entry.h"

#include <stdexcept>

#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/euroc.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/core/io/tum.h"

namespace gpeio::fuzz {

namespace {

using namespace gpeio::io;

void require(bool ok, const char* what) {
  if (!ok) throw std::logic_error(std::string("fuzz invariant broken: ") + what);
}

template <typename V, typename F>
void requireIncreasing(const V& v, F&& t, bool strict) {
  for (std::size_t i = 1; i < v.size(); ++i)
    require(strict ? t(v[i]) > t(v[i - 1]) : t(v[i]) >= t(v[i - 1]), "time order");
}

template <typename V>
void requireUnitQuats(const V& v) {
  for (const auto& p : v) require(std::abs(p.T_w_b.quat().norm() - 1.0) < 1e-12, "unit quaternion");
}

CameraModel fuzzCamera() {
  CameraModel c;
  c.width = 240;
  c.height = 180;
  c.fx = 199.092366542;
  c.fy = 198.82882047;
  c.cx = 132.192071378;
  c.cy = 110.712660011;
  c.distortion = Distortion::RadTan;
  c.dist = {-0.368436311798, 0.150947243557, -0.000296130534385, -0.000759431726241, 0};
  return c;
}

void run(Target t, const std::string& s) {
  auto mem = [&] { return LineReader::fromMemory(s, "fuzz.txt"); };
  switch (t) {
    case Target::Seconds: {
      Timestamp ns = 0;
      if (parseSecondsToNs(s, &ns)) {
        Timestamp back = 0;
        require(parseSecondsToNs(formatNsAsSeconds(ns), &back) && back == ns, "seconds round trip");
      } else {
        throw std::runtime_error("rejected");
      }
      return;
    }
    case Target::Events: {
      for (bool skip : {false, true}) {
        EventReaderConfig cfg;
        cfg.width = 240;
        cfg.height = 180;
        cfg.batch_size = 5;
        cfg.skip_truncated_last_line = skip;
        EventReader r(mem(), cfg);
        std::vector<Event> b;
        Timestamp last = INT64_MIN;
        while (r.next(b)) {
          require(!b.empty() && b.size() <= 5, "batch size");
          for (const Event& e : b) {
            require(e.t_ns >= last, "events sorted");
            require(e.polarity == 1 || e.polarity == -1, "polarity");
            require(e.x < 240 && e.y < 180, "inside sensor");
            last = e.t_ns;
          }
        }
      }
      return;
    }
    case Target::EcdImu: {
      LineReader lr = mem();
      const auto v = readEcdImu(lr);
      requireIncreasing(v, [](const ImuSample& x) { return x.t_ns; }, true);
      for (const auto& x : v) require(x.accel.allFinite() && x.gyro.allFinite(), "finite imu");
      return;
    }
    case Target::EcdGroundTruth: {
      LineReader lr = mem();
      const auto v = readEcdGroundTruth(lr);
      requireIncreasing(v, [](const StampedPose& x) { return x.t_ns; }, true);
      requireUnitQuats(v);
      return;
    }
    case Target::EcdImages: {
      LineReader lr = mem();
      const auto v = readEcdImages(lr, ".", false);
      requireIncreasing(v, [](const ImageStamp& x) { return x.t_ns; }, true);
      return;
    }
    case Target::EcdCalib: {
      LineReader lr = mem();
      const CameraModel c = readEcdCalib(lr, 240, 180);
      require(c.fx > 0 && c.fy > 0, "positive focal length");
      return;
    }
    case Target::GroundTruthFull: {
      LineReader lr = mem();
      const auto v = readGroundTruthFull(lr);
      requireIncreasing(v, [](const GroundTruthState& x) { return x.state.t_ns; }, true);
      return;
    }
    case Target::Landmarks: {
      LineReader lr = mem();
      for (const Landmark& l : readLandmarks(lr)) require(l.id >= 0 && l.p_w.allFinite(), "landmark");
      return;
    }
    case Target::EurocImu: {
      LineReader lr = mem();
      requireIncreasing(readEurocImu(lr), [](const ImuSample& x) { return x.t_ns; }, true);
      return;
    }
    case Target::EurocGroundTruth: {
      LineReader lr = mem();
      const auto v = readEurocGroundTruth(lr);
      requireIncreasing(v, [](const NavState& x) { return x.t_ns; }, true);
      requireUnitQuats(v);
      return;
    }
    case Target::Tum: {
      LineReader lr = mem();
      requireUnitQuats(readTum(lr));
      return;
    }
    case Target::CsvTrajectory: {
      LineReader lr = mem();
      requireUnitQuats(readCsvTrajectory(lr));
      return;
    }
    case Target::Tracks: {
      const CameraModel cam = fuzzCamera();
      TrackReader r(mem(), &cam);
      FeatureObservation o;
      Timestamp last = INT64_MIN;
      while (r.next(o)) {
        require(o.t_ns >= last && o.feature_id >= 0 && o.pixel.allFinite(), "track observation");
        last = o.t_ns;
      }
      return;
    }
    case Target::KalibrCamchain: {
      const CameraImuCalib c = parseKalibrCamchain(s, "fuzz.yaml", 0, false);
      require(c.camera.fx > 0 && c.camera.width > 0, "valid camera");
      return;
    }
    case Target::KalibrImu: {
      const ImuNoise n = parseKalibrImu(s, "fuzz.yaml");
      require(n.rate_hz > 0, "positive rate");
      return;
    }
    case Target::EurocSensor:
      parseEurocSensorYaml(s, "fuzz.yaml");
      return;
  }
}

}  // namespace

std::vector<Target> allTargets() {
  std::vector<Target> v;
  for (int i = 0; i <= static_cast<int>(Target::EurocSensor); ++i) v.push_back(static_cast<Target>(i));
  return v;
}

const char* targetName(Target t) {
  static const char* names[] = {"seconds", "events", "ecd_imu", "ecd_groundtruth", "ecd_images",
                                "ecd_calib", "groundtruth_full", "landmarks", "euroc_imu",
                                "euroc_groundtruth", "tum", "csv_trajectory", "tracks",
                                "kalibr_camchain", "kalibr_imu", "euroc_sensor"};
  return names[static_cast<int>(t)];
}

int runTarget(Target t, const std::uint8_t* data, std::size_t size) {
  const std::string s(reinterpret_cast<const char*>(data), size);
  try {
    run(t, s);
    return 1;
  } catch (const std::logic_error&) {
    throw;  // invariant broken: a real bug
  } catch (const std::runtime_error&) {
    return 0;  // ParseError and friends: input rejected, as designed
  }
}

std::vector<std::string> seedCorpus(Target t) {
  switch (t) {
    case Target::Seconds: return {"49.006624000", "1.5e-3", "-0.000000001", "9223372036.854775807", ".5"};
    case Target::Events:
      return {"49.006624000 192 13 0\r\n49.006624000 207 13 1\r\n49.012157999 151 95 0\r\n",
              "# c\n1.0 1 2 1\n\n1.5e0\t10  20 0\n2 0 0 0"};
    case Target::EcdImu: return {"# t ax ay az gx gy gz\n1.0 0.1 0.2 9.81 1e-3 -2E-3 0\n1.001 0 0 9.8 0 0 0.5\n"};
    case Target::EcdGroundTruth:
    case Target::Tum: return {"# timestamp tx ty tz qx qy qz qw\r\n1.0 1 2 3 0 0 0 1\r\n1.5 1 2 3 0 0 0.70710678 0.70710678\r\n"};
    case Target::EcdImages: return {"# t path\n1.0 images/frame_00000000.png\n1.05 images/frame_00000001.png\n"};
    case Target::EcdCalib: return {"199.092366542 198.82882047 132.192071378 110.712660011 -0.368436311798 0.150947243557 -0.000296130534385 -0.000759431726241 0.0\r\n", "200 199 132 110\n"};
    case Target::GroundTruthFull:
      return {"# t_ns px py pz qx qy qz qw vx vy vz wx wy wz bax bay baz bgx bgy bgz\n"
              "1000 1 2 3 0 0 0 1 0.1 0.2 0.3 0 0 0.5 0.01 0.02 0.03 1e-4 2e-4 3e-4\n"};
    case Target::Landmarks: return {"# id x y z\n0 1 2 3\n7 -1 0.5 2\n"};
    case Target::EurocImu:
      return {"#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n1403715523912140000,-0.0006981317,0.0195476876,0.0767944871,9.218251,0.3023717083,-3.1544724167\n1403715523917140000,0,0,0,1e1,0,0\n"};
    case Target::EurocGroundTruth:
      return {"#timestamp,...\n1403715524907143168,0.515356,1.996773,0.971104,0.161996,0.789985,-0.205376,0.554528,-0.002276,-0.009616,-0.005214,-0.002153,0.020744,0.075806,-0.013337,0.103464,0.093086\n"};
    case Target::CsvTrajectory: return {"# timestamp, x, y, z, qx, qy, qz, qw\n0,4.43,-0.45,1.43,0.5065,-0.5011,0.5053,-0.4868\n4999161,4.43,-0.45,1.43,0.5063,-0.5011,0.5053,-0.4870\n"};
    case Target::Tracks: return {"# gpeio tracks v1\n# c\n1000 2 100.1 0.3333333333333333\n2000 1 10.25 20.125\n2000 0 239.4 179.4\n"};
    case Target::KalibrCamchain:
      return {"cam0:\n  T_cam_imu:\n  - [1, 0, 0, 0.1]\n  - [0, 1, 0, 0]\n  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n"
              "  camera_model: pinhole\n  intrinsics: [200, 199, 132, 110]\n  distortion_model: radtan\n"
              "  distortion_coeffs: [-0.3, 0.1, 0, 0]\n  resolution: [240, 180]\n  timeshift_cam_imu: 0.001\n",
              "cameras:\n- camera:\n    image_height: 180\n    image_width: 240\n    type: pinhole\n"
              "    intrinsics: {cols: 1, rows: 4, data: [199.3, 199.7, 133.7, 113.9]}\n"
              "    distortion: {type: radial-tangential, parameters: {cols: 1, rows: 4, data: [-0.38, 0.19, -0.001, -0.0005]}}\n"
              "  T_B_C: {cols: 4, rows: 4, data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.034, 0, 0, 0, 1]}\n"};
    case Target::KalibrImu:
      return {"accelerometer_noise_density: 0.1\naccelerometer_random_walk: 0.002\ngyroscope_noise_density: 0.05\n"
              "gyroscope_random_walk: 4.0e-06\nupdate_rate: 1000.0\n",
              "%YAML:1.0\nimu0:\n  accelerometer_noise_density: 2.0e-3\n  accelerometer_random_walk: 3.0e-3\n"
              "  gyroscope_noise_density: 1.6968e-04\n  gyroscope_random_walk: 1.9393e-05\n  update_rate: 200.0\n"};
    case Target::EurocSensor:
      return {"sensor_type: camera\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"
              "rate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\nintrinsics: [458.654, 457.296, 367.215, 248.375]\n"
              "distortion_model: radial-tangential\ndistortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"};
  }
  return {};
}

}  // namespace gpeio::fuzz

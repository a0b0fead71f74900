// ECD text files other than events.txt, the simulator's extras, and folder discovery.
#include <filesystem>

#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/kalibr.h"
#include "io_util.h"

namespace gpeio::io {

namespace fs = std::filesystem;
using detail::checkTimeOrder;
using detail::forEachRecord;
using detail::TextOut;

// ---------------------------------------------------------------------------- imu.txt
std::vector<ImuSample> readEcdImu(LineReader& lr, ImuRepairs* repairs) {
  std::vector<ImuSample> out;
  Timestamp last = 0;
  forEachRecord(lr, [&](std::string_view line) {
    std::string_view f[7];
    requireFields(lr, line, ' ', f, 7, "t ax ay az gx gy gz");
    ImuSample s;
    s.t_ns = fieldSeconds(lr, f[0], "t");
    s.accel = Vec3(fieldDouble(lr, f[1], "ax"), fieldDouble(lr, f[2], "ay"), fieldDouble(lr, f[3], "az"));
    s.gyro = Vec3(fieldDouble(lr, f[4], "gx"), fieldDouble(lr, f[5], "gy"), fieldDouble(lr, f[6], "gz"));
    detail::checkBounded(lr, s.accel, detail::kMaxAbsRate, "accel", "m/s^2");
    detail::checkBounded(lr, s.gyro, detail::kMaxAbsRate, "gyro", "rad/s");
    if (repairs && !out.empty()) {
      const ImuSample& prev = out.back();
      const bool repeat = s.t_ns == prev.t_ns && s.accel == prev.accel && s.gyro == prev.gyro;
      // A transport swap of two neighbours is lossless to undo; a larger disorder is not.
      const bool swapped = s.t_ns < prev.t_ns && (out.size() < 2 || s.t_ns > out[out.size() - 2].t_ns);
      if (repeat || swapped) {
        if (repairs->first_line == 0) repairs->first_line = lr.lineNumber();
        if (repeat) {
          ++repairs->duplicates_dropped;
        } else {
          ++repairs->pairs_reordered;
          out.insert(out.end() - 1, s);
        }
        return;
      }
    }
    checkTimeOrder(lr, s.t_ns, &last, true, out.empty());
    out.push_back(s);
  });
  return out;
}

std::vector<ImuSample> readEcdImu(const std::string& path, ImuRepairs* repairs) {
  LineReader lr(path);
  return readEcdImu(lr, repairs);
}

void writeEcdImu(const std::string& path, const std::vector<ImuSample>& imu, bool overwrite,
                 bool allow_non_finite) {
  if (!allow_non_finite)
    detail::requireFiniteRows(
      path, imu, "IMU sample", [](const ImuSample& s) { return s.t_ns; },
      [](const ImuSample& s) { return (Eigen::Matrix<double, 6, 1>() << s.accel, s.gyro).finished(); });
  TextOut o(path, overwrite);
  o.str("# t ax ay az gx gy gz  (t in s, accel in m/s^2, gyro in rad/s)\n");
  for (const ImuSample& s : imu) o.sec(s.t_ns).vec(s.accel).vec(s.gyro).ch('\n');
  o.close();
}

// ---------------------------------------------------------------------------- groundtruth.txt
std::vector<StampedPose> readEcdGroundTruth(LineReader& lr) {
  std::vector<StampedPose> out;
  Timestamp last = 0;
  forEachRecord(lr, [&](std::string_view line) {
    std::string_view f[8];
    requireFields(lr, line, ' ', f, 8, "t px py pz qx qy qz qw");
    StampedPose s;
    s.t_ns = fieldSeconds(lr, f[0], "t");
    const Vec3 p(fieldDouble(lr, f[1], "px"), fieldDouble(lr, f[2], "py"), fieldDouble(lr, f[3], "pz"));
    detail::checkBounded(lr, p, detail::kMaxAbsPosition, "position", "m");
    const Eigen::Quaterniond q =
        detail::fieldQuat(lr, fieldDouble(lr, f[4], "qx"), fieldDouble(lr, f[5], "qy"),
                          fieldDouble(lr, f[6], "qz"), fieldDouble(lr, f[7], "qw"));
    s.T_w_b = SE3d(q, p);
    checkTimeOrder(lr, s.t_ns, &last, true, out.empty());
    out.push_back(s);
  });
  return out;
}

std::vector<StampedPose> readEcdGroundTruth(const std::string& path) {
  LineReader lr(path);
  return readEcdGroundTruth(lr);
}

void writeEcdGroundTruth(const std::string& path, const std::vector<StampedPose>& poses,
                         bool overwrite) {
  detail::requireFiniteRows(
      path, poses, "pose", [](const StampedPose& s) { return s.t_ns; },
      [](const StampedPose& s) {
        return (Eigen::Matrix<double, 7, 1>() << s.T_w_b.translation(), s.T_w_b.quat().coeffs())
            .finished();
      });
  TextOut o(path, overwrite);
  o.str("# t px py pz qx qy qz qw  (T_w_b, t in s)\n");
  for (const StampedPose& s : poses)
    o.sec(s.t_ns).vec(s.T_w_b.translation()).vec(s.T_w_b.quat().coeffs()).ch('\n');
  o.close();
}

// ---------------------------------------------------------------------------- images.txt
std::vector<ImageStamp> readEcdImages(LineReader& lr, const std::string& folder, bool check_files) {
  std::vector<ImageStamp> out;
  Timestamp last = 0;
  forEachRecord(lr, [&](std::string_view line) {
    std::string_view f[2];
    requireFields(lr, line, ' ', f, 2, "t image_path");
    ImageStamp s;
    s.t_ns = fieldSeconds(lr, f[0], "t");
    s.path = std::string(f[1]);
    checkTimeOrder(lr, s.t_ns, &last, true, out.empty());
    if (check_files) {
      std::error_code ec;
      if (!fs::is_regular_file(fs::path(folder) / s.path, ec))
        lr.fail("image '" + s.path + "' does not exist in " + folder);
    }
    out.push_back(std::move(s));
  });
  return out;
}

std::vector<ImageStamp> readEcdImages(const std::string& path, bool check_files) {
  LineReader lr(path);
  return readEcdImages(lr, detail::parentDir(path), check_files);
}

void writeEcdImages(const std::string& path, const std::vector<ImageStamp>& images, bool overwrite) {
  TextOut o(path, overwrite);
  o.str("# t image_path  (t in s, path relative to this folder)\n");
  for (const ImageStamp& s : images) {
    if (s.path.empty() || s.path.find_first_of(" \t\r\n") != std::string::npos)
      throw std::invalid_argument(path + ": image path '" + s.path + "' is empty or has blanks");
    o.sec(s.t_ns).ch(' ').str(s.path).ch('\n');
  }
  o.close();
}

// ---------------------------------------------------------------------------- calib.txt
CameraModel readEcdCalib(LineReader& lr, int width, int height) {
  CameraModel cam;
  cam.width = width;
  cam.height = height;
  bool seen = false;
  forEachRecord(lr, [&](std::string_view line) {
    if (seen) lr.fail("calib.txt must hold a single line of values (found a second one)");
    seen = true;
    std::string_view f[10];
    const int n = splitFields(line, ' ', f, 10);
    if (n != 4 && n != 8 && n != 9)
      lr.fail("expected 4, 8 or 9 columns (fx fy cx cy [k1 k2 p1 p2 [k3]]), got " +
              std::to_string(n) + (lr.lastLineUnterminated() ? " (truncated last line?)" : ""));
    static const char* names[9] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
    double v[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < n; ++i) v[i] = fieldDouble(lr, f[i], names[i]);
    // A file cut inside its last number still parses ("132.19" of "132.192071378").
    if (lr.lastLineUnterminated())
      lr.fail("truncated last line (no newline at end of file): the calibration line must "
              "end with a newline, else its last value '" + std::string(f[n - 1].substr(0, 40)) +
              "' may be cut");
    cam.fx = v[0];
    cam.fy = v[1];
    cam.cx = v[2];
    cam.cy = v[3];
    cam.distortion = n == 4 ? Distortion::None : Distortion::RadTan;
    cam.dist = {v[4], v[5], v[6], v[7], v[8]};
    if (!(cam.fx > 0) || !(cam.fy > 0)) lr.fail("focal lengths must be positive");
  });
  if (!seen) throw ParseError(lr.name(), lr.lineNumber(), "no calibration values in file");
  return cam;
}

CameraModel readEcdCalib(const std::string& path, int width, int height) {
  LineReader lr(path);
  return readEcdCalib(lr, width, height);
}

void writeEcdCalib(const std::string& path, const CameraModel& cam, bool overwrite) {
  if (cam.distortion == Distortion::Equidistant)
    throw std::invalid_argument(path + ": calib.txt cannot store an equidistant camera");
  TextOut o(path, overwrite);
  o.num(cam.fx).ch(' ').num(cam.fy).ch(' ').num(cam.cx).ch(' ').num(cam.cy);
  if (cam.distortion == Distortion::RadTan)
    for (int i = 0; i < 5; ++i) o.ch(' ').num(cam.dist[i]);
  o.ch('\n');
  o.close();
}

// ---------------------------------------------------------------------------- groundtruth_full.txt
std::vector<GroundTruthState> readGroundTruthFull(LineReader& lr) {
  std::vector<GroundTruthState> out;
  Timestamp last = 0;
  forEachRecord(lr, [&](std::string_view line) {
    std::string_view f[20];
    requireFields(lr, line, ' ', f, 20,
                  "t_ns px py pz qx qy qz qw vx vy vz wx wy wz bax bay baz bgx bgy bgz");
    static const char* names[20] = {"t_ns", "px", "py", "pz", "qx", "qy", "qz", "qw", "vx", "vy",
                                    "vz", "wx", "wy", "wz", "bax", "bay", "baz", "bgx", "bgy", "bgz"};
    double v[20];
    for (int i = 1; i < 20; ++i) v[i] = fieldDouble(lr, f[i], names[i]);
    GroundTruthState g;
    g.state.t_ns = fieldInt(lr, f[0], "t_ns");
    g.state.T_w_b = SE3d(detail::fieldQuat(lr, v[4], v[5], v[6], v[7]), Vec3(v[1], v[2], v[3]));
    g.state.v_w = Vec3(v[8], v[9], v[10]);
    g.omega_b = Vec3(v[11], v[12], v[13]);
    g.state.b_a = Vec3(v[14], v[15], v[16]);
    g.state.b_g = Vec3(v[17], v[18], v[19]);
    detail::checkBounded(lr, g.state.T_w_b.translation(), detail::kMaxAbsPosition, "position", "m");
    detail::checkBounded(lr, g.state.v_w, detail::kMaxAbsRate, "velocity", "m/s");
    detail::checkBounded(lr, g.omega_b, detail::kMaxAbsRate, "angular rate", "rad/s");
    detail::checkBounded(lr, g.state.b_a, detail::kMaxAbsRate, "accelerometer bias", "m/s^2");
    detail::checkBounded(lr, g.state.b_g, detail::kMaxAbsRate, "gyroscope bias", "rad/s");
    checkTimeOrder(lr, g.state.t_ns, &last, true, out.empty());
    out.push_back(g);
  });
  return out;
}

std::vector<GroundTruthState> readGroundTruthFull(const std::string& path) {
  LineReader lr(path);
  return readGroundTruthFull(lr);
}

void writeGroundTruthFull(const std::string& path, const std::vector<GroundTruthState>& rows,
                          bool overwrite) {
  detail::requireFiniteRows(
      path, rows, "ground-truth state", [](const GroundTruthState& g) { return g.state.t_ns; },
      [](const GroundTruthState& g) {
        return (Eigen::Matrix<double, 19, 1>() << g.state.T_w_b.translation(),
                g.state.T_w_b.quat().coeffs(), g.state.v_w, g.omega_b, g.state.b_a, g.state.b_g)
            .finished();
      });
  TextOut o(path, overwrite);
  o.str("# t_ns px py pz qx qy qz qw vx vy vz wx wy wz bax bay baz bgx bgy bgz\n");
  for (const GroundTruthState& g : rows) {
    o.integer(g.state.t_ns).vec(g.state.T_w_b.translation()).vec(g.state.T_w_b.quat().coeffs());
    o.vec(g.state.v_w).vec(g.omega_b).vec(g.state.b_a).vec(g.state.b_g).ch('\n');
  }
  o.close();
}

// ---------------------------------------------------------------------------- landmarks.txt
std::vector<Landmark> readLandmarks(LineReader& lr) {
  std::vector<Landmark> out;
  forEachRecord(lr, [&](std::string_view line) {
    std::string_view f[4];
    requireFields(lr, line, ' ', f, 4, "id x y z");
    Landmark l;
    l.id = fieldInt(lr, f[0], "id");
    if (l.id < 0) lr.fail("landmark id must be >= 0");
    l.p_w = Vec3(fieldDouble(lr, f[1], "x"), fieldDouble(lr, f[2], "y"), fieldDouble(lr, f[3], "z"));
    detail::checkBounded(lr, l.p_w, detail::kMaxAbsPosition, "landmark position", "m");
    out.push_back(l);
  });
  return out;
}

std::vector<Landmark> readLandmarks(const std::string& path) {
  LineReader lr(path);
  return readLandmarks(lr);
}

void writeLandmarks(const std::string& path, const std::vector<Landmark>& landmarks, bool overwrite) {
  TextOut o(path, overwrite);
  o.str("# id x y z  (world frame, m)\n");
  for (const Landmark& l : landmarks) o.integer(l.id).vec(l.p_w).ch('\n');
  o.close();
}

// ---------------------------------------------------------------------------- folder
EcdFolder listEcdFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(dir + ": not a directory");
  EcdFolder f;
  f.root = dir;
  auto pick = [&](const char* name) {
    const fs::path p = fs::path(dir) / name;
    return fs::is_regular_file(p, ec) ? p.string() : std::string();
  };
  f.events = pick("events.txt");
  f.imu = pick("imu.txt");
  f.groundtruth = pick("groundtruth.txt");
  f.images = pick("images.txt");
  f.calib = pick("calib.txt");
  f.camera_yaml = pick("camera.yaml");
  f.imu_yaml = pick("imu.yaml");
  f.groundtruth_full = pick("groundtruth_full.txt");
  f.landmarks = pick("landmarks.txt");
  f.tracks_ideal = pick("tracks_ideal.txt");
  return f;
}

EcdFolder findEcdFolder(const std::string& dir) {
  EcdFolder f = listEcdFolder(dir);
  if (f.events.empty()) throw std::runtime_error(dir + ": not an ECD folder (no events.txt)");
  return f;
}

std::optional<CameraImuCalib> loadEcdCamera(const EcdFolder& folder, int width, int height) {
  if (!folder.camera_yaml.empty()) return readKalibrCamchain(folder.camera_yaml);
  if (!folder.calib.empty()) {
    CameraImuCalib c;
    c.camera = readEcdCalib(folder.calib, width, height);
    return c;
  }
  return std::nullopt;
}

}  // namespace gpeio::io

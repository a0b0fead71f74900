// EuRoC / ASL CSV and sensor.yaml readers.
#include "gpeio/core/io/euroc.h"

#include <filesystem>

#include "io_util.h"
#include "io_yaml_util.h"

namespace gpeio::io {

namespace fs = std::filesystem;
using namespace detail;

EurocFolder findEurocFolder(const std::string& dir) {
  std::error_code ec;
  fs::path root(dir);
  if (!fs::is_directory(root, ec)) throw std::runtime_error(dir + ": not a directory");
  if (fs::is_directory(root / "mav0", ec)) root /= "mav0";
  EurocFolder f;
  f.mav0 = root.string();
  auto file = [&](const char* rel) {
    const fs::path p = root / rel;
    return fs::is_regular_file(p, ec) ? p.string() : std::string();
  };
  f.imu_csv = file("imu0/data.csv");
  f.imu_yaml = file("imu0/sensor.yaml");
  f.gt_csv = file("state_groundtruth_estimate0/data.csv");
  for (int i = 0; i < 16; ++i) {
    const fs::path c = root / ("cam" + std::to_string(i));
    if (fs::is_directory(c, ec)) f.camera_dirs.push_back(c.string());
  }
  if (!fs::is_directory(root / "imu0", ec) && !fs::is_directory(root / "state_groundtruth_estimate0", ec))
    throw std::runtime_error(dir + ": not a EuRoC folder (no mav0/imu0 or state_groundtruth_estimate0)");
  return f;
}

std::vector<ImuSample> readEurocImu(LineReader& lr) {
  std::vector<ImuSample> out;
  Timestamp last = 0;
  forEachRecord(lr, [&](std::string_view line) {
    std::string_view f[7];
    requireFields(lr, line, ',', f, 7, "timestamp_ns,wx,wy,wz,ax,ay,az");
    ImuSample s;
    s.t_ns = fieldInt(lr, f[0], "timestamp");
    s.gyro = Vec3(fieldDouble(lr, f[1], "w_x"), fieldDouble(lr, f[2], "w_y"), fieldDouble(lr, f[3], "w_z"));
    s.accel = Vec3(fieldDouble(lr, f[4], "a_x"), fieldDouble(lr, f[5], "a_y"), fieldDouble(lr, f[6], "a_z"));
    checkBounded(lr, s.gyro, kMaxAbsRate, "gyro", "rad/s");
    checkBounded(lr, s.accel, kMaxAbsRate, "accel", "m/s^2");
    checkTimeOrder(lr, s.t_ns, &last, true, out.empty());
    out.push_back(s);
  });
  return out;
}

std::vector<ImuSample> readEurocImu(const std::string& path) {
  LineReader lr(path);
  return readEurocImu(lr);
}

void writeEurocImu(const std::string& path, const std::vector<ImuSample>& imu, bool overwrite) {
  TextOut o(path, overwrite);
  o.str("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
        "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n");
  for (const ImuSample& s : imu) o.integer(s.t_ns).vec(s.gyro, ',').vec(s.accel, ',').ch('\n');
  o.close();
}

std::vector<NavState> readEurocGroundTruth(LineReader& lr) {
  std::vector<NavState> out;
  Timestamp last = 0;
  forEachRecord(lr, [&](std::string_view line) {
    std::string_view f[17];
    requireFields(lr, line, ',', f, 17,
                  "timestamp_ns,px,py,pz,qw,qx,qy,qz,vx,vy,vz,bwx,bwy,bwz,bax,bay,baz");
    static const char* names[17] = {"timestamp", "p_x", "p_y", "p_z", "q_w", "q_x", "q_y", "q_z", "v_x",
                                    "v_y", "v_z", "b_w_x", "b_w_y", "b_w_z", "b_a_x", "b_a_y", "b_a_z"};
    double v[17];
    for (int i = 1; i < 17; ++i) v[i] = fieldDouble(lr, f[i], names[i]);
    NavState s;
    s.t_ns = fieldInt(lr, f[0], "timestamp");
    s.T_w_b = SE3d(fieldQuat(lr, v[5], v[6], v[7], v[4]), Vec3(v[1], v[2], v[3]));
    s.v_w = Vec3(v[8], v[9], v[10]);
    s.b_g = Vec3(v[11], v[12], v[13]);
    s.b_a = Vec3(v[14], v[15], v[16]);
    checkBounded(lr, s.T_w_b.translation(), kMaxAbsPosition, "position", "m");
    checkBounded(lr, s.v_w, kMaxAbsRate, "velocity", "m/s");
    checkBounded(lr, s.b_g, kMaxAbsRate, "gyroscope bias", "rad/s");
    checkBounded(lr, s.b_a, kMaxAbsRate, "accelerometer bias", "m/s^2");
    checkTimeOrder(lr, s.t_ns, &last, true, out.empty());
    out.push_back(s);
  });
  return out;
}

std::vector<NavState> readEurocGroundTruth(const std::string& path) {
  LineReader lr(path);
  return readEurocGroundTruth(lr);
}

void writeEurocGroundTruth(const std::string& path, const std::vector<NavState>& states,
                           bool overwrite) {
  TextOut o(path, overwrite);
  o.str("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
        "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
        "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
        "b_a_RS_S_z [m s^-2]\n");
  for (const NavState& s : states) {
    const Eigen::Quaterniond& q = s.T_w_b.quat();
    o.integer(s.t_ns).vec(s.T_w_b.translation(), ',');
    o.ch(',').num(q.w()).ch(',').num(q.x()).ch(',').num(q.y()).ch(',').num(q.z());
    o.vec(s.v_w, ',').vec(s.b_g, ',').vec(s.b_a, ',').ch('\n');
  }
  o.close();
}

EurocSensor parseEurocSensorYaml(const std::string& text, const std::string& name) {
  const YAML::Node root = loadYaml(text, name);
  EurocSensor s;
  try {
    if (root["sensor_type"].IsDefined()) s.sensor_type = root["sensor_type"].Scalar();
    if (root["T_BS"].IsDefined()) s.T_b_s = asTransform(root["T_BS"], "T_BS", name);
    if (root["rate_hz"].IsDefined()) s.rate_hz = asDouble(root["rate_hz"], "rate_hz", name);
    s.is_camera = s.sensor_type == "camera" || root["intrinsics"].IsDefined();
    if (s.is_camera) {
      CameraModel& c = s.camera;
      const YAML::Node res = required(root, "resolution", name);
      if (!res.IsSequence() || res.size() != 2) yamlFail(name, res, "'resolution' must be [width, height]");
      c.width = asInt(res[0], "resolution", name);
      c.height = asInt(res[1], "resolution", name);
      if (root["camera_model"].IsDefined() && root["camera_model"].Scalar() != "pinhole")
        yamlFail(name, root["camera_model"], "camera_model '" + root["camera_model"].Scalar() +
                                                 "' unsupported (pinhole only)");
      const std::vector<double> k = asMatrixData(required(root, "intrinsics", name), "intrinsics", name, 4, 1);
      c.fx = k[0];
      c.fy = k[1];
      c.cx = k[2];
      c.cy = k[3];
      if (root["distortion_model"].IsDefined()) {
        try {
          c.distortion = distortionFromName(root["distortion_model"].Scalar());
        } catch (const std::runtime_error& e) {
          yamlFail(name, root["distortion_model"], e.what());
        }
      }
      std::vector<double> d;
      if (root["distortion_coefficients"].IsDefined())
        d = asDoubles(root["distortion_coefficients"], "distortion_coefficients", name);
      const std::size_t need_min = c.distortion == Distortion::None ? 0 : 4;
      const std::size_t need_max = c.distortion == Distortion::RadTan ? 5 : need_min;
      if (d.size() < need_min || d.size() > need_max)
        yamlFail(name, root, "wrong number of distortion_coefficients (" + std::to_string(d.size()) + ")");
      for (std::size_t i = 0; i < d.size(); ++i) c.dist[i] = d[i];
      c.validate(name);
    }
    if (root["gyroscope_noise_density"].IsDefined()) {
      s.has_imu_noise = true;
      s.imu_noise.gyro_noise_density = asDouble(root["gyroscope_noise_density"], "gyroscope_noise_density", name);
      s.imu_noise.gyro_random_walk = asDouble(required(root, "gyroscope_random_walk", name), "gyroscope_random_walk", name);
      s.imu_noise.accel_noise_density = asDouble(required(root, "accelerometer_noise_density", name), "accelerometer_noise_density", name);
      s.imu_noise.accel_random_walk = asDouble(required(root, "accelerometer_random_walk", name), "accelerometer_random_walk", name);
      if (s.rate_hz > 0) s.imu_noise.rate_hz = s.rate_hz;
    }
  } catch (const YAML::Exception& e) {
    throw ParseError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.msg);
  }
  return s;
}

EurocSensor readEurocSensorYaml(const std::string& path) {
  return parseEurocSensorYaml(readWholeFile(path), path);
}

}  // namespace gpeio::io

// Kalibr camchain / IMU YAML readers and writers (and the rpg "ncamera" layout).
#include "gpeio/core/io/kalibr.h"

#include <cctype>
#include <filesystem>

#include "gpeio/core/io/ecd.h"
#include "io_util.h"
#include "io_yaml_util.h"

namespace gpeio::io {

using namespace detail;

namespace {

/// YAML 1.1 readers (PyYAML) need a '.' in a float with an exponent: 1e-05 -> 1.0e-05.
std::string yamlNum(double v) {
  std::string s = formatDouble(v);
  const auto e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

void setDistortion(CameraModel& cam, Distortion d, const std::vector<double>& c,
                   const YAML::Node& node, const std::string& name) {
  cam.distortion = d;
  cam.dist = {0, 0, 0, 0, 0};
  const std::size_t n = c.size();
  const bool ok = (d == Distortion::None && (n == 0 || std::all_of(c.begin(), c.end(), [](double x) { return x == 0; }))) ||
                  (d == Distortion::RadTan && (n == 4 || n == 5)) ||
                  (d == Distortion::Equidistant && n == 4);
  if (!ok)
    yamlFail(name, node, std::string("wrong number of distortion coefficients for ") +
                             distortionName(d) + ": " + std::to_string(n));
  if (d != Distortion::None)
    for (std::size_t i = 0; i < n; ++i) cam.dist[i] = c[i];
}

Distortion distortionAt(const YAML::Node& n, const std::string& name) {
  if (!n.IsScalar()) yamlFail(name, n, "distortion model must be a string");
  try {
    return distortionFromName(n.Scalar());
  } catch (const std::runtime_error& e) {
    yamlFail(name, n, e.what());
  }
}

void setIntrinsics(CameraModel& cam, const YAML::Node& n, const std::string& key,
                   const std::string& name) {
  const std::vector<double> k = asMatrixData(n, key, name, 4, 1);
  cam.fx = k[0];
  cam.fy = k[1];
  cam.cx = k[2];
  cam.cy = k[3];
  if (!(cam.fx > 0) || !(cam.fy > 0)) yamlFail(name, n, "focal lengths must be positive");
}

CameraImuCalib parseNCamera(const YAML::Node& root, const std::string& name, int idx,
                            bool require_extrinsics) {
  const YAML::Node cams = root["cameras"];
  if (!cams.IsSequence()) yamlFail(name, cams, "'cameras' must be a list");
  if (idx < 0 || idx >= static_cast<int>(cams.size()))
    yamlFail(name, cams, "camera index " + std::to_string(idx) + " not present (" +
                             std::to_string(cams.size()) + " cameras)");
  const YAML::Node entry = cams[static_cast<std::size_t>(idx)];
  const YAML::Node cam = required(entry, "camera", name);
  CameraImuCalib out;
  CameraModel& m = out.camera;
  m.width = asInt(required(cam, "image_width", name), "image_width", name);
  m.height = asInt(required(cam, "image_height", name), "image_height", name);
  if (cam["type"].IsDefined() && cam["type"].Scalar() != "pinhole")
    yamlFail(name, cam["type"], "camera type '" + cam["type"].Scalar() + "' unsupported (pinhole only)");
  setIntrinsics(m, required(cam, "intrinsics", name), "intrinsics", name);
  if (const YAML::Node d = cam["distortion"]; d.IsDefined()) {
    const Distortion dm = distortionAt(required(d, "type", name), name);
    std::vector<double> c;
    if (d["parameters"].IsDefined()) {
      const YAML::Node p = d["parameters"];
      c = p.IsMap() ? asDoubles(required(p, "data", name), "parameters.data", name)
                    : asDoubles(p, "parameters", name);
    }
    setDistortion(m, dm, c, d, name);
  }
  if (entry["T_B_C"].IsDefined()) {
    out.T_b_c = asTransform(entry["T_B_C"], "T_B_C", name);
  } else if (require_extrinsics) {
    yamlFail(name, entry, "missing key 'T_B_C'");
  }
  m.validate(name + ":" + std::to_string(nodeLine(cam)));
  return out;
}

CameraImuCalib parseCamchainEntry(const YAML::Node& cam, const std::string& name,
                                  bool require_extrinsics) {
  CameraImuCalib out;
  CameraModel& m = out.camera;
  if (cam["camera_model"].IsDefined() && cam["camera_model"].Scalar() != "pinhole")
    yamlFail(name, cam["camera_model"],
             "camera_model '" + cam["camera_model"].Scalar() + "' unsupported (pinhole only)");
  setIntrinsics(m, required(cam, "intrinsics", name), "intrinsics", name);
  const std::vector<int> res = [&] {
    const YAML::Node r = required(cam, "resolution", name);
    if (!r.IsSequence() || r.size() != 2) yamlFail(name, r, "'resolution' must be [width, height]");
    return std::vector<int>{asInt(r[0], "resolution", name), asInt(r[1], "resolution", name)};
  }();
  m.width = res[0];
  m.height = res[1];
  const Distortion dm = cam["distortion_model"].IsDefined()
                            ? distortionAt(cam["distortion_model"], name)
                            : Distortion::None;
  std::vector<double> c;
  if (cam["distortion_coeffs"].IsDefined())
    c = asDoubles(cam["distortion_coeffs"], "distortion_coeffs", name);
  setDistortion(m, dm, c, cam, name);
  if (cam["T_cam_imu"].IsDefined()) {
    out.T_b_c = asTransform(cam["T_cam_imu"], "T_cam_imu", name).inverse();
  } else if (cam["T_B_C"].IsDefined()) {
    out.T_b_c = asTransform(cam["T_B_C"], "T_B_C", name);
  } else if (cam["T_b_c"].IsDefined()) {
    out.T_b_c = asTransform(cam["T_b_c"], "T_b_c", name);
  } else if (require_extrinsics) {
    yamlFail(name, cam, "missing key 'T_cam_imu' (or T_B_C)");
  }
  if (cam["timeshift_cam_imu"].IsDefined())
    out.time_shift_s = asDouble(cam["timeshift_cam_imu"], "timeshift_cam_imu", name);
  m.validate(name + ":" + std::to_string(nodeLine(cam)));
  return out;
}

}  // namespace

CameraImuCalib parseKalibrCamchain(const std::string& text, const std::string& name, int idx,
                                   bool require_extrinsics) {
  const YAML::Node root = loadYaml(text, name);
  try {
    if (root["cameras"].IsDefined()) return parseNCamera(root, name, idx, require_extrinsics);
    const std::string key = "cam" + std::to_string(idx);
    const YAML::Node cam = root[key];
    if (!cam.IsDefined()) yamlFail(name, root, "missing key '" + key + "' (not a Kalibr camchain)");
    if (!cam.IsMap()) yamlFail(name, cam, "'" + key + "' must be a map");
    return parseCamchainEntry(cam, name, require_extrinsics);
  } catch (const YAML::Exception& e) {
    throw ParseError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.msg);
  }
}

CameraImuCalib readKalibrCamchain(const std::string& path, int idx, bool require_extrinsics) {
  return parseKalibrCamchain(readWholeFile(path), path, idx, require_extrinsics);
}

int countKalibrCameras(const std::string& path) {
  const YAML::Node root = loadYaml(readWholeFile(path), path);
  if (root["cameras"].IsDefined() && root["cameras"].IsSequence()) return static_cast<int>(root["cameras"].size());
  int n = 0;
  while (root["cam" + std::to_string(n)].IsDefined()) ++n;
  return n;
}

std::string formatKalibrCamchain(const CameraImuCalib& calib) {
  const CameraModel& c = calib.camera;
  std::string s = "cam0:\n  T_cam_imu:\n";
  s += formatMatrix4Rows(calib.T_b_c.inverse().matrix(), "  ");
  s += "  camera_model: pinhole\n";
  s += "  intrinsics: [" + yamlNum(c.fx) + ", " + yamlNum(c.fy) + ", " + yamlNum(c.cx) + ", " +
       yamlNum(c.cy) + "]\n";
  s += std::string("  distortion_model: ") + distortionName(c.distortion) + "\n";
  int n = 0;
  if (c.distortion == Distortion::RadTan) n = c.dist[4] != 0 ? 5 : 4;
  if (c.distortion == Distortion::Equidistant) n = 4;
  s += "  distortion_coeffs: [";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + yamlNum(c.dist[static_cast<std::size_t>(i)]);
  s += "]\n";
  s += "  resolution: [" + std::to_string(c.width) + ", " + std::to_string(c.height) + "]\n";
  s += "  timeshift_cam_imu: " + yamlNum(calib.time_shift_s) + "\n";
  s += "  rostopic: /cam0/image_raw\n";
  return s;
}

void writeKalibrCamchain(const std::string& path, const CameraImuCalib& calib, bool overwrite) {
  calib.camera.validate(path);
  TextOut o(path, overwrite);
  o.str(formatKalibrCamchain(calib));
  o.close();
}

ImuNoise parseKalibrImu(const std::string& text, const std::string& name) {
  YAML::Node root = loadYaml(text, name);
  if (!root["accelerometer_noise_density"].IsDefined() && root["imu0"].IsDefined() &&
      root["imu0"].IsMap())
    root = root["imu0"];
  auto get = [&](const char* key) {
    const double v = asDouble(required(root, key, name), key, name);
    if (!(v > 0)) yamlFail(name, root[key], std::string("'") + key + "' must be positive");
    return v;
  };
  ImuNoise n;
  n.accel_noise_density = get("accelerometer_noise_density");
  n.accel_random_walk = get("accelerometer_random_walk");
  n.gyro_noise_density = get("gyroscope_noise_density");
  n.gyro_random_walk = get("gyroscope_random_walk");
  n.rate_hz = get("update_rate");
  return n;
}

ImuNoise readKalibrImu(const std::string& path) { return parseKalibrImu(readWholeFile(path), path); }

std::string formatKalibrImu(const ImuNoise& n) {
  std::string s = "# Kalibr IMU noise model (continuous-time densities)\n";
  s += "accelerometer_noise_density: " + yamlNum(n.accel_noise_density) + "  # m/s^2/sqrt(Hz)\n";
  s += "accelerometer_random_walk: " + yamlNum(n.accel_random_walk) + "  # m/s^3/sqrt(Hz)\n";
  s += "gyroscope_noise_density: " + yamlNum(n.gyro_noise_density) + "  # rad/s/sqrt(Hz)\n";
  s += "gyroscope_random_walk: " + yamlNum(n.gyro_random_walk) + "  # rad/s^2/sqrt(Hz)\n";
  s += "update_rate: " + yamlNum(n.rate_hz) + "  # Hz\n";
  s += "rostopic: /imu0\n";
  return s;
}

void writeKalibrImu(const std::string& path, const ImuNoise& noise, bool overwrite) {
  TextOut o(path, overwrite);
  o.str(formatKalibrImu(noise));
  o.close();
}

namespace {

/// Whether cam0 of a parsed camchain root gives the camera-IMU transform.
bool camchainHasExtrinsics(const YAML::Node& root) {
  if (root["cameras"].IsDefined()) {
    const YAML::Node cams = root["cameras"];
    return cams.IsSequence() && cams.size() > 0 && cams[0].IsDefined() && cams[0].IsMap() &&
           cams[0]["T_B_C"].IsDefined();
  }
  const YAML::Node cam = root["cam0"];
  return cam.IsDefined() && cam.IsMap() && (cam["T_cam_imu"].IsDefined() || cam["T_B_C"].IsDefined() ||
                         cam["T_b_c"].IsDefined());
}

/// Whether a YAML root holds Kalibr IMU noise keys (top level or under imu0).
bool holdsImuNoise(const YAML::Node& root) {
  return root["accelerometer_noise_density"].IsDefined() ||
         (root["imu0"].IsDefined() && root["imu0"].IsMap() &&
          root["imu0"]["accelerometer_noise_density"].IsDefined());
}

}  // namespace

bool isKalibrYaml(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".yaml" || ext == ".yml";
}

std::string applyCalibrationFiles(DatasetCalibration& calib, const std::string& dataset,
                                  const CalibrationFiles& files) {
  std::string camera = calib.has_camera ? "the dataset (" + dataset + ")" : "none";
  std::string extrinsics = calib.extrinsics_known
                               ? "the dataset (" + dataset + ")"
                               : "identity (neither --calib nor the dataset gives it)";
  std::string noise = calib.imu_noise_known
                          ? "the dataset (" + dataset + ")"
                          : "the default DAVIS densities (neither --imu-calib nor the dataset gives them)";
  if (!files.camchain.empty() && !isKalibrYaml(files.camchain)) {
    // An ECD calib.txt: intrinsics only, so T_b_c and the time shift stay the dataset's.
    const int w = calib.has_camera ? calib.camera_imu.camera.width : 0;
    const int h = calib.has_camera ? calib.camera_imu.camera.height : 0;
    calib.camera_imu.camera = readEcdCalib(files.camchain, w, h);
    calib.has_camera = true;
    camera = files.camchain + " (--calib, ECD calib.txt)";
  } else if (!files.camchain.empty()) {
    const std::string text = readWholeFile(files.camchain);
    const YAML::Node root = loadYaml(text, files.camchain);
    const bool has_T = camchainHasExtrinsics(root);
    const CameraImuCalib c = parseKalibrCamchain(text, files.camchain, 0, false);
    calib.camera_imu.camera = c.camera;
    calib.camera_imu.time_shift_s = c.time_shift_s;
    calib.has_camera = true;
    camera = files.camchain + " (--calib, cam0)";
    if (has_T) {
      calib.camera_imu.T_b_c = c.T_b_c;
      calib.extrinsics_known = true;
      extrinsics = files.camchain + " (--calib)";
    }
    if (files.imu.empty() && holdsImuNoise(root)) {
      calib.imu_noise = parseKalibrImu(text, files.camchain);
      calib.imu_noise_known = true;
      noise = files.camchain + " (--calib)";
    }
  }
  if (!files.imu.empty()) {
    calib.imu_noise = readKalibrImu(files.imu);
    calib.imu_noise_known = true;
    noise = files.imu + " (--imu-calib)";
  }
  return "camera: " + camera + "\nT_b_c: " + extrinsics + "\nIMU noise: " + noise + "\n";
}

}  // namespace gpeio::io

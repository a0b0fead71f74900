// Strict YAML map reader for scene files (see scene_yaml.h).
#include "scene_yaml.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gpeio/sim/trajectory.h"

namespace gpeio::sim::detail {

namespace {
std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

MapReader::MapReader(std::string file, const YAML::Node& node, std::string path)
    : file_(std::move(file)), node_(node), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    failAt(node_, "", "expected a map of key: value");
  }
}

void MapReader::failAt(const YAML::Node& n, const std::string& key, const std::string& what) const {
  std::ostringstream os;
  os << file_;
  if (n && n.Mark().line >= 0) os << ":" << (n.Mark().line + 1);
  const std::string kp = key.empty() ? path_ : keyPath(key);
  if (!kp.empty()) os << ": key '" << kp << "'";
  os << ": " << what;
  throw std::runtime_error(os.str());
}

void MapReader::fail(const std::string& key, const std::string& what) const {
  if (has(key)) failAt(node_[key], key, what);
  failAt(node_, key, what);
}

bool MapReader::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YAML::Node MapReader::node(const std::string& key) {
  used_.insert(key);
  if (!has(key)) fail(key, "required key is missing");
  return node_[key];
}

MapReader MapReader::sub(const std::string& key) {
  used_.insert(key);
  if (!has(key)) return MapReader(file_, YAML::Node(), keyPath(key));
  return MapReader(file_, node_[key], keyPath(key));
}

namespace {
double asReal(const MapReader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) r.failAt(n, key, "expected a number");
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) r.failAt(n, key, "value must be finite");
    if (std::abs(v) > kMaxAbsNumber)
      r.failAt(n, key, "value " + fmt(v) + " is out of range (scene numbers must be within +-" +
                           fmt(kMaxAbsNumber) + ")");
    return v;
  } catch (const YAML::BadConversion&) {
    r.failAt(n, key, "expected a number, got '" + n.Scalar() + "'");
  }
}
}  // namespace

double MapReader::real(const std::string& key, double def, double lo, double hi, bool lo_open) {
  used_.insert(key);
  if (!has(key)) return def;
  const double v = asReal(*this, node_[key], key);
  if (v < lo || v > hi || (lo_open && v <= lo)) {
    failAt(node_[key], key,
           "value " + fmt(v) + " is out of range " + (lo_open ? "(" : "[") + fmt(lo) + ", " +
               fmt(hi) + "]");
  }
  return v;
}

double MapReader::requiredReal(const std::string& key, double lo, double hi, bool lo_open) {
  if (!has(key)) fail(key, "required key is missing");
  return real(key, 0, lo, hi, lo_open);
}

std::int64_t MapReader::integer(const std::string& key, std::int64_t def, std::int64_t lo,
                                std::int64_t hi) {
  used_.insert(key);
  if (!has(key)) return def;
  const YAML::Node n = node_[key];
  std::int64_t v = 0;
  try {
    if (!n.IsScalar()) throw YAML::BadConversion(n.Mark());
    v = n.as<std::int64_t>();
  } catch (const YAML::BadConversion&) {
    failAt(n, key, "expected an integer, got '" + (n.IsScalar() ? n.Scalar() : "?") + "'");
  }
  if (v < lo || v > hi) {
    failAt(n, key,
           "value " + std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
  }
  return v;
}

std::uint64_t MapReader::unsignedInt(const std::string& key, std::uint64_t def) {
  used_.insert(key);
  if (!has(key)) return def;
  const YAML::Node n = node_[key];
  try {
    if (!n.IsScalar() || n.Scalar().find('-') != std::string::npos) {
      throw YAML::BadConversion(n.Mark());
    }
    return n.as<std::uint64_t>();
  } catch (const YAML::BadConversion&) {
    failAt(n, key, "expected a non-negative integer");
  }
}

bool MapReader::boolean(const std::string& key, bool def) {
  used_.insert(key);
  if (!has(key)) return def;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::BadConversion&) {
    failAt(node_[key], key, "expected true or false");
  }
}

std::string MapReader::str(const std::string& key, const std::string& def) {
  used_.insert(key);
  if (!has(key)) return def;
  if (!node_[key].IsScalar()) failAt(node_[key], key, "expected a string");
  return node_[key].Scalar();
}

std::string MapReader::requiredStr(const std::string& key) {
  if (!has(key)) fail(key, "required key is missing");
  return str(key, "");
}

std::vector<double> MapReader::list(const std::string& key, size_t min_n, size_t max_n) {
  const YAML::Node n = node(key);
  if (!n.IsSequence()) failAt(n, key, "expected a list of numbers");
  if (n.size() < min_n || n.size() > max_n) {
    failAt(n, key,
           "expected " + (min_n == max_n ? std::to_string(min_n)
                                         : std::to_string(min_n) + " to " + std::to_string(max_n)) +
               " numbers, got " + std::to_string(n.size()));
  }
  std::vector<double> v;
  for (const YAML::Node& e : n) v.push_back(asReal(*this, e, key));
  return v;
}

Vec3 MapReader::vec3(const std::string& key, const Vec3& def, double lo, double hi) {
  used_.insert(key);
  if (!has(key)) return def;
  const std::vector<double> v = list(key, 3, 3);
  for (double x : v)
    if (x < lo || x > hi)
      failAt(node_[key], key, "value " + fmt(x) + " is out of range [" + fmt(lo) + ", " + fmt(hi) + "]");
  return Vec3(v[0], v[1], v[2]);
}

SE3d MapReader::pose(const std::string& key, const SE3d& def) {
  used_.insert(key);
  if (!has(key)) return def;
  MapReader r = sub(key);
  const SE3d T = r.poseHere();
  r.done();
  return T;
}

SE3d MapReader::poseHere() {
  const Vec3 p = vec3("position", Vec3::Zero());
  int n_rot = int(has("rotation")) + int(has("rotation_rpy_deg")) + int(has("look_at"));
  if (n_rot > 1) fail("rotation", "give at most one of rotation, rotation_rpy_deg, look_at");
  SO3d R;
  if (has("rotation")) {
    const std::vector<double> q = list("rotation", 4, 4);
    const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    if (std::abs(quat.norm() - 1.0) > 1e-3) {
      fail("rotation", "quaternion [qx qy qz qw] must have unit norm (got " + fmt(quat.norm()) + ")");
    }
    R = SO3d(quat);
  } else if (has("rotation_rpy_deg")) {
    const std::vector<double> a = list("rotation_rpy_deg", 3, 3);
    const double d = M_PI / 180.0;
    R = SO3d::exp(Vec3(0, 0, a[2] * d)) * SO3d::exp(Vec3(0, a[1] * d, 0)) *
        SO3d::exp(Vec3(a[0] * d, 0, 0));
  } else if (has("look_at")) {
    const Vec3 target = vec3("look_at", Vec3::Zero());
    try {
      R = lookAtRotation(p, target);
    } catch (const std::invalid_argument& e) {
      fail("look_at", e.what());
    }
  }
  return SE3d(R, p);
}

void MapReader::done() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!used_.count(k)) failAt(kv.first, k, "unknown key");
  }
}

}  // namespace gpeio::sim::detail

// Private: strict YAML map reading for scene files. Every read marks the key as used;
// done() rejects unknown keys. Errors are "<file>:<line>: key '<path>': <what>".
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "gpeio/core/se3.h"

namespace gpeio::sim::detail {

/// Largest magnitude of any number in a scene file (every key without a tighter range): far
/// beyond any scene (positions, rates), small enough that the motion and the IMU it implies
/// stay finite.
constexpr double kMaxAbsNumber = 1e9;

class MapReader {
 public:
  /// node must be a map (or null/absent = empty map); path is the key path of the node.
  MapReader(std::string file, const YAML::Node& node, std::string path);

  bool has(const std::string& key) const;
  /// Raw child node (marks the key used); throws if absent.
  YAML::Node node(const std::string& key);
  MapReader sub(const std::string& key);  ///< child map (empty if absent)

  double real(const std::string& key, double def, double lo = -std::numeric_limits<double>::max(),
              double hi = std::numeric_limits<double>::max(), bool lo_open = false);
  double requiredReal(const std::string& key, double lo, double hi, bool lo_open = false);
  std::int64_t integer(const std::string& key, std::int64_t def, std::int64_t lo, std::int64_t hi);
  std::uint64_t unsignedInt(const std::string& key, std::uint64_t def);
  bool boolean(const std::string& key, bool def);
  std::string str(const std::string& key, const std::string& def);
  std::string requiredStr(const std::string& key);
  /// A list of numbers with size in [min_n, max_n].
  std::vector<double> list(const std::string& key, size_t min_n, size_t max_n);
  /// Three numbers, each in [lo, hi].
  Vec3 vec3(const std::string& key, const Vec3& def, double lo = -kMaxAbsNumber,
            double hi = kMaxAbsNumber);
  /// <pose> map (see scene.h); def if absent.
  SE3d pose(const std::string& key, const SE3d& def);
  /// Parses the current map itself as a <pose> (keys position/rotation/rotation_rpy_deg/look_at).
  SE3d poseHere();

  /// Throws for the first key that was never read.
  void done() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  [[noreturn]] void failAt(const YAML::Node& n, const std::string& key,
                           const std::string& what) const;
  const std::string& file() const { return file_; }
  std::string keyPath(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const YAML::Node& self() const { return node_; }

 private:
  std::string file_;
  YAML::Node node_;
  std::string path_;
  mutable std::set<std::string> used_;
};

}  // namespace gpeio::sim::detail

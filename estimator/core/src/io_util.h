// Private helpers of the io_*.cpp readers and writers (not installed, not public API).
#pragma once

#include <cmath>
#include <filesystem>
#include <string>

#include "gpeio/core/io/output_file.h"
#include "gpeio/core/io/text.h"

namespace gpeio::io::detail {

/// Calls f(line) for every line that is not blank or a '#' comment.
template <typename F>
void forEachRecord(LineReader& lr, F&& f) {
  std::string_view line;
  while (lr.next(line)) {
    if (isBlankOrComment(line)) continue;
    f(line);
  }
}

/// Hamilton quaternion from file values; must have norm within 1e-2 of 1 (then renormalised).
inline Eigen::Quaterniond fieldQuat(const LineReader& lr, double qx, double qy, double qz,
                                    double qw) {
  Eigen::Quaterniond q(qw, qx, qy, qz);
  const double n = q.norm();
  if (!(std::abs(n - 1.0) < 1e-2))
    lr.fail("quaternion norm " + formatDouble(n) + " is not 1 (expected a unit quaternion)");
  q.coeffs() /= n;
  return q;
}

/// Requires t > last (strict) or t >= last; `last` is updated.
inline void checkTimeOrder(const LineReader& lr, Timestamp t, Timestamp* last, bool strict,
                           bool first) {
  if (!first && (strict ? t <= *last : t < *last)) {
    lr.fail(std::string("timestamp ") + formatNsAsSeconds(t) + " s is " +
            (t == *last ? "repeated" : "smaller than the previous ") +
            (t == *last ? "" : formatNsAsSeconds(*last) + " s") +
            (strict ? " (timestamps must be strictly increasing)" : " (timestamps must not decrease)"));
  }
  *last = t;
}

/// Buffered text writer over OutputFile (PATH.partial, renamed at close(); every write checked).
class TextOut {
 public:
  TextOut(const std::string& path, bool overwrite)
      : f_(path, overwrite ? OutputFile::Mode::Replace : OutputFile::Mode::Create) {}
  TextOut& str(std::string_view s) {
    f_.write(s);
    return *this;
  }
  TextOut& ch(char c) { return str(std::string_view(&c, 1)); }
  TextOut& num(double v) {
    char b[40];
    return str(std::string_view(b, static_cast<std::size_t>(formatDouble(v, b))));
  }
  TextOut& sec(Timestamp t) {
    char b[40];
    return str(std::string_view(b, static_cast<std::size_t>(formatNsAsSeconds(t, b))));
  }
  TextOut& integer(std::int64_t v) { return str(std::to_string(v)); }
  /// " v0 v1 v2" (each preceded by sep)
  TextOut& vec(const Eigen::Ref<const Eigen::VectorXd>& v, char sep = ' ') {
    for (Eigen::Index i = 0; i < v.size(); ++i) ch(sep).num(v[i]);
    return *this;
  }
  void close() { f_.commit(); }

 private:
  OutputFile f_;
};

inline std::string parentDir(const std::string& path) {
  const std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

inline void requireFinite(const Eigen::Ref<const Eigen::VectorXd>& v, const std::string& what) {
  if (!v.allFinite()) throw std::invalid_argument(what + ": non-finite value");
}

}  // namespace gpeio::io::detail

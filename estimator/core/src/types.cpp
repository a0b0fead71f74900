#include "gpeio/core/types.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gpeio/core/io/text.h"

namespace gpeio {

Timestamp fromSecondsChecked(double t_s, const std::string& what) {
  if (!std::isfinite(t_s) || std::abs(t_s) > kMaxAbsSeconds)
    throw std::invalid_argument(what + ": " + io::formatDouble(t_s) +
                                " s is not a finite time within +-9.2e9 s (the int64 "
                                "nanosecond range)");
  return fromSeconds(t_s);
}

ImuSpread imuSpread(const std::vector<ImuSample>& imu, Timestamp from_ns, Timestamp to_ns) {
  ImuSpread r;
  Vec3 sg = Vec3::Zero(), sa = Vec3::Zero();
  for (const ImuSample& s : imu) {  // every sample: the test must not assume sorted input
    if (s.t_ns < from_ns || s.t_ns > to_ns) continue;
    r.gyro_mean += s.gyro;
    r.accel_mean += s.accel;
    sg += s.gyro.cwiseAbs2();
    sa += s.accel.cwiseAbs2();
    ++r.n;
  }
  if (r.n == 0) return r;
  r.gyro_mean /= r.n;
  r.accel_mean /= r.n;
  r.gyro_std = std::sqrt(std::max(0.0, (sg / r.n - r.gyro_mean.cwiseAbs2()).maxCoeff()));
  r.accel_std = std::sqrt(std::max(0.0, (sa / r.n - r.accel_mean.cwiseAbs2()).maxCoeff()));
  return r;
}

}  // namespace gpeio

#include "gpeio/inertial/wnoa_qc.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gpeio {

namespace {

struct TwistSample {
  Timestamp t_ns;
  Vec6 varpi;
};

/// Body twists at every sample of imu[first, last] by strapdown from `ref` at sample `r`.
std::vector<TwistSample> strapdownTwists(const std::vector<ImuSample>& imu, size_t first,
                                         size_t last, size_t r, const NavState& ref,
                                         const Vec3& g_w) {
  const size_t n = last - first + 1;
  std::vector<SO3d> R(n);
  std::vector<Vec3> v(n);
  // The reference state is at ref.t_ns; move it to sample r first (|dt| < one sample period).
  {
    const double dt = toSeconds(imu[r].t_ns - ref.t_ns);
    const Vec3 w = imu[r].gyro - ref.b_g;
    const Vec3 f = imu[r].accel - ref.b_a;
    R[r - first] = ref.T_w_b.so3() * SO3d::exp(w * dt);
    v[r - first] = ref.v_w + (ref.T_w_b.so3() * f + g_w) * dt;
  }
  for (size_t k = r; k < last; ++k) {  // forwards
    const double dt = toSeconds(imu[k + 1].t_ns - imu[k].t_ns);
    const Vec3 w = 0.5 * (imu[k].gyro + imu[k + 1].gyro) - ref.b_g;
    const size_t i = k - first;
    R[i + 1] = R[i] * SO3d::exp(w * dt);
    const Vec3 a = 0.5 * (R[i] * (imu[k].accel - ref.b_a) + R[i + 1] * (imu[k + 1].accel - ref.b_a));
    v[i + 1] = v[i] + (a + g_w) * dt;
  }
  for (size_t k = r; k > first; --k) {  // backwards
    const double dt = toSeconds(imu[k].t_ns - imu[k - 1].t_ns);
    const Vec3 w = 0.5 * (imu[k].gyro + imu[k - 1].gyro) - ref.b_g;
    const size_t i = k - first;
    R[i - 1] = R[i] * SO3d::exp(-w * dt);
    const Vec3 a = 0.5 * (R[i] * (imu[k].accel - ref.b_a) + R[i - 1] * (imu[k - 1].accel - ref.b_a));
    v[i - 1] = v[i] - (a + g_w) * dt;
  }
  std::vector<TwistSample> out(n);
  for (size_t i = 0; i < n; ++i) {
    out[i].t_ns = imu[first + i].t_ns;
    out[i].varpi << R[i].inverse() * v[i], imu[first + i].gyro - ref.b_g;
  }
  return out;
}

}  // namespace

Mat6 wnoaQcFromImu(const std::vector<ImuSample>& imu, Timestamp t_begin_ns, Timestamp t_end_ns,
                   Timestamp lag_ns, const NavState& ref, const Vec3& gravity_w,
                   const ImuNoise& noise, const Mat6& floor_Qc, double scale) {
  if (lag_ns <= 0) throw std::invalid_argument("wnoaQcFromImu: lag must be positive");
  if (t_end_ns <= t_begin_ns)
    throw std::invalid_argument("wnoaQcFromImu: empty span [" + std::to_string(t_begin_ns) +
                                ", " + std::to_string(t_end_ns) + "] ns");
  for (int i = 0; i < 6; ++i)
    if (!(floor_Qc(i, i) > 0.0))
      throw std::invalid_argument("wnoaQcFromImu: the floor Qc's diagonal must be positive");
  if (!(scale >= 0.0)) throw std::invalid_argument("wnoaQcFromImu: scale must be >= 0");

  Mat6 Qc = Mat6::Zero();
  for (int i = 0; i < 6; ++i) Qc(i, i) = floor_Qc(i, i);
  const auto byTime = [](const ImuSample& s, Timestamp t) { return s.t_ns < t; };
  const auto lo = std::lower_bound(imu.begin(), imu.end(), t_begin_ns, byTime);
  const auto hi = std::lower_bound(imu.begin(), imu.end(), t_end_ns + 1, byTime);
  if (hi - lo < 2) return Qc;
  const size_t first = static_cast<size_t>(lo - imu.begin());
  const size_t last = static_cast<size_t>(hi - imu.begin()) - 1;
  // Reference sample: the one nearest ref.t_ns inside the span.
  size_t r = static_cast<size_t>(
      std::lower_bound(imu.begin() + first, imu.begin() + last + 1, ref.t_ns, byTime) -
      imu.begin());
  r = std::min(r, last);
  if (r > first && ref.t_ns - imu[r - 1].t_ns < imu[r].t_ns - ref.t_ns) --r;

  const std::vector<TwistSample> tw = strapdownTwists(imu, first, last, r, ref, gravity_w);
  Vec6 sum = Vec6::Zero();
  double lag_sum_s = 0.0;
  int pairs = 0;
  size_t j = 0;
  for (size_t i = 0; i < tw.size(); ++i) {
    const Timestamp target = tw[i].t_ns + lag_ns;
    if (target > tw.back().t_ns) break;
    j = std::max(j, i + 1);
    while (j + 1 < tw.size() && tw[j].t_ns < target) ++j;
    if (j > i + 1 && target - tw[j - 1].t_ns < tw[j].t_ns - target) --j;
    const Vec6 d = tw[j].varpi - tw[i].varpi;
    sum += d.cwiseProduct(d);
    lag_sum_s += toSeconds(tw[j].t_ns - tw[i].t_ns);
    ++pairs;
  }
  if (pairs == 0 || !(lag_sum_s > 0.0)) return Qc;
  // mean(d^2) / mean(lag): the PSD of a random walk, robust to a slightly uneven sample grid.
  const double lag_s = lag_sum_s / pairs;
  const double n_v = noise.accel_noise_density * noise.accel_noise_density;
  const double n_w =
      2.0 * noise.gyro_noise_density * noise.gyro_noise_density * noise.rate_hz / lag_s;
  Vec6 psd = sum / lag_sum_s;
  psd.head<3>().array() -= n_v;
  psd.tail<3>().array() -= n_w;
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(psd[i])) continue;
    Qc(i, i) = std::max(floor_Qc(i, i), scale * psd[i]);
  }
  return Qc;
}

}  // namespace gpeio

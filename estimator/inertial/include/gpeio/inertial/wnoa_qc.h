// Adaptive WNOA power spectral density: Qc estimated locally from the IMU (empirical Bayes).
//
// The WNOA prior models the body twist varpi = [v_b; omega_b] as a random walk,
// varpi(t + dt) - varpi(t) ~ N(0, Qc dt). A fixed Qc = 0.05 I (the paper's value) matches slow
// hand-held motion but not the Event Camera Dataset's poster_6dof: measured on its ground truth,
// E[d omega^2]/dt is 30 to 400 rad^2/s^3 per axis, so a fixed prior is 10^3 times too tight,
// fights the IMU factors and makes the WNOA interpolation of CT-IMU lose vision
// (reports/backend/adaptive_qc.md).
//
// The estimate, per axis i, over the IMU history [t_begin, t_end]:
//   varpi(t_k) at every sample by strapdown integration (midpoint, bias-corrected) from a known
//   state at t_ref (forwards and backwards), v_b = R_w_b^T v_w, omega_b = gyro - b_g;
//   Qc_ii = max(floor_ii, scale * (mean_k (varpi_i(t_k + lag) - varpi_i(t_k))^2 / lag - n_i))
// over all sample pairs lag apart (overlapping differences); off-diagonal terms are zero.
// n_i removes the IMU white noise's share of the differences (from the noise model):
// 2 sigma_g^2 rate / lag for omega (the sample variance is sigma_g^2 rate) and sigma_a^2 for
// v_b (the integrated accelerometer noise grows as sigma_a^2 lag). Errors of the reference
// tilt enter v_b through gravity: 1 deg gives ~0.17 m/s^2 of spurious body acceleration,
// ~1.5e-3 m^2/s^3 at lag 0.05 s, far below the 0.05 floor.
#pragma once

#include <vector>

#include "gpeio/core/types.h"
#include "gpeio/inertial/inertial_config.h"  // AdaptiveQcConfig

namespace gpeio {

/// Per-axis empirical PSD of the body twist from IMU samples in [t_begin_ns, t_end_ns], as
/// described above, floored by `floor_Qc`'s diagonal. `ref` is the navigation state at
/// ref.t_ns (inside the span) with its biases; `noise` is the IMU's noise model. Samples must be time-sorted. Throws
/// std::invalid_argument if lag_ns <= 0, the span is empty or floor_Qc's diagonal is not
/// positive; returns the floor when fewer than two samples lie lag_ns apart in the span.
Mat6 wnoaQcFromImu(const std::vector<ImuSample>& imu, Timestamp t_begin_ns, Timestamp t_end_ns,
                   Timestamp lag_ns, const NavState& ref, const Vec3& gravity_w,
                   const ImuNoise& noise, const Mat6& floor_Qc, double scale = 1.0);

}  // namespace gpeio

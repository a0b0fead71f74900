// Configuration of the inertial back-end pieces: discrete IMU preintegration, the IMU factor
// and the WNOA (white-noise-on-acceleration) GP prior on SE(3).
//
// Defaults:
//   * IMU noise = ImuNoise{} (gpeio/core/types.h), i.e. the Kalibr values of the DAVIS240C
//     MPU-6150 shipped with the Event Camera Dataset
//     (shared/data/ecd/calibration/davis_mpu6150.yaml): accelerometer_noise_density 0.1,
//     accelerometer_random_walk 0.002, gyroscope_noise_density 0.05, gyroscope_random_walk
//     4e-6, 1000 Hz. They are large compared with typical MEMS figures; they are kept as given.
//   * WNOA power spectral density Qc = 0.05 * I(6) (as in the paper), by default
//     adaptive: per interval, max(Qc, the twist's empirical PSD from the IMU).
//   * Integration scheme: midpoint (trapezoidal on the samples).
#pragma once

#include "gpeio/core/types.h"

namespace gpeio {

/// How the samples are combined over one integration step [t_k, t_k+1].
enum class IntegrationScheme {
  /// Forward Euler on the sample at t_k (Forster et al. 2016, eq. 26-28).
  Rectangle,
  /// Mean gyro of both ends for the rotation, mean of the two rotated accelerations for
  /// velocity and position (trapezoidal rule on the samples).
  Midpoint,
};

/// Configuration of Preintegrator.
struct PreintegrationConfig {
  ImuNoise noise{};                                   ///< Kalibr continuous-time densities
  IntegrationScheme scheme = IntegrationScheme::Midpoint;
};

/// Adaptive WNOA power spectral density (gpeio/inertial/wnoa_qc.h): each prior factor's Qc is
/// the larger of the fixed Qc and the twist's empirical PSD over the IMU history. window_s,
/// scale and lag_s are back-end settings, documented once in its settings table
/// (backend_settings.cpp, `gpeio settings`: qc_adaptive_window_s, _scale, _lag_s); the reasons
/// and measurements behind the defaults are in estimator/backend/README.md, section 2.
struct AdaptiveQcConfig {
  bool enabled = true;  ///< off: every prior factor uses the fixed Qc (the paper profile's)
  double window_s = 0.25;
  double scale = 1.0;
  double lag_s = 0.01;
};

/// Configuration of the WNOA SE(3) prior (the knot grid is BackendConfig::knot_dt_ns).
struct WnoaConfig {
  /// Power spectral density of the white-noise generalised acceleration, 6x6, ordered like
  /// the body twist [v_b; omega_b] (translation first). Units: m^2/s^3 and rad^2/s^3.
  Mat6 Qc = 0.05 * Mat6::Identity();
  /// Qc above is the floor when this is enabled (the default).
  AdaptiveQcConfig adaptive{};
};

/// Everything the inertial module needs, bundled for the back-end configuration files.
struct InertialConfig {
  PreintegrationConfig preintegration{};
  WnoaConfig wnoa{};
  Vec3 gravity_w = Vec3(0.0, 0.0, -9.81);  ///< gravity in the world frame (z up)
};

}  // namespace gpeio

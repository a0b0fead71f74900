// Tiny self-contained event generator for the front-end's tests and benchmark (NOT the
// simulator): an intensity function of image position and time is sampled on a fine time
// grid, and every pixel emits an event each time its log intensity crosses the next
// multiple of the contrast threshold, with the crossing time interpolated linearly between
// samples (the ideal DVS model). Deterministic: the only randomness (texture, per-pixel
// threshold mismatch, noise events) comes from mt19937_64 streams seeded by the configs.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "gpeio/core/image.h"
#include "gpeio/core/types.h"

namespace gpeio::frontend {

/// Smooth random texture on the plane: a periodic canvas of Gaussian blobs (random signs and
/// sizes), squashed into [lo, hi] with tanh((v - mean) / (1.5 std)) and sampled bilinearly.
class SyntheticTexture {
 public:
  struct Config {
    int size = 256;          ///< canvas period, px
    int num_blobs = 500;
    double sigma_min = 1.5;  ///< blob std-dev range, px
    double sigma_max = 5.0;
    double lo = 0.1, hi = 0.9;
    std::uint64_t seed = 1;
  };
  explicit SyntheticTexture(const Config& cfg);
  SyntheticTexture() : SyntheticTexture(Config{}) {}
  float sample(double X, double Y) const;

 private:
  int n_;
  std::vector<float> canvas_;
};

/// Rigid image-plane motion: a texture point X appears at x(t) = R(omega t)(X - c) + c + v t
/// (t in seconds from t0_ns).
struct PlanarMotion {
  Eigen::Vector2d velocity_px_s = Eigen::Vector2d::Zero();
  double omega_rad_s = 0;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Timestamp t0_ns = 0;
  Eigen::Vector2d textureToImage(const Eigen::Vector2d& X, Timestamp t_ns) const;
  Eigen::Vector2d imageToTexture(const Eigen::Vector2d& x, Timestamp t_ns) const;
};

/// Intensity in (0, 1] at image point (x, y) and time t_ns.
using IntensityFn = std::function<float(double x, double y, Timestamp t_ns)>;

/// The texture moving with the motion (tex is captured by reference: it must outlive the result).
IntensityFn movingTexture(const SyntheticTexture& tex, const PlanarMotion& motion);

struct EventGenConfig {
  int width = 160, height = 120;
  double contrast = 0.2;      ///< C for both polarities (log units)
  double sigma_contrast = 0;  ///< per-pixel fixed mismatch of C (std-dev)
  double log_eps = 1e-3;      ///< log(I + log_eps)
  Timestamp dt_ns = 250'000;  ///< sampling step; keep the motion per step well below 0.1 px
  double noise_rate_hz = 0;   ///< uniform noise events per pixel per second
  /// At reset each pixel's reference sits below its log intensity by U(0, this) x C (1: as the
  /// simulator's randomize_leak_phase); 0: at it.
  double initial_ref_phase = 0;
  std::uint64_t seed = 7;
};

class SyntheticEventGenerator {
 public:
  SyntheticEventGenerator(const EventGenConfig& cfg, IntensityFn fn);
  /// Sets the per-pixel reference log intensities at t0.
  void reset(Timestamp t0_ns);
  /// Samples up to t1_ns (last sample exactly at t1_ns) and appends the events, sorted by time.
  void advance(Timestamp t1_ns, std::vector<Event>* out);
  /// The intensity frame at t_ns (pixel centres), for detection.
  ImageF render(Timestamp t_ns) const;
  Timestamp time() const { return t_; }

 private:
  void sample(Timestamp t, std::vector<float>* logI) const;
  EventGenConfig cfg_;
  IntensityFn fn_;
  std::mt19937_64 rng_;
  Timestamp t_ = 0;
  std::vector<float> ref_, prev_, cur_, C_;
  std::vector<Event> step_;
};

}  // namespace gpeio::frontend

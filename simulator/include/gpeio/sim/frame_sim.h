// Intensity frames of the event camera's APS (DAVIS-style): frames at a fixed rate, each the
// average of blur_samples renders spread uniformly over the exposure (motion blur), with
// optional fixed per-pixel gain mismatch and per-frame read noise, clamped to [0, 1].
// A frame is stamped at mid-exposure (as ESIM): the renders are at
//   t_k = t_mid - exposure/2 + (k + 1/2) exposure / blur_samples,  k = 0 .. blur_samples-1
// (midpoint rule; blur_samples = 1 renders once at t_mid). The frame stays float; quantise
// with quantizeTo8Bit() only when writing an 8-bit PNG.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "gpeio/core/image.h"
#include "gpeio/core/types.h"

namespace gpeio::sim {

struct FrameSimConfig {
  double rate_hz = 20;                ///< frame rate
  Timestamp exposure_ns = 5'000'000;  ///< exposure time (>= 0; 0 = instantaneous)
  int blur_samples = 1;               ///< renders averaged over the exposure (>= 1)
  double gain_sigma = 0.0;       ///< fixed per-pixel relative gain mismatch (std dev), drawn once
  double read_noise_sigma = 0.0; ///< additive per-frame Gaussian noise (intensity units)
  std::uint64_t seed = 1;        ///< seeds the gain pattern and the read-noise stream
};

/// Renders the linear intensity image (size given by the simulator) at time t.
using RenderFn = std::function<void(Timestamp t_ns, ImageF& intensity)>;

/// One APS frame: values in [0, 1], stamped at mid-exposure.
struct ApsFrame {
  Timestamp t_ns = 0;
  ImageF image;
};

class FrameSimulator {
 public:
  /// Frames are at t_first + k / rate_hz (rounded to ns). Throws std::runtime_error naming the
  /// FrameSimConfig field on bad settings.
  FrameSimulator(int width, int height, const FrameSimConfig& config, Timestamp t_first);

  /// Mid-exposure time of the next frame captureNext() will produce.
  Timestamp nextFrameTime() const;
  /// Exposes the next frame (calls render blur_samples times) and advances to the one after.
  ApsFrame captureNext(const RenderFn& render);
  /// Exposes one frame centred at t_mid (does not change the frame counter; does advance the
  /// read-noise stream). Throws if render returns an image of the wrong size or non-finite
  /// values.
  ApsFrame expose(Timestamp t_mid, const RenderFn& render);

  const FrameSimConfig& config() const { return config_; }
  /// The fixed gain of pixel (x, y) (1 when gain_sigma = 0).
  double gain(int x, int y) const;

 private:
  int width_, height_;
  FrameSimConfig config_;
  Timestamp t_first_;
  std::int64_t next_index_ = 0;
  std::vector<float> gain_;  // empty when gain_sigma = 0
  std::mt19937_64 rng_read_;
  ImageF render_buf_;
  std::vector<double> accum_;
};

/// 8-bit quantisation for writing PNG files: round(255 * clamp(v, 0, 1)), row-major like ImageF.
/// Throws on a non-finite value.
std::vector<std::uint8_t> quantizeTo8Bit(const ImageF& image);

}  // namespace gpeio::sim

// FrameSimulator: see gpeio/sim/frame_sim.h.
#include "gpeio/sim/frame_sim.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "event_sim_rng.h"

namespace gpeio::sim {
namespace {

[[noreturn]] void fail(const std::string& msg) {
  throw std::runtime_error("FrameSimulator: " + msg);
}

}  // namespace

FrameSimulator::FrameSimulator(int width, int height, const FrameSimConfig& config,
                               Timestamp t_first)
    : width_(width), height_(height), config_(config), t_first_(t_first) {
  if (width < 1 || height < 1) fail("image size must be positive");
  if (!(config.rate_hz > 0.0) || !std::isfinite(config.rate_hz))
    fail("FrameSimConfig.rate_hz must be finite and > 0");
  if (config.exposure_ns < 0) fail("FrameSimConfig.exposure_ns must be >= 0");
  if (config.blur_samples < 1) fail("FrameSimConfig.blur_samples must be >= 1");
  if (!(config.gain_sigma >= 0.0) || !std::isfinite(config.gain_sigma))
    fail("FrameSimConfig.gain_sigma must be finite and >= 0");
  if (!(config.read_noise_sigma >= 0.0) || !std::isfinite(config.read_noise_sigma))
    fail("FrameSimConfig.read_noise_sigma must be finite and >= 0");
  if (double(config.exposure_ns) * 1e-9 * config.rate_hz > 1.0)
    fail("FrameSimConfig.exposure_ns is longer than the frame period 1/rate_hz");

  const std::size_t n = std::size_t(width) * std::size_t(height);
  if (config.gain_sigma > 0.0) {
    auto rng = event_rng::makeStream(config.seed, event_rng::kFrameGain);
    gain_.resize(n);
    for (auto& g : gain_) g = float(std::max(0.0, 1.0 + config.gain_sigma * event_rng::normal01(rng)));
  }
  rng_read_ = event_rng::makeStream(config.seed, event_rng::kFrameRead);
  accum_.resize(n);
}

Timestamp FrameSimulator::nextFrameTime() const {
  return t_first_ + std::llround(double(next_index_) * 1e9 / config_.rate_hz);
}

double FrameSimulator::gain(int x, int y) const {
  if (x < 0 || x >= width_ || y < 0 || y >= height_) fail("gain: pixel outside the image");
  return gain_.empty() ? 1.0 : double(gain_[std::size_t(y) * width_ + x]);
}

ApsFrame FrameSimulator::captureNext(const RenderFn& render) {
  ApsFrame f = expose(nextFrameTime(), render);
  ++next_index_;
  return f;
}

ApsFrame FrameSimulator::expose(Timestamp t_mid, const RenderFn& render) {
  if (!render) fail("expose: empty render callback");
  const int n_s = config_.blur_samples;
  const double E = double(config_.exposure_ns);
  std::fill(accum_.begin(), accum_.end(), 0.0);
  for (int k = 0; k < n_s; ++k) {
    const Timestamp t_k = t_mid + std::llround(-0.5 * E + (k + 0.5) * E / n_s);
    // reused buffer: the renderers overwrite every pixel (and resize a wrong size)
    if (render_buf_.width != width_ || render_buf_.height != height_) render_buf_ = ImageF(width_, height_);
    render(t_k, render_buf_);
    if (render_buf_.width != width_ || render_buf_.height != height_ ||
        render_buf_.data.size() != accum_.size()) {
      std::ostringstream os;
      os << "expose: render at t = " << t_k << " ns returned a " << render_buf_.width << "x"
         << render_buf_.height << " image, expected " << width_ << "x" << height_;
      fail(os.str());
    }
    for (std::size_t i = 0; i < accum_.size(); ++i) {
      const float v = render_buf_.data[i];
      if (!std::isfinite(v)) {
        std::ostringstream os;
        os << "expose: render at t = " << t_k << " ns returned a non-finite value at index " << i;
        fail(os.str());
      }
      accum_[i] += v;
    }
  }
  ApsFrame f;
  f.t_ns = t_mid;
  f.image = ImageF(width_, height_);
  const bool read = config_.read_noise_sigma > 0.0;
  for (std::size_t i = 0; i < accum_.size(); ++i) {
    double v = accum_[i] / n_s;  // exact for identical renders (float sum in double)
    if (!gain_.empty()) v *= gain_[i];
    if (read) v += config_.read_noise_sigma * event_rng::normal01(rng_read_);
    f.image.data[i] = float(std::clamp(v, 0.0, 1.0));
  }
  return f;
}

std::vector<std::uint8_t> quantizeTo8Bit(const ImageF& image) {
  std::vector<std::uint8_t> out(image.data.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const float v = image.data[i];
    if (!std::isfinite(v)) {
      std::ostringstream os;
      os << "quantizeTo8Bit: non-finite value at pixel (" << i % std::size_t(image.width) << ", "
         << i / std::size_t(image.width) << ")";
      throw std::runtime_error(os.str());
    }
    const float c = std::clamp(v, 0.f, 1.f);
    out[i] = std::uint8_t(std::lround(255.0f * c));
  }
  return out;
}

}  // namespace gpeio::sim

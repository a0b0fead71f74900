#include "gpeio/frontend/synthetic_events.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gpeio::frontend {

SyntheticTexture::SyntheticTexture(const Config& cfg) : n_(cfg.size) {
  if (n_ < 8) throw std::invalid_argument("SyntheticTexture: size must be >= 8");
  std::mt19937_64 rng(cfg.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> acc(size_t(n_) * n_, 0.0);
  for (int b = 0; b < cfg.num_blobs; ++b) {
    const double cx = U(rng) * n_, cy = U(rng) * n_;
    const double s = cfg.sigma_min + U(rng) * (cfg.sigma_max - cfg.sigma_min);
    const double amp = (U(rng) < 0.5 ? -1.0 : 1.0) * (0.5 + U(rng));
    const int r = int(std::ceil(3 * s));
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int x = int(std::floor(cx)) + dx, y = int(std::floor(cy)) + dy;
        const double ex = x - cx, ey = y - cy;
        const int px = ((x % n_) + n_) % n_, py = ((y % n_) + n_) % n_;
        acc[size_t(py) * n_ + px] += amp * std::exp(-(ex * ex + ey * ey) / (2 * s * s));
      }
  }
  // Squash (mean +- 1.5 std -> most of [lo, hi]) so the contrast does not depend on outliers.
  double mean = 0, var = 0;
  for (double v : acc) mean += v;
  mean /= double(acc.size());
  for (double v : acc) var += (v - mean) * (v - mean);
  const double sd = std::max(1e-12, std::sqrt(var / double(acc.size())));
  canvas_.resize(acc.size());
  for (size_t i = 0; i < acc.size(); ++i)
    canvas_[i] = float(0.5 * (cfg.lo + cfg.hi) +
                       0.5 * (cfg.hi - cfg.lo) * std::tanh((acc[i] - mean) / (1.5 * sd)));
}

float SyntheticTexture::sample(double X, double Y) const {
  const double fxr = std::floor(X), fyr = std::floor(Y);
  const float fx = float(X - fxr), fy = float(Y - fyr);
  int x0 = int(std::fmod(fxr, double(n_)));
  int y0 = int(std::fmod(fyr, double(n_)));
  if (x0 < 0) x0 += n_;
  if (y0 < 0) y0 += n_;
  const int x1 = x0 + 1 == n_ ? 0 : x0 + 1, y1 = y0 + 1 == n_ ? 0 : y0 + 1;
  const float* r0 = &canvas_[size_t(y0) * n_];
  const float* r1 = &canvas_[size_t(y1) * n_];
  const float top = r0[x0] + fx * (r0[x1] - r0[x0]);
  const float bot = r1[x0] + fx * (r1[x1] - r1[x0]);
  return top + fy * (bot - top);
}

Eigen::Vector2d PlanarMotion::textureToImage(const Eigen::Vector2d& X, Timestamp t_ns) const {
  const double t = toSeconds(t_ns - t0_ns);
  const double c = std::cos(omega_rad_s * t), s = std::sin(omega_rad_s * t);
  const Eigen::Vector2d d = X - center;
  return Eigen::Vector2d(c * d.x() - s * d.y(), s * d.x() + c * d.y()) + center + velocity_px_s * t;
}

Eigen::Vector2d PlanarMotion::imageToTexture(const Eigen::Vector2d& x, Timestamp t_ns) const {
  const double t = toSeconds(t_ns - t0_ns);
  const double c = std::cos(omega_rad_s * t), s = std::sin(omega_rad_s * t);
  const Eigen::Vector2d d = x - center - velocity_px_s * t;
  return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y()) + center;
}

IntensityFn movingTexture(const SyntheticTexture& tex, const PlanarMotion& motion) {
  return [&tex, motion](double x, double y, Timestamp t) {
    const Eigen::Vector2d X = motion.imageToTexture(Eigen::Vector2d(x, y), t);
    return tex.sample(X.x(), X.y());
  };
}

SyntheticEventGenerator::SyntheticEventGenerator(const EventGenConfig& cfg, IntensityFn fn)
    : cfg_(cfg), fn_(std::move(fn)), rng_(cfg.seed) {
  if (cfg.width <= 0 || cfg.height <= 0 || cfg.width > 32767 || cfg.height > 32767 ||
      !(cfg.contrast > 0) || cfg.dt_ns <= 0)
    throw std::invalid_argument("SyntheticEventGenerator: bad size, contrast or dt_ns");
  const size_t n = size_t(cfg.width) * cfg.height;
  C_.resize(n);
  std::normal_distribution<double> N(0.0, 1.0);
  for (auto& c : C_) c = float(std::max(0.25 * cfg.contrast, cfg.contrast + cfg.sigma_contrast * N(rng_)));
}

void SyntheticEventGenerator::sample(Timestamp t, std::vector<float>* logI) const {
  logI->resize(size_t(cfg_.width) * cfg_.height);
  for (int y = 0; y < cfg_.height; ++y)
    for (int x = 0; x < cfg_.width; ++x)
      (*logI)[size_t(y) * cfg_.width + x] = float(std::log(fn_(x, y, t) + cfg_.log_eps));
}

void SyntheticEventGenerator::reset(Timestamp t0) {
  t_ = t0;
  sample(t0, &prev_);
  ref_ = prev_;
  if (cfg_.initial_ref_phase > 0) {
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (size_t i = 0; i < ref_.size(); ++i) ref_[i] -= float(cfg_.initial_ref_phase) * u(rng_) * C_[i];
  }
}

void SyntheticEventGenerator::advance(Timestamp t1, std::vector<Event>* out) {
  if (ref_.empty()) throw std::logic_error("SyntheticEventGenerator::advance before reset");
  const int w = cfg_.width;
  while (t_ < t1) {
    const Timestamp tn = std::min(t1, t_ + cfg_.dt_ns);
    const double dt = double(tn - t_);
    sample(tn, &cur_);
    step_.clear();
    for (size_t i = 0; i < cur_.size(); ++i) {
      const float L0 = prev_[i], L1 = cur_[i], C = C_[i];
      float& ref = ref_[i];
      const float dL = L1 - L0;
      while (L1 - ref >= C || ref - L1 >= C) {
        const int pol = L1 > ref ? 1 : -1;
        ref += float(pol) * C;
        double frac = std::abs(dL) > 1e-12f ? double(ref - L0) / double(dL) : 1.0;
        frac = std::clamp(frac, 0.0, 1.0);
        Event e;
        e.t_ns = t_ + Timestamp(std::llround(frac * dt));
        e.x = std::uint16_t(i % w);
        e.y = std::uint16_t(i / w);
        e.polarity = std::int8_t(pol);
        step_.push_back(e);
      }
    }
    if (cfg_.noise_rate_hz > 0) {
      std::poisson_distribution<int> Np(cfg_.noise_rate_hz * double(cur_.size()) * dt * 1e-9);
      std::uniform_int_distribution<size_t> Upx(0, cur_.size() - 1);
      std::uniform_int_distribution<Timestamp> Ut(t_ + 1, tn);
      const int k = Np(rng_);
      for (int j = 0; j < k; ++j) {
        const size_t i = Upx(rng_);
        Event e;
        e.t_ns = Ut(rng_);
        e.x = std::uint16_t(i % w);
        e.y = std::uint16_t(i / w);
        e.polarity = std::int8_t((rng_() & 1) ? 1 : -1);
        step_.push_back(e);
      }
    }
    std::stable_sort(step_.begin(), step_.end(),
                     [](const Event& a, const Event& b) { return a.t_ns < b.t_ns; });
    out->insert(out->end(), step_.begin(), step_.end());
    prev_.swap(cur_);
    t_ = tn;
  }
}

ImageF SyntheticEventGenerator::render(Timestamp t) const {
  ImageF img(cfg_.width, cfg_.height);
  for (int y = 0; y < cfg_.height; ++y)
    for (int x = 0; x < cfg_.width; ++x) img.at(x, y) = fn_(x, y, t);
  return img;
}

}  // namespace gpeio::frontend

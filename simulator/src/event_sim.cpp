// EventSimulator: see gpeio/sim/event_sim.h for the model.
//
// Per addSample the work is two passes over the image: a validation pass (so bad input
// throws before any state changes) and the event pass. The event pass has a fast path for
// the common pixel (no shot arrival, not in refractory, no threshold reached: a handful of
// flops) and a general per-pixel routine, processPixel(), that walks the interval segment by
// segment. Within a segment the (filtered) log intensity y and the leaking reference are both
// linear in time, so d = y - ref is linear and each crossing time is solved exactly.
#include "gpeio/sim/event_sim.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "event_sim_math.h"
#include "event_sim_rng.h"

namespace gpeio::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr Timestamp kNeverBlind = std::numeric_limits<Timestamp>::min();

[[noreturn]] void fail(const std::string& msg) {
  throw std::runtime_error("EventSimulator: " + msg);
}

void requireFinite(double v, bool positive, const char* name) {
  if (!std::isfinite(v) || v < 0.0 || (positive && v <= 0.0)) {
    std::ostringstream os;
    os << "EventSimConfig." << name << " must be finite and " << (positive ? "> 0" : ">= 0")
       << " (got " << v << ")";
    fail(os.str());
  }
}

}  // namespace

EventSimulator::EventSimulator(int width, int height, const EventSimConfig& config)
    : width_(width), height_(height), config_(config) {
  if (width < 1 || height < 1 || width > 65535 || height > 65535 ||
      std::int64_t(width) * height >= (std::int64_t(1) << 31)) {
    std::ostringstream os;
    os << "sensor size " << width << "x" << height
       << " outside [1, 65535] per side or with 2^31 or more pixels";
    fail(os.str());
  }
  requireFinite(config.C_pos, true, "C_pos");
  requireFinite(config.C_neg, true, "C_neg");
  requireFinite(config.sigma_C, false, "sigma_C");
  requireFinite(config.sigma_C_event, false, "sigma_C_event");
  requireFinite(config.log_eps, true, "log_eps");
  requireFinite(config.leak_rate_hz, false, "leak_rate_hz");
  requireFinite(config.shot_noise_rate_hz, false, "shot_noise_rate_hz");
  requireFinite(config.cutoff_hz, false, "cutoff_hz");
  requireFinite(config.min_C, true, "min_C");
  requireFinite(config.leak_rate_sigma_decades, false, "leak_rate_sigma_decades");
  if (config.refractory_ns < 0) fail("EventSimConfig.refractory_ns must be >= 0");

  leak_on_ = config.leak_rate_hz > 0.0;
  shot_on_ = config.shot_noise_rate_hz > 0.0;
  lowpass_on_ = config.cutoff_hz > 0.0;
  refractory_on_ = config.refractory_ns > 0;
  event_noise_on_ = config.sigma_C_event > 0.0;

  const std::size_t n = std::size_t(width) * std::size_t(height);
  C_pos_.resize(n);
  C_neg_.resize(n);
  auto rng_mismatch = event_rng::makeStream(config.seed, event_rng::kThresholdMismatch);
  for (std::size_t i = 0; i < n; ++i) {
    // Always draw both values so the stream layout does not depend on sigma_C.
    double np = 0.0, nn = 0.0;
    event_rng::normalPair(rng_mismatch, &np, &nn);
    C_pos_[i] = float(std::max(config.min_C, config.C_pos + config.sigma_C * np));
    C_neg_[i] = float(std::max(config.min_C, config.C_neg + config.sigma_C * nn));
  }
  if (leak_on_) {
    // r_i = 10^(s N(0,1)) is log-normal with mean exp((s ln 10)^2 / 2): divide it out so
    // the mean rate over pixels is leak_rate_hz.
    const double s = config.leak_rate_sigma_decades * std::log(10.0);
    const double mean_r = std::exp(0.5 * s * s);
    auto rng_leak_pattern = event_rng::makeStream(config.seed, event_rng::kLeakPattern);
    leak_slope_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double r = std::exp(s * event_rng::normal01(rng_leak_pattern)) / mean_r;
      leak_slope_[i] = float(config.leak_rate_hz * r * C_pos_[i]);
    }
  }
  if (event_noise_on_) {
    cur_C_pos_ = C_pos_;
    cur_C_neg_ = C_neg_;
  }
  if (lowpass_on_) u_.resize(n);
  if (refractory_on_) {
    blind_until_.assign(n, kNeverBlind);
    blind_now_.assign(n, 0);
  }
  ref_.resize(n);
  y_.resize(n);
  blk_log_.resize(kBlock);
  blk_y1_.resize(kBlock);
  blk_ref0_.resize(kBlock);
  blk_flag_.resize(kBlock);
  blk_flagged_.resize(kBlock);
}

std::size_t EventSimulator::index(int x, int y) const {
  if (x < 0 || x >= width_ || y < 0 || y >= height_) {
    std::ostringstream os;
    os << "pixel (" << x << ", " << y << ") outside the " << width_ << "x" << height_
       << " sensor";
    fail(os.str());
  }
  return std::size_t(y) * std::size_t(width_) + std::size_t(x);
}

double EventSimulator::leakRateHz(int x, int y) const {
  const std::size_t i = index(x, y);
  return leak_on_ ? double(leak_slope_[i]) / double(C_pos_[i]) : 0.0;
}

void EventSimulator::drawEventThresholds(std::size_t i) {
  const double sd = config_.sigma_C_event;
  double np = 0.0, nn = 0.0;
  event_rng::normalPair(rng_event_threshold_, &np, &nn);
  cur_C_pos_[i] = float(std::max(config_.min_C, C_pos_[i] + sd * np));
  cur_C_neg_[i] = float(std::max(config_.min_C, C_neg_[i] + sd * nn));
}

void EventSimulator::reset(Timestamp t, const ImageF& intensity) {
  validateImage(intensity, "reset");
  rng_event_threshold_ = event_rng::makeStream(config_.seed, event_rng::kThresholdPerEvent);
  rng_leak_ = event_rng::makeStream(config_.seed, event_rng::kLeak);
  rng_shot_ = event_rng::makeStream(config_.seed, event_rng::kShot);

  const float eps = float(config_.log_eps);
  const std::size_t n = y_.size();
  const bool phase = leak_on_ && config_.randomize_leak_phase;
  for (std::size_t i = 0; i < n; ++i) {
    const float L = event_math::fastLog(eps + intensity.data[i]);  // the log of addSample
    y_[i] = L;
    ref_[i] = phase ? double(L) - event_rng::uniform01(rng_leak_) * C_pos_[i] : double(L);
    if (lowpass_on_) u_[i] = L;
    if (event_noise_on_) drawEventThresholds(i);
  }
  if (refractory_on_) {
    std::fill(blind_until_.begin(), blind_until_.end(), kNeverBlind);
    std::fill(blind_now_.begin(), blind_now_.end(), std::uint8_t(0));
  }

  t_reset_ = t;
  t_last_ = t;
  last_dt_ns_ = 0;
  last_max_log_rate_ = 0.0;
  if (shot_on_) {
    next_shot_s_ = event_rng::exponential(rng_shot_, config_.shot_noise_rate_hz * double(n));
    next_shot_ns_ = t_reset_ + std::llround(next_shot_s_ * 1e9);
  }
  initialized_ = true;
}

void EventSimulator::generateShots(Timestamp t0, Timestamp t1) {
  shots_.clear();
  if (!shot_on_) return;
  const std::uint64_t n = y_.size();
  const double total_rate = config_.shot_noise_rate_hz * double(n);
  while (next_shot_ns_ <= t1) {
    const std::uint64_t r = rng_shot_();
    if (next_shot_ns_ > t0) {
      shots_.push_back(Shot{std::uint32_t((r >> 1) % n), next_shot_ns_,
                            std::int8_t((r & 1ULL) ? 1 : -1)});
    }
    next_shot_s_ += event_rng::exponential(rng_shot_, total_rate);
    next_shot_ns_ = t_reset_ + std::llround(next_shot_s_ * 1e9);
  }
  // Generated in time order; a stable sort by pixel keeps each pixel's arrivals in time order.
  std::stable_sort(shots_.begin(), shots_.end(),
                   [](const Shot& a, const Shot& b) { return a.pixel < b.pixel; });
}

void EventSimulator::addSample(Timestamp t, const ImageF& intensity, std::vector<Event>* out) {
  if (!initialized_) fail("addSample before reset()");
  if (out == nullptr) fail("addSample: output vector is null");
  if (t <= t_last_) {
    std::ostringstream os;
    os << "addSample: time " << t << " ns is not after the previous sample " << t_last_ << " ns";
    fail(os.str());
  }
  validateImage(intensity, "addSample");

  const Timestamp t0 = t_last_;
  generateShots(t0, t);
  raw_.clear();
  const int mode = (lowpass_on_ ? 1 : 0) | (leak_on_ ? 2 : 0) | (refractory_on_ ? 4 : 0) |
                   (event_noise_on_ ? 8 : 0);
  const double max_dy = (this->*kEventPasses[mode])(intensity.data.data(), t0, t);
  emitSorted(t0, t, out);
  last_dt_ns_ = t - t0;
  last_max_log_rate_ = max_dy / (double(t - t0) * 1e-9);
  t_last_ = t;
}

template <bool kLowpass, bool kLeak, bool kRefractory, bool kEventNoise>
double EventSimulator::eventPass(const float* in, Timestamp t0, Timestamp t1) {
  using event_math::fastExpNeg;
  using event_math::fastLog;
  const double dt_s = double(t1 - t0) * 1e-9;
  const float eps = float(config_.log_eps);
  const std::size_t n = y_.size();
  // Low-pass: x = dt / tau(I) = omega_dt b(I), b(I) = (255 I + 20) / 275, affine in I.
  const double omega_dt = kTwoPi * config_.cutoff_hz * dt_s;  // dt / tau at b(I) = 1
  const float x_slope = float(omega_dt * 255.0 / 275.0), x_offset = float(omega_dt * 20.0 / 275.0);
  const float* cp = kEventNoise ? cur_C_pos_.data() : C_pos_.data();
  const float* cm = kEventNoise ? cur_C_neg_.data() : C_neg_.data();
  const float* slope = kLeak ? leak_slope_.data() : nullptr;
  float* u = kLowpass ? u_.data() : nullptr;
  std::uint8_t* blind_now = kRefractory ? blind_now_.data() : nullptr;
  double* ref = ref_.data();
  double* yv = y_.data();
  float* L = blk_log_.data();
  double* Y1 = blk_y1_.data();
  double* R0 = blk_ref0_.data();
  std::uint8_t* flag = blk_flag_.data();
  std::uint16_t* flagged = blk_flagged_.data();
  double max_dy = 0.0;
  const std::size_t n_shots = shots_.size();
  std::size_t shot_k = 0;

  for (std::size_t i0 = 0; i0 < n; i0 += kBlock) {
    const std::size_t m = std::min(kBlock, n - i0);
    const float* inb = in + i0;
    double* refb = ref + i0;
    const double* y0b = yv + i0;
    const float* cpb = cp + i0;
    const float* cmb = cm + i0;
    // Stage 1 (branch-free loops that the compiler vectorises): new log level, low-pass,
    // max |dy|, leak, and a conservative threshold pre-test in float.
    for (std::size_t k = 0; k < m; ++k) L[k] = fastLog(eps + inb[k]);
    if constexpr (kLowpass) {
      // Exact solution of dy/dt = (u - y)/tau for u linear from u0 to L1 over dt:
      // y1 = L1 - (L1 - u0) g + (y0 - u0) a, a = exp(-x), g = (1 - a) / x, x = dt / tau(I).
      float* ub = u + i0;
      for (std::size_t k = 0; k < m; ++k) {
        float a, g;
        event_math::lowpassStep(x_offset + x_slope * inb[k], &a, &g);
        const double u0 = ub[k], L1 = L[k];
        Y1[k] = L1 - (L1 - u0) * double(g) + (y0b[k] - u0) * double(a);
        ub[k] = L[k];
      }
    } else {
      for (std::size_t k = 0; k < m; ++k) Y1[k] = L[k];
    }
    {
      double mx[4] = {max_dy, 0.0, 0.0, 0.0};  // independent chains (scalar maxsd)
      std::size_t k = 0;
      for (; k + 4 <= m; k += 4) {
        for (int j = 0; j < 4; ++j) {
          const double dy = std::abs(Y1[k + j] - y0b[k + j]);
          mx[j] = mx[j] < dy ? dy : mx[j];
        }
      }
      for (; k < m; ++k) {
        const double dy = std::abs(Y1[k] - y0b[k]);
        mx[0] = mx[0] < dy ? dy : mx[0];
      }
      max_dy = std::max(std::max(mx[0], mx[1]), std::max(mx[2], mx[3]));
    }
    // Shot arrivals and refractory pixels of this block take the general path.
    if constexpr (kRefractory) {
      std::copy(blind_now + i0, blind_now + i0 + m, flag);
    } else {
      std::fill(flag, flag + m, std::uint8_t(0));
    }
    for (std::size_t s = shot_k; s < n_shots && shots_[s].pixel < i0 + m; ++s) flag[shots_[s].pixel - i0] = 1;
    std::copy(refb, refb + m, R0);
    // Pre-test in float with a 1e-4 margin (the float rounding of d is < 1e-5 for |d| < 100;
    // a larger |d| fails the test anyway), so the exact double test of stage 2 decides.
    const float* slopeb = kLeak ? slope + i0 : nullptr;
    for (std::size_t k = 0; k < m; ++k) {
      const double r1 = kLeak ? refb[k] - double(slopeb[k]) * dt_s : refb[k];
      if constexpr (kLeak) refb[k] = r1;
      const float d1 = float(Y1[k] - r1);
      flag[k] |= std::uint8_t((d1 >= cpb[k] - 1e-4f) | (d1 <= 1e-4f - cmb[k]));
    }
    // Stage 2: the flagged pixels, one by one (their indices first, without branches).
    std::size_t n_flagged = 0;
    for (std::size_t k = 0; k < m; ++k) {
      flagged[n_flagged] = std::uint16_t(k);
      n_flagged += flag[k];
    }
    for (std::size_t j = 0; j < n_flagged; ++j) {
      const std::size_t k = flagged[j];
      const std::size_t i = i0 + k;
      const double y0 = yv[i], y1 = Y1[k];
      ref[i] = R0[k];  // the reference at t0
      std::size_t shot_end = shot_k;
      while (shot_end < n_shots && shots_[shot_end].pixel == i) ++shot_end;
      const bool has_shot = shot_end != shot_k;
      if constexpr (kRefractory) {
        if (blind_until_[i] >= t1 && !has_shot) {
          // Held in reset for the whole interval (common with a ms-long refractory period and
          // sub-ms samples): the reference follows the input, no event (processPixel's result).
          ref[i] = y1;
          blind_now[i] = std::uint8_t(blind_until_[i] > t1);
          continue;
        }
      }
      const bool in_reset = kRefractory && blind_until_[i] > t0;
      if (!has_shot && !in_reset) {
        const double ref1 = kLeak ? ref[i] - double(slope[i]) * dt_s : ref[i];
        const double d1 = y1 - ref1;
        const double c_pos = cp[i], c_neg = cm[i];
        if (d1 < c_pos && d1 > -c_neg) {  // no threshold reached after all
          ref[i] = ref1;
          continue;
        }
        if constexpr (kRefractory) {
          // One crossing whose refractory period outlasts the interval (the common case with
          // a ms-long period): processPixel's arithmetic for it, inline. d runs linearly from
          // da to db; after the event the pixel is held in reset, so the reference ends at y1.
          const double da = y0 - ref[i];
          const bool on = d1 >= c_pos;
          const double level = on ? c_pos : -c_neg;
          const double frac = std::min(1.0, std::max(0.0, (level - da) / (d1 - da)));
          const double te = frac * dt_s;
          const Timestamp te_ns = std::min(t1, std::max(t0 + 1, t0 + Timestamp(te * 1e9 + 0.5)));
          const Timestamp blind = te_ns + config_.refractory_ns;
          if (blind >= t1) {
            raw_.push_back(RawEvent{te_ns, std::uint32_t(i), std::int8_t(on ? 1 : -1)});
            if constexpr (kEventNoise) drawEventThresholds(i);
            ref[i] = y1;
            blind_until_[i] = blind;
            blind_now[i] = std::uint8_t(blind > t1);
            continue;
          }
        }
      }
      if constexpr (!kRefractory) {
        if (!has_shot) {
          // No reset and no shot: d is one straight line from d0 to d1 over the interval, so
          // the crossings are where it meets d0-side levels acc + C, acc + C + C', ...
          const double ref1 = kLeak ? ref[i] - double(slope[i]) * dt_s : ref[i];
          const double d1 = y1 - ref1;
          const double d0 = y0 - ref[i];
          const double ns_per_d = double(t1 - t0) / (d1 - d0);
          const bool on = d1 > 0.0;
          const double sign = on ? 1.0 : -1.0;
          const float* c_next = on ? cp : cm;
          const double excess = sign * d1;  // > 0: how far past the reference d ends
          double acc = 0.0;                 // thresholds crossed so far (positive)
          for (double c = c_next[i]; excess >= acc + c; c = c_next[i]) {
            acc += c;
            const double te = (sign * acc - d0) * ns_per_d;
            const Timestamp te_ns = std::min(t1, std::max(t0 + 1, t0 + Timestamp(te + 0.5)));
            raw_.push_back(RawEvent{te_ns, std::uint32_t(i), std::int8_t(on ? 1 : -1)});
            if constexpr (kEventNoise) drawEventThresholds(i);
          }
          ref[i] = ref1 + sign * acc;
          continue;
        }
      }
      processPixel(i, y0, y1, t0, t1, shots_.data() + shot_k, shots_.data() + shot_end);
      shot_k = shot_end;
      if constexpr (kRefractory) blind_now[i] = std::uint8_t(blind_until_[i] > t1);
    }
    std::copy(Y1, Y1 + m, yv + i0);
  }
  return max_dy;
}

template <int kMode>
constexpr EventSimulator::EventPass EventSimulator::passFor() {
  return &EventSimulator::eventPass<(kMode & 1) != 0, (kMode & 2) != 0, (kMode & 4) != 0,
                                    (kMode & 8) != 0>;
}

const EventSimulator::EventPass EventSimulator::kEventPasses[16] = {
    passFor<0>(),  passFor<1>(),  passFor<2>(),  passFor<3>(),  passFor<4>(),  passFor<5>(),
    passFor<6>(),  passFor<7>(),  passFor<8>(),  passFor<9>(),  passFor<10>(), passFor<11>(),
    passFor<12>(), passFor<13>(), passFor<14>(), passFor<15>()};

void EventSimulator::processPixel(std::size_t i, double y0, double y1, Timestamp t0, Timestamp t1,
                                  const Shot* shot, const Shot* shot_end) {
  // Local time tau in seconds since t0; y(tau) = y0 + dy_dt * tau on [0, T].
  const double T = double(t1 - t0) * 1e-9;
  const double dy_dt = (y1 - y0) / T;
  const double slope = leak_on_ ? double(leak_slope_[i]) : 0.0;
  const auto y_at = [&](double tau) { return tau >= T ? y1 : y0 + dy_dt * tau; };
  const auto to_ns = [&](double tau) {
    const Timestamp t = t0 + Timestamp(tau * 1e9 + 0.5);  // tau >= 0
    return std::min(t1, std::max(t0 + 1, t));
  };
  const std::uint32_t pixel = std::uint32_t(i);

  double ref = ref_[i];  // reference level at tau = ta
  double ta = 0.0;
  Timestamp blind = refractory_on_ ? blind_until_[i] : kNeverBlind;

  for (long guard = 0;; ++guard) {
    if (guard > 100000000L) fail("processPixel: no progress (internal error)");
    if (blind > t0) {
      // Held in reset until `blind`: the reference follows y, events there are lost.
      if (blind >= t1) {
        ref = y1;
        break;
      }
      const double tb = double(blind - t0) * 1e-9;
      if (tb > ta) {
        ta = tb;
        ref = y_at(ta);
      }
      while (shot != shot_end && shot->t_ns < blind) ++shot;  // dropped: inside refractory
    }
    const bool is_shot = shot != shot_end;
    const double tb = is_shot ? std::max(ta, double(shot->t_ns - t0) * 1e-9) : T;
    const double da = y_at(ta) - ref;
    const double yb = y_at(tb);
    const double ref_b = ref - slope * (tb - ta);
    const double db = yb - ref_b;
    const double cp = event_noise_on_ ? cur_C_pos_[i] : C_pos_[i];
    const double cm = event_noise_on_ ? cur_C_neg_[i] : C_neg_[i];
    if (db >= cp || db <= -cm) {
      const bool on = db >= cp;
      const double level = on ? cp : -cm;
      const double frac = std::min(1.0, std::max(0.0, (level - da) / (db - da)));
      const double te = ta + frac * (tb - ta);
      const Timestamp te_ns = to_ns(te);
      raw_.push_back(RawEvent{te_ns, pixel, std::int8_t(on ? 1 : -1)});
      ref = ref - slope * (te - ta) + level;  // d(te) = 0
      ta = te;
      if (event_noise_on_) drawEventThresholds(i);
      if (refractory_on_) blind = te_ns + config_.refractory_ns;
      continue;
    }
    ref = ref_b;
    ta = tb;
    if (!is_shot) break;
    raw_.push_back(RawEvent{shot->t_ns, pixel, shot->polarity});
    ref = yb;  // a shot event resets the pixel
    if (event_noise_on_) drawEventThresholds(i);
    if (refractory_on_) blind = shot->t_ns + config_.refractory_ns;
    ++shot;
  }
  ref_[i] = ref;
  if (refractory_on_) blind_until_[i] = blind;
}

}  // namespace gpeio::sim

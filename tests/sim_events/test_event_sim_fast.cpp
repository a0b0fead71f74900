// The vectorised event pass: accuracy of its float log / exp (private event_sim_math.h) and
// identical events to a plain per-pixel re-statement of the model (header of event_sim.h)
// that uses the same log values, with and without low-pass, leak and refractory period.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "event_sim_math.h"
#include "gpeio/sim/event_sim.h"
#include "sim_test_scenes.h"

namespace gpeio::sim {
namespace {

TEST(EventSimFast, FastLogMatchesLog) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-30.0, 40.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const float x = float(std::exp(u(rng)));
    const double err = std::abs(double(event_math::fastLog(x)) - std::log(double(x)));
    worst = std::max(worst, err / std::max(1.0, std::abs(std::log(double(x)))));
  }
  for (float x : {1e-3f, 0.70710677f, 0.70710683f, 1.0f, 1.41421354f, 1.4142137f, 2.0f, 1001.0f}) {
    const double err = std::abs(double(event_math::fastLog(x)) - std::log(double(x)));
    worst = std::max(worst, err / std::max(1.0, std::abs(std::log(double(x)))));
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_EQ(event_math::fastLog(1.0f), 0.0f);
}

TEST(EventSimFast, FastExpAndLowpassCoefficients) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 80.0), lu(-20.0, 4.3);
  double worst_exp = 0.0, worst_g = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const float x = float(u(rng));
    const double ref = std::exp(-double(x));
    worst_exp = std::max(worst_exp, std::abs(double(event_math::fastExpNeg(x)) - ref) / ref);
    const float xl = float(std::exp(lu(rng)));  // 2e-9 .. 74, both sides of the series switch
    float a = 0, g = 0;
    event_math::lowpassStep(xl, &a, &g);
    const double g_ref = -std::expm1(-double(xl)) / double(xl);
    worst_g = std::max(worst_g, std::abs(double(g) - g_ref) / g_ref);
    EXPECT_NEAR(a, std::exp(-double(xl)), 3e-7 * std::exp(-double(xl)));
  }
  EXPECT_LT(worst_exp, 2e-7);
  EXPECT_LT(worst_g, 1e-6);
  EXPECT_EQ(event_math::fastExpNeg(0.0f), 1.0f);
  EXPECT_GT(event_math::fastExpNeg(1e30f), 0.0f);  // clamped at exp(-80), still normal
  EXPECT_LT(event_math::fastExpNeg(1e30f), 2e-35f);
}

/// The model of event_sim.h for one pixel, written out directly (no shot noise, no
/// per-event threshold noise): state and one interval.
struct RefPixel {
  double ref = 0, y = 0;
  float u = 0;
  Timestamp blind = std::numeric_limits<Timestamp>::min();
};

struct RefEvent {
  Timestamp t;
  int pixel;
  int polarity;
  bool operator==(const RefEvent& o) const { return t == o.t && pixel == o.pixel && polarity == o.polarity; }
};

void refInterval(RefPixel& p, int pixel, float intensity, Timestamp t0, Timestamp t1,
                 const EventSimulator& sim, std::vector<RefEvent>* out) {
  const EventSimConfig& c = sim.config();
  const double T = double(t1 - t0) * 1e-9;
  const float L1 = event_math::fastLog(float(c.log_eps) + intensity);
  double y1 = L1;
  if (c.cutoff_hz > 0) {
    const double omega_dt = 6.283185307179586 * c.cutoff_hz * T;
    float a, g;
    event_math::lowpassStep(float(omega_dt * 20.0 / 275.0) + float(omega_dt * 255.0 / 275.0) * intensity, &a, &g);
    y1 = double(L1) - (double(L1) - double(p.u)) * double(g) + (p.y - double(p.u)) * double(a);
    p.u = L1;
  }
  const int x = pixel % sim.width(), yy = pixel / sim.width();
  const double cp = sim.thresholdPos(x, yy), cm = sim.thresholdNeg(x, yy);
  // the simulator keeps the slope as a float: rate x C rounds back to exactly that float
  const double slope = double(float(sim.leakRateHz(x, yy) * cp));
  const double y0 = p.y;
  const double ref1 = p.ref - slope * T;
  if (c.refractory_ns == 0) {  // one straight line d(t): crossings at d0-side levels
    const double d0 = y0 - p.ref, d1 = y1 - ref1;
    if (d1 >= cp || d1 <= -cm) {
      const bool on = d1 > 0;
      const double sign = on ? 1 : -1, C = on ? cp : cm, ns_per_d = double(t1 - t0) / (d1 - d0);
      double acc = 0;
      while (sign * d1 >= acc + C) {
        acc += C;
        const double te = (sign * acc - d0) * ns_per_d;
        out->push_back({std::min(t1, std::max(t0 + 1, t0 + Timestamp(te + 0.5))), pixel, on ? 1 : -1});
      }
      p.ref = ref1 + sign * acc;
    } else {
      p.ref = ref1;
    }
  } else {  // segment walk with the reset hold
    const double dy_dt = (y1 - y0) / T;
    const auto y_at = [&](double tau) { return tau >= T ? y1 : y0 + dy_dt * tau; };
    double ref = p.ref, ta = 0;
    for (;;) {
      if (p.blind > t0) {
        if (p.blind >= t1) {
          ref = y1;
          break;
        }
        const double tb = double(p.blind - t0) * 1e-9;
        if (tb > ta) {
          ta = tb;
          ref = y_at(ta);
        }
      }
      const double da = y_at(ta) - ref, ref_b = ref - slope * (T - ta), db = y1 - ref_b;
      if (!(db >= cp || db <= -cm)) {
        ref = ref_b;
        break;
      }
      const bool on = db >= cp;
      const double level = on ? cp : -cm;
      const double te = ta + std::min(1.0, std::max(0.0, (level - da) / (db - da))) * (T - ta);
      const Timestamp te_ns = std::min(t1, std::max(t0 + 1, t0 + Timestamp(te * 1e9 + 0.5)));
      out->push_back({te_ns, pixel, on ? 1 : -1});
      ref = ref - slope * (te - ta) + level;
      ta = te;
      p.blind = te_ns + c.refractory_ns;
    }
    p.ref = ref;
  }
  p.y = y1;
}

void expectSameAsReference(EventSimConfig cfg, const char* what) {
  SCOPED_TRACE(what);
  // 600 px: more than one block of the pass, and a partial last block.
  const int W = 40, H = 15;
  cfg.randomize_leak_phase = false;  // reference starts every pixel at its log level
  EventSimulator sim(W, H, cfg);
  ImageF img = test::movingPattern(W, H, 0);
  sim.reset(0, img);
  std::vector<RefPixel> px(W * H);
  for (int i = 0; i < W * H; ++i) {
    const float L = event_math::fastLog(float(cfg.log_eps) + img.data[i]);
    px[i].ref = px[i].y = L;
    px[i].u = L;
  }
  std::vector<Event> ev;
  std::vector<RefEvent> ref_ev, got;
  Timestamp t = 0;
  std::size_t total = 0;
  for (int k = 1; k <= 400; ++k) {
    const Timestamp t0 = t;
    t += 200'000 + 900'000 * (k % 4);  // 0.2 .. 2.9 ms: intervals shorter and longer than refractory
    img = test::movingPattern(W, H, t);
    ev.clear();
    sim.addSample(t, img, &ev);
    ref_ev.clear();
    for (int i = 0; i < W * H; ++i) refInterval(px[i], i, img.data[i], t0, t, sim, &ref_ev);
    std::stable_sort(ref_ev.begin(), ref_ev.end(), [](const RefEvent& a, const RefEvent& b) { return a.t < b.t; });
    got.clear();
    for (const Event& e : ev) got.push_back({e.t_ns, e.y * W + e.x, e.polarity});
    ASSERT_EQ(got.size(), ref_ev.size()) << "sample " << k;
    for (std::size_t j = 0; j < got.size(); ++j) ASSERT_TRUE(got[j] == ref_ev[j]) << "sample " << k << " event " << j << ": got t " << got[j].t << " px " << got[j].pixel << " pol " << got[j].polarity << ", model t " << ref_ev[j].t << " px " << ref_ev[j].pixel << " pol " << ref_ev[j].polarity;
    total += got.size();
  }
  EXPECT_GT(total, 2000u);  // the sequence exercises the crossing paths
  for (int i = 0; i < W * H; ++i) {
    EXPECT_EQ(sim.referenceLevel(i % W, i / W), px[i].ref) << "pixel " << i;
    EXPECT_EQ(sim.logLevel(i % W, i / W), px[i].y) << "pixel " << i;
  }
}

TEST(EventSimFast, SameEventsAsPerPixelModel) {
  EventSimConfig base;
  base.sigma_C = 0.03;
  base.C_pos = 0.15;
  base.C_neg = 0.12;
  base.shot_noise_rate_hz = 0;
  base.sigma_C_event = 0;
  EventSimConfig c = base;
  c.leak_rate_hz = 0;
  c.cutoff_hz = 0;
  c.refractory_ns = 0;
  expectSameAsReference(c, "ideal");
  c.leak_rate_hz = 2.0;
  expectSameAsReference(c, "leak");
  c.cutoff_hz = 300;
  expectSameAsReference(c, "leak + low-pass");
  c.refractory_ns = 1'350'000;
  expectSameAsReference(c, "leak + low-pass + refractory");
  c.leak_rate_hz = 0;
  c.cutoff_hz = 0;
  c.refractory_ns = 400'000;
  expectSameAsReference(c, "refractory shorter than some intervals");
}

}  // namespace
}  // namespace gpeio::sim

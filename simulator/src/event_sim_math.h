// Internal: branch-free float log / exp for the event simulator's per-pixel pass (not
// installed). Written so that GCC/Clang auto-vectorise loops calling them with the baseline
// x86-64 instruction set (SSE2: bit casts, integer adds, selects, no table look-ups), which
// glibc's logf/expf calls prevent. Accuracy (tests/sim_events/test_event_sim_fast.cpp):
//   fastLog:    |fastLog(x) - log(x)| < 1e-7 max(1, |log x|) for every positive normal x
//               (the Cephes single-precision polynomial on [sqrt(1/2), sqrt(2)));
//   fastExpNeg: exp(-x) for x in [0, 80] to 2e-7 relative (x > 80 is taken as 80; exp(-80)
//               = 1.8e-35, i.e. 0 for every use here), Cody-Waite reduction + degree-6 poly;
//   lowpassStep: g to 1e-6 relative (worst just above the series switch at x = 0.05).
// fastLog is THE log of the event model (reset, addSample and sampling.h's toLogImage).
#pragma once

#include <cstdint>
#include <algorithm>
#include <cstring>

namespace gpeio::sim::event_math {

inline float bitsToFloat(std::uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

inline std::uint32_t floatToBits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

/// Natural log of a positive, normal, finite x (no checks: the caller guarantees x >= 1e-30).
inline float fastLog(float x) {
  // x = m 2^e with m in [sqrt(1/2), sqrt(2)), from integer arithmetic on the bits only
  // (0x3F3504F3 = bits of sqrt(1/2)), so the polynomial argument m - 1 is small.
  const std::int32_t b = std::int32_t(floatToBits(x)) - 0x3F3504F3;
  const std::int32_t e = b >> 23;  // arithmetic shift (C++20; GCC/Clang always)
  const float m = bitsToFloat(std::uint32_t((b & 0x007FFFFF) + 0x3F3504F3));
  const float f = m - 1.0f;
  const float z = f * f;
  float p = 7.0376836292e-2f;
  p = p * f - 1.1514610310e-1f;
  p = p * f + 1.1676998740e-1f;
  p = p * f - 1.2420140846e-1f;
  p = p * f + 1.4249322787e-1f;
  p = p * f - 1.6668057665e-1f;
  p = p * f + 2.0000714765e-1f;
  p = p * f - 2.4999993993e-1f;
  p = p * f + 3.3333331174e-1f;
  const float fe = float(e);
  float y = f * z * p;
  y += -2.12194440e-4f * fe;  // ln 2 = 0.693359375 - 2.12194440e-4 (exact high part)
  y += -0.5f * z;
  return f + y + 0.693359375f * fe;
}

/// exp(-x) for x >= 0 (x > 80 is clamped to 80; x must not be NaN or negative).
inline float fastExpNeg(float x) {
  // Clamp on the bits (x >= 0, so their order is the float order): an integer select keeps
  // the loop vectorisable under the default -ftrapping-math.
  x = bitsToFloat(std::min(floatToBits(x), floatToBits(80.0f)));
  const float t = x * 1.44269504089f;          // x / ln 2 >= 0
  const std::int32_t k = std::int32_t(t + 0.5f);  // round(t), t >= 0
  const float fk = float(k);
  // r = -x + k ln 2 in [-ln2/2, ln2/2], Cody-Waite split of ln 2.
  const float r = (fk * 0.693359375f - x) + fk * -2.12194440e-4f;
  const float z = r * r;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  const float er = p * z + r + 1.0f;  // exp(r) in [0.7, 1.42]
  // times 2^-k (k <= 116: the result stays a normal float)
  return bitsToFloat(floatToBits(er) - (std::uint32_t(k) << 23));
}

/// Low-pass step coefficients for x = dt / tau >= 0: a = exp(-x), g = (1 - a) / x (g -> 1 as
/// x -> 0; its series below x = 0.05, error < x^5 / 720).
inline void lowpassStep(float x, float* a, float* g) {
  const float ea = fastExpNeg(x);
  const float g_series = 1.0f - x * (0.5f - x * (1.0f / 6.0f - x * (1.0f / 24.0f - x * (1.0f / 120.0f))));
  const float g_exact = (1.0f - ea) / bitsToFloat(std::max(floatToBits(x), floatToBits(0.05f)));
  // Blend with a 0/1 weight rather than a select, which the compiler would turn back into a
  // branch around the division (not vectorisable under -ftrapping-math).
  // (x >= 0: the sign bit of bits(x) - bits(0.05) is x < 0.05.)
  const float w_series = -float(std::int32_t(floatToBits(x) - floatToBits(0.05f)) >> 31);
  *a = ea;
  *g = w_series * g_series + (1.0f - w_series) * g_exact;
}

}  // namespace gpeio::sim::event_math

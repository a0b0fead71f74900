// Private: the texture sampler of the CPU planar back-end (render_cpu_planar.cpp): the mip
// pyramid in one float array laid out for GL_REPEAT bilinear taps without wrap branches, and
// the trilinear (GL_LINEAR_MIPMAP_LINEAR) lookup of a span of pixels, scalar and 4-wide SSE2.
//
// Layout: level l occupies rows [0, h_l] of stride S_l at offset base_l; row h_l is a copy of
// row 0 and column w_l a copy of column 0, so the four texels of a bilinear tap at
// (x0, y0) in [0, w) x [0, h) are always base + y0 S + {x0, x0 + 1} and the same + S: one
// 64-bit load per row. S_l = w_l + 16 from 256 texels on (rows of a power-of-two width 4 KiB
// apart alias in the caches when sampling down a column), w_l + 1 below.
//
// Both samplers compute exactly the same float operations in the same order (no FMA on the
// baseline x86-64 target), so the SSE2 and scalar paths give bit-identical texels:
//   X = u sx_l - 0.5, ix = floor X, ax = X - ix (same for y), x0 = ix mod w_l (masks for
//   power-of-two sizes), top = T00 + ax (T10 - T00), bot = T01 + ax (T11 - T01),
//   bilinear = top + ay (bot - top); trilinear with l0 = clamp(floor lam, 0, q),
//   l1 = min(l0 + 1, q), f = max(lam - l0, 0): t0 + f (t1 - t0) (= t0 when lam <= 0, i.e.
//   magnified: GL_LINEAR on level 0, and when l0 = q).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "render_planar.h"

namespace gpeio::sim::detail {

struct TexAtlas {
  /// Per-level constants; 32 bytes so that four lanes' entries transpose into vectors.
  struct alignas(16) Level {
    float sx, sy;              ///< level texels per level-0 texel
    std::int32_t wmask, hmask; ///< w - 1, h - 1 (wrap masks when pot)
    float stride, base;        ///< row stride and offset of texel (0, 0), exact in float
    float inv_w, inv_h;        ///< 1 / w, 1 / h (the SSE2 wrap of other sizes)
  };
  std::vector<Level> levels;
  std::vector<float> texels;
  bool pot = false;   ///< every level has power-of-two width and height
  bool simd = false;  ///< the SSE2 path may be used (offsets < 2^24: exact in float)
  int qmax = 0;

  explicit TexAtlas(const std::vector<MipLevel>& pyr = {}) {
    if (pyr.empty()) return;
    pot = true;
    size_t total = 0;
    for (const MipLevel& m : pyr) {
      Level l;
      l.wmask = m.width - 1;
      l.hmask = m.height - 1;
      l.inv_w = 1.f / float(m.width);
      l.inv_h = 1.f / float(m.height);
      l.sx = float(double(m.width) / pyr[0].width);
      l.sy = float(double(m.height) / pyr[0].height);
      const int S = m.width >= 256 ? m.width + 16 : m.width + 1;
      l.stride = float(S);
      l.base = float(total);
      total += size_t(S) * size_t(m.height + 1);
      pot = pot && (m.width & l.wmask) == 0 && (m.height & l.hmask) == 0;
      levels.push_back(l);
    }
    simd = total < (size_t(1) << 24);
    texels.assign(total, 0.f);
    for (size_t k = 0; k < pyr.size(); ++k) {
      const Level& l = levels[k];
      const size_t S = size_t(l.stride);
      const int w = pyr[k].width, h = pyr[k].height;
      float* dst = texels.data() + size_t(l.base);
      for (int y = 0; y <= h; ++y) {
        const float* src = pyr[k].texels.data() + size_t(y == h ? 0 : y) * size_t(w);
        float* row = dst + size_t(y) * S;
        for (int x = 0; x < w; ++x) row[x] = src[x];
        row[w] = src[0];
      }
    }
    qmax = int(pyr.size()) - 1;
  }

  /// Bilinear GL_REPEAT lookup at level-0 texel coordinates (u, v) in level k.
  template <bool kPot>
  float bilinear(int k, float u, float v) const {
    const Level& l = levels[size_t(k)];
    const float X = u * l.sx - 0.5f, Y = v * l.sy - 0.5f;
    int ix = int(X), iy = int(Y);
    ix -= X < float(ix);  // floor (|X| < 2^31)
    iy -= Y < float(iy);
    const float ax = X - float(ix), ay = Y - float(iy);
    int x0, y0;
    if (kPot) {
      x0 = ix & l.wmask;
      y0 = iy & l.hmask;
    } else {
      const int w = l.wmask + 1, h = l.hmask + 1;
      x0 = ix % w;
      x0 += x0 < 0 ? w : 0;
      y0 = iy % h;
      y0 += y0 < 0 ? h : 0;
    }
    const float* r0 = texels.data() + size_t(l.base) + size_t(y0) * size_t(l.stride) + size_t(x0);
    const float* r1 = r0 + size_t(l.stride);
    const float top = r0[0] + ax * (r0[1] - r0[0]);
    const float bot = r1[0] + ax * (r1[1] - r1[0]);
    return top + ay * (bot - top);
  }

  /// Trilinear texels of the n pixels with m[x] != 0 into tex[x] (scalar).
  template <bool kPot>
  void sampleScalar(int n, const std::int32_t* m, const float* U, const float* V, const float* L,
                    float* tex) const {
    const float qf = float(qmax);
    for (int x = 0; x < n; ++x) {
      if (!m[x]) continue;
      const float lam = L[x];
      const float l0f = float(int(std::min(std::max(lam, 0.f), qf)));
      const int l0 = int(l0f), l1 = std::min(l0 + 1, qmax);
      const float f = std::max(lam - l0f, 0.f);
      const float t0 = bilinear<kPot>(l0, U[x], V[x]);
      tex[x] = f > 0.f && l1 != l0 ? t0 + f * (bilinear<kPot>(l1, U[x], V[x]) - t0) : t0;
    }
  }

#if defined(__SSE2__)
  /// Level constants of four lanes as vectors.
  struct Lanes {
    __m128 sx, sy, wmask, hmask, stride, base, inv_w, inv_h;
  };
  /// Lanes of the levels l[0..3]: one level for all (the common case, broadcasts) or a
  /// transpose of the four 32-byte entries.
  Lanes lanes(const std::int32_t l[4]) const {
    const Level* lv = levels.data();
    Lanes r;
    if (l[0] == l[1] && l[0] == l[2] && l[0] == l[3]) {
      const Level& q = lv[l[0]];
      r.sx = _mm_set1_ps(q.sx);
      r.sy = _mm_set1_ps(q.sy);
      r.wmask = _mm_castsi128_ps(_mm_set1_epi32(q.wmask));
      r.hmask = _mm_castsi128_ps(_mm_set1_epi32(q.hmask));
      r.stride = _mm_set1_ps(q.stride);
      r.base = _mm_set1_ps(q.base);
      r.inv_w = _mm_set1_ps(q.inv_w);
      r.inv_h = _mm_set1_ps(q.inv_h);
      return r;
    }
    __m128 a0 = _mm_load_ps(&lv[l[0]].sx), a1 = _mm_load_ps(&lv[l[1]].sx), a2 = _mm_load_ps(&lv[l[2]].sx),
           a3 = _mm_load_ps(&lv[l[3]].sx);
    __m128 b0 = _mm_load_ps(&lv[l[0]].stride), b1 = _mm_load_ps(&lv[l[1]].stride),
           b2 = _mm_load_ps(&lv[l[2]].stride), b3 = _mm_load_ps(&lv[l[3]].stride);
    _MM_TRANSPOSE4_PS(a0, a1, a2, a3);  // sx, sy, wmask, hmask
    _MM_TRANSPOSE4_PS(b0, b1, b2, b3);  // stride, base, inv_w, inv_h
    r.sx = a0, r.sy = a1, r.wmask = a2, r.hmask = a3, r.stride = b0, r.base = b1, r.inv_w = b2, r.inv_h = b3;
    return r;
  }

  /// ix mod (m + 1) for non-negative int m (as float bits), as the scalar path's %, in float:
  /// exact while |ix| < 2^24 (the quotient's rounding corrected by one step either way);
  /// the result is clamped into [0, m] (a NaN or garbage lane gives a valid index).
  static __m128i wrapNpot(__m128i ix, __m128 mi, __m128 inv) {
    const __m128 one = _mm_set1_ps(1.f), zero = _mm_setzero_ps();
    const __m128 x = _mm_cvtepi32_ps(ix), w = _mm_add_ps(_mm_cvtepi32_ps(_mm_castps_si128(mi)), one);
    const __m128 qt = _mm_mul_ps(x, inv);
    __m128 q = _mm_cvtepi32_ps(_mm_cvttps_epi32(qt));
    q = _mm_sub_ps(q, _mm_and_ps(_mm_cmplt_ps(qt, q), one));  // floor
    __m128 r = _mm_sub_ps(x, _mm_mul_ps(q, w));
    r = _mm_add_ps(r, _mm_and_ps(_mm_cmplt_ps(r, zero), w));
    r = _mm_sub_ps(r, _mm_and_ps(_mm_cmpge_ps(r, w), w));
    r = _mm_min_ps(_mm_max_ps(r, zero), _mm_sub_ps(w, one));
    return _mm_cvttps_epi32(r);
  }

  /// The bilinear taps of four pixels at level-0 texel coordinates (u, v) in levels q.
  template <bool kPot>
  __m128 bilinear4(const Lanes& q, __m128 u, __m128 v) const {
    const __m128 a0 = q.sx, a1 = q.sy, a2 = q.wmask, a3 = q.hmask, b0 = q.stride, b1 = q.base;
    const __m128 half = _mm_set1_ps(0.5f);
    const __m128 X = _mm_sub_ps(_mm_mul_ps(u, a0), half), Y = _mm_sub_ps(_mm_mul_ps(v, a1), half);
    __m128i ix = _mm_cvttps_epi32(X), iy = _mm_cvttps_epi32(Y);
    ix = _mm_add_epi32(ix, _mm_castps_si128(_mm_cmplt_ps(X, _mm_cvtepi32_ps(ix))));  // floor
    iy = _mm_add_epi32(iy, _mm_castps_si128(_mm_cmplt_ps(Y, _mm_cvtepi32_ps(iy))));
    const __m128 ax = _mm_sub_ps(X, _mm_cvtepi32_ps(ix)), ay = _mm_sub_ps(Y, _mm_cvtepi32_ps(iy));
    const __m128i x0 = kPot ? _mm_and_si128(ix, _mm_castps_si128(a2)) : wrapNpot(ix, a2, q.inv_w);
    const __m128i y0 = kPot ? _mm_and_si128(iy, _mm_castps_si128(a3)) : wrapNpot(iy, a3, q.inv_h);
    const __m128 off = _mm_add_ps(_mm_add_ps(b1, _mm_mul_ps(_mm_cvtepi32_ps(y0), b0)), _mm_cvtepi32_ps(x0));
    alignas(16) std::int32_t o[4], s[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(o), _mm_cvttps_epi32(off));
    _mm_store_si128(reinterpret_cast<__m128i*>(s), _mm_cvttps_epi32(b0));
    const float* T = texels.data();
    const auto pair = [](const float* q) { return _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(q))); };
    const __m128 t01 = _mm_movelh_ps(pair(T + o[0]), pair(T + o[1]));  // T00 T10 of lanes 0, 1
    const __m128 t23 = _mm_movelh_ps(pair(T + o[2]), pair(T + o[3]));
    const __m128 b01 = _mm_movelh_ps(pair(T + o[0] + s[0]), pair(T + o[1] + s[1]));
    const __m128 b23 = _mm_movelh_ps(pair(T + o[2] + s[2]), pair(T + o[3] + s[3]));
    const __m128 T00 = _mm_shuffle_ps(t01, t23, _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 T10 = _mm_shuffle_ps(t01, t23, _MM_SHUFFLE(3, 1, 3, 1));
    const __m128 T01 = _mm_shuffle_ps(b01, b23, _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 T11 = _mm_shuffle_ps(b01, b23, _MM_SHUFFLE(3, 1, 3, 1));
    const __m128 top = _mm_add_ps(T00, _mm_mul_ps(ax, _mm_sub_ps(T10, T00)));
    const __m128 bot = _mm_add_ps(T01, _mm_mul_ps(ax, _mm_sub_ps(T11, T01)));
    return _mm_add_ps(top, _mm_mul_ps(ay, _mm_sub_ps(bot, top)));
  }

  /// sampleScalar<kPot> four pixels at a time (requires simd). Writes tex[x] for every x of
  /// the groups of four that hold a plane pixel, garbage where m[x] == 0; the arrays must
  /// hold n rounded up to 4 elements. Masked lanes are harmless: a NaN or huge coordinate
  /// converts to 0x80000000, which the wrap brings into the level, and a NaN LOD to 0.
  template <bool kPot>
  void sampleSimd(int n, const std::int32_t* m, const float* U, const float* V, const float* L,
                  float* tex) const {
    const __m128 qf = _mm_set1_ps(float(qmax)), zero = _mm_setzero_ps(), one = _mm_set1_ps(1.f);
    for (int x = 0; x < n; x += 4) {
      const __m128i mk = _mm_loadu_si128(reinterpret_cast<const __m128i*>(m + x));
      if (_mm_movemask_epi8(_mm_cmpeq_epi32(mk, _mm_setzero_si128())) == 0xFFFF) continue;
      const __m128 lam = _mm_loadu_ps(L + x), u = _mm_loadu_ps(U + x), v = _mm_loadu_ps(V + x);
      // l0 = floor clamp(lam, 0, q) (maxps returns its second operand, 0, for a NaN lam)
      const __m128 lp = _mm_min_ps(_mm_max_ps(lam, zero), qf);
      const __m128 l0f = _mm_cvtepi32_ps(_mm_cvttps_epi32(lp));
      const __m128 l1f = _mm_min_ps(_mm_add_ps(l0f, one), qf);
      const __m128 f = _mm_max_ps(_mm_sub_ps(lam, l0f), zero);
      alignas(16) std::int32_t i0[4], i1[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(i0), _mm_cvttps_epi32(l0f));
      _mm_store_si128(reinterpret_cast<__m128i*>(i1), _mm_cvttps_epi32(l1f));
      const __m128 t0 = bilinear4<kPot>(lanes(i0), u, v);
      // second level only where it contributes (f > 0 and l1 != l0)
      const __m128 need = _mm_and_ps(_mm_cmpgt_ps(f, zero), _mm_cmpneq_ps(l1f, l0f));
      if (_mm_movemask_ps(need) == 0) {
        _mm_storeu_ps(tex + x, t0);
        continue;
      }
      const __m128 t1 = bilinear4<kPot>(lanes(i1), u, v);
      const __m128 tri = _mm_add_ps(t0, _mm_mul_ps(f, _mm_sub_ps(t1, t0)));
      _mm_storeu_ps(tex + x, _mm_or_ps(_mm_and_ps(need, tri), _mm_andnot_ps(need, t0)));
    }
  }
#endif
};

}  // namespace gpeio::sim::detail

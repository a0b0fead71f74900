#include "gpeio/frontend/frame_align.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <type_traits>

namespace gpeio::frontend {

namespace {

// Bilinear sample at (x, y) known to be inside (bilinear's test passes).
inline double bilinearInside(const std::vector<float>& v, int w, int stride, int ch, double x,
                             double y) {
  const int ix = int(x), iy = int(y);
  const double fx = x - ix, fy = y - iy;
  const float* r0 = &v[(size_t(iy) * w + ix) * stride + ch];
  const float* r1 = r0 + size_t(w) * stride;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[stride]) + fy * ((1 - fx) * r1[0] + fx * r1[stride]);
}

// Bilinear sample of a row-major float image with `stride` values per pixel (channel ch).
inline bool bilinear(const std::vector<float>& v, int w, int h, int stride, int ch, double x,
                     double y, double* out) {
  if (!(x >= 0 && y >= 0 && x <= w - 1.001 && y <= h - 1.001)) return false;
  *out = bilinearInside(v, w, stride, ch, x, y);
  return true;
}

}  // namespace

namespace detail {
bool warpedPatchInside(const Eigen::Vector2d& c, const Eigen::Matrix2d& A, int half, int width,
                       int height) {
  // x = c + A u is affine in u, so over the grid it takes its extremes at the corners; the
  // margin covers the rounding of the per-point sums (|x| < 1e5: a few 1e-11 px).
  constexpr double kMargin = 1e-6;
  const double h = half;
  for (const double uy : {-h, h})
    for (const double ux : {-h, h}) {
      const double x = c.x() + A(0, 0) * ux + A(0, 1) * uy;
      const double y = c.y() + A(1, 0) * ux + A(1, 1) * uy;
      if (!(x >= kMargin && y >= kMargin && x <= width - 1.001 - kMargin &&
            y <= height - 1.001 - kMargin))
        return false;
    }
  return true;
}
}  // namespace detail

void buildFrameAlignTemplate(const GradientImage& a, const Eigen::Vector2d& c_ref, int half,
                             FrameAlignTemplate* t) {
  const int P = 2 * half + 1;
  const size_t N = size_t(P) * P;
  t->valid = false;
  t->half = half;
  t->c_ref = c_ref;
  t->T.assign(N, 0.f);
  t->gx.assign(N, 0.f);
  t->gy.assign(N, 0.f);
  if (a.L.size() != size_t(a.width) * a.height || a.g.size() != 2 * a.L.size()) return;
  Eigen::Matrix<double, 7, 7> H = Eigen::Matrix<double, 7, 7>::Zero();
  double s = 0, s2 = 0;
  for (int j = 0; j < P; ++j)
    for (int i = 0; i < P; ++i) {
      const double x = i - half, y = j - half, px = c_ref.x() + x, py = c_ref.y() + y;
      double T, gx, gy;
      if (px < 1 || py < 1 || px > a.width - 2 || py > a.height - 2 ||
          !bilinear(a.L, a.width, a.height, 1, 0, px, py, &T) ||
          !bilinear(a.g, a.width, a.height, 2, 0, px, py, &gx) ||
          !bilinear(a.g, a.width, a.height, 2, 1, px, py, &gy))
        return;
      const size_t k = size_t(j) * P + i;
      t->T[k] = float(T);
      t->gx[k] = float(gx);
      t->gy[k] = float(gy);
      s += T;
      s2 += T * T;
      const double sd[7] = {gx, gy, gx * x, gx * y, gy * x, gy * y, 1.0};
      for (int r = 0; r < 7; ++r)
        for (int c = r; c < 7; ++c) H(r, c) += sd[r] * sd[c];
    }
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < r; ++c) H(r, c) = H(c, r);
  t->mean_T = s / double(N);
  t->var_T = s2 / double(N) - t->mean_T * t->mean_T;
  if (!(t->var_T > 1e-8)) return;
  Eigen::LDLT<Eigen::Matrix<double, 7, 7>> ldlt(H);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-9 * H.trace())) return;
  t->Hinv = ldlt.solve(Eigen::Matrix<double, 7, 7>::Identity());
  t->valid = t->Hinv.allFinite();
}

FrameAlignResult alignToFrame(const FrameAlignTemplate& t, const GradientImage& f,
                              const Eigen::Vector2d& c0, const Eigen::Matrix2d& A0,
                              const FrameAlignOptions& opt) {
  FrameAlignResult res;
  res.c = c0;
  res.A = A0;
  if (!t.valid || f.L.size() != size_t(f.width) * f.height) return res;
  const int half = t.half, P = 2 * half + 1;
  const size_t N = size_t(P) * P;
  std::vector<float> I(N);
  // in[k]: the point is inside the frame; all_in: every point is (the plain full-patch fit).
  std::vector<char> in(N, 1);
  bool all_in = true;
  const bool partial = opt.min_inside_fraction < 1;
  // Samples the frame at W(x; c, A) into I; false if a point leaves the image (or, with
  // partial patches allowed, if too few points stay inside).
  auto sample = [&](const Eigen::Vector2d& c, const Eigen::Matrix2d& A) {
    if (detail::warpedPatchInside(c, A, half, f.width, f.height)) {
      // Every point inside (the usual case): the same samples without the per-point test.
      if (!all_in) std::fill(in.begin(), in.end(), char(1));
      for (int j = 0; j < P; ++j) {
        const double y = j - half;
        for (int i = 0; i < P; ++i) {
          const double x = i - half;
          I[size_t(j) * P + i] = float(bilinearInside(f.L, f.width, 1, 0, c.x() + A(0, 0) * x + A(0, 1) * y,
                                                      c.y() + A(1, 0) * x + A(1, 1) * y));
        }
      }
      all_in = true;
      return double(N) >= opt.min_inside_fraction * double(N);
    }
    size_t n_in = 0;
    for (int j = 0; j < P; ++j) {
      const double y = j - half;
      for (int i = 0; i < P; ++i) {
        const double x = i - half;
        double v;
        const size_t k = size_t(j) * P + i;
        if (!bilinear(f.L, f.width, f.height, 1, 0, c.x() + A(0, 0) * x + A(0, 1) * y,
                      c.y() + A(1, 0) * x + A(1, 1) * y, &v)) {
          if (!partial) return false;
          in[k] = 0;
          I[k] = 0.f;
          continue;
        }
        in[k] = 1;
        ++n_in;
        I[k] = float(v);
      }
    }
    all_in = n_in == N;
    return double(n_in) >= opt.min_inside_fraction * double(N);
  };
  // The template mean over the inside points, and the Gauss-Newton matrix of a clipped patch.
  auto meanT = [&] {
    if (all_in) return t.mean_T;
    double s = 0, n = 0;
    for (size_t k = 0; k < N; ++k)
      if (in[k]) s += t.T[k], n += 1;
    return s / n;
  };
  // The clipped matrix depends on the inside mask only: rebuilt when the mask changes.
  std::vector<char> in_of_Hc;
  bool Hc_ok = false;
  auto clippedHinv = [&](Eigen::Matrix<double, 7, 7>* Hinv) {
    if (in_of_Hc == in) return Hc_ok;
    in_of_Hc = in;
    Hc_ok = false;
    Eigen::Matrix<double, 7, 7> H = Eigen::Matrix<double, 7, 7>::Zero();
    for (int j = 0; j < P; ++j)
      for (int i = 0; i < P; ++i) {
        const size_t k = size_t(j) * P + i;
        if (!in[k]) continue;
        const double x = i - half, y = j - half, gx = t.gx[k], gy = t.gy[k];
        const double sd[7] = {gx, gy, gx * x, gx * y, gy * x, gy * y, 1.0};
        for (int r = 0; r < 7; ++r)
          for (int cc = 0; cc < 7; ++cc) H(r, cc) += sd[r] * sd[cc];
      }
    Eigen::LDLT<Eigen::Matrix<double, 7, 7>> ldlt(H);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-9 * H.trace())) return false;
    *Hinv = ldlt.solve(Eigen::Matrix<double, 7, 7>::Identity());
    Hc_ok = Hinv->allFinite();
    return Hc_ok;
  };
  Eigen::Vector2d c = c0;
  Eigen::Matrix2d A = A0;
  if (!sample(c, A)) {
    res.out_of_image = true;
    return res;
  }
  double b = 0, n_in = 0;
  for (size_t k = 0; k < N; ++k)
    if (in[k]) b += I[k], n_in += 1;
  b = b / n_in - meanT();
  bool converged = false;
  Eigen::Matrix<double, 7, 7> Hc;
  for (int it = 0; it < opt.max_iterations; ++it) {
    // Steepest-descent sums g = sum sd(x) e(x), the (gx, gy) pairs as 2-lane packets: the
    // same products and sums, lane by lane, as the scalar form.
    using A2 = Eigen::Array2d;
    A2 s01 = A2::Zero(), s24 = A2::Zero(), s35 = A2::Zero();  // (g0 g1), (g2 g4), (g3 g5)
    double g6 = 0;
    auto accumulate = [&](auto every_in) {
      for (int j = 0; j < P; ++j) {
        const double y = j - half;
        for (int i = 0; i < P; ++i) {
          const double x = i - half;
          const size_t k = size_t(j) * P + i;
          if (!decltype(every_in)::value && !in[k]) continue;
          const double e = I[k] - b - t.T[k];
          const A2 exy = A2(t.gx[k], t.gy[k]) * e;
          s01 += exy;
          s24 += exy * x;
          s35 += exy * y;
          g6 += e;
        }
      }
    };
    if (all_in) accumulate(std::true_type());
    else accumulate(std::false_type());
    double g[7] = {s01[0], s01[1], s24[0], s35[0], s24[1], s35[1], g6};
    if (!all_in && !clippedHinv(&Hc)) return res;
    const Eigen::Matrix<double, 7, 1> d =
        (all_in ? t.Hinv : Hc) * Eigen::Map<Eigen::Matrix<double, 7, 1>>(g);
    if (!d.allFinite()) return res;
    Eigen::Matrix2d M;
    M << 1 + d[2], d[3], d[4], 1 + d[5];
    if (!(std::abs(M.determinant()) > 1e-3)) return res;
    // Inverse composition: W(x; p) <- W(W(x; d)^-1; p).
    const Eigen::Matrix2d An = A * M.inverse();
    const Eigen::Vector2d cn = c - An * Eigen::Vector2d(d[0], d[1]);
    const double step = (cn - c).norm(), dshape = d.segment<4>(2).norm();
    c = cn;
    A = An;
    b += d[6];
    ++res.iterations;
    if ((c - c0).norm() > opt.max_shift_px) return res;
    if (!sample(c, A)) {
      res.out_of_image = true;
      return res;
    }
    if (step < opt.step_tol_px && dshape < opt.shape_tol) {
      converged = true;
      break;
    }
  }
  (void)converged;  // an unconverged solve is still scored by its NCC
  double mI = 0;
  n_in = 0;
  for (size_t k = 0; k < N; ++k)
    if (in[k]) mI += I[k], n_in += 1;
  mI /= n_in;
  const double mT = meanT();
  double sIT = 0, sII = 0, sTT = 0;
  for (size_t k = 0; k < N; ++k) {
    if (!in[k]) continue;
    const double di = I[k] - mI, dt = t.T[k] - mT;
    sIT += di * dt;
    sII += di * di;
    sTT += dt * dt;
  }
  // Quadrants (the centre row / column is shared by two of them).
  for (int qy = 0; qy < 2; ++qy)
    for (int qx = 0; qx < 2; ++qx) {
      double n = 0, si = 0, st = 0, sii = 0, stt = 0, sit = 0;
      double h00 = 0, h01 = 0, h11 = 0, g0 = 0, g1 = 0;
      for (int j = qy * half; j <= qy * half + half; ++j)
        for (int i = qx * half; i <= qx * half + half; ++i) {
          const size_t k = size_t(j) * P + i;
          if (!in[k]) continue;
          const double vi = I[k], vt = t.T[k];
          n += 1;
          si += vi;
          st += vt;
          sii += vi * vi;
          stt += vt * vt;
          sit += vi * vt;
          const double gx = t.gx[k], gy = t.gy[k], e = vi - b - vt;
          h00 += gx * gx;
          h01 += gx * gy;
          h11 += gy * gy;
          g0 += gx * e;
          g1 += gy * e;
        }
      if (n < 2) continue;  // a quadrant outside the frame
      const double cii = sii - si * si / n, ctt = stt - st * st / n, cit = sit - si * st / n;
      if (ctt < n * opt.min_quadrant_var) continue;  // flat quadrant: says nothing
      const double q = cii > 1e-12 ? cit / std::sqrt(cii * ctt) : 0.0;
      res.ncc_min_quadrant = std::min(res.ncc_min_quadrant, q);
      const double lam = opt.quadrant_damping * 0.5 * (h00 + h11);
      Eigen::Matrix2d Hq;
      Hq << h00 + lam, h01, h01, h11 + lam;
      if (Hq.determinant() > 1e-12)
        res.max_quadrant_shift =
            std::max(res.max_quadrant_shift, (Hq.inverse() * Eigen::Vector2d(g0, g1)).norm());
    }
  res.c = c;
  res.A = A;
  res.bias = b;
  res.ncc = (sII > 1e-12 && sTT > 1e-12) ? sIT / std::sqrt(sII * sTT) : 0.0;
  res.valid = true;
  return res;
}

double affineDeformation(const Eigen::Matrix2d& A) {
  const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(A).singularValues();
  return std::max(std::abs(s[0] - 1), std::abs(s[1] - 1));
}

}  // namespace gpeio::frontend

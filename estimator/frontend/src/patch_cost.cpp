#include "gpeio/frontend/patch_cost.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "patch_lm.h"
#include "spline_sample.h"

namespace gpeio::frontend {

std::shared_ptr<const GradientImage> makeLogGradient(const ImageF& img, double log_eps,
                                                     Timestamp t_ns) {
  if (img.empty() || img.width < 2 || img.height < 2)
    throw std::invalid_argument("makeLogGradient: empty or degenerate image");
  const int w = img.width, h = img.height;
  auto out = std::make_shared<GradientImage>();
  std::vector<float>& L = out->L;
  L.resize(size_t(w) * h);
  for (size_t i = 0; i < L.size(); ++i)
    L[i] = float(std::log(std::max(0.f, img.data[i]) + log_eps));
  out->width = w;
  out->height = h;
  out->t_ns = t_ns;
  out->g.resize(2 * size_t(w) * h);
  auto at = [&](int x, int y) {
    x = x < 0 ? 0 : (x >= w ? w - 1 : x);
    y = y < 0 ? 0 : (y >= h ? h - 1 : y);
    return L[size_t(y) * w + x];
  };
  // Sobel / 8 with the border replicated; `at` clamps, so any (x, y) works. sobel(x, y, at)
  // is the one formula; the interior rows use an unclamped lookup (the same values).
  auto sobel = [&](int x, int y, const auto& L_at) {
    const float gx = (L_at(x + 1, y - 1) + 2 * L_at(x + 1, y) + L_at(x + 1, y + 1)) -
                     (L_at(x - 1, y - 1) + 2 * L_at(x - 1, y) + L_at(x - 1, y + 1));
    const float gy = (L_at(x - 1, y + 1) + 2 * L_at(x, y + 1) + L_at(x + 1, y + 1)) -
                     (L_at(x - 1, y - 1) + 2 * L_at(x, y - 1) + L_at(x + 1, y - 1));
    out->g[2 * (size_t(y) * w + x)] = gx / 8.f;
    out->g[2 * (size_t(y) * w + x) + 1] = gy / 8.f;
  };
  const float* Lp = L.data();
  auto inside = [&](int x, int y) { return Lp[size_t(y) * w + x]; };
  for (int y = 0; y < h; ++y) {
    if (y == 0 || y == h - 1 || w < 3) {
      for (int x = 0; x < w; ++x) sobel(x, y, at);
      continue;
    }
    sobel(0, y, at);
    for (int x = 1; x < w - 1; ++x) sobel(x, y, inside);
    sobel(w - 1, y, at);
  }
  return out;
}

namespace {

// Calls f(k, a_k, D_k[4], g[2], e_k) for each grid pixel.
template <typename F>
inline void forEachPixel(const GradientImage& t, const Eigen::Vector2d& c_ref, const float* dE,
                         int half, const Eigen::Vector4d& q, F&& f) {
  const double ct = std::cos(q[2]), st = std::sin(q[2]);
  const double vx = std::cos(q[3]), vy = std::sin(q[3]);
  const int P = 2 * half + 1;
  const double bx = c_ref.x() + q[0], by = c_ref.y() + q[1];
  double g[2], H[4], D[4];
  for (int j = 0; j < P; ++j) {
    const double uy = j - half;
    for (int i = 0; i < P; ++i) {
      const double ux = i - half;
      const double wx = bx + ct * ux - st * uy, wy = by + st * ux + ct * uy;
      const int k = j * P + i;
      if (!detail::sampleGrad(t, wx, wy, g, H)) {
        D[0] = D[1] = D[2] = D[3] = 0;
        f(k, 0.0, D, g, double(dE[k]));
        continue;
      }
      const double a = g[0] * vx + g[1] * vy;
      // w = H^T v_hat: derivative of a w.r.t. the warped point.
      const double w0 = H[0] * vx + H[2] * vy, w1 = H[1] * vx + H[3] * vy;
      // dW/dtheta = R S u = (-st ux - ct uy, ct ux - st uy)
      const double dwx = -st * ux - ct * uy, dwy = ct * ux - st * uy;
      D[0] = w0;
      D[1] = w1;
      D[2] = w0 * dwx + w1 * dwy;
      D[3] = -g[0] * vy + g[1] * vx;
      f(k, a, D, g, double(dE[k]));
    }
  }
}

constexpr double kTiny = 1e-12;

}  // namespace

PatchEval evaluatePatch(const GradientImage& t, const Eigen::Vector2d& c_ref, const float* dE,
                        int half, const Eigen::Vector4d& q) {
  double Saa = 0, Sae = 0, See = 0, Sabs = 0;
  double DtD[10] = {0};
  double Dta[4] = {0}, Dte[4] = {0};
  forEachPixel(t, c_ref, dE, half, q, [&](int, double a, const double* D, const double*, double e) {
    Saa += a * a;
    Sae += a * e;
    See += e * e;
    Sabs += std::abs(a);
    int n = 0;
    for (int r = 0; r < 4; ++r) {
      Dta[r] += D[r] * a;
      Dte[r] += D[r] * e;
      for (int c = r; c < 4; ++c) DtD[n++] += D[r] * D[c];
    }
  });
  PatchEval out;
  out.abs_a_sum = Sabs;
  out.a_sq_sum = Saa;
  if (Saa < kTiny || See < kTiny) return out;
  const double A = std::sqrt(Saa), E = std::sqrt(See);
  const double corr = Sae / (A * E);
  out.valid = true;
  out.cost = 0.5 * (2.0 + 2.0 * corr);
  Eigen::Matrix4d M;
  int n = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = r; c < 4; ++c) M(r, c) = M(c, r) = DtD[n++];
  const Eigen::Vector4d va(Dta[0], Dta[1], Dta[2], Dta[3]);
  const Eigen::Vector4d ve(Dte[0], Dte[1], Dte[2], Dte[3]);
  out.JtJ = (M - va * va.transpose() / Saa) / Saa;
  out.Jtr = (ve / E - (va / A) * corr) / A;
  return out;
}

bool patchResidual(const GradientImage& t, const Eigen::Vector2d& c_ref, const float* dE, int half,
                   const Eigen::Vector4d& q, Eigen::VectorXd* r,
                   Eigen::Matrix<double, Eigen::Dynamic, 4>* J) {
  const int N = (2 * half + 1) * (2 * half + 1);
  Eigen::VectorXd a(N), e(N);
  Eigen::Matrix<double, Eigen::Dynamic, 4> D(N, 4);
  forEachPixel(t, c_ref, dE, half, q, [&](int k, double ak, const double* Dk, const double*,
                                          double ek) {
    a[k] = ak;
    e[k] = ek;
    for (int c = 0; c < 4; ++c) D(k, c) = Dk[c];
  });
  const double A = a.norm(), E = e.norm();
  if (A * A < kTiny || E * E < kTiny) return false;
  const Eigen::VectorXd ah = a / A;
  if (r) *r = e / E + ah;
  if (J) *J = (D - ah * (ah.transpose() * D)) / A;
  return true;
}

PatchSolveResult solvePatch(const GradientImage& t, const Eigen::Vector2d& c_ref, const float* dE,
                            int half, const Eigen::Vector4d& q0, const PatchSolverOptions& opt) {
  PatchSolveResult res;
  res.q = q0;
  PatchEval cur = evaluatePatch(t, c_ref, dE, half, q0);
  res.evaluations = 1;
  res.abs_a_sum = cur.abs_a_sum;
  if (!cur.valid) return res;
  detail::runPatchLevenbergMarquardt(
      opt, opt.max_iterations, &res.q, &cur,
      [&](const Eigen::Vector4d& q) {
        ++res.evaluations;
        return evaluatePatch(t, c_ref, dE, half, q);
      },
      [] { return detail::AfterAccept::kStopIfConverged; });
  res.valid = true;
  res.cost = cur.cost;
  res.abs_a_sum = cur.abs_a_sum;
  res.abs_a_sum2 = cur.a_sq_sum;
  return res;
}

bool bootstrapFlowAngle(const GradientImage& t, const Eigen::Vector2d& c_ref, const float* dE,
                        int half, const Eigen::Vector4d& q, double* phi) {
  Eigen::Matrix2d GtG = Eigen::Matrix2d::Zero();
  Eigen::Vector2d Gte = Eigen::Vector2d::Zero();
  double See = 0;
  forEachPixel(t, c_ref, dE, half, q, [&](int, double, const double*, const double* g, double e) {
    GtG(0, 0) += g[0] * g[0];
    GtG(0, 1) += g[0] * g[1];
    GtG(1, 1) += g[1] * g[1];
    Gte[0] += g[0] * e;
    Gte[1] += g[1] * e;
    See += e * e;
  });
  GtG(1, 0) = GtG(0, 1);
  if (See < kTiny || std::abs(GtG.determinant()) < 1e-12) return false;
  const Eigen::Vector2d v = -GtG.inverse() * Gte;
  if (!v.allFinite() || v.norm() < 1e-12) return false;
  *phi = std::atan2(v.y(), v.x());
  return true;
}

}  // namespace gpeio::frontend

#include "gpeio/frontend/patch_linear.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "patch_lm.h"
#include "spline_sample.h"

namespace gpeio::frontend {

namespace {
constexpr double kTiny = 1e-12;

// G(v, w) = sum_u B^T v w^T B.
inline Eigen::Matrix4d gram(const LinearPatchModel& m, double vx, double vy, double wx,
                            double wy) {
  return vx * wx * m.S00 + vx * wy * m.S01 + vy * wx * m.S01.transpose() + vy * wy * m.S11;
}

inline Eigen::Vector4d zOf(const LinearPatchModel& m, const Eigen::Vector4d& q) {
  return Eigen::Vector4d(1.0, q[0] - m.d0.x(), q[1] - m.d0.y(), q[2] - m.theta0);
}
}  // namespace

void buildLinearPatchModel(const GradientImage& t, const Eigen::Vector2d& c_ref, int half,
                           const Eigen::Vector2d& d0, double theta0, LinearPatchModel* m,
                           const PatchRect& valid) {
  const int P = 2 * half + 1;
  const bool full = valid.x1 < 0;
  m->half = half;
  m->valid_rect = valid;
  m->c_ref = c_ref;
  m->d0 = d0;
  m->theta0 = theta0;
  for (auto& v : m->b) v.assign(size_t(P) * P, 0.f);
  const double ct = std::cos(theta0), st = std::sin(theta0);
  const double bx = c_ref.x() + d0.x(), by = c_ref.y() + d0.y();
  // Row r of S_ij accumulates b_i[r] b_j^T as 4-lane rows (Eigen packets): the same products
  // and sums, entry by entry, as scalar loops. S00 and S11 get both triangles; a b = b a in
  // floating point, so they come out exactly symmetric.
  using A4 = Eigen::Array4d;
  A4 S00[4], S01[4], S11[4];
  for (int r = 0; r < 4; ++r) S00[r] = S01[r] = S11[r] = A4::Zero();
  double g[2], H[4];
  for (int j = 0; j < P; ++j) {
    const double uy = j - half;
    for (int i = 0; i < P; ++i) {
      if (!full && (i < valid.x0 || i > valid.x1 || j < valid.y0 || j > valid.y1)) continue;
      const double ux = i - half;
      const double wx = bx + ct * ux - st * uy, wy = by + st * ux + ct * uy;
      if (!detail::sampleGrad(t, wx, wy, g, H)) continue;
      const double dwx = -st * ux - ct * uy, dwy = ct * ux - st * uy;
      const A4 r0(g[0], H[0], H[1], H[0] * dwx + H[1] * dwy);
      const A4 r1(g[1], H[2], H[3], H[2] * dwx + H[3] * dwy);
      const size_t k = size_t(j) * P + i;
      for (int c = 0; c < 4; ++c) {
        m->b[c][k] = float(r0[c]);
        m->b[4 + c][k] = float(r1[c]);
      }
      for (int r = 0; r < 4; ++r) {
        S00[r] += r0[r] * r0;
        S11[r] += r1[r] * r1;
        S01[r] += r0[r] * r1;
      }
    }
  }
  for (int r = 0; r < 4; ++r) {
    m->S00.row(r) = S00[r].matrix().transpose();
    m->S11.row(r) = S11[r].matrix().transpose();
    m->S01.row(r) = S01[r].matrix().transpose();
  }
  m->valid = true;
}

double thresholdLagAlongFlow(const GradientImage& t, const Eigen::Vector2d& c_ref, int half,
                             const Eigen::Vector2d& d, double theta, double phi, double contrast,
                             const PatchRect& valid, double max_abs) {
  constexpr double kStep = 1.0;  // px along the flow (trapezoid rule on the B-spline template)
  constexpr int kStride = 3;     // every third patch row and column: the lag is a patch mean
  const int P = 2 * half + 1;
  const int max_steps = int(std::ceil(half / kStep));  // a past farther than half a patch: old
  const bool full = valid.x1 < 0;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double vx = std::cos(phi), vy = std::sin(phi);
  // Pass 1: a = grad L . v_hat and a_v at every sampled pixel; each pixel's share of the
  // numerator, c = a a_v, counts iff the pixel is in the dead band (its walk, pass 2).
  struct Sample {
    double wx, wy, a, c;
  };
  std::vector<Sample> px;
  px.reserve(size_t((P + kStride - 1) / kStride) * ((P + kStride - 1) / kStride));
  double g[2], H[4];
  double den = 0;
  for (int j = 0; j < P; j += kStride)
    for (int i = 0; i < P; i += kStride) {
      if (!full && (i < valid.x0 || i > valid.x1 || j < valid.y0 || j > valid.y1)) continue;
      const double ux = i - half, uy = j - half;
      const double wx = c_ref.x() + d.x() + ct * ux - st * uy;
      const double wy = c_ref.y() + d.y() + st * ux + ct * uy;
      if (!detail::sampleGrad(t, wx, wy, g, H)) continue;
      const double av = vx * (H[0] * vx + H[1] * vy) + vy * (H[2] * vx + H[3] * vy);
      const double a = g[0] * vx + g[1] * vy;
      den += av * av;
      px.push_back({wx, wy, a, a * av});
    }
  if (!(den > kTiny)) return 0.0;
  // D: the log intensity now minus in the pixel's past, signed so that the change now is
  // positive; the pixel fires iff D reaches C before it returns to 0 (the past held this level
  // already: the threshold's dead band is not yet crossed).
  auto inDeadBand = [&](const Sample& s) {
    const double sgn = s.a > 0 ? 1.0 : -1.0;
    double D = 0, a_prev = s.a;
    for (int k = 1; k <= max_steps; ++k) {
      if (!detail::sampleGrad(t, s.wx + k * kStep * vx, s.wy + k * kStep * vy, g, H))
        return false;  // the past leaves the template: assume it is long past
      const double a_next = g[0] * vx + g[1] * vy;
      D += 0.5 * kStep * sgn * (a_prev + a_next);
      a_prev = a_next;
      if (D >= contrast) return false;
      if (D < 0) break;
    }
    return true;
  };
  // Pass 2: the walks. A pixel with c = 0 adds nothing (num, a sum of nonzero terms from +0, is
  // never -0): no walk. With a clamp, the walks go by decreasing |c| (in three tiers, |c| at
  // least 1/4, 1/32 of the largest, the rest; pixel order within a tier: a counting sort, no
  // compare-and-branch sort) and stop once the bounds of the numerator put the lag beyond the
  // clamp: the clamped value is then known exactly. The order only decides how soon they stop.
  std::vector<char> dead(px.size(), 0);
  if (max_abs > 0) {
    double known = 0, pos = 0, neg = 0, mag = 0, c_max = 0;  // num in [known + neg, known + pos]
    for (const Sample& s : px) {
      (s.c > 0 ? pos : neg) += s.c;
      mag += std::abs(s.c);
      c_max = std::max(c_max, std::abs(s.c));
    }
    std::vector<int> tier(px.size()), order(px.size());
    int start[4] = {0, 0, 0, 0};  // tiers 0-2 by decreasing |c|, 3: c = 0 (not walked)
    for (size_t k = 0; k < px.size(); ++k) {
      const double ac = std::abs(px[k].c);
      tier[k] = px[k].c == 0 ? 3 : ac >= 0.25 * c_max ? 0 : ac >= c_max / 32 ? 1 : 2;
      ++start[tier[k]];
    }
    const int n_walk = start[0] + start[1] + start[2];
    for (int r = 3, sum = int(px.size()); r >= 0; --r) start[r] = (sum -= start[r]);
    for (size_t k = 0; k < px.size(); ++k) order[size_t(start[tier[k]]++)] = int(k);
    const double lim = max_abs * den, margin = 1e-9 * mag;  // >> the rounding of these sums
    for (int n = 0; n < n_walk; ++n) {
      // The lag's bounds against the clamp (times den > 0); the value returned is past it.
      if (-(known + pos + margin) > lim)
        return std::max(-(known + pos + margin) / den, std::nextafter(max_abs, HUGE_VAL));
      if (-(known + neg - margin) < -lim)
        return std::min(-(known + neg - margin) / den, std::nextafter(-max_abs, -HUGE_VAL));
      const int k = order[size_t(n)];
      const double c = px[size_t(k)].c;
      (c > 0 ? pos : neg) -= c;
      dead[size_t(k)] = inDeadBand(px[size_t(k)]);
      if (dead[size_t(k)]) known += c;
    }
  } else {
    for (size_t k = 0; k < px.size(); ++k)
      if (px[k].c != 0) dead[k] = inDeadBand(px[k]);
  }
  double num = 0;  // in pixel order, as one pass would sum it
  for (size_t k = 0; k < px.size(); ++k)
    if (dead[k]) num += px[k].c;
  return -num / den;
}

LinearPatchData accumulateLinearData(const LinearPatchModel& m, const float* dE) {
  const int N = (2 * m.half + 1) * (2 * m.half + 1);
  double q[8] = {0}, see = 0;
  // One pass with 4-lane float partial sums (Eigen packets), reduced in double; relative
  // rounding ~1e-7.
  using A4 = Eigen::Array4f;
  using M4 = Eigen::Map<const A4>;
  A4 acc[9];
  for (auto& a : acc) a.setZero();
  const float* b[8];
  for (int c = 0; c < 8; ++c) b[c] = m.b[c].data();
  int k = 0;
  for (; k + 4 <= N; k += 4) {
    const A4 e = M4(dE + k);
    acc[8] += e * e;
    for (int c = 0; c < 8; ++c) acc[c] += e * M4(b[c] + k);
  }
  for (int c = 0; c < 8; ++c) q[c] = double(acc[c][0]) + acc[c][1] + acc[c][2] + acc[c][3];
  see = double(acc[8][0]) + acc[8][1] + acc[8][2] + acc[8][3];
  for (; k < N; ++k) {
    const double e = dE[k];
    see += e * e;
    for (int c = 0; c < 8; ++c) q[c] += e * b[c][k];
  }
  LinearPatchData d;
  for (int c = 0; c < 4; ++c) {
    d.Q(0, c) = q[c];
    d.Q(1, c) = q[4 + c];
  }
  d.See = see;
  return d;
}

PatchEval evaluateLinearPatch(const LinearPatchModel& m, const LinearPatchData& d,
                              const Eigen::Vector4d& q) {
  PatchEval out;
  const double vx = std::cos(q[3]), vy = std::sin(q[3]);
  const double wx = -vy, wy = vx;  // d v_hat / d phi
  const Eigen::Vector4d z = zOf(m, q);
  const Eigen::Matrix4d Gvv = gram(m, vx, vy, vx, vy);
  const Eigen::Matrix4d Gvw = gram(m, vx, vy, wx, wy);
  const Eigen::Vector4d Gvv_z = Gvv * z, Gvw_z = Gvw * z;
  const double Saa = z.dot(Gvv_z);
  out.a_sq_sum = Saa;
  if (Saa < kTiny || d.See < kTiny) return out;
  const Eigen::Vector2d v(vx, vy), w(wx, wy);
  const Eigen::Matrix<double, 1, 4> vQ = v.transpose() * d.Q;
  const double Sae = vQ.dot(z.transpose());
  Eigen::Matrix4d M;  // D^T D, D = da/d[dx dy theta phi]
  M.topLeftCorner<3, 3>() = Gvv.bottomRightCorner<3, 3>();
  M.block<3, 1>(0, 3) = Gvw_z.tail<3>();
  M.block<1, 3>(3, 0) = Gvw_z.tail<3>().transpose();
  M(3, 3) = z.dot(gram(m, wx, wy, wx, wy) * z);
  Eigen::Vector4d va, ve;  // D^T a, D^T dE
  va.head<3>() = Gvv_z.tail<3>();
  va[3] = z.dot(Gvw_z);
  ve.head<3>() = vQ.tail<3>().transpose();
  ve[3] = (w.transpose() * d.Q).dot(z.transpose());
  const double A = std::sqrt(Saa), E = std::sqrt(d.See);
  const double corr = Sae / (A * E);
  out.valid = true;
  out.cost = 0.5 * (2.0 + 2.0 * corr);
  out.JtJ = (M - va * va.transpose() / Saa) / Saa;
  out.Jtr = (ve / E - (va / A) * corr) / A;
  return out;
}

double linearAbsSum(const LinearPatchModel& m, const Eigen::Vector4d& q) {
  const double vx = std::cos(q[3]), vy = std::sin(q[3]);
  const Eigen::Vector4d z = zOf(m, q);
  float c0[4], c1[4];
  for (int j = 0; j < 4; ++j) {
    c0[j] = float(vx * z[j]);
    c1[j] = float(vy * z[j]);
  }
  const Eigen::Index N = Eigen::Index(m.b[0].size());
  using MapA = Eigen::Map<const Eigen::ArrayXf>;
  auto B = [&](int c) { return MapA(m.b[c].data(), N); };
  // One vectorised pass (Eigen packets) over the 8 planes.
  return double((c0[0] * B(0) + c0[1] * B(1) + c0[2] * B(2) + c0[3] * B(3) + c1[0] * B(4) +
                 c1[1] * B(5) + c1[2] * B(6) + c1[3] * B(7))
                    .abs()
                    .sum());
}

bool bootstrapFlowAngleLinear(const LinearPatchModel& m, const LinearPatchData& d, double* phi) {
  Eigen::Matrix2d GtG;
  GtG << m.S00(0, 0), m.S01(0, 0), m.S01(0, 0), m.S11(0, 0);
  const Eigen::Vector2d Gte(d.Q(0, 0), d.Q(1, 0));
  if (d.See < kTiny || std::abs(GtG.determinant()) < 1e-12) return false;
  const Eigen::Vector2d v = -GtG.inverse() * Gte;
  if (!v.allFinite() || v.norm() < 1e-12) return false;
  *phi = std::atan2(v.y(), v.x());
  return true;
}

PatchSolveResult solvePatchLinear(const GradientImage& t, LinearPatchModel* m,
                                  LinearPatchData* d, const float* dE,
                                  const Eigen::Vector4d& q0, const PatchSolverOptions& opt,
                                  const LinearSolverOptions& lopt) {
  PatchSolveResult res;
  res.q = q0;
  res.evaluations = 1;
  PatchEval cur = evaluateLinearPatch(*m, *d, q0);
  if (!cur.valid) return res;
  int relin = 0;
  const bool ok = detail::runPatchLevenbergMarquardt(
      opt, lopt.max_iterations, &res.q, &cur,
      [&](const Eigen::Vector4d& q) { return evaluateLinearPatch(*m, *d, q); },
      [&] {
        const Eigen::Vector2d off(res.q[0] - m->d0.x(), res.q[1] - m->d0.y());
        if (off.norm() > lopt.trust_radius_px && relin < lopt.max_relinearizations) {
          // Left the region where the first-order template model holds: rebuild it here.
          ++relin;
          buildLinearPatchModel(t, m->c_ref, m->half, res.q.head<2>(), res.q[2], m, m->valid_rect);
          *d = accumulateLinearData(*m, dE);
          ++res.evaluations;
          cur = evaluateLinearPatch(*m, *d, res.q);
          return cur.valid ? detail::AfterAccept::kContinue : detail::AfterAccept::kAbort;
        }
        return detail::AfterAccept::kStopIfConverged;
      });
  if (!ok) return res;
  res.valid = true;
  res.cost = cur.cost;
  res.abs_a_sum2 = cur.a_sq_sum;
  res.abs_a_sum = linearAbsSum(*m, res.q);
  return res;
}

}  // namespace gpeio::frontend

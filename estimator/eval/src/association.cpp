#include "gpeio/eval/association.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gpeio::eval {
namespace {

void checkSorted(const std::vector<StampedPose>& v, const char* what) {
  if (v.empty()) throw std::invalid_argument(std::string("associate: empty ") + what);
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i].t_ns <= v[i - 1].t_ns)
      throw std::invalid_argument(std::string("associate: ") + what +
                                  " timestamps not strictly increasing at index " +
                                  std::to_string(i));
}

void checkRates(const std::vector<PoseRate>& rates, std::size_t n) {
  if (rates.size() != n)
    throw std::invalid_argument("associate: " + std::to_string(rates.size()) +
                                " ground-truth rates for " + std::to_string(n) + " poses");
  for (std::size_t i = 0; i < n; ++i)
    if (!rates[i].v_w.allFinite() || !rates[i].omega_b.allFinite())
      throw std::invalid_argument("associate: non-finite ground-truth rate at index " +
                                  std::to_string(i));
}

}  // namespace

const char* associationName(AssociationMethod method, bool have_rates) {
  switch (method) {
    case AssociationMethod::Nearest: return "nearest";
    case AssociationMethod::Interpolate: return have_rates ? "hermite" : "linear";
    case AssociationMethod::Linear: return "linear";
  }
  return "?";
}

SE3d interpolatePoseHermite(const StampedPose& a, const PoseRate& rate_a, const StampedPose& b,
                            const PoseRate& rate_b, Timestamp t_ns) {
  if (b.t_ns == a.t_ns) return a.T_w_b;
  const double dt = toSeconds(b.t_ns - a.t_ns);
  const double u = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
               h11 = u3 - u2;
  const Vec3 p = h00 * a.T_w_b.translation() + h10 * dt * rate_a.v_w +
                 h01 * b.T_w_b.translation() + h11 * dt * rate_b.v_w;
  const Vec3 phi = (a.T_w_b.so3().inverse() * b.T_w_b.so3()).log();
  const Vec3 tangent = h10 * dt * rate_a.omega_b + h01 * phi +
                       h11 * dt * (SO3d::rightJacobianInverse(phi) * rate_b.omega_b);
  return SE3d(a.T_w_b.so3() * SO3d::exp(tangent), p);
}

SE3d interpolatePose(const StampedPose& a, const StampedPose& b, Timestamp t_ns) {
  if (b.t_ns == a.t_ns) return a.T_w_b;
  const double u = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  const Vec3 p = (1.0 - u) * a.T_w_b.translation() + u * b.T_w_b.translation();
  const Eigen::Quaterniond q = a.T_w_b.quat().slerp(u, b.T_w_b.quat());
  return SE3d(q, p);
}

Association associate(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est,
                      const AssociationConfig& cfg, const std::vector<PoseRate>* gt_rates) {
  checkSorted(gt, "ground truth");
  checkSorted(est, "estimate");
  if (gt_rates != nullptr) checkRates(*gt_rates, gt.size());
  Association out;
  out.n_est_total = est.size();
  out.hermite = cfg.method == AssociationMethod::Interpolate && gt_rates != nullptr;
  auto lessT = [](const StampedPose& p, Timestamp t) { return p.t_ns < t; };
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Timestamp t = est[i].t_ns + cfg.time_offset_ns;
    const auto it = std::lower_bound(gt.begin(), gt.end(), t, lessT);  // first t_gt >= t
    StampedPose g;
    g.t_ns = t;
    bool ok = false;
    Timestamp used_dt = 0;
    if (cfg.method == AssociationMethod::Nearest) {
      Timestamp best = -1;
      const StampedPose* bp = nullptr;
      if (it != gt.end()) best = it->t_ns - t, bp = &*it;
      if (it != gt.begin()) {
        const auto prev = std::prev(it);
        const Timestamp d = t - prev->t_ns;
        if (bp == nullptr || d <= best) best = d, bp = &*prev;  // tie: earlier sample, as evo
      }
      if (bp != nullptr && best <= cfg.max_dt_ns) {
        g.T_w_b = bp->T_w_b;
        ok = true;
        used_dt = best;
      }
    } else {
      if (it != gt.end() && it->t_ns == t) {
        g.T_w_b = it->T_w_b;
        ok = true;
      } else if (it != gt.end() && it != gt.begin()) {
        const auto prev = std::prev(it);
        const Timestamp gap = it->t_ns - prev->t_ns;
        if (gap <= cfg.max_gap_ns) {
          if (out.hermite) {
            const auto i = static_cast<std::size_t>(it - gt.begin());
            g.T_w_b = interpolatePoseHermite(*prev, (*gt_rates)[i - 1], *it, (*gt_rates)[i], t);
          } else {
            g.T_w_b = interpolatePose(*prev, *it, t);
          }
          ok = true;
          used_dt = gap;
        }
      }
    }
    if (!ok) {
      ++out.n_unmatched;
      continue;
    }
    out.max_abs_dt_ns = std::max(out.max_abs_dt_ns, used_dt);
    out.gt.push_back(g);
    out.est.push_back(est[i]);
    out.est_index.push_back(i);
  }
  return out;
}

double pathLength(const std::vector<StampedPose>& traj, Timestamp t_begin, Timestamp t_end) {
  double L = 0.0;
  for (std::size_t i = 1; i < traj.size(); ++i) {
    if (traj[i - 1].t_ns < t_begin || traj[i].t_ns > t_end) continue;
    L += (traj[i].T_w_b.translation() - traj[i - 1].T_w_b.translation()).norm();
  }
  return L;
}

std::vector<double> accumulatedDistance(const std::vector<StampedPose>& traj) {
  std::vector<double> d(traj.size(), 0.0);
  for (std::size_t i = 1; i < traj.size(); ++i)
    d[i] = d[i - 1] + (traj[i].T_w_b.translation() - traj[i - 1].T_w_b.translation()).norm();
  return d;
}

}  // namespace gpeio::eval

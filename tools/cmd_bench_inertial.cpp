// gpeio bench-inertial: cost of the inertial back-end pieces, measured in one process.
// Analytic factors (ImuFactor, ImuTwistFactor, WnoaPriorFactor) against ceres::AutoDiff
// versions of the same residuals (baseline, ratio analytic / autodiff), discrete
// preintegration per window and per at() query, and WNOA interpolation with/without Jacobians.
// Prints to stdout only.
#include <cmath>
#include <ctime>
#include <iostream>
#include <memory>

#include "commands.h"

#if defined(GPEIO_HAVE_INERTIAL)
#include <ceres/autodiff_cost_function.h>

#include "gpeio/core/manifolds.h"
#include "gpeio/inertial/imu_factor.h"
#include "gpeio/inertial/preintegration.h"
#include "gpeio/inertial/wnoa.h"
#include "gpeio/inertial/wnoa_factors.h"

namespace gpeio::tools {
namespace {

/// Noise-free IMU of a smooth synthetic motion (sinusoids), 1 kHz, from t = 0.
std::vector<ImuSample> syntheticImu(Timestamp t_end) {
  std::vector<ImuSample> out;
  for (Timestamp t = 0; t <= t_end; t += 1'000'000) {
    const double s = toSeconds(t);
    ImuSample m;
    m.t_ns = t;
    m.gyro = Vec3(0.8 * std::sin(2.1 * s), 0.6 * std::cos(2.9 * s), 0.5 * std::sin(1.7 * s + 1));
    m.accel = Vec3(1.5 * std::sin(2.5 * s), -1.0 * std::cos(3.1 * s), 9.81 + 0.8 * std::sin(3.7 * s));
    out.push_back(m);
  }
  return out;
}

/// Same residual as ImuResidual, templated for autodiff (baseline only).
struct ImuAuto {
  PreintegratedImu pim;
  Vec3 g;
  Mat15 S;
  template <typename T>
  bool operator()(const T* Ti, const T* vi, const T* bi, const T* Tj, const T* vj, const T* bj,
                  T* out) const {
    const SE3<T> T_i = se3FromParams(Ti), T_j = se3FromParams(Tj);
    const Vec3T<T> v_i(vi[0], vi[1], vi[2]), v_j(vj[0], vj[1], vj[2]);
    const Vec3T<T> da = Vec3T<T>(bi[0], bi[1], bi[2]) - pim.b_a_lin.cast<T>();
    const Vec3T<T> dg = Vec3T<T>(bi[3], bi[4], bi[5]) - pim.b_g_lin.cast<T>();
    const SO3<T> dRc = pim.dR.cast<T>() * SO3<T>::exp(pim.dR_dbg().cast<T>() * dg);
    const T dt(pim.dt);
    const SO3<T> Rit = T_i.so3().inverse();
    Eigen::Matrix<T, 15, 1> r;
    r.template segment<3>(0) = (dRc.inverse() * Rit * T_j.so3()).log();
    r.template segment<3>(3) = Rit * Vec3T<T>(v_j - v_i - g.cast<T>() * dt) -
                               (pim.dv.cast<T>() + pim.dv_dba().cast<T>() * da + pim.dv_dbg().cast<T>() * dg);
    r.template segment<3>(6) =
        Rit * Vec3T<T>(T_j.translation() - T_i.translation() - v_i * dt - T(0.5) * g.cast<T>() * dt * dt) -
        (pim.dp.cast<T>() + pim.dp_dba().cast<T>() * da + pim.dp_dbg().cast<T>() * dg);
    for (int k = 0; k < 6; ++k) r[9 + k] = bj[k] - bi[k];
    Eigen::Map<Eigen::Matrix<T, 15, 1>> o(out);
    o = S.cast<T>() * r;
    return true;
  }
};

/// Same residual as WnoaPriorFactor, templated for autodiff (baseline only).
struct WnoaAuto {
  double dt;
  Mat12 S;
  template <typename T>
  bool operator()(const T* p1, const T* w1p, const T* p2, const T* w2p, T* out) const {
    const SE3<T> T1 = se3FromParams(p1), T2 = se3FromParams(p2);
    Vec6T<T> w1, w2;
    for (int k = 0; k < 6; ++k) w1[k] = w1p[k], w2[k] = w2p[k];
    const Vec6T<T> xi = (T1.inverse() * T2).log();
    Eigen::Matrix<T, 12, 1> e;
    e.template head<6>() = xi - T(dt) * w1;
    e.template tail<6>() = SE3<T>::rightJacobianInverse(xi) * w2 - w1;
    Eigen::Map<Eigen::Matrix<T, 12, 1>> o(out);
    o = S.cast<T>() * e;
    return true;
  }
};

/// Mean process CPU nanoseconds per call of f over reps calls (CPU time, not wall time, so
/// that other processes on a shared machine disturb the figures less).
template <typename F>
double nsPerCall(F&& f, int reps) {
  for (int i = 0; i < reps / 10 + 1; ++i) f();  // warm-up
  const std::clock_t c = std::clock();
  for (int i = 0; i < reps; ++i) f();
  return 1e9 * static_cast<double>(std::clock() - c) / CLOCKS_PER_SEC / reps;
}

double evalCost(const ceres::CostFunction& cf, const double* const* params, int reps) {
  const int nres = cf.num_residuals();
  std::vector<double> r(nres);
  std::vector<std::vector<double>> jac;
  std::vector<double*> jp;
  for (int32_t sz : cf.parameter_block_sizes()) jac.emplace_back(nres * sz);
  for (auto& j : jac) jp.push_back(j.data());
  volatile double sink = 0;
  const double ns = nsPerCall([&] {
    cf.Evaluate(params, r.data(), jp.data());
    sink = sink + r[0];
  }, reps);
  return ns;
}

void printRow(const std::string& what, double ns, double base_ns) {
  std::cout << "  " << what;
  for (std::size_t k = what.size(); k < 52; ++k) std::cout << ' ';
  std::cout << ns / 1000.0 << " us";
  if (base_ns > 0) std::cout << "   ratio " << ns / base_ns;
  std::cout << "\n";
}

int run(int reps) {
  const auto imu = syntheticImu(1'000'000'000);
  const Timestamp t0 = 100'300'000, t1 = t0 + 50'000'000;
  PreintegrationConfig cfg;
  Preintegrator pre(cfg, Vec3(0.01, 0.02, -0.01), Vec3(0.001, 0.0, -0.002));
  pre.integrate(imu, t0, t1);
  const PreintegratedImu& pim = pre.result();

  // States with a non-zero residual.
  const Vec3 g(0, 0, -9.81);
  NavState si;
  si.T_w_b = SE3d(SO3d::exp(Vec3(0.1, -0.2, 0.3)), Vec3(1, 2, 3));
  si.v_w = Vec3(0.3, -0.1, 0.2);
  NavState sj = pim.predict(si, g);
  sj.v_w += Vec3(0.01, 0.02, -0.01);
  double Ti[7], Tj[7];
  se3ToParams(si.T_w_b, Ti);
  se3ToParams(sj.T_w_b * SE3d::exp(Vec6::Constant(0.01)), Tj);
  Vec6 bi = Vec6::Constant(0.002), bj = Vec6::Constant(0.0021);
  Vec6 wi, wj;
  wi << si.T_w_b.so3().inverse() * si.v_w, 0.2, -0.1, 0.3;
  wj << sj.T_w_b.so3().inverse() * sj.v_w, 0.25, -0.05, 0.35;

  std::cout << "gpeio bench-inertial (" << reps
            << " evaluations each, Jacobians on, process CPU time per call)\n";
  const ImuFactor imu_f(pim, cfg.noise, g);
  ceres::AutoDiffCostFunction<ImuAuto, 15, 7, 3, 6, 7, 3, 6> imu_auto(
      new ImuAuto{pim, g, imu_f.residual().sqrtInformation()});
  const double* p_imu[6] = {Ti, si.v_w.data(), bi.data(), Tj, sj.v_w.data(), bj.data()};
  const double base_imu = evalCost(imu_auto, p_imu, reps);
  printRow("ImuFactor autodiff (baseline)", base_imu, 0);
  printRow("ImuFactor analytic", evalCost(imu_f, p_imu, reps), base_imu);
  const ImuTwistFactor twist_f(pim, cfg.noise, g);
  const double* p_tw[6] = {Ti, wi.data(), bi.data(), Tj, wj.data(), bj.data()};
  printRow("ImuTwistFactor analytic (vs ImuFactor autodiff)", evalCost(twist_f, p_tw, reps),
           base_imu);

  const WnoaPriorFactor wnoa_f(t0, t1);
  ceres::AutoDiffCostFunction<WnoaAuto, 12, 7, 6, 7, 6> wnoa_auto(
      new WnoaAuto{wnoa_f.dt(), wnoa_f.sqrtInformation()});
  const double* p_w[4] = {Ti, wi.data(), Tj, wj.data()};
  const double base_w = evalCost(wnoa_auto, p_w, reps);
  printRow("WnoaPriorFactor autodiff (baseline)", base_w, 0);
  printRow("WnoaPriorFactor analytic (exact D)", evalCost(wnoa_f, p_w, reps), base_w);

  const SE3d T1 = se3FromParams(Ti), T2 = se3FromParams(Tj);
  const WnoaInterpolator interp(t0, t1);
  volatile double sink = 0;
  const double interp_plain = nsPerCall([&] {
    SE3d T;
    interp.interpolate(t0 + 17'000'000, T1, wi, T2, wj, &T, nullptr);
    sink = sink + T.translation().x();
  }, reps);
  printRow("WNOA interpolate pose (baseline)", interp_plain, 0);
  printRow("WNOA interpolate pose + pose Jacobians", nsPerCall([&] {
    SE3d T;
    WnoaPoseJacobians J;
    interp.interpolate(t0 + 17'000'000, T1, wi, T2, wj, &T, nullptr, &J);
    sink = sink + J.T1(0, 0);
  }, reps), interp_plain);
  printRow("WNOA interpolate pose+twist + all Jacobians", nsPerCall([&] {
    SE3d T;
    Vec6 w;
    WnoaPoseJacobians J;
    WnoaTwistJacobians Jw;
    interp.interpolate(t0 + 17'000'000, T1, wi, T2, wj, &T, &w, &J, &Jw);
    sink = sink + J.T1(0, 0) + Jw.T1(0, 0);
  }, reps), interp_plain);
  const WnoaSegment seg(T1, wi, T2, wj, true);
  const WnoaInterpCoeffs c = interp.coefficients(t0 + 17'000'000);
  printRow("pose + pose Jacobians from a cached WnoaSegment", nsPerCall([&] {
    SE3d T;
    WnoaPoseJacobians J;
    seg.interpolate(c, &T, nullptr, &J);
    sink = sink + J.T1(0, 0);
  }, reps), interp_plain);

  const int preps = std::max(1, reps / 100);
  const double win_ns = nsPerCall([&] {
    Preintegrator p(cfg, Vec3::Zero(), Vec3::Zero());
    p.integrate(imu, t0, t1);
    sink = sink + p.result().dv.x();
  }, preps);
  printRow("Preintegrator 50 ms window @1 kHz (baseline)", win_ns, 0);
  printRow("Preintegrator::at(t) one query", nsPerCall([&] {
    sink = sink + pre.at(t0 + 23'456'789).dv.x();
  }, reps), win_ns);
  return 0;
}

}  // namespace

void registerBenchInertial(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand("bench-inertial",
                                 "Time the IMU/WNOA factors (analytic vs autodiff), discrete "
                                 "preintegration and WNOA interpolation");
  auto reps = std::make_shared<int>(20000);
  cmd->add_option("--reps", *reps, "evaluations per timed item")->check(CLI::PositiveNumber);
  cmd->callback([result, reps] { result->exit_code = run(*reps); });
}

}  // namespace gpeio::tools

#else

namespace gpeio::tools {
void registerBenchInertial(CLI::App& app, std::shared_ptr<CommandResult> result) {
  registerUnavailable(app, result, "bench-inertial", "gpeio::inertial");
}
}  // namespace gpeio::tools

#endif

// gpeio bench-preint: discrete (Forster, midpoint) vs GP (UGPM-style) preintegration: accuracy,
// NEES against the chi-square band, and cost per window / per extra query, measured in the same
// process (ratios GP / discrete). Simulated 1 kHz DAVIS-like IMU on a slow shake and on the
// replayed ECD poster_6dof motion, plus the real EuRoC V1_02_medium IMU (200 Hz).
#include <algorithm>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

#include "commands.h"
#include "gpeio/core/io/output_file.h"

#if defined(GPEIO_HAVE_INERTIAL) && defined(GPEIO_HAVE_SIMULATOR)
#include "gpeio/core/io/euroc.h"
#include "gpeio/inertial/gp_preintegration.h"
#include "gpeio/inertial/preintegration.h"
#include "gpeio/sim/imu_sim.h"
#include "gpeio/sim/spline.h"
#include "gpeio/sim/trajectory.h"

namespace gpeio::tools {
namespace {

// Thread CPU time: the figures stay meaningful on a loaded machine (wall time does not).
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  }
};
double msSince(double t) { return Clock::now() - t; }

struct Acc {  // accumulates one method's results over windows
  std::vector<double> rot, vel, pos, nees, t_ms;
  void add(double r, double v, double p) { rot.push_back(r), vel.push_back(v), pos.push_back(p); }
};
double mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return x.empty() ? NAN : s / x.size();
}
double median(std::vector<double> x) {
  if (x.empty()) return NAN;
  std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
  return x[x.size() / 2];
}
/// Wilson-Hilferty quantile of chi2(k).
double chi2q(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

struct Truth {
  SO3d dR;
  Vec3 dv, dp;
};
Truth truthFrom(const SE3d& T0, const Vec3& v0, const SE3d& T1, const Vec3& v1, double T) {
  const Vec3 g(0, 0, -9.81);
  const SO3d R0i = T0.so3().inverse();
  return {R0i * T1.so3(), R0i * (v1 - v0 - g * T),
          R0i * (T1.translation() - T0.translation() - v0 * T - 0.5 * g * T * T)};
}
Vec9 errorOf(const Truth& tr, const SO3d& dR, const Vec3& dv, const Vec3& dp) {
  Vec9 e;
  e << (tr.dR.inverse() * dR).log(), dv - tr.dv, dp - tr.dp;
  return e;
}
void addError(Acc* a, const Vec9& e, const Mat9* cov) {
  a->add(e.head<3>().norm() * 180.0 / M_PI, e.segment<3>(3).norm(), e.tail<3>().norm());
  if (cov) a->nees.push_back(e.dot(cov->ldlt().solve(e)));
}

struct Row {
  std::string data, method;
  double len = 0;
  Acc acc;
  double query_us = NAN, query_cov_us = NAN;
};

std::string fmt(double v, int prec = 2, bool sci = true) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s.precision(prec);
  if (sci) s << std::scientific; else s << std::fixed;
  s << v;
  return s.str();
}

/// Times `reps` queries at random times of a window; returns microseconds per query.
template <typename F>
double timeQueries(F&& f, Timestamp t0, Timestamp t1, int reps, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Timestamp> U(t0, t1);
  std::vector<Timestamp> ts(reps);
  for (auto& t : ts) t = U(rng);
  const auto c = Clock::now();
  double sink = 0;
  for (Timestamp t : ts) sink += f(t);
  const double us = 1e3 * msSince(c) / reps;
  return sink == 12345.678 ? 0 : us;  // keep `sink` alive
}

struct Scenario {
  std::string name;
  std::shared_ptr<const sim::Trajectory> traj;
};

/// One simulated scenario and window length: `seeds` windows, each with its own start and noise.
void runSim(const Scenario& sc, double len, int seeds, bool noise, std::vector<Row>* rows) {
  const ImuNoise davis{};  // acc 0.1, acc RW 0.002, gyro 0.05, gyro RW 4e-6 (Kalibr), 1 kHz
  GpPreintConfig gcfg;
  gcfg.noise = davis;
  gcfg.covariance_at_any_time = false;  // the factor needs the window end only
  GpPreintConfig g100 = gcfg, gany = gcfg;
  g100.state_freq_hz = 100;
  gany.covariance_at_any_time = true;
  GpPreintegrator gp(gcfg), gp100(g100), gpany(gany);
  PreintegrationConfig dcfg;
  dcfg.noise = davis;
  Row rd{sc.name + (noise ? "" : " (noise-free)"), "discrete (midpoint)", len, {}, NAN, NAN};
  Row rg = rd, rg100 = rd, rcold = rd;
  rg.method = "GP 400 states/s";
  rg100.method = "GP 100 states/s";
  rcold.method = "GP 400 states/s, cold cache";
  const Timestamp L = fromSeconds(len), margin = 150'000'000;
  const Timestamp lo = sc.traj->startTime() + margin, hi = sc.traj->endTime() - L - margin;
  for (int s = 0; s < seeds; ++s) {
    std::mt19937_64 rng(7919 * (s + 1));
    // Window start on a 1 ms IMU grid plus a sub-sample offset (windows rarely align).
    const Timestamp base = lo + (std::uniform_int_distribution<Timestamp>(0, (hi - lo) / 1'000'000)(rng)) * 1'000'000;
    const Timestamp t0 = base + 400'000, t1 = t0 + L;
    sim::ImuSimConfig ic;
    ic.noise = davis;
    ic.rate_hz = 1000;
    ic.seed = 1000 + s;
    ic.add_noise = noise;
    ic.b_a0 = Vec3(0.05, -0.03, 0.08);
    ic.b_g0 = Vec3(0.004, -0.002, 0.003);
    std::vector<sim::ImuGroundTruth> gtb;
    const auto imu = sim::simulateImu(*sc.traj, ic, base - margin, t1 + margin, &gtb);
    const auto it = std::lower_bound(gtb.begin(), gtb.end(), t0,
                                     [](const sim::ImuGroundTruth& g, Timestamp t) { return g.t_ns < t; });
    const Vec3 ba = it->b_a, bg = it->b_g;
    const auto s0 = sc.traj->sample(t0), s1 = sc.traj->sample(t1);
    const Truth tr = truthFrom(s0.T_w_b, s0.v_w, s1.T_w_b, s1.v_w, len);
    auto c = Clock::now();
    Preintegrator pre(dcfg, ba, bg);
    pre.integrate(imu, t0, t1);
    const PreintegratedImu& pd = pre.result();
    rd.acc.t_ms.push_back(msSince(c));
    addError(&rd.acc, errorOf(tr, pd.dR, pd.dv, pd.dp), noise ? &pd.cov : nullptr);
    try {
      c = Clock::now();
      const GpPreintegration res = gp.integrate(imu, t0, t1, ba, bg);
      const GpPreintegratedImu m = res.end();
      rg.acc.t_ms.push_back(msSince(c));
      addError(&rg.acc, errorOf(tr, m.dR, m.dv, m.dp), noise ? &m.cov : nullptr);
      c = Clock::now();
      const GpPreintegratedImu m100 = gp100.integrate(imu, t0, t1, ba, bg).end();
      rg100.acc.t_ms.push_back(msSince(c));
      addError(&rg100.acc, errorOf(tr, m100.dR, m100.dv, m100.dp), noise ? &m100.cov : nullptr);
      if (s < 5) {
        c = Clock::now();
        GpPreintegrator fresh(gcfg);
        fresh.integrate(imu, t0, t1, ba, bg).end();
        rcold.acc.t_ms.push_back(msSince(c));
        const int reps = 300;
        rd.query_us = timeQueries([&](Timestamp t) { return pre.at(t).dv.x(); }, t0, t1, reps, s);
        rd.query_cov_us = rd.query_us;  // the discrete at(t) always propagates the covariance
        rg.query_us = timeQueries([&](Timestamp t) { return res.query(t).dv.x(); }, t0, t1, reps, s);
        const GpPreintegration any = gpany.integrate(imu, t0, t1, ba, bg);
        GpQueryOptions qc;
        qc.covariance = true;
        rg.query_cov_us =
            timeQueries([&](Timestamp t) { return any.query(t, qc).cov(0, 0); }, t0, t1, reps, s);
      }
    } catch (const std::exception& e) {
      std::cerr << "bench-preint: " << sc.name << " window " << len << " s seed " << s
                << ": GP skipped: " << e.what() << "\n";
    }
  }
  rows->push_back(rd);
  rows->push_back(rg);
  rows->push_back(rg100);
  if (!rcold.acc.t_ms.empty()) rows->push_back(rcold);
}

void runEuroc(const std::string& dir, std::vector<Row>* rows, int windows) {
  const auto folder = io::findEurocFolder(dir);
  const auto imu = io::readEurocImu(folder.imu_csv);
  const auto gt = io::readEurocGroundTruth(folder.gt_csv);
  ImuNoise en;  // kalibr_imu_chain.yaml of the shared data
  en.accel_noise_density = 2.0e-3;
  en.accel_random_walk = 3.0e-3;
  en.gyro_noise_density = 1.6968e-4;
  en.gyro_random_walk = 1.9393e-5;
  en.rate_hz = 200;
  GpPreintConfig gcfg;
  gcfg.noise = en;
  gcfg.covariance_at_any_time = false;
  GpPreintegrator gp(gcfg);
  PreintegrationConfig dcfg;
  dcfg.noise = en;
  const Timestamp a = std::max(imu.front().t_ns, gt.front().t_ns) + 200'000'000;
  const Timestamp b = std::min(imu.back().t_ns, gt.back().t_ns) - 1'200'000'000;
  for (double len : {0.05, 0.1, 0.2, 0.5}) {
    Row rd{"EuRoC V1_02_medium (200 Hz)", "discrete (midpoint)", len, {}, NAN, NAN};
    Row rg = rd;
    rg.method = "GP 400 states/s (clamped to 200)";
    for (int k = 0; k < windows; ++k) {
      const Timestamp want = a + (b - a) * k / std::max(1, windows - 1);
      auto i0 = std::lower_bound(gt.begin(), gt.end(), want,
                                 [](const NavState& s, Timestamp t) { return s.t_ns < t; });
      auto i1 = std::lower_bound(i0, gt.end(), i0->t_ns + fromSeconds(len),
                                 [](const NavState& s, Timestamp t) { return s.t_ns < t; });
      const double T = toSeconds(i1->t_ns - i0->t_ns);
      const Truth tr = truthFrom(i0->T_w_b, i0->v_w, i1->T_w_b, i1->v_w, T);
      auto c = Clock::now();
      Preintegrator pre(dcfg, i0->b_a, i0->b_g);
      pre.integrate(imu, i0->t_ns, i1->t_ns);
      rd.acc.t_ms.push_back(msSince(c));
      addError(&rd.acc, errorOf(tr, pre.result().dR, pre.result().dv, pre.result().dp), nullptr);
      try {
        c = Clock::now();
        const GpPreintegratedImu m = gp.integrate(imu, i0->t_ns, i1->t_ns, i0->b_a, i0->b_g).end();
        rg.acc.t_ms.push_back(msSince(c));
        addError(&rg.acc, errorOf(tr, m.dR, m.dv, m.dp), nullptr);
      } catch (const std::exception& e) {
        std::cerr << "bench-preint: EuRoC window " << k << ": GP skipped: " << e.what() << "\n";
      }
    }
    rows->push_back(rd);
    rows->push_back(rg);
  }
}

std::string table(const std::vector<Row>& rows, int seeds) {
  std::ostringstream o;
  o << "| data | window [s] | method | n | rot err [deg] | vel err [m/s] | pos err [m] | NEES (9 dof) "
       "| time/window [ms] | ratio to discrete | time/extra query [us] | query+cov [us] |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  double base_t = NAN;
  for (const Row& r : rows) {
    const double t = median(r.acc.t_ms);
    if (r.method.rfind("discrete", 0) == 0) base_t = t;
    std::string nees = "-";
    if (!r.acc.nees.empty()) {
      const double k = 9.0 * r.acc.nees.size();
      const double lo = chi2q(k, -1.959964) / r.acc.nees.size();
      const double hi = chi2q(k, 1.959964) / r.acc.nees.size();
      const double m = mean(r.acc.nees);
      nees = fmt(m, 2, false) + (m >= lo && m <= hi ? " (in " : " (OUT of ") + "[" +
             fmt(lo, 2, false) + ", " + fmt(hi, 2, false) + "])";
    }
    o << "| " << r.data << " | " << r.len << " | " << r.method << " | " << std::max(r.acc.rot.size(), r.acc.t_ms.size())
      << " | " << fmt(mean(r.acc.rot)) << " | " << fmt(mean(r.acc.vel)) << " | "
      << fmt(mean(r.acc.pos)) << " | " << nees << " | " << fmt(t, 3, false) << " | "
      << fmt(t / base_t, 1, false) << " | " << fmt(r.query_us, 2, false) << " | "
      << fmt(r.query_cov_us, 1, false) << " |\n";
  }
  (void)seeds;
  return o.str();
}

}  // namespace

void registerBenchPreint(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand("bench-preint",
                                 "Discrete vs GP preintegration: accuracy, NEES and cost");
  struct Opts {
    std::string out, data;
    bool force = false;
    int seeds = 100, euroc_windows = 60;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--out", o->out, "Also write DIR/preint_benchmark.md (DIR must not exist unless --force)");
  cmd->add_flag("--force", o->force, "Allow writing into an existing output directory");
  cmd->add_option("--seeds", o->seeds, "Windows (= noise seeds) per scenario and length")->check(CLI::PositiveNumber);
  cmd->add_option("--euroc-windows", o->euroc_windows, "Windows per length on EuRoC")->check(finiteIn(1, 1e6));
  cmd->add_option("--data", o->data, "Shared data folder (default $GPEIO_SHARED_DATA or ../shared/data)");
  cmd->callback([o, result] {
    namespace fs = std::filesystem;
    if (!o->out.empty() && fs::exists(o->out) && !o->force) {
      std::cerr << "gpeio bench-preint: output directory '" << o->out << "' exists; pass --force\n";
      result->exit_code = 2;
      return;
    }
    std::string data = o->data;
    if (data.empty()) {
      const char* env = std::getenv("GPEIO_SHARED_DATA");
      data = env && *env ? env : "../shared/data";
    }
    std::ostringstream md;
    md << "# Preintegration benchmark (gpeio bench-preint)\n\n";
    std::vector<Scenario> scen;
    sim::ShakeConfig sh;
    sh.t1_ns = 30 * kSToNs;
    scen.push_back({"sim slow shake (1 rad/s, 1 m/s^2)", std::make_shared<sim::ShakeTrajectory>(sh)});
    const std::string poster = data + "/ecd/trajectories/poster_6dof.csv";
    if (fs::exists(poster)) {
      auto poses = sim::readEsimCsvPoses(poster);
      std::vector<StampedPose> part;
      for (const auto& p : poses)
        if (p.t_ns >= 35 * kSToNs && p.t_ns <= 50 * kSToNs) part.push_back(p);
      sim::SplineFitConfig fc;
      fc.max_gap_s = 0.1;
      scen.push_back({"sim poster_6dof replay 35-50 s (aggressive)",
                      std::make_shared<sim::SplineSE3>(sim::fitSplineSE3(part, fc, poster))});
    } else {
      sim::ShakeConfig ag;
      ag.peak_rate = Vec3(6, 5, 7);
      ag.rot_freq_hz = Vec3(1.7, 2.3, 1.9);
      ag.peak_accel = Vec3(15, 12, 10);
      ag.lin_freq_hz = Vec3(2.1, 1.6, 2.6);
      ag.t1_ns = 30 * kSToNs;
      md << "poster_6dof.csv not found: aggressive motion is an analytic shake (6 rad/s).\n\n";
      scen.push_back({"sim aggressive shake", std::make_shared<sim::ShakeTrajectory>(ag)});
    }
    std::vector<Row> rows, clean;
    for (const auto& sc : scen)
      for (double len : {0.05, 0.1, 0.2, 0.5}) {
        runSim(sc, len, o->seeds, true, &rows);
        runSim(sc, len, std::min(o->seeds, 20), false, &clean);
      }
    md << "DAVIS IMU noise at 1 kHz (Kalibr: acc 0.1, acc RW 0.002, gyro 0.05, gyro RW 4e-6), "
       << o->seeds << " windows per row, each with its own start and noise seed; errors are means "
       << "over windows; NEES is the mean over windows with the 95% band of the mean of chi2(9). "
       << "Times are medians, measured in this process; the ratio is GP / discrete.\n\n"
       << table(rows, o->seeds) << "\n## Noise-free IMU (integration error only)\n\n"
       << table(clean, o->seeds) << "\n";
    const std::string euroc = data + "/euroc/V1_02_medium";
    if (fs::exists(euroc)) {
      std::vector<Row> er;
      runEuroc(euroc, &er, o->euroc_windows);
      md << "## Real IMU: EuRoC V1_02_medium, ground-truth biases, errors vs ground truth\n\n"
         << table(er, 0) << "\n";
    }
    std::cout << md.str();
    if (!o->out.empty()) {
      fs::create_directories(o->out);
      io::writeTextFile(o->out + "/preint_benchmark.md", md.str());
    }
    result->exit_code = 0;
  });
}

}  // namespace gpeio::tools

#else
namespace gpeio::tools {
void registerBenchPreint(CLI::App& app, std::shared_ptr<CommandResult> result) {
  registerUnavailable(app, result, "bench-preint", "gpeio::inertial / gpeio::simulator");
}
}  // namespace gpeio::tools
#endif

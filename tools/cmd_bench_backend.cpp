// gpeio bench-backend: the back-end's CPU cost on one dataset, a baseline configuration
// against a variant (e.g. `--variant gp_visual_bias_jacobian=1`), measured in one process.
// The IMU and the track file are read into memory once; then each round runs the baseline
// and the variant back to back (the order alternates between rounds) over the same data, on
// this thread, timed by the thread's CPU clock (meaningful on a loaded machine). Prints each
// run's CPU seconds, its real-time factor (data seconds per CPU second) and the ratio
// variant / baseline (median over rounds), and whether the two trajectories are identical.
// Prints to stdout only; writes no file.
#include <algorithm>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.h"

#if GPEIO_HAVE_PIPELINE
#include "gpeio/core/io/tracks.h"
#include "gpeio/pipeline/pipeline.h"
#include "run_setup.h"

namespace gpeio::tools {
namespace {

double threadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

struct BenchOptions {
  std::string dataset, tracks, method = "gp-imu";
  std::vector<std::string> sets, variant;
  std::string profile;  ///< --profile, for both runs, before --set
  double max_duration_s = 10;
  int rounds = 2;
  bool no_covariance = false;
};

struct RunResult {
  double cpu_s = 0, data_s = 0;
  std::vector<StampedPose> traj;
  std::size_t failures = 0;
};

RunResult runOnce(const backend::BackendConfig& cfg, const std::vector<ImuSample>& imu,
                  const std::vector<FeatureObservation>& obs, Timestamp t_stop, bool cov) {
  RunResult r;
  const double c0 = threadCpuSeconds();
  backend::Estimator est(cfg);
  est.setComputeCovariance(cov);
  pipeline::VectorFeed feed(obs);
  pipeline::driveEstimator(est, imu, t_stop, feed, nullptr,
                           [&](std::vector<backend::Estimate>&& estimates) {
                             for (const auto& e : estimates)
                               r.traj.push_back({e.state.t_ns, e.state.T_w_b});
                           });
  r.cpu_s = threadCpuSeconds() - c0;
  r.data_s = r.traj.size() > 1 ? toSeconds(r.traj.back().t_ns - r.traj.front().t_ns) : 0.0;
  r.failures = est.failures().size();
  return r;
}

bool sameTrajectory(const std::vector<StampedPose>& a, const std::vector<StampedPose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].t_ns != b[i].t_ns) return false;
    if (a[i].T_w_b.translation() != b[i].T_w_b.translation()) return false;
    if (a[i].T_w_b.so3().quat().coeffs() != b[i].T_w_b.so3().quat().coeffs()) return false;
  }
  return true;
}

int runBench(const BenchOptions& o) {
  if (o.variant.empty()) throw std::invalid_argument("give at least one --variant key=value");
  if (o.rounds < 1) throw std::invalid_argument("--rounds must be >= 1");
  const pipeline::RunDataset data = pipeline::loadRunDataset(o.dataset);
  backend::BackendConfig base = pipeline::backendConfigFor(data, o.method);
  applyProfile(base, o.profile);
  for (const auto& s : o.sets) applyOverride(base, s);
  backend::BackendConfig var = base;
  for (const auto& s : o.variant) applyOverride(var, s);
  base.validate();
  var.validate();

  const Timestamp t_first = data.imu.front().t_ns;
  const Timestamp t_stop = o.max_duration_s > 0
                               ? std::min(data.imu.back().t_ns, t_first + fromSecondsChecked(o.max_duration_s, "--max-duration"))
                               : data.imu.back().t_ns;
  std::vector<FeatureObservation> obs;
  {
    io::TrackReader reader(o.tracks, nullptr);
    FeatureObservation f;
    while (reader.next(f) && f.t_ns <= t_stop) obs.push_back(f);
  }
  std::cout << "gpeio bench-backend: " << o.method << ", " << std::fixed << std::setprecision(1)
            << toSeconds(t_stop - t_first) << " s of data, " << obs.size() << " observations, "
            << o.rounds << " rounds, covariance " << (o.no_covariance ? "off" : "on") << "\n";
  std::vector<double> cpu_base, cpu_var, ratio;
  RunResult last_base, last_var;
  for (int round = 0; round < o.rounds; ++round) {
    const bool base_first = round % 2 == 0;
    for (int k = 0; k < 2; ++k) {
      const bool is_base = (k == 0) == base_first;
      std::cerr << "[bench-backend] round " << round + 1 << "/" << o.rounds << ": "
                << (is_base ? "baseline" : "variant") << "...\n";
      RunResult r = runOnce(is_base ? base : var, data.imu, obs, t_stop, !o.no_covariance);
      std::cout << "  round " << round + 1 << " " << (is_base ? "baseline" : "variant ")
                << std::setprecision(2) << " cpu " << r.cpu_s << " s, real-time factor "
                << (r.cpu_s > 0 ? r.data_s / r.cpu_s : 0) << ", " << r.traj.size() << " poses, "
                << r.failures << " failures\n";
      (is_base ? cpu_base : cpu_var).push_back(r.cpu_s);
      (is_base ? last_base : last_var) = std::move(r);
    }
    ratio.push_back(cpu_var.back() / cpu_base.back());
  }
  std::sort(ratio.begin(), ratio.end());
  const double med = ratio.size() % 2 ? ratio[ratio.size() / 2]
                                      : 0.5 * (ratio[ratio.size() / 2 - 1] + ratio[ratio.size() / 2]);
  std::cout << std::setprecision(3) << "cpu ratio variant / baseline (median of " << o.rounds
            << "): " << med << "  (min " << ratio.front() << ", max " << ratio.back() << ")\n"
            << "trajectories identical: " << (sameTrajectory(last_base.traj, last_var.traj) ? "yes" : "no")
            << "\n";
  return 0;
}

}  // namespace

void registerBenchBackend(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "bench-backend", "Back-end CPU cost: a baseline configuration against a variant, same process");
  auto o = std::make_shared<BenchOptions>();
  std::string keys;
  for (const auto& [k, d] : overrideKeys()) keys += "\n    " + k + ": " + d;
  cmd->add_option("--dataset", o->dataset, "Dataset folder (imu.txt, camera)")->required();
  cmd->add_option("--tracks", o->tracks, "Feature-track file (# gpeio tracks v1)")->required();
  cmd->add_option("--method", o->method, "ct-imu or gp-imu (default gp-imu)");
  cmd->add_option("--profile", o->profile, "Named back-end profile for both runs, before --set (paper)");
  cmd->add_option("--set", o->sets, "Override for both runs, key=value (repeatable); keys:" + keys);
  cmd->add_option("--variant", o->variant, "Override for the variant only (repeatable)")->required();
  cmd->add_option("--max-duration", o->max_duration_s, "Seconds of data (default 10; <= 0: all)")
      ->check(finiteIn(-1e6, 1e6));
  cmd->add_option("--rounds", o->rounds, "Baseline/variant pairs, order alternating (default 2)")
      ->check(finiteIn(1, 1000));
  cmd->add_flag("--no-covariance", o->no_covariance, "Skip the marginal covariance");
  cmd->callback([o, result] {
    try {
      result->exit_code = runBench(*o);
    } catch (const std::exception& e) {
      std::cerr << "gpeio bench-backend: " << e.what() << "\n";
      result->exit_code = 1;
    }
  });
}

}  // namespace gpeio::tools
#else
namespace gpeio::tools {
void registerBenchBackend(CLI::App& app, std::shared_ptr<CommandResult> result) {
  registerUnavailable(app, result, "bench-backend", "gpeio::pipeline");
}
}  // namespace gpeio::tools
#endif

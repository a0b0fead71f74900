// gpeio bench-frontend: event-tracker throughput on a synthetic moving texture (in-process
// generator of gpeio::frontend, ~1.8 M events/s at the default speed), measured in one process:
//   baseline  the same tracker with a Ceres solve per update (how rpg_eklt does it),
//   exact LM  the hand-written Levenberg-Marquardt re-sampling the exact cost (previous default),
//   lin x1    LM on the cached linearised template model (patch_linear.h, default), 1 thread,
//   lin x2    the same with features split over 2 threads (identical output).
// Events and frames are generated before timing. Prints events/s, the real-time factor
// (processed events/s over the sequence's own event rate), ratios, and the tracking error
// against the known motion. Prints to stdout only.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include "commands.h"

#if defined(GPEIO_HAVE_FRONTEND)
#include "gpeio/frontend/event_tracker.h"
#include "gpeio/frontend/synthetic_events.h"

namespace gpeio::tools {
namespace {

struct Sequence {
  std::vector<std::pair<Timestamp, ImageF>> frames;
  std::vector<std::vector<Event>> events;  // events after each frame
  size_t n_events = 0;
  Timestamp duration_ns = 0;
};

// CPU time of the whole process (all threads), s: robust to other load on the machine.
double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct RunResult {
  double seconds = 0;      ///< wall
  double cpu_seconds = 0;  ///< process CPU time over the same intervals
  size_t events = 0, updates = 0, born = 0;
  double mean_err = 0;
  std::uint64_t evaluations = 0;
};

RunResult runTracker(const Sequence& seq, const frontend::PlanarMotion& motion, int w, int h,
                     const frontend::TrackerConfig& cfg, size_t max_frames) {
  frontend::EventTracker tracker(w, h, cfg);
  std::map<std::int64_t, std::pair<Eigen::Vector2d, Timestamp>> birth;
  std::vector<frontend::TrackUpdate> all;
  RunResult r;
  double timed = 0, cpu = 0;
  for (size_t i = 0; i < seq.frames.size() && i < max_frames; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    double c0 = processCpuSeconds();
    tracker.addFrame(seq.frames[i].first, seq.frames[i].second);
    timed += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += processCpuSeconds() - c0;
    for (const auto& f : tracker.features())  // untimed: ground-truth bookkeeping
      if (!birth.count(f.feature_id)) birth[f.feature_id] = {f.birth_pixel, f.birth_t_ns};
    t0 = std::chrono::steady_clock::now();
    c0 = processCpuSeconds();
    tracker.addEvents(seq.events[i]);
    auto u = tracker.takeUpdates();
    tracker.takeLost();
    timed += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += processCpuSeconds() - c0;
    all.insert(all.end(), u.begin(), u.end());
    r.events += seq.events[i].size();
  }
  double err = 0;
  for (const auto& u : all) {
    const auto& b = birth.at(u.feature_id);
    const Eigen::Vector2d gt = motion.textureToImage(motion.imageToTexture(b.first, b.second), u.t_ns);
    err += (u.pixel - gt).norm();
  }
  r.seconds = timed;
  r.cpu_seconds = cpu;
  r.updates = all.size();
  r.mean_err = all.empty() ? 0 : err / double(all.size());
  r.born = tracker.stats().born;
  r.evaluations = tracker.stats().evaluations;
  return r;
}

}  // namespace

void registerBenchFrontend(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand("bench-frontend",
                                 "Event-tracker throughput: hand-written LM (1 and 2 threads) vs a "
                                 "Ceres solve per update, on a synthetic moving texture");
  struct Opts {
    int width = 240, height = 180;
    double speed = 110, omega = 0.3, duration = 1.0, contrast = 0.2, contrast_hint = 1.0;
    int threads = 2, update_every = 20, max_corners = 100, patch = 25, max_iterations = 3;
    double baseline_fraction = 0.2, relin_theta = 0.1, trust_radius = 1.0;
    std::uint64_t seed = 1;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--width", o->width, "Image width (240)")->check(finiteIn(16, 4096));
  cmd->add_option("--height", o->height, "Image height (180)")->check(finiteIn(16, 4096));
  cmd->add_option("--speed", o->speed, "Texture speed, px/s (110: about 1.8 M events/s)")
      ->check(finiteIn(0, 1e5));
  cmd->add_option("--omega", o->omega, "Texture rotation rate, rad/s (0.3)")->check(finiteIn(-100, 100));
  cmd->add_option("--duration", o->duration, "Sequence length, s (1.0)")->check(finiteIn(0, 3600, true));
  cmd->add_option("--contrast", o->contrast, "Generator contrast threshold C (0.2)")->check(finiteIn(0, 10, true));
  cmd->add_option("--contrast-hint", o->contrast_hint, "Tracker contrast_hint (1.0 = rpg_eklt)")->check(finiteIn(0, 10, true));
  cmd->add_option("--threads", o->threads, "Threads of the parallel run (2)")->check(finiteIn(1, 64));
  cmd->add_option("--update-every", o->update_every, "update_every_n_events (20)")->check(finiteIn(1, 1e6));
  cmd->add_option("--max-corners", o->max_corners, "max_corners (100)")->check(finiteIn(1, 1e5));
  cmd->add_option("--patch", o->patch, "patch_size (25)")->check(finiteIn(3, 255));
  cmd->add_option("--max-iterations", o->max_iterations, "solver max_iterations (3)")->check(finiteIn(1, 1000));
  cmd->add_option("--baseline-fraction", o->baseline_fraction,
                  "Fraction of the sequence run with the (slow) Ceres baseline (0.2)")
      ->check(finiteIn(0, 1));
  cmd->add_option("--seed", o->seed, "Texture seed (1)");
  cmd->add_option("--relin-theta", o->relin_theta, "Linearised: model rebuild angle, rad (0.1)")
      ->check(finiteIn(0, 10, true));
  cmd->add_option("--trust-radius", o->trust_radius, "Linearised: re-linearisation radius, px (1.0)")
      ->check(finiteIn(0, 1e3, true));
  cmd->callback([o, result] {
    frontend::SyntheticTexture::Config tc;
    tc.num_blobs = 6000;
    tc.size = 512;
    tc.sigma_min = 1.0;
    tc.sigma_max = 3.0;
    tc.seed = o->seed;
    frontend::SyntheticTexture tex(tc);
    frontend::PlanarMotion motion;
    motion.velocity_px_s = Eigen::Vector2d(o->speed * 0.8, o->speed * 0.6);
    motion.omega_rad_s = o->omega;
    motion.center = Eigen::Vector2d(o->width / 2.0, o->height / 2.0);
    frontend::EventGenConfig gc;
    gc.width = o->width;
    gc.height = o->height;
    gc.contrast = o->contrast;
    gc.dt_ns = Timestamp(std::max(1e4, 0.05 / std::max(1.0, o->speed) * 1e9));
    frontend::SyntheticEventGenerator gen(gc, frontend::movingTexture(tex, motion));
    Sequence seq;
    seq.duration_ns = fromSecondsChecked(o->duration, "--duration");
    const Timestamp frame_dt = 50'000'000;
    gen.reset(0);
    std::cout << "bench-frontend: generating " << o->duration << " s of " << o->width << "x"
              << o->height << " events..." << std::flush;
    for (Timestamp t = 0; t < seq.duration_ns; t += frame_dt) {
      seq.frames.emplace_back(t, gen.render(t));
      seq.events.emplace_back();
      gen.advance(std::min(seq.duration_ns, t + frame_dt), &seq.events.back());
      seq.n_events += seq.events.back().size();
    }
    const double rate = double(seq.n_events) / o->duration;
    std::printf(" %zu events (%.2f M events/s)\n", seq.n_events, rate * 1e-6);

    frontend::TrackerConfig cfg;
    cfg.contrast_hint = o->contrast_hint;
    cfg.update_every_n_events = o->update_every;
    cfg.max_corners = o->max_corners;
    cfg.patch_size = o->patch;
    cfg.solver_options.max_iterations = o->max_iterations;
    cfg.relinearize_theta = o->relin_theta;
    cfg.linear_options.trust_radius_px = o->trust_radius;
    const size_t n_frames = seq.frames.size();
    const size_t base_frames = std::max<size_t>(1, size_t(o->baseline_fraction * n_frames + 0.5));

    auto report = [&](const char* name, const RunResult& r) {
      const double eps = r.events / std::max(1e-9, r.seconds);
      const double eps_cpu = r.events / std::max(1e-9, r.cpu_seconds);
      std::printf("  %-22s wall %7.3f s %6.3f M ev/s (x%5.2f real time) | cpu %7.3f s %6.3f M "
                  "ev/cpu-s (x%5.2f) | updates %7zu  cpu us/update %6.1f  evals/update %4.2f  "
                  "mean err %.3f px\n",
                  name, r.seconds, eps * 1e-6, eps / rate, r.cpu_seconds, eps_cpu * 1e-6,
                  eps_cpu / rate, r.updates, 1e6 * r.cpu_seconds / std::max<size_t>(1, r.updates),
                  double(r.evaluations) / std::max<size_t>(1, r.updates), r.mean_err);
      return eps;
    };
    std::printf("tracker: patch %d, batch %d, update every %d, max corners %d, contrast hint %.2f, "
                "max iterations %d\n",
                cfg.patch_size, cfg.batch_size, cfg.update_every_n_events, cfg.max_corners,
                cfg.contrast_hint, cfg.solver_options.max_iterations);
    frontend::TrackerConfig ceres_cfg = cfg;
    ceres_cfg.solver = frontend::PatchSolver::Ceres;
    frontend::TrackerConfig exact_cfg = cfg;
    exact_cfg.solver = frontend::PatchSolver::GaussNewton;
    const RunResult rc = runTracker(seq, motion, o->width, o->height, ceres_cfg, base_frames);
    const RunResult gxb = runTracker(seq, motion, o->width, o->height, exact_cfg, base_frames);
    const RunResult g1b = runTracker(seq, motion, o->width, o->height, cfg, base_frames);
    const RunResult gx = runTracker(seq, motion, o->width, o->height, exact_cfg, n_frames);
    const RunResult g1 = runTracker(seq, motion, o->width, o->height, cfg, n_frames);
    frontend::TrackerConfig par = cfg;
    par.num_threads = o->threads;
    const RunResult g2 = runTracker(seq, motion, o->width, o->height, par, n_frames);
    std::printf("(evals/update: passes over the patch per update; linearised: model rebuilds)\n");
    std::printf("first %zu of %zu frame intervals:\n", base_frames, n_frames);
    const double e_c = report("Ceres x1 (baseline)", rc);
    const double e_xb = report("exact LM x1", gxb);
    const double e_g1b = report("linearised LM x1", g1b);
    std::printf("whole sequence:\n");
    const double e_x = report("exact LM x1", gx);
    const double e_g1 = report("linearised LM x1", g1);
    char name[48];
    std::snprintf(name, sizeof(name), "linearised LM x%d", o->threads);
    const double e_g2 = report(name, g2);
    std::printf("ratios (same events): exact LM x1 / Ceres x1 = %.1f, linearised x1 / Ceres x1 = "
                "%.1f\n",
                e_xb / e_c, e_g1b / e_c);
    std::printf("ratios (whole sequence): linearised x1 / exact LM x1 = %.2f, linearised x%d / "
                "linearised x1 = %.2f, linearised x%d / exact LM x1 = %.2f\n",
                e_g1 / e_x, o->threads, e_g2 / e_g1, o->threads, e_g2 / e_x);
    auto cps = [](const RunResult& r) { return r.events / std::max(1e-9, r.cpu_seconds); };
    std::printf("ratios by CPU time (load-independent, 1 thread): exact LM / Ceres = %.1f, "
                "linearised / Ceres = %.1f, linearised / exact LM (whole) = %.2f\n",
                cps(gxb) / cps(rc), cps(g1b) / cps(rc), cps(g1) / cps(gx));
    std::printf("output identical across thread counts: %s\n",
                (g1.updates == g2.updates && g1.mean_err == g2.mean_err) ? "yes" : "NO");
    result->exit_code = 0;
  });
}

}  // namespace gpeio::tools

#else
namespace gpeio::tools {
void registerBenchFrontend(CLI::App& app, std::shared_ptr<CommandResult> result) {
  registerUnavailable(app, result, "bench-frontend", "gpeio::frontend");
}
}  // namespace gpeio::tools
#endif

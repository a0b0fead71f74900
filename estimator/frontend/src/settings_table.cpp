#include "gpeio/frontend/settings_table.h"

#include <cstdint>
#include <sstream>

#include "gpeio/frontend/event_tracker.h"
#include "gpeio/frontend/feature_manager.h"

namespace gpeio::frontend {

namespace {

std::string show(bool v) { return v ? "true" : "false"; }
std::string show(PatchSolver s) {
  return s == PatchSolver::Linearized ? "linearized" : s == PatchSolver::GaussNewton ? "exact" : "ceres";
}
template <class T>
std::string show(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::vector<FrontendSetting> frontendSettings() {
  std::vector<FrontendSetting> rows;
  const TrackerConfig t;
  const FeatureManagerConfig m;
  // One row: the struct, the member path (written once: it also reads the default), unit, doc.
#define GPEIO_ROW(config, obj, path, unit, doc) rows.push_back({config, #path, show(obj.path), unit, doc})
#define GPEIO_T(path, unit, doc) GPEIO_ROW("TrackerConfig", t, path, unit, doc)
#define GPEIO_M(path, unit, doc) GPEIO_ROW("FeatureManagerConfig", m, path, unit, doc)
  GPEIO_T(patch_size, "px", "side P of a feature's square patch (odd; rpg_eklt 25)");
  GPEIO_T(batch_size, "events", "most events kept per patch (the ring's capacity; eklt.conf 300)");
  GPEIO_T(displacement_px, "px", "displacement d a batch should show: sets the adaptive batch size N_e (EKLT eq. 15)");
  GPEIO_T(contrast_hint, "", "the sensor's contrast threshold C: divides the expected increment (1: rpg_eklt, no division)");
  GPEIO_T(min_batch_size, "events", "lower clamp of N_e");
  GPEIO_T(update_every_n_events, "events", "new events of a patch between two updates of its feature");
  GPEIO_T(quality_threshold, "", "a feature is lost when its quality 1 - cost/2 is below this");
  GPEIO_T(border_margin_px, "px", "lost when the centre is closer to the border (linearised solver; the others need the whole patch inside)");
  GPEIO_T(min_patch_fraction, "", "lost when less of the patch is inside the image (linearised solver)");
  GPEIO_T(max_corners, "features", "features alive after a detection");
  GPEIO_T(min_corners, "features", "detect on a frame when fewer are alive (0: the first frame only)");
  GPEIO_T(log_eps, "", "the template is log(I + log_eps), I in [0, 1]");
  GPEIO_T(num_threads, "threads", "workers, the calling thread one of them (features split by id; output identical for any count)");
  GPEIO_T(chunk_events, "events", "events per parallel chunk (one thread hand-off each)");
  GPEIO_T(grid_cell_px, "px", "cell of the grid that routes events to the patches");
  GPEIO_T(solver, "", "patch solver: linearized (the cached linear model), exact (hand-written LM) or ceres");
  GPEIO_T(solver_options.max_iterations, "evaluations", "exact/ceres solver: evaluations after the first (warm-started)");
  GPEIO_T(solver_options.initial_lambda, "", "exact/ceres solver: LM damping on diag(J^T J)");
  GPEIO_T(solver_options.step_tol_px, "px", "exact/ceres solver: stop when the translation step is below this (and the angle steps below angle_tol)");
  GPEIO_T(solver_options.angle_tol, "rad", "exact/ceres solver: angle steps below which a step counts as converged");
  GPEIO_T(solver_options.cost_tol, "", "exact/ceres solver: stop when an accepted step lowers the cost by less than this (relative)");
  GPEIO_T(linear_options.max_iterations, "iterations", "linearised solver: LM iterations on the model");
  GPEIO_T(linear_options.trust_radius_px, "px", "linearised solver: re-linearise when the translation leaves this radius");
  GPEIO_T(linear_options.max_relinearizations, "", "linearised solver: re-linearisations per solve at most");
  GPEIO_T(relinearize_theta, "rad", "rebuild the cached linear model when theta drifts by more");
  GPEIO_T(threshold_lag_contrast, "", "C the emitted positions are led for along the flow (README section 2; 0: off; gpeio track / run: contrast_hint unless --no-lag-lead)");
  GPEIO_T(threshold_lag_max_px, "px", "the lag lead is clamped to this (0: not clamped; the predicted lag overshoots past ~0.3 px)");
  GPEIO_T(first_event_skip, "", "after a rest of the scene, a pixel's first event is not used (it crossed a leaked or start-up reference)");
  GPEIO_T(first_event_silence_s, "s", "first_event_skip: an event whose pixel had none this long, within this long of a rest");
  GPEIO_T(first_event_rest_rate_hz, "Hz", "first_event_skip: the scene rests in a bin (silence / 10) with fewer events per pixel and second");
  GPEIO_T(detector.use_harris, "", "Harris response (false: Shi-Tomasi minimum eigenvalue)");
  GPEIO_T(detector.harris_k, "", "Harris k (rpg_eklt)");
  GPEIO_T(detector.block_size, "px", "window of the corner response (eklt.conf 3)");
  GPEIO_T(detector.quality_level, "", "keep responses of at least this times the strongest");
  GPEIO_T(detector.min_distance, "px", "between corners and to live features (Chebyshev box)");
  GPEIO_T(detector.grid_cols, "cells", "bucketing grid columns: each cell first gets at most ceil(max_new / cells) corners");
  GPEIO_T(detector.grid_rows, "cells", "bucketing grid rows");
  GPEIO_T(verify.enabled, "", "frame verification: each feature's birth patch aligned to every later frame");
  GPEIO_T(verify.min_ncc, "", "drop a feature whose aligned patch has a lower NCC");
  GPEIO_T(verify.min_quadrant_ncc, "", "also drop when a textured quadrant's NCC is below (-1: off)");
  GPEIO_T(verify.max_quadrant_shift_px, "px", "drop when one quadrant would move on its own by more (at rest)");
  GPEIO_T(verify.quadrant_shift_per_speed_s, "s", "the quadrant limit grows by this times the track's image speed, once it passed a check");
  GPEIO_T(verify.max_disagreement_px, "px", "drop when the aligned position disagrees with the tracker's by more");
  GPEIO_T(verify.max_deformation, "", "drop when a singular value of the affine warp is outside [1 - this, 1 + this]");
  GPEIO_T(verify.reanchor_deformation, "", "re-anchor the event template on the frame beyond this scale/shear");
  GPEIO_T(verify.correct_position, "", "move the tracker's position to the aligned one");
  GPEIO_T(verify.velocity_tau_s, "s", "low-pass time constant of the track velocity (the check's prediction)");
  GPEIO_T(verify.record_checks, "", "keep every check (gpeio track --checks-out; grows with the sequence)");
  GPEIO_T(verify.align.max_iterations, "iterations", "frame alignment: Gauss-Newton iterations at most");
  GPEIO_T(verify.align.step_tol_px, "px", "frame alignment: stop when the position moves less than this ...");
  GPEIO_T(verify.align.shape_tol, "", "... and the affine increment is below this (Frobenius)");
  GPEIO_T(verify.align.max_shift_px, "px", "frame alignment: fail when the position moves farther from the start");
  GPEIO_T(verify.align.min_quadrant_var, "", "log-intensity variance below which a quadrant is flat (not scored)");
  GPEIO_T(verify.align.quadrant_damping, "", "a quadrant's own step is (H + damping trace(H)/2 I)^-1 g");
  GPEIO_T(verify.align.min_inside_fraction, "", "least fraction of the warped patch inside the frame (the linearised tracker lowers it to min_patch_fraction)");
  GPEIO_T(reid.enabled, "", "re-identification of lost tracks (needs verify.enabled)");
  GPEIO_T(reid.keep_s, "s", "how long a lost track waits in the bank");
  GPEIO_T(reid.search_radius_px, "px", "a candidate corner is at most this far from the predicted position");
  GPEIO_T(reid.min_ncc, "", "NCC of the birth patch aligned to the frame at the candidate, at least");
  GPEIO_T(reid.max_ratio, "", "the best 1 - NCC at most this times the runner-up's (unique)");
  GPEIO_T(reid.min_frames_passed, "checks", "frame checks the lost track must have passed");
  GPEIO_T(reid.min_common_tracks, "tracks", "tracks alive at its loss and now that predict its position, at least");
  GPEIO_M(min_parallax_px, "px", "release a track once it moved this far from its first observation (paper Sec. IV-A)");
  GPEIO_M(min_track_length, "observations", "... and has this many (paper Sec. IV-A)");
  GPEIO_M(max_pending, "observations", "held per unreleased track at most (the oldest dropped, the first kept)");
  GPEIO_M(smoothness_check, "", "the alpha-beta smoothness gate");
  GPEIO_M(max_innovation_px, "px", "reject a track whose innovation exceeds this after the warm-up");
  GPEIO_M(tau_pos_s, "s", "position time constant of the alpha-beta filter");
  GPEIO_M(tau_vel_s, "s", "velocity time constant of the alpha-beta filter");
  GPEIO_M(smooth_warmup_ns, "ns", "track age before the smoothness gate applies");
  GPEIO_M(ransac, "", "the epipolar RANSAC gate (and release only after a fit)");
  GPEIO_M(ransac_interval_ns, "ns", "observation time between two RANSAC rounds");
  GPEIO_M(ransac_window_ns, "ns", "longest window t_b - t_a of a round");
  GPEIO_M(ransac_min_window_ns, "ns", "shortest window (short-lived tracks)");
  GPEIO_M(ransac_cover_fraction, "", "share of the tracks at t_b the window must keep");
  GPEIO_M(ransac_lag_ns, "ns", "t_b behind the newest observation time");
  GPEIO_M(ransac_threshold_px, "px", "reject a track with a larger Sampson distance");
  GPEIO_M(ransac_iterations, "samples", "RANSAC samples per round");
  GPEIO_M(ransac_min_tracks, "tracks", "skip a round with fewer");
  GPEIO_M(ransac_min_disparity_px, "px", "skip a round whose median disparity is below (too little motion)");
  GPEIO_M(release_unverified_if_few_tracks, "", "release when a round finds too few tracks to verify anything");
  GPEIO_M(seed, "", "seed of the RANSAC sampler (mt19937_64)");
#undef GPEIO_M
#undef GPEIO_T
#undef GPEIO_ROW
  return rows;
}

std::string frontendSettingsMarkdown() {
  std::ostringstream os;
  std::string config;
  for (const FrontendSetting& s : frontendSettings()) {
    if (s.config != config) {
      config = s.config;
      os << (os.tellp() > 0 ? "\n" : "") << "**`" << config << "`**\n\n"
         << "| setting | default | unit | meaning |\n|---|---|---|---|\n";
    }
    os << "| `" << s.name << "` | " << s.value << " | " << (s.unit.empty() ? "-" : s.unit) << " | " << s.doc
       << " |\n";
  }
  return os.str();
}

}  // namespace gpeio::frontend

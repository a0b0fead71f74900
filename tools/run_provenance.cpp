// See run_provenance.h. Field lists follow the config headers; a field added there belongs
// here too (run.json must show every setting the run used).
#include "run_provenance.h"

#include "gpeio_source_version.h"  // generated: GPEIO_SOURCE_VERSION

namespace gpeio::tools {

using json = nlohmann::json;

const char* sourceVersion() { return GPEIO_SOURCE_VERSION; }

namespace {

template <typename Derived>
json matrixJson(const Eigen::MatrixBase<Derived>& m) {
  if (m.cols() == 1) return std::vector<double>(m.derived().data(), m.derived().data() + m.size());
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    std::vector<double> row(static_cast<std::size_t>(m.cols()));
    for (Eigen::Index k = 0; k < m.cols(); ++k) row[static_cast<std::size_t>(k)] = m(r, k);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

// j["name"] = c.name for each listed field
#define GPEIO_FIELD(f) j[#f] = c.f;

#if GPEIO_HAVE_BACKEND
namespace {
json noiseJson(const ImuNoise& c) {
  json j;
  GPEIO_FIELD(accel_noise_density) GPEIO_FIELD(accel_random_walk)
  GPEIO_FIELD(gyro_noise_density) GPEIO_FIELD(gyro_random_walk) GPEIO_FIELD(rate_hz)
  return j;
}
json calibJson(const CameraImuCalib& c) {
  const CameraModel& m = c.camera;
  json cam = {{"width", m.width}, {"height", m.height}, {"fx", m.fx}, {"fy", m.fy},
              {"cx", m.cx},       {"cy", m.cy},         {"distortion", distortionName(m.distortion)},
              {"dist", m.dist}};
  return {{"camera", cam},
          {"T_b_c", {{"p", matrixJson(c.T_b_c.translation())},
                     {"q_xyzw", matrixJson(c.T_b_c.quat().coeffs())}}},
          {"time_shift_s", c.time_shift_s}};
}
json inertialJson(const InertialConfig& c) {
  const WnoaConfig& w = c.wnoa;
  const AdaptiveQcConfig& a = w.adaptive;
  return {{"preintegration",
           {{"noise", noiseJson(c.preintegration.noise)},
            {"scheme", static_cast<int>(c.preintegration.scheme)}}},
          {"wnoa",
           {{"Qc", matrixJson(w.Qc)},
            {"adaptive",
             {{"enabled", a.enabled}, {"window_s", a.window_s}, {"scale", a.scale}, {"lag_s", a.lag_s}}}}},
          {"gravity_w", matrixJson(c.gravity_w)}};
}
json gpJson(const GpPreintConfig& c) {
  json j;
  j["noise"] = noiseJson(c.noise);
  GPEIO_FIELD(state_freq_hz) GPEIO_FIELD(lengthscale_factor) GPEIO_FIELD(overlap_states)
  GPEIO_FIELD(max_iterations) GPEIO_FIELD(tolerance_rad) GPEIO_FIELD(prior_weight)
  GPEIO_FIELD(jitter) GPEIO_FIELD(cache_capacity) GPEIO_FIELD(covariance_at_any_time)
  return j;
}
json triangulationJson(const backend::TriangulationConfig& c) {
  json j;
  GPEIO_FIELD(min_parallax_deg) GPEIO_FIELD(max_rms_px) GPEIO_FIELD(focal_px)
  GPEIO_FIELD(min_depth_m) GPEIO_FIELD(max_depth_m) GPEIO_FIELD(gauss_newton_iterations)
  return j;
}
}  // namespace

json backendConfigJson(const backend::BackendConfig& c) {
  json j;
  j["method"] = backend::methodName(c.method);
  GPEIO_FIELD(knot_dt_ns) GPEIO_FIELD(window_knots) GPEIO_FIELD(landmark_truth_init)
  j["inertial"] = inertialJson(c.inertial);
  j["gp"] = gpJson(c.gp_imu.preint);
  j["calib"] = calibJson(c.calib);
  GPEIO_FIELD(pixel_sigma) GPEIO_FIELD(whiten_distortion) GPEIO_FIELD(huber_px)
  // The per-twin sub-structs' fields under their setting keys, as before the sub-structs.
  j["preint_pose_uncertainty"] = c.gp_imu.preint_pose_uncertainty;
  j["gp_visual_bias_jacobian"] = c.gp_imu.visual_bias_jacobian;
  j["gp_visual_bias_jacobian_start_s"] = c.gp_imu.visual_bias_jacobian_start_s;
  j["ct_segment_cache"] = c.ct_imu.segment_cache;
  j["ct_interp_uncertainty"] = c.ct_imu.interp_uncertainty;
  j["ct_interp_shared"] = c.ct_imu.interp_shared;
  GPEIO_FIELD(max_obs_per_interval) GPEIO_FIELD(drop_first_track_obs) GPEIO_FIELD(obs_corr_share)
  GPEIO_FIELD(obs_corr_time_s) GPEIO_FIELD(obs_offset_share) GPEIO_FIELD(chi2_gate)
  GPEIO_FIELD(max_outliers_per_track) GPEIO_FIELD(track_outlier_memory) GPEIO_FIELD(max_outlier_share)
  j["triangulation"] = triangulationJson(c.triangulation);
  GPEIO_FIELD(min_track_obs) GPEIO_FIELD(max_landmarks) GPEIO_FIELD(solve_every_knots)
  GPEIO_FIELD(max_iterations)
  j["linear_solver"] = ceres::LinearSolverTypeToString(c.linear_solver);
  j["dense_linear_algebra"] = ceres::DenseLinearAlgebraLibraryTypeToString(c.dense_linear_algebra);
  GPEIO_FIELD(prior_rows_per_factor) GPEIO_FIELD(function_tolerance)
  GPEIO_FIELD(initial_trust_region_radius)
  GPEIO_FIELD(max_solver_time_s) GPEIO_FIELD(num_threads)
  j["init_mode"] = c.init_mode == backend::InitMode::Auto ? "auto" : "gt";
  GPEIO_FIELD(init_window_s) GPEIO_FIELD(init_max_window_s) GPEIO_FIELD(static_gyro_std)
  GPEIO_FIELD(static_accel_std) GPEIO_FIELD(static_max_flow_px)
  GPEIO_FIELD(static_sigma_accel) GPEIO_FIELD(init_min_median_depth_m)
  GPEIO_FIELD(max_speed) GPEIO_FIELD(max_bias_accel) GPEIO_FIELD(max_bias_gyro)
  GPEIO_FIELD(min_landmarks) GPEIO_FIELD(vision_lost_s) GPEIO_FIELD(warm_restart)
  GPEIO_FIELD(warm_max_gap_s) GPEIO_FIELD(warm_min_interval_s)
  GPEIO_FIELD(warm_sigma_tilt) GPEIO_FIELD(warm_sigma_velocity)
  GPEIO_FIELD(warm_sigma_bg) GPEIO_FIELD(max_imu_gap_s) GPEIO_FIELD(init_sigma_position)
  GPEIO_FIELD(init_sigma_yaw) GPEIO_FIELD(init_sigma_omega) GPEIO_FIELD(init_sigma_ba)
  GPEIO_FIELD(init_sigma_tilt_moving)
  return j;
}
#endif

#if GPEIO_HAVE_FRONTEND
namespace {
json detectorJson(const frontend::DetectorConfig& c) {
  json j;
  GPEIO_FIELD(use_harris) GPEIO_FIELD(harris_k) GPEIO_FIELD(block_size)
  GPEIO_FIELD(quality_level) GPEIO_FIELD(min_distance) GPEIO_FIELD(grid_cols)
  GPEIO_FIELD(grid_rows)
  return j;
}
json verifyJson(const frontend::FrameVerifyConfig& c) {
  json j;
  GPEIO_FIELD(enabled) GPEIO_FIELD(min_ncc) GPEIO_FIELD(min_quadrant_ncc)
  GPEIO_FIELD(max_quadrant_shift_px) GPEIO_FIELD(max_disagreement_px)
  GPEIO_FIELD(max_deformation) GPEIO_FIELD(reanchor_deformation)
  GPEIO_FIELD(correct_position) GPEIO_FIELD(velocity_tau_s)
  const frontend::FrameAlignOptions& a = c.align;
  j["align"] = {{"max_iterations", a.max_iterations}, {"step_tol_px", a.step_tol_px},
                {"shape_tol", a.shape_tol},           {"max_shift_px", a.max_shift_px},
                {"min_quadrant_var", a.min_quadrant_var}, {"quadrant_damping", a.quadrant_damping}};
  return j;
}
json trackerJson(const frontend::TrackerConfig& c) {
  json j;
  GPEIO_FIELD(patch_size) GPEIO_FIELD(batch_size) GPEIO_FIELD(displacement_px)
  GPEIO_FIELD(contrast_hint) GPEIO_FIELD(min_batch_size) GPEIO_FIELD(update_every_n_events)
  GPEIO_FIELD(quality_threshold) GPEIO_FIELD(border_margin_px) GPEIO_FIELD(min_patch_fraction)
  GPEIO_FIELD(max_corners) GPEIO_FIELD(min_corners)
  GPEIO_FIELD(log_eps) GPEIO_FIELD(num_threads) GPEIO_FIELD(chunk_events)
  GPEIO_FIELD(grid_cell_px) j["solver"] = static_cast<int>(c.solver);
  const frontend::PatchSolverOptions& s = c.solver_options;
  j["solver_options"] = {{"max_iterations", s.max_iterations}, {"initial_lambda", s.initial_lambda},
                         {"step_tol_px", s.step_tol_px},       {"angle_tol", s.angle_tol},
                         {"cost_tol", s.cost_tol}};
  const frontend::LinearSolverOptions& l = c.linear_options;
  j["linear_options"] = {{"max_iterations", l.max_iterations}, {"trust_radius_px", l.trust_radius_px},
                         {"max_relinearizations", l.max_relinearizations}};
  GPEIO_FIELD(relinearize_theta) GPEIO_FIELD(threshold_lag_contrast)
  GPEIO_FIELD(threshold_lag_max_px)
  GPEIO_FIELD(first_event_skip) GPEIO_FIELD(first_event_silence_s)
  GPEIO_FIELD(first_event_rest_rate_hz)
  j["detector"] = detectorJson(c.detector);
  j["verify"] = verifyJson(c.verify);
  return j;
}
json managerJson(const frontend::FeatureManagerConfig& c) {
  json j;
  GPEIO_FIELD(min_parallax_px) GPEIO_FIELD(min_track_length) GPEIO_FIELD(max_pending)
  GPEIO_FIELD(smoothness_check) GPEIO_FIELD(max_innovation_px) GPEIO_FIELD(tau_pos_s)
  GPEIO_FIELD(tau_vel_s) GPEIO_FIELD(smooth_warmup_ns) GPEIO_FIELD(ransac)
  GPEIO_FIELD(ransac_interval_ns) GPEIO_FIELD(ransac_window_ns) GPEIO_FIELD(ransac_lag_ns)
  GPEIO_FIELD(ransac_min_window_ns) GPEIO_FIELD(ransac_cover_fraction)
  GPEIO_FIELD(ransac_threshold_px) GPEIO_FIELD(ransac_iterations)
  GPEIO_FIELD(ransac_min_tracks) GPEIO_FIELD(ransac_min_disparity_px)
  GPEIO_FIELD(release_unverified_if_few_tracks) GPEIO_FIELD(seed)
  return j;
}
}  // namespace

json frontendConfigJson(const frontend::PipelineConfig& c) {
  return {{"tracker", trackerJson(c.tracker)}, {"manager", managerJson(c.manager)},
          {"event_slice", c.event_slice}};
}
#endif

}  // namespace gpeio::tools

// Scene files (scenes/*.yaml): everything one simulated sequence needs, loaded strictly.
//
// Layout (all keys optional unless marked required; units in the key names or comments;
// see scenes/README.md for the full reference and scenes/*.yaml for examples):
//   name, description, seed, duration_s
//   camera:     width, height (required), intrinsics [fx fy cx cy] (required),
//               distortion_model none|radtan|equidistant, distortion [..], T_b_c <pose>,
//               time_shift_s
//   renderer:   backend osmesa (default)|auto|cpu_planar (see RendererBackend; cpu_planar on a scene that
//               does not qualify is an error naming this key), supersample, mipmaps, ambient,
//               diffuse, light_dir_w, background, z_near, z_far, max_anisotropy, lp_num_threads
//   meshes:     list of {mesh (required, relative to the scene file), texture (file relative
//               to the scene file, or procedural:<kind>:<seed>[:<size>]), pose <pose>, scale,
//               albedo}
//   imu:        rate_hz, accelerometer_noise_density, accelerometer_random_walk,
//               gyroscope_noise_density, gyroscope_random_walk, initial_accel_bias [3],
//               initial_gyro_bias [3], initial_accel_bias_sigma, initial_gyro_bias_sigma
//               (per-seed draws about the initial biases, default 0), gravity, add_noise
//   events:     the EventSimConfig fields (C_pos, C_neg, sigma_C, sigma_C_event, refractory_ns,
//               log_eps, leak_rate_hz, shot_noise_rate_hz, cutoff_hz, min_C,
//               leak_rate_sigma_decades, randomize_leak_phase)
//   sampling:   the AdaptiveSamplingConfig fields
//   frames:     enabled, rate_hz, exposure_ns, blur_samples, gain_sigma, read_noise_sigma
//   trajectory: type spline|shake|circle|replay (required), frame body|camera (which frame
//               the trajectory describes; camera poses are turned into body poses with
//               T_b_c), then per type:
//                 spline: waypoints [{t_s, <pose>}] (>= 2), fit {order, knot_dt_s,
//                         smoothing, rotation_weight, max_gap_s}
//                 shake:  centre <pose>, peak_rate, rot_freq_hz, rot_phase, peak_accel,
//                         lin_freq_hz, lin_phase, ramp_s, duration_s
//                 circle: centre, radius, look_at, angular_speed, start_angle, ramp_s,
//                         duration_s
//                 replay: file (relative to the scene, or ${GPEIO_SHARED_DATA}/...), start_s,
//                         end_s, transform <pose> (T_w_recording), fit {...}
//   groundtruth: rate_hz
//   tracks:     num_landmarks, pixel_sigma, obs_per_pixel, min_rate_hz, max_rate_hz,
//               border_px, min_depth_m, reference_views
//   faults:     list of {type (required; gpeio/sim/faults.h), start_s (required), duration_s
//               (required except for time_jump), probability (imu_duplicate,
//               imu_out_of_order, nan_imu), jump_s (time_jump, required), rate_hz
//               (event_burst, required)}; applied to the recorded streams only
// <pose> is a map {position [x y z], and at most one of rotation [qx qy qz qw],
// rotation_rpy_deg [roll pitch yaw] (R = Rz(yaw) Ry(pitch) Rx(roll)), look_at [x y z]
// (optical-frame look-at with world z up)}.
//
// Errors: an unknown key, a wrong type, an out-of-range value, a missing required key, a
// missing mesh / texture / replay file all throw std::runtime_error
// "<scene file>:<line>: key '<path.to.key>': <what>".
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/sim/event_sim.h"
#include "gpeio/sim/faults.h"
#include "gpeio/sim/frame_sim.h"
#include "gpeio/sim/imu_sim.h"
#include "gpeio/sim/renderer.h"
#include "gpeio/sim/sampling.h"
#include "gpeio/sim/spline.h"
#include "gpeio/sim/trajectory.h"

namespace gpeio::sim {

struct Waypoint {
  double t_s = 0;
  SE3d pose;  ///< pose of the trajectory frame (body or camera) in the world
};

struct TrajectoryConfig {
  enum class Type { Spline, Shake, Circle, Replay };
  Type type = Type::Shake;
  bool camera_frame = true;  ///< true: poses are T_w_c (converted with T_b_c); false: T_w_b
  std::vector<Waypoint> waypoints;  ///< spline
  SplineFitConfig fit;              ///< spline and replay
  ShakeConfig shake;                ///< shake (t0/t1 from duration_s)
  CircleConfig circle;              ///< circle
  std::string replay_file;          ///< resolved path
  std::string replay_file_spec;     ///< as written in the scene file
  double replay_start_s = 0;        ///< skip the recording before this time (recording clock)
  double replay_end_s = 0;          ///< 0 = to the end
  SE3d T_w_rec;                     ///< world <- recording frame
};

/// Ideal feature tracks (the feature-track file of README.md) generated from the ground truth.
struct IdealTracksConfig {
  int num_landmarks = 200;       ///< landmarks sampled on visible surfaces
  double pixel_sigma = 0.5;      ///< Gaussian pixel noise of each observation, px
  /// Each landmark is observed at its own random times (Poisson process) with rate
  /// obs_per_pixel x its image speed (px/s), clamped to [min_rate_hz, max_rate_hz] —
  /// like event-based feature tracks, which update when the feature has moved.
  double obs_per_pixel = 1.0;
  double min_rate_hz = 1.0;
  double max_rate_hz = 500.0;
  double border_px = 2.0;        ///< observations only this far inside the image
  double min_depth_m = 0.1;
  int reference_views = 16;      ///< views along the trajectory used to pick landmarks
  std::uint64_t seed = 1;        ///< derived from the scene seed (applySeed)
};

struct SceneConfig {
  std::string path;  ///< the scene file
  std::string name, description;
  std::uint64_t seed = 1;
  double duration_s = 0;  ///< default run length (0 = whole trajectory)
  CameraImuCalib calib;
  RendererConfig renderer;
  std::vector<MeshInstance> meshes;  ///< paths resolved (absolute or relative to the cwd)
  ImuSimConfig imu;
  EventSimConfig events;
  AdaptiveSamplingConfig sampling;
  bool frames_enabled = true;
  FrameSimConfig frames;
  TrajectoryConfig trajectory;
  double groundtruth_rate_hz = 200;
  IdealTracksConfig tracks;
  std::vector<FaultConfig> faults;  ///< recording faults, in scene-file order
};

struct SceneLoadOptions {
  /// Replaces ${GPEIO_SHARED_DATA} in paths. Empty: the environment variable of that name is
  /// read (and a path using it is an error when it is unset).
  std::string shared_data_dir;
  /// Overrides applied to the YAML tree before validation, in order: {"events.C_pos", "0.2"}
  /// sets key C_pos of map events (created if absent); a numeric part indexes a list
  /// ("meshes.0.scale"); the value is parsed as YAML ("[1, 2, 3]" is a list). The strict
  /// loader then validates the result, so an unknown key path is the usual "unknown key"
  /// error naming the key (the message also lists the overrides).
  std::vector<std::pair<std::string, std::string>> overrides;
};

/// Loads and validates a scene file (see the header comment for the layout and errors).
SceneConfig loadScene(const std::string& path, const SceneLoadOptions& options = {});

/// Sets the master seed and derives every component's seed from it (imu, events, frames,
/// tracks each get deriveSeed(seed, id); fault i gets deriveSeed(deriveSeed(seed, 105), i + 1)).
void applySeed(SceneConfig* scene, std::uint64_t seed);

/// The effective configuration as YAML (resolved paths, derived seeds) for scene_effective.yaml.
/// Loading it again gives the same SceneConfig.
std::string sceneToYaml(const SceneConfig& scene);

/// The body trajectory T_w_b(t) the scene describes (replay/spline fits happen here).
/// Starts at t = 0 for every type (replays are shifted to start at 0).
std::shared_ptr<const Trajectory> makeTrajectory(const SceneConfig& scene);

}  // namespace gpeio::sim

// Effective-config dump of a scene (scene_effective.yaml) and the scene's body trajectory.
#include <yaml-cpp/yaml.h>

#include <sstream>
#include <stdexcept>

#include "gpeio/sim/scene.h"

namespace gpeio::sim {

namespace {

void emitVec(YAML::Emitter& e, const char* key, const Vec3& v) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z()
    << YAML::EndSeq;
}

void emitPoseBody(YAML::Emitter& e, const SE3d& T) {
  emitVec(e, "position", T.translation());
  const Eigen::Quaterniond q = T.quat();
  e << YAML::Key << "rotation" << YAML::Value << YAML::Flow << YAML::BeginSeq << q.x() << q.y()
    << q.z() << q.w() << YAML::EndSeq;
}

void emitPose(YAML::Emitter& e, const char* key, const SE3d& T) {
  e << YAML::Key << key << YAML::Value << YAML::BeginMap;
  emitPoseBody(e, T);
  e << YAML::EndMap;
}

template <typename T>
void kv(YAML::Emitter& e, const char* key, const T& v) {
  e << YAML::Key << key << YAML::Value << v;
}

void emitFit(YAML::Emitter& e, const SplineFitConfig& f) {
  e << YAML::Key << "fit" << YAML::Value << YAML::BeginMap;
  kv(e, "order", f.order);
  kv(e, "knot_dt_s", f.knot_dt_s);
  kv(e, "smoothing", f.smoothing);
  kv(e, "rotation_weight", f.rotation_weight);
  kv(e, "max_gap_s", f.max_gap_s);
  e << YAML::EndMap;
}

void emitTrajectory(YAML::Emitter& e, const TrajectoryConfig& t) {
  e << YAML::Key << "trajectory" << YAML::Value << YAML::BeginMap;
  kv(e, "frame", t.camera_frame ? "camera" : "body");
  switch (t.type) {
    case TrajectoryConfig::Type::Shake: {
      const ShakeConfig& c = t.shake;
      kv(e, "type", "shake");
      emitPose(e, "centre", c.T_w_x0);
      emitVec(e, "peak_rate", c.peak_rate);
      emitVec(e, "rot_freq_hz", c.rot_freq_hz);
      emitVec(e, "rot_phase", c.rot_phase);
      emitVec(e, "peak_accel", c.peak_accel);
      emitVec(e, "lin_freq_hz", c.lin_freq_hz);
      emitVec(e, "lin_phase", c.lin_phase);
      kv(e, "ramp_s", c.ramp_s);
      kv(e, "duration_s", toSeconds(c.t1_ns - c.t0_ns));
      break;
    }
    case TrajectoryConfig::Type::Circle: {
      const CircleConfig& c = t.circle;
      kv(e, "type", "circle");
      emitVec(e, "centre", c.centre);
      kv(e, "radius", c.radius);
      emitVec(e, "look_at", c.look_at);
      kv(e, "angular_speed", c.angular_speed);
      kv(e, "start_angle", c.start_angle);
      kv(e, "ramp_s", c.ramp_s);
      kv(e, "duration_s", toSeconds(c.t1_ns - c.t0_ns));
      break;
    }
    case TrajectoryConfig::Type::Spline: {
      kv(e, "type", "spline");
      e << YAML::Key << "waypoints" << YAML::Value << YAML::BeginSeq;
      for (const Waypoint& w : t.waypoints) {
        e << YAML::BeginMap;
        kv(e, "t_s", w.t_s);
        emitPoseBody(e, w.pose);
        e << YAML::EndMap;
      }
      e << YAML::EndSeq;
      emitFit(e, t.fit);
      break;
    }
    case TrajectoryConfig::Type::Replay: {
      kv(e, "type", "replay");
      kv(e, "file", t.replay_file);
      kv(e, "start_s", t.replay_start_s);
      kv(e, "end_s", t.replay_end_s);
      emitPose(e, "transform", t.T_w_rec);
      emitFit(e, t.fit);
      break;
    }
  }
  e << YAML::EndMap;
}

}  // namespace

std::string sceneToYaml(const SceneConfig& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  kv(e, "name", s.name);
  kv(e, "description", s.description);
  kv(e, "seed", s.seed);
  kv(e, "duration_s", s.duration_s);
  const CameraModel& c = s.calib.camera;
  e << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  kv(e, "width", c.width);
  kv(e, "height", c.height);
  e << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginSeq << c.fx << c.fy
    << c.cx << c.cy << YAML::EndSeq;
  kv(e, "distortion_model", distortionName(c.distortion));
  if (c.distortion != Distortion::None) {
    e << YAML::Key << "distortion" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    const int n = c.distortion == Distortion::RadTan ? 5 : 4;
    for (int i = 0; i < n; ++i) e << c.dist[i];
    e << YAML::EndSeq;
  }
  emitPose(e, "T_b_c", s.calib.T_b_c);
  kv(e, "time_shift_s", s.calib.time_shift_s);
  e << YAML::EndMap;

  const RendererConfig& r = s.renderer;
  e << YAML::Key << "renderer" << YAML::Value << YAML::BeginMap;
  kv(e, "backend", std::string(rendererBackendName(r.backend)));
  kv(e, "supersample", r.supersample);
  kv(e, "mipmaps", r.mipmaps);
  kv(e, "ambient", double(r.ambient));
  kv(e, "diffuse", double(r.diffuse));
  emitVec(e, "light_dir_w", r.light_dir_w);
  kv(e, "max_anisotropy", double(r.max_anisotropy));
  kv(e, "background", double(r.background));
  kv(e, "z_near", r.z_near);
  kv(e, "z_far", r.z_far);
  kv(e, "lp_num_threads", r.lp_num_threads);
  kv(e, "footprint_mask", r.footprint_mask);
  e << YAML::EndMap;

  e << YAML::Key << "meshes" << YAML::Value << YAML::BeginSeq;
  for (const MeshInstance& m : s.meshes) {
    e << YAML::BeginMap;
    kv(e, "mesh", m.mesh_path);
    if (!m.texture.empty()) kv(e, "texture", m.texture);
    emitPose(e, "pose", m.T_w_m);
    kv(e, "scale", m.scale);
    kv(e, "albedo", double(m.albedo));
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;

  const ImuSimConfig& i = s.imu;
  e << YAML::Key << "imu" << YAML::Value << YAML::BeginMap;
  kv(e, "rate_hz", i.rate_hz);
  kv(e, "accelerometer_noise_density", i.noise.accel_noise_density);
  kv(e, "accelerometer_random_walk", i.noise.accel_random_walk);
  kv(e, "gyroscope_noise_density", i.noise.gyro_noise_density);
  kv(e, "gyroscope_random_walk", i.noise.gyro_random_walk);
  emitVec(e, "initial_accel_bias", i.b_a0);
  emitVec(e, "initial_gyro_bias", i.b_g0);
  kv(e, "initial_accel_bias_sigma", i.b_a0_sigma);
  kv(e, "initial_gyro_bias_sigma", i.b_g0_sigma);
  kv(e, "gravity", i.gravity);
  kv(e, "add_noise", i.add_noise);
  e << YAML::EndMap;

  const EventSimConfig& ev = s.events;
  e << YAML::Key << "events" << YAML::Value << YAML::BeginMap;
  kv(e, "C_pos", ev.C_pos);
  kv(e, "C_neg", ev.C_neg);
  kv(e, "sigma_C", ev.sigma_C);
  kv(e, "sigma_C_event", ev.sigma_C_event);
  kv(e, "refractory_ns", ev.refractory_ns);
  kv(e, "log_eps", ev.log_eps);
  kv(e, "leak_rate_hz", ev.leak_rate_hz);
  kv(e, "shot_noise_rate_hz", ev.shot_noise_rate_hz);
  kv(e, "cutoff_hz", ev.cutoff_hz);
  kv(e, "min_C", ev.min_C);
  kv(e, "leak_rate_sigma_decades", ev.leak_rate_sigma_decades);
  kv(e, "randomize_leak_phase", ev.randomize_leak_phase);
  e << YAML::EndMap;

  const AdaptiveSamplingConfig& a = s.sampling;
  e << YAML::Key << "sampling" << YAML::Value << YAML::BeginMap;
  kv(e, "max_log_change", a.max_log_change);
  kv(e, "max_pixel_flow", a.max_pixel_flow);
  kv(e, "min_dt_ns", a.min_dt_ns);
  kv(e, "max_dt_ns", a.max_dt_ns);
  kv(e, "max_growth", a.max_growth);
  e << YAML::EndMap;

  const FrameSimConfig& f = s.frames;
  e << YAML::Key << "frames" << YAML::Value << YAML::BeginMap;
  kv(e, "enabled", s.frames_enabled);
  kv(e, "rate_hz", f.rate_hz);
  kv(e, "exposure_ns", f.exposure_ns);
  kv(e, "blur_samples", f.blur_samples);
  kv(e, "gain_sigma", f.gain_sigma);
  kv(e, "read_noise_sigma", f.read_noise_sigma);
  e << YAML::EndMap;

  emitTrajectory(e, s.trajectory);

  e << YAML::Key << "groundtruth" << YAML::Value << YAML::BeginMap;
  kv(e, "rate_hz", s.groundtruth_rate_hz);
  e << YAML::EndMap;

  const IdealTracksConfig& t = s.tracks;
  e << YAML::Key << "tracks" << YAML::Value << YAML::BeginMap;
  kv(e, "num_landmarks", t.num_landmarks);
  kv(e, "pixel_sigma", t.pixel_sigma);
  kv(e, "obs_per_pixel", t.obs_per_pixel);
  kv(e, "min_rate_hz", t.min_rate_hz);
  kv(e, "max_rate_hz", t.max_rate_hz);
  kv(e, "border_px", t.border_px);
  kv(e, "min_depth_m", t.min_depth_m);
  kv(e, "reference_views", t.reference_views);
  e << YAML::EndMap;
  if (!s.faults.empty()) {  // absent when empty, so fault-free scenes dump as before
    e << YAML::Key << "faults" << YAML::Value << YAML::BeginSeq;
    for (const FaultConfig& f : s.faults) {
      e << YAML::BeginMap;
      kv(e, "type", faultTypeName(f.type));
      kv(e, "start_s", toSeconds(f.start_ns));
      if (f.type == FaultType::TimeJump) {
        kv(e, "jump_s", toSeconds(f.jump_ns));
      } else {
        kv(e, "duration_s", toSeconds(f.duration_ns));
      }
      if (f.type == FaultType::ImuDuplicate || f.type == FaultType::ImuOutOfOrder ||
          f.type == FaultType::NanImu) {
        kv(e, "probability", f.probability);
      }
      if (f.type == FaultType::EventBurst) kv(e, "rate_hz", f.rate_hz);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  std::ostringstream os;
  os << "# gpeio effective scene configuration (derived seeds: imu " << s.imu.seed << ", events "
     << s.events.seed << ", frames " << s.frames.seed << ", tracks " << s.tracks.seed << ")\n"
     << e.c_str() << "\n";
  return os.str();
}

std::shared_ptr<const Trajectory> makeTrajectory(const SceneConfig& s) {
  const TrajectoryConfig& t = s.trajectory;
  std::shared_ptr<const Trajectory> base;
  switch (t.type) {
    case TrajectoryConfig::Type::Shake:
      base = std::make_shared<ShakeTrajectory>(t.shake);
      break;
    case TrajectoryConfig::Type::Circle:
      base = std::make_shared<CircleTrajectory>(t.circle);
      break;
    case TrajectoryConfig::Type::Spline: {
      std::vector<StampedPose> poses;
      for (const Waypoint& w : t.waypoints) poses.push_back({fromSeconds(w.t_s), w.pose});
      base = std::make_shared<SplineSE3>(fitSplineSE3(poses, t.fit, s.path + ": trajectory.waypoints"));
      break;
    }
    case TrajectoryConfig::Type::Replay: {
      const std::vector<StampedPose> raw = readPoseFile(t.replay_file);
      const Timestamp t_first = raw.front().t_ns;
      const Timestamp from = t_first + fromSeconds(t.replay_start_s);
      const Timestamp to = t.replay_end_s > 0 ? t_first + fromSeconds(t.replay_end_s) : raw.back().t_ns;
      std::vector<StampedPose> poses;
      for (const StampedPose& p : raw) {
        if (p.t_ns < from || p.t_ns > to) continue;
        poses.push_back({p.t_ns - from, t.T_w_rec * p.T_w_b});
      }
      if (poses.size() < 2) {
        throw std::runtime_error(s.path + ": trajectory: fewer than 2 poses of " + t.replay_file +
                                 " in [start_s, end_s]");
      }
      // Start exactly at 0 (the first kept sample may be a little after `from`).
      const Timestamp shift = poses.front().t_ns;
      for (StampedPose& p : poses) p.t_ns -= shift;
      base = std::make_shared<SplineSE3>(fitSplineSE3(poses, t.fit, t.replay_file));
      break;
    }
  }
  if (t.camera_frame) return std::make_shared<AttachedTrajectory>(base, s.calib.T_b_c.inverse());
  return base;
}

}  // namespace gpeio::sim

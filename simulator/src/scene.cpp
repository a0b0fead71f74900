// Strict scene-file loader (see scene.h).
#include "gpeio/sim/scene.h"

#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "scene_yaml.h"

namespace gpeio::sim {

namespace fs = std::filesystem;
using detail::MapReader;

namespace {

constexpr double kInf = std::numeric_limits<double>::max();
const char* kProceduralKinds[] = {"shapes", "poster", "wood",     "floor",  "box",
                                  "room",   "ceiling", "gradient", "checker"};

/// Expands ${GPEIO_SHARED_DATA} and makes relative paths relative to the scene's folder.
std::string resolvePath(MapReader& r, const std::string& key, const std::string& spec,
                        const fs::path& base, const SceneLoadOptions& opt) {
  std::string s = spec;
  const std::string var = "${GPEIO_SHARED_DATA}";
  const size_t pos = s.find(var);
  if (pos != std::string::npos) {
    std::string dir = opt.shared_data_dir;
    if (dir.empty()) {
      const char* env = std::getenv("GPEIO_SHARED_DATA");
      if (!env || !*env) {
        r.fail(key, "'" + spec + "' uses ${GPEIO_SHARED_DATA} but the environment variable "
                    "GPEIO_SHARED_DATA is not set (point it at the shared data folder)");
      }
      dir = env;
    }
    s.replace(pos, var.size(), dir);
    return s;
  }
  const fs::path p(s);
  return p.is_absolute() ? s : (base / p).lexically_normal().string();
}

std::string requireFile(MapReader& r, const std::string& key, const std::string& spec,
                        const fs::path& base, const SceneLoadOptions& opt, const char* what) {
  const std::string path = resolvePath(r, key, spec, base, opt);
  if (!fs::is_regular_file(path)) r.fail(key, std::string(what) + " '" + path + "' not found");
  return path;
}

std::string resolveTexture(MapReader& r, const std::string& spec, const fs::path& base,
                           const SceneLoadOptions& opt) {
  if (spec.empty()) return spec;
  const std::string pre = "procedural:";
  if (spec.rfind(pre, 0) == 0) {
    const std::string rest = spec.substr(pre.size());
    const std::string kind = rest.substr(0, rest.find(':'));
    bool ok = false;
    for (const char* k : kProceduralKinds) ok = ok || kind == k;
    if (!ok || rest.find(':') == std::string::npos) {
      r.fail("texture", "bad procedural texture '" + spec +
                            "' (expected procedural:<kind>:<seed>[:<size>] with kind one of "
                            "shapes, poster, wood, floor, box, room, ceiling, gradient, checker)");
    }
    return spec;
  }
  return requireFile(r, "texture", spec, base, opt, "texture file");
}

void loadCamera(MapReader r, SceneConfig* s) {
  CameraModel& c = s->calib.camera;
  c.width = static_cast<int>(r.integer("width", 0, 1, 65535));
  c.height = static_cast<int>(r.integer("height", 0, 1, 65535));
  if (!r.has("width") || !r.has("height")) r.fail("width", "camera width and height are required");
  const std::vector<double> k = r.list("intrinsics", 4, 4);
  if (!(k[0] > 0) || !(k[1] > 0)) r.fail("intrinsics", "fx and fy must be > 0");
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  const std::string model = r.str("distortion_model", "none");
  try {
    c.distortion = distortionFromName(model);
  } catch (const std::exception& e) {
    r.fail("distortion_model", e.what());
  }
  c.dist = {};
  if (c.distortion != Distortion::None) {
    const size_t n = c.distortion == Distortion::RadTan ? 5 : 4;
    const std::vector<double> d = r.list("distortion", c.distortion == Distortion::RadTan ? 4 : 4, n);
    for (size_t i = 0; i < d.size(); ++i) c.dist[i] = d[i];
  } else if (r.has("distortion")) {
    r.fail("distortion", "distortion coefficients given with distortion_model none");
  }
  s->calib.T_b_c = r.pose("T_b_c", SE3d());
  s->calib.time_shift_s = r.real("time_shift_s", 0.0, -1.0, 1.0);
  r.done();
  try {
    c.validate(r.file() + ": camera");
  } catch (const std::exception& e) {
    r.fail("", e.what());
  }
}

void loadRenderer(MapReader r, RendererConfig* c) {
  const std::string backend = r.str("backend", rendererBackendName(c->backend));
  try {
    c->backend = rendererBackendFromName(backend);
  } catch (const std::exception& e) {
    r.fail("backend", e.what());
  }
  c->supersample = static_cast<int>(r.integer("supersample", c->supersample, 1, 8));
  c->mipmaps = r.boolean("mipmaps", c->mipmaps);
  c->ambient = static_cast<float>(r.real("ambient", c->ambient, 0, 10));
  c->diffuse = static_cast<float>(r.real("diffuse", c->diffuse, 0, 10));
  c->light_dir_w = r.vec3("light_dir_w", c->light_dir_w);
  c->max_anisotropy = static_cast<float>(r.real("max_anisotropy", c->max_anisotropy, 1, 16));
  c->background = static_cast<float>(r.real("background", c->background, 0, 1));
  c->z_near = r.real("z_near", c->z_near, 0, 100, true);
  c->z_far = r.real("z_far", c->z_far, c->z_near, 1e6, true);
  c->lp_num_threads = static_cast<int>(r.integer("lp_num_threads", c->lp_num_threads, -1, 64));
  c->footprint_mask = r.boolean("footprint_mask", c->footprint_mask);
  r.done();
}

void loadMeshes(MapReader& parent, SceneConfig* s, const fs::path& base,
                const SceneLoadOptions& opt) {
  if (!parent.has("meshes")) {
    parent.node("meshes");  // required: throws "required key is missing"
  }
  const YAML::Node list = parent.node("meshes");
  if (!list.IsSequence() || list.size() == 0) {
    parent.failAt(list, "meshes", "expected a non-empty list of meshes");
  }
  for (size_t i = 0; i < list.size(); ++i) {
    MapReader r(parent.file(), list[i], "meshes[" + std::to_string(i) + "]");
    MeshInstance m;
    m.mesh_path = requireFile(r, "mesh", r.requiredStr("mesh"), base, opt, "mesh file");
    m.texture = resolveTexture(r, r.str("texture", ""), base, opt);
    m.T_w_m = r.pose("pose", SE3d());
    m.scale = r.real("scale", 1.0, 0, 1e6, true);
    m.albedo = static_cast<float>(r.real("albedo", 1.0, 0, 10));
    r.done();
    s->meshes.push_back(m);
  }
}

void loadImu(MapReader r, ImuSimConfig* c) {
  c->rate_hz = r.real("rate_hz", 1000, 1, 100000);
  c->noise.rate_hz = c->rate_hz;
  c->noise.accel_noise_density = r.real("accelerometer_noise_density", c->noise.accel_noise_density, 0, 100);
  c->noise.accel_random_walk = r.real("accelerometer_random_walk", c->noise.accel_random_walk, 0, 100);
  c->noise.gyro_noise_density = r.real("gyroscope_noise_density", c->noise.gyro_noise_density, 0, 100);
  c->noise.gyro_random_walk = r.real("gyroscope_random_walk", c->noise.gyro_random_walk, 0, 100);
  c->b_a0 = r.vec3("initial_accel_bias", c->b_a0);
  c->b_g0 = r.vec3("initial_gyro_bias", c->b_g0);
  c->b_a0_sigma = r.real("initial_accel_bias_sigma", c->b_a0_sigma, 0, 100);
  c->b_g0_sigma = r.real("initial_gyro_bias_sigma", c->b_g0_sigma, 0, 100);
  c->gravity = r.real("gravity", c->gravity, 0, 100);
  c->add_noise = r.boolean("add_noise", c->add_noise);
  r.done();
}

void loadEvents(MapReader r, EventSimConfig* c) {
  c->C_pos = r.real("C_pos", c->C_pos, 0, 10, true);
  c->C_neg = r.real("C_neg", c->C_neg, 0, 10, true);
  c->sigma_C = r.real("sigma_C", c->sigma_C, 0, 10);
  c->sigma_C_event = r.real("sigma_C_event", c->sigma_C_event, 0, 10);
  c->refractory_ns = r.integer("refractory_ns", c->refractory_ns, 0, kSToNs);
  c->log_eps = r.real("log_eps", c->log_eps, 0, 1, true);
  c->leak_rate_hz = r.real("leak_rate_hz", c->leak_rate_hz, 0, 1e4);
  c->shot_noise_rate_hz = r.real("shot_noise_rate_hz", c->shot_noise_rate_hz, 0, 1e4);
  c->cutoff_hz = r.real("cutoff_hz", c->cutoff_hz, 0, 1e6);
  c->min_C = r.real("min_C", c->min_C, 0, 10, true);
  c->leak_rate_sigma_decades = r.real("leak_rate_sigma_decades", c->leak_rate_sigma_decades, 0, 3);
  c->randomize_leak_phase = r.boolean("randomize_leak_phase", c->randomize_leak_phase);
  r.done();
}

void loadSampling(MapReader r, AdaptiveSamplingConfig* c) {
  c->max_log_change = r.real("max_log_change", c->max_log_change, -1, 10);
  c->max_pixel_flow = r.real("max_pixel_flow", c->max_pixel_flow, -1, 100);
  c->min_dt_ns = r.integer("min_dt_ns", c->min_dt_ns, 1, kSToNs);
  c->max_dt_ns = r.integer("max_dt_ns", c->max_dt_ns, c->min_dt_ns, kSToNs);
  c->max_growth = r.real("max_growth", c->max_growth, -1, 100);
  r.done();
}

void loadFrames(MapReader r, SceneConfig* s) {
  FrameSimConfig& c = s->frames;
  s->frames_enabled = r.boolean("enabled", s->frames_enabled);
  c.rate_hz = r.real("rate_hz", c.rate_hz, 0, 1000, true);
  c.exposure_ns = r.integer("exposure_ns", c.exposure_ns, 0, fromSeconds(1.0 / c.rate_hz));
  c.blur_samples = static_cast<int>(r.integer("blur_samples", c.blur_samples, 1, 64));
  c.gain_sigma = r.real("gain_sigma", c.gain_sigma, 0, 1);
  c.read_noise_sigma = r.real("read_noise_sigma", c.read_noise_sigma, 0, 1);
  r.done();
}

void loadFit(MapReader r, SplineFitConfig* f) {
  f->order = static_cast<int>(r.integer("order", f->order, 4, 8));
  f->knot_dt_s = r.real("knot_dt_s", f->knot_dt_s, 1e-4, 10);
  f->smoothing = r.real("smoothing", f->smoothing, 0, 1e3);
  f->rotation_weight = r.real("rotation_weight", f->rotation_weight, 0, 1e3, true);
  f->max_gap_s = r.real("max_gap_s", f->max_gap_s, 0, 1e6, true);
  r.done();
}

void loadTrajectory(MapReader r, SceneConfig* s, const fs::path& base, const SceneLoadOptions& opt) {
  TrajectoryConfig& t = s->trajectory;
  const std::string type = r.requiredStr("type");
  const std::string frame = r.str("frame", type == "replay" ? "body" : "camera");
  if (frame != "body" && frame != "camera") r.fail("frame", "expected body or camera");
  t.camera_frame = frame == "camera";
  if (type == "shake") {
    t.type = TrajectoryConfig::Type::Shake;
    ShakeConfig& c = t.shake;
    c.T_w_x0 = r.pose("centre", c.T_w_x0);
    // Rates and accelerations far beyond any camera rig, yet finite through the motion model.
    c.peak_rate = r.vec3("peak_rate", c.peak_rate, -1e3, 1e3);
    c.rot_freq_hz = r.vec3("rot_freq_hz", c.rot_freq_hz, 1e-3, 1e3);
    c.rot_phase = r.vec3("rot_phase", c.rot_phase, -1e3, 1e3);
    c.peak_accel = r.vec3("peak_accel", c.peak_accel, -1e4, 1e4);
    c.lin_freq_hz = r.vec3("lin_freq_hz", c.lin_freq_hz, 1e-3, 1e3);
    c.lin_phase = r.vec3("lin_phase", c.lin_phase, -1e3, 1e3);
    if (c.rot_freq_hz.minCoeff() <= 0 || c.lin_freq_hz.minCoeff() <= 0) {
      r.fail("rot_freq_hz", "frequencies must be > 0");
    }
    c.ramp_s = r.real("ramp_s", c.ramp_s, 0, 1e4);
    c.t0_ns = 0;
    c.t1_ns = fromSeconds(r.requiredReal("duration_s", 0, 1e5, true));
  } else if (type == "circle") {
    t.type = TrajectoryConfig::Type::Circle;
    CircleConfig& c = t.circle;
    c.centre = r.vec3("centre", c.centre);
    c.radius = r.real("radius", c.radius, 0, 1e4, true);
    c.look_at = r.vec3("look_at", c.look_at);
    c.angular_speed = r.real("angular_speed", c.angular_speed, -100, 100);
    c.start_angle = r.real("start_angle", c.start_angle, -10, 10);
    c.ramp_s = r.real("ramp_s", c.ramp_s, 0, 1e4);
    c.t0_ns = 0;
    c.t1_ns = fromSeconds(r.requiredReal("duration_s", 0, 1e5, true));
  } else if (type == "spline") {
    t.type = TrajectoryConfig::Type::Spline;
    t.fit.knot_dt_s = 0.1;
    t.fit.max_gap_s = 1e6;
    const YAML::Node wps = r.node("waypoints");
    if (!wps.IsSequence() || wps.size() < 2) r.failAt(wps, "waypoints", "expected >= 2 waypoints");
    for (size_t i = 0; i < wps.size(); ++i) {
      MapReader w(r.file(), wps[i], r.keyPath("waypoints[" + std::to_string(i) + "]"));
      Waypoint wp;
      wp.t_s = w.requiredReal("t_s", 0, 1e5);
      wp.pose = w.poseHere();
      w.done();
      if (!t.waypoints.empty() && wp.t_s <= t.waypoints.back().t_s) {
        w.fail("t_s", "waypoint times must strictly increase");
      }
      t.waypoints.push_back(wp);
    }
    if (t.waypoints.front().t_s != 0) r.fail("waypoints", "the first waypoint must have t_s: 0");
    loadFit(r.sub("fit"), &t.fit);
  } else if (type == "replay") {
    t.type = TrajectoryConfig::Type::Replay;
    t.fit.knot_dt_s = 0.01;
    t.fit.max_gap_s = 0.06;
    t.replay_file_spec = r.requiredStr("file");
    t.replay_file = requireFile(r, "file", t.replay_file_spec, base, opt, "trajectory file");
    t.replay_start_s = r.real("start_s", 0, 0, 1e6);
    t.replay_end_s = r.real("end_s", 0, 0, 1e6);
    if (t.replay_end_s != 0 && t.replay_end_s <= t.replay_start_s) {
      r.fail("end_s", "end_s must be > start_s (or 0 for the end of the recording)");
    }
    t.T_w_rec = r.pose("transform", SE3d());
    loadFit(r.sub("fit"), &t.fit);
  } else {
    r.fail("type", "unknown trajectory type '" + type + "' (expected spline, shake, circle, replay)");
  }
  r.done();
}

void loadTracks(MapReader r, IdealTracksConfig* c) {
  c->num_landmarks = static_cast<int>(r.integer("num_landmarks", c->num_landmarks, 0, 100000));
  c->pixel_sigma = r.real("pixel_sigma", c->pixel_sigma, 0, 100);
  c->obs_per_pixel = r.real("obs_per_pixel", c->obs_per_pixel, 0, 100, true);
  c->min_rate_hz = r.real("min_rate_hz", c->min_rate_hz, 0, 1e5);
  c->max_rate_hz = r.real("max_rate_hz", c->max_rate_hz, c->min_rate_hz, 1e5, true);
  c->border_px = r.real("border_px", c->border_px, 0, 1000);
  c->min_depth_m = r.real("min_depth_m", c->min_depth_m, 0, 1e4, true);
  c->reference_views = static_cast<int>(r.integer("reference_views", c->reference_views, 1, 1000));
  r.done();
}

void loadFaults(MapReader& parent, SceneConfig* s) {
  if (!parent.has("faults")) return;
  const YAML::Node list = parent.node("faults");
  if (!list.IsSequence()) parent.failAt(list, "faults", "expected a list of faults");
  for (size_t i = 0; i < list.size(); ++i) {
    MapReader r(parent.file(), list[i], "faults[" + std::to_string(i) + "]");
    FaultConfig f;
    const std::string type = r.requiredStr("type");
    try {
      f.type = faultTypeFromName(type);
    } catch (const std::exception& e) {
      r.fail("type", e.what());
    }
    f.start_ns = fromSeconds(r.requiredReal("start_s", 0, 1e5));
    switch (f.type) {
      case FaultType::TimeJump:
        f.jump_ns = fromSeconds(r.requiredReal("jump_s", 0, 1e4, true));
        break;
      case FaultType::ImuDropout:
        // Shorter gaps are ordinary IMU jitter; longer ones are a lost sensor, not a dropout.
        f.duration_ns = fromSeconds(r.requiredReal("duration_s", 0.05, 2.0));
        break;
      default:
        f.duration_ns = fromSeconds(r.requiredReal("duration_s", 0, 1e5, true));
    }
    if (f.type == FaultType::ImuDuplicate || f.type == FaultType::ImuOutOfOrder ||
        f.type == FaultType::NanImu) {
      f.probability = r.real("probability", f.probability, 0, 1, true);
    }
    if (f.type == FaultType::EventBurst) f.rate_hz = r.requiredReal("rate_hz", 0, 1e9, true);
    r.done();
    s->faults.push_back(f);
  }
}

/// Applies one "a.b.c=value" override (SceneLoadOptions::overrides) to the YAML tree.
void applyOverride(YAML::Node root, const std::string& path, const std::string& key,
                   const std::string& value) {
  const auto bad = [&](const std::string& what) {
    throw std::runtime_error(path + ": override '" + key + "=" + value + "': " + what);
  };
  std::vector<std::string> parts;
  for (size_t b = 0;;) {
    const size_t e = key.find('.', b);
    parts.push_back(key.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (parts.back().empty()) bad("empty key path component");
    if (e == std::string::npos) break;
    b = e + 1;
  }
  YAML::Node v;
  try {
    v = YAML::Load(value);
  } catch (const YAML::Exception& ex) {
    bad("value is not valid YAML: " + ex.msg);
  }
  YAML::Node n = root;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    if (n.IsSequence()) {
      if (p.find_first_not_of("0123456789") != std::string::npos) {
        bad("'" + p + "' indexes a list and must be a number");
      }
      // More digits than any list could need would overflow std::stoul.
      const size_t idx = p.size() > 9 ? n.size() : std::stoul(p);
      if (idx >= n.size()) bad("index " + p + " is out of range (list of " + std::to_string(n.size()) + ")");
      if (last) {
        n[idx] = v;
        return;
      }
      YAML::Node next = n[idx];
      n.reset(next);
      continue;
    }
    if (!n.IsMap() && !n.IsNull()) bad("'" + p + "' is below a value that is not a map");
    if (last) {
      n[p] = v;
      return;
    }
    if (!n[p] || n[p].IsNull()) n[p] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = n[p];
    n.reset(next);
  }
}

}  // namespace

void applySeed(SceneConfig* scene, std::uint64_t seed) {
  scene->seed = seed;
  scene->imu.seed = deriveSeed(seed, 101);
  scene->events.seed = deriveSeed(seed, 102);
  scene->frames.seed = deriveSeed(seed, 103);
  scene->tracks.seed = deriveSeed(seed, 104);
  const std::uint64_t faults_seed = deriveSeed(seed, 105);
  for (size_t i = 0; i < scene->faults.size(); ++i)
    scene->faults[i].seed = deriveSeed(faults_seed, i + 1);
}

static SceneConfig loadSceneTree(const std::string& path, YAML::Node root,
                                 const SceneLoadOptions& options);

SceneConfig loadScene(const std::string& path, const SceneLoadOptions& options) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open scene file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": YAML error: " + e.msg);
  }
  if (!root.IsMap()) throw std::runtime_error(path + ": a scene file must be a YAML map");
  if (!options.overrides.empty()) {
    for (const auto& [k, v] : options.overrides) applyOverride(root, path, k, v);
    std::string list;
    for (const auto& [k, v] : options.overrides) list += (list.empty() ? "" : ", ") + k + "=" + v;
    try {
      SceneLoadOptions plain = options;
      plain.overrides.clear();
      return loadSceneTree(path, root, plain);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string(e.what()) + " (scene overrides: " + list + ")");
    }
  }
  return loadSceneTree(path, root, options);
}

static SceneConfig loadSceneTree(const std::string& path, YAML::Node root,
                                 const SceneLoadOptions& options) {
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  MapReader r(path, root, "");
  SceneConfig s;
  s.path = path;
  s.name = r.str("name", fs::path(path).stem().string());
  s.description = r.str("description", "");
  const std::uint64_t seed = r.unsignedInt("seed", 1);
  s.duration_s = r.real("duration_s", 0, 0, 1e5);
  if (!r.has("camera")) r.fail("camera", "required key is missing");
  loadCamera(r.sub("camera"), &s);
  loadRenderer(r.sub("renderer"), &s.renderer);
  loadMeshes(r, &s, base, options);
  if (s.renderer.backend == RendererBackend::CpuPlanar) {
    std::string why;
    if (!cpuPlanarQualifies(s.meshes, s.renderer, &why))
      r.sub("renderer").fail("backend", "cpu_planar cannot render this scene: " + why +
                                            " (use auto or osmesa)");
  }
  loadImu(r.sub("imu"), &s.imu);
  loadEvents(r.sub("events"), &s.events);
  loadSampling(r.sub("sampling"), &s.sampling);
  loadFrames(r.sub("frames"), &s);
  if (!r.has("trajectory")) r.fail("trajectory", "required key is missing");
  loadTrajectory(r.sub("trajectory"), &s, base, options);
  {
    MapReader g = r.sub("groundtruth");
    s.groundtruth_rate_hz = g.real("rate_hz", s.groundtruth_rate_hz, 0, 1e5, true);
    g.done();
  }
  loadTracks(r.sub("tracks"), &s.tracks);
  loadFaults(r, &s);
  r.done();
  applySeed(&s, seed);
  return s;
}

}  // namespace gpeio::sim

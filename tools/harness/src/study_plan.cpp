// Study-file loading and run-list expansion (see study_plan.h).
#include "gpeio/harness/study_plan.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#ifdef GPEIO_HAVE_SIMULATOR
#include "gpeio/sim/scene.h"
#endif
#if GPEIO_HAVE_BACKEND
#include "gpeio/backend/backend_settings.h"
#include "run_setup.h"
#endif

namespace gpeio::tools::study {

namespace fs = std::filesystem;

namespace {

/// The back-end keys a study may write without backend. (the settings table's
/// study_shortcut rows; the same list where the loader is built without the back-end).
const std::vector<std::string>& backendShortcuts() {
#if GPEIO_HAVE_BACKEND
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const backend::Setting& s : backend::backendSettings())
      if (s.study_shortcut) k.push_back(s.key);
    return k;
  }();
#else
  static const std::vector<std::string> keys = {"knot_dt_s", "window_knots", "qc_scale", "max_iterations"};
#endif
  return keys;
}

[[noreturn]] void failAt(const std::string& file, const YAML::Node& n, const std::string& key,
                         const std::string& what) {
  std::string msg = file;
  if (n && n.Mark().line >= 0) msg += ":" + std::to_string(n.Mark().line + 1);
  if (!key.empty()) msg += ": key '" + key + "'";
  throw std::runtime_error(msg + ": " + what);
}

std::string scalar(const std::string& file, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) failAt(file, n, key, "expected a scalar value");
  return n.Scalar();
}

double number(const std::string& file, const YAML::Node& n, const std::string& key) {
  const std::string s = scalar(file, n, key);
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    failAt(file, n, key, "expected a number, got '" + s + "'");
  }
}

std::vector<std::string> stringList(const std::string& file, const YAML::Node& n,
                                    const std::string& key) {
  if (!n.IsSequence() || n.size() == 0) failAt(file, n, key, "expected a non-empty list");
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i) {
    out.push_back(scalar(file, n[i], key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::string sanitize(const std::string& s) {
  std::string o;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '.';
    o += ok ? c : '_';
  }
  return o;
}

std::string fmt17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// "a+b+c" -> {a, b, c}: one value applied to several parameters (e.g. both thresholds).
std::vector<std::string> splitPlus(const std::string& name) {
  std::vector<std::string> out;
  for (size_t b = 0;;) {
    const size_t e = name.find('+', b);
    out.push_back(name.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) return out;
    b = e + 1;
  }
}

constexpr std::size_t kSaturated = std::numeric_limits<std::size_t>::max();
std::size_t saturatingMul(std::size_t a, std::size_t b) {
  return b != 0 && a > kSaturated / b ? kSaturated : a * b;
}
std::size_t saturatingAdd(std::size_t a, std::size_t b) { return a > kSaturated - b ? kSaturated : a + b; }
std::string countText(std::size_t n) {
  return n == kSaturated ? "more than " + std::to_string(n) : std::to_string(n);
}

void checkParamName(const std::string& file, const YAML::Node& n, const std::string& name) {
  try {
    for (const std::string& part : splitPlus(name)) paramKind(part);
  } catch (const std::invalid_argument& e) {
    failAt(file, n, name, e.what());
  }
}


}  // namespace

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  // final avalanche (splitmix64) so that short hex prefixes of similar texts differ
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  h ^= h >> 31;
  return h;
}

std::string hex(std::uint64_t v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return std::string(buf).substr(16 - digits);
}

ParamKind paramKind(const std::string& name) {
  if (name == "imu_noise_scale") return ParamKind::ImuNoiseScale;
  if (name.rfind("backend.", 0) == 0 && name.size() > 8) return ParamKind::Backend;
  std::string shortcuts;
  for (const std::string& k : backendShortcuts()) {
    if (name == k) return ParamKind::Backend;
    shortcuts += (shortcuts.empty() ? "" : ", ") + k;
  }
  if (name.find('.') != std::string::npos && name.front() != '.' && name.back() != '.') {
    return ParamKind::Scene;
  }
  if (name == "pixel_sigma")
    throw std::invalid_argument(
        "ambiguous parameter: backend.assumed_pixel_sigma (the noise the estimator assumes) or "
        "tracks.pixel_sigma (the simulated tracks' noise)");
  throw std::invalid_argument(
      "unknown parameter (expected imu_noise_scale, a scene key <section>.<key>, backend.<key> "
      "or one of " + shortcuts + ")");
}

std::string backendKey(const std::string& name) {
  return name.rfind("backend.", 0) == 0 ? name.substr(8) : name;
}

Study loadStudy(const std::string& path, const std::string& default_scene_dir) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open study file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": YAML error: " + e.msg);
  }
  if (!root.IsMap()) throw std::runtime_error(path + ": a study file must be a YAML map");
  const std::set<std::string> known = {"name",       "description", "scene_dir", "scenes",
                                       "duration_s", "methods",     "seeds",     "input",
                                       "init",       "sweep_mode",  "sweeps",    "set",
                                       "timeout_s",  "diverge_threshold_m", "execution",
                                       "report"};
  for (const auto& kv : root) {
    if (!known.count(kv.first.Scalar())) failAt(path, kv.first, kv.first.Scalar(), "unknown key");
  }
  for (const char* req : {"name", "scenes", "duration_s", "methods", "seeds"}) {
    if (!root[req]) failAt(path, root, req, "required key is missing");
  }
  // report: the commands that make the study's committed tables (reports/regenerate.sh runs
  // them); checked to be a list of text, not used by the runs
  if (root["report"]) (void)stringList(path, root["report"], "report");
  Study s;
  s.file = path;
  const fs::path base = fs::absolute(path).parent_path();
  s.name = scalar(path, root["name"], "name");
  if (root["description"]) s.description = scalar(path, root["description"], "description");
  fs::path scene_dir = default_scene_dir;
  if (root["scene_dir"]) scene_dir = base / scalar(path, root["scene_dir"], "scene_dir");
  s.scene_names = stringList(path, root["scenes"], "scenes");
  for (size_t i = 0; i < s.scene_names.size(); ++i) {
    std::string& n = s.scene_names[i];
    fs::path p;
    if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") {
      p = fs::path(n).is_absolute() ? fs::path(n) : base / n;
      n = p.stem().string();
    } else {
      p = scene_dir / (n + ".yaml");
    }
    if (!fs::is_regular_file(p)) {
      failAt(path, root["scenes"][i], "scenes[" + std::to_string(i) + "]",
             "scene file '" + p.string() + "' not found");
    }
    s.scene_paths.push_back(fs::absolute(p).lexically_normal().string());
  }
  const YAML::Node dur = root["duration_s"];
  if (dur.IsMap()) {
    for (const auto& kv : dur) {
      const std::string name = kv.first.as<std::string>();
      if (std::find(s.scene_names.begin(), s.scene_names.end(), name) == s.scene_names.end())
        failAt(path, kv.first, "duration_s." + name, "not one of the study's scenes");
    }
    for (const std::string& name : s.scene_names) {
      if (!dur[name]) failAt(path, dur, "duration_s", "no duration for scene '" + name + "'");
      const double v = number(path, dur[name], "duration_s." + name);
      if (!(v > 0)) failAt(path, dur[name], "duration_s." + name, "must be > 0");
      s.scene_duration_s.push_back(v);
    }
    s.duration_s = *std::max_element(s.scene_duration_s.begin(), s.scene_duration_s.end());
  } else {
    s.duration_s = number(path, dur, "duration_s");
    if (!(s.duration_s > 0)) failAt(path, dur, "duration_s", "must be > 0");
    s.scene_duration_s.assign(s.scene_names.size(), s.duration_s);
  }
  s.methods = stringList(path, root["methods"], "methods");
  for (size_t i = 0; i < s.methods.size(); ++i) {
    if (s.methods[i] != "ct-imu" && s.methods[i] != "gp-imu") {
      failAt(path, root["methods"][i], "methods", "expected ct-imu or gp-imu, got '" + s.methods[i] + "'");
    }
  }
  const YAML::Node seeds = root["seeds"];
  const auto seedValue = [&](const YAML::Node& n, const std::string& key) {
    const double v = number(path, n, key);
    if (v < 0 || v != std::floor(v) || v > 9e15) failAt(path, n, key, "expected an integer >= 0");
    return static_cast<std::uint64_t>(v);
  };
  if (seeds.IsMap()) {
    if (!seeds["first"] || !seeds["count"] || seeds.size() != 2) {
      failAt(path, seeds, "seeds", "expected a list or {first: N, count: M}");
    }
    const std::uint64_t first = seedValue(seeds["first"], "seeds.first");
    const std::uint64_t count = seedValue(seeds["count"], "seeds.count");
    if (count == 0 || count > 100000) failAt(path, seeds["count"], "seeds.count", "must be in [1, 100000]");
    for (std::uint64_t k = 0; k < count; ++k) s.seeds.push_back(first + k);
  } else {
    if (!seeds.IsSequence() || seeds.size() == 0) failAt(path, seeds, "seeds", "expected a non-empty list");
    for (size_t i = 0; i < seeds.size(); ++i) s.seeds.push_back(seedValue(seeds[i], "seeds"));
  }
  if (std::set<std::uint64_t>(s.seeds.begin(), s.seeds.end()).size() != s.seeds.size()) {
    failAt(path, seeds, "seeds", "seeds must be distinct");
  }
  const auto choice = [&](const char* key, std::string* v, std::initializer_list<const char*> opts) {
    if (!root[key]) return;
    *v = scalar(path, root[key], key);
    for (const char* o : opts) {
      if (*v == o) return;
    }
    std::string all;
    for (const char* o : opts) all += std::string(all.empty() ? "" : ", ") + o;
    failAt(path, root[key], key, "expected one of " + all + ", got '" + *v + "'");
  };
  choice("input", &s.input, {"ideal", "events"});
  choice("init", &s.init, {"auto", "gt"});
  choice("sweep_mode", &s.sweep_mode, {"grid", "one_at_a_time"});
  choice("execution", &s.execution, {"processes", "in_process"});
  // imu_noise_scale values (alone or in an a+b name) are numbers >= 0.
  const auto checkScale = [&](const std::string& name, const YAML::Node& v, const std::string& key) {
    if (name.find("imu_noise_scale") != std::string::npos && !(number(path, v, key) >= 0)) {
      failAt(path, v, key, "must be >= 0");
    }
  };
  if (root["sweeps"]) {
    const YAML::Node sw = root["sweeps"];
    if (!sw.IsMap()) failAt(path, sw, "sweeps", "expected a map parameter -> list of values");
    for (const auto& kv : sw) {
      const std::string name = kv.first.Scalar();
      checkParamName(path, kv.first, name);
      std::vector<std::string> values = stringList(path, kv.second, "sweeps." + name);
      if (std::set<std::string>(values.begin(), values.end()).size() != values.size()) {
        failAt(path, kv.second, "sweeps." + name, "values must be distinct");
      }
      for (size_t i = 0; i < values.size(); ++i) {
        if (kv.second[i].Mark().line >= 0)
          s.value_lines[name + "=" + values[i]] = kv.second[i].Mark().line + 1;
        checkScale(name, kv.second[i], "sweeps." + name);
      }
      s.sweeps.emplace_back(name, values);
    }
  }
  if (root["set"]) {
    const YAML::Node st = root["set"];
    if (!st.IsMap()) failAt(path, st, "set", "expected a map parameter -> value");
    for (const auto& kv : st) {
      const std::string name = kv.first.Scalar();
      checkParamName(path, kv.first, name);
      for (const auto& [sw, vals] : s.sweeps) {
        if (sw == name) failAt(path, kv.first, "set." + name, "is also swept");
      }
      checkScale(name, kv.second, "set." + name);
      s.fixed.push_back({name, scalar(path, kv.second, "set." + name)});
      if (kv.second.Mark().line >= 0)
        s.value_lines[name + "=" + s.fixed.back().value] = kv.second.Mark().line + 1;
    }
  }
  if (root["timeout_s"]) s.timeout_s = number(path, root["timeout_s"], "timeout_s");
  if (root["diverge_threshold_m"]) {
    s.diverge_threshold_m = number(path, root["diverge_threshold_m"], "diverge_threshold_m");
  }
  if (!(s.timeout_s > 0)) failAt(path, root["timeout_s"], "timeout_s", "must be > 0");
  return s;
}

namespace {

/// The sweep points: each a list of (param, value) in sweep order.
std::vector<std::vector<Param>> sweepPoints(const Study& s) {
  std::vector<std::vector<Param>> pts;
  if (s.sweeps.empty()) return {{}};
  if (s.sweep_mode == "one_at_a_time") {
    for (const auto& [name, vals] : s.sweeps) {
      for (const auto& v : vals) pts.push_back({{name, v}});
    }
    return pts;
  }
  pts.push_back({});
  for (const auto& [name, vals] : s.sweeps) {
    std::vector<std::vector<Param>> next;
    for (const auto& p : pts) {
      for (const auto& v : vals) {
        auto q = p;
        q.push_back({name, v});
        next.push_back(q);
      }
    }
    pts = next;
  }
  return pts;
}

}  // namespace

#if GPEIO_HAVE_BACKEND
namespace {

/// Parses every back-end value of the study as `gpeio run --set` would (key known, value a
/// number of the right kind), naming its line; the ranges need the whole configuration.
void checkBackendValues(const Study& s) {
  const auto check = [&](const std::string& key, const std::string& name, const std::string& value) {
    for (const std::string& part : splitPlus(name)) {
      if (paramKind(part) != ParamKind::Backend) continue;
      backend::BackendConfig cfg;
      try {
        applyOverride(cfg, backendKey(part) + "=" + value);
      } catch (const std::exception& e) {
        const auto line = s.value_lines.find(name + "=" + value);
        throw std::runtime_error(
            s.file + (line == s.value_lines.end() ? "" : ":" + std::to_string(line->second)) +
            ": key '" + key + "': " + e.what());
      }
    }
  };
  for (const auto& [name, values] : s.sweeps)
    for (const std::string& v : values) check("sweeps." + name, name, v);
  for (const Param& p : s.fixed) check("set." + p.name, p.name, p.value);
}

}  // namespace
#endif

#if defined(GPEIO_HAVE_SIMULATOR) && GPEIO_HAVE_BACKEND
namespace {

/// What a run's back-end configuration takes from its simulated dataset.
struct SceneInputs {
  CameraImuCalib calib;
  ImuNoise noise;
};

/// Builds the configuration `gpeio run` will use for this run and validates it; the error
/// names the study file, the run and every back-end setting with its line.
void checkBackendConfig(const Study& s, const std::string& scene, const std::string& method,
                        const SceneInputs& in, const std::vector<Param>& all,
                        const std::vector<std::string>& run_sets) {
  backend::BackendConfig cfg;
  try {
    cfg.method = backend::methodFromName(method);
    cfg.calib = in.calib;
    cfg.inertial.preintegration.noise = in.noise;
    if (s.init == "gt") cfg.init_mode = backend::InitMode::GroundTruth;
    for (const std::string& kv : run_sets) applyOverride(cfg, kv);
    cfg.validate();
  } catch (const std::exception& e) {
    std::string settings;
    for (const Param& p : all) {
      bool backend = false;
      for (const std::string& part : splitPlus(p.name)) backend |= paramKind(part) == ParamKind::Backend;
      if (!backend) continue;
      const auto line = s.value_lines.find(p.name + "=" + p.value);
      settings += (settings.empty() ? " " : ", ") + p.name + "=" + p.value;
      if (line != s.value_lines.end()) settings += " (line " + std::to_string(line->second) + ")";
    }
    throw std::runtime_error(s.file + ": scene '" + scene + "', method " + method +
                             (settings.empty() ? std::string(", default back-end settings")
                                               : ", back-end settings" + settings) +
                             ": " + e.what());
  }
}

}  // namespace
#endif

std::vector<RunSpec> expandStudy(const Study& s, bool check_backend) {
  if (const std::size_t n = plannedRunCount(s); n > kMaxRuns) {
    throw std::runtime_error(s.file + ": the study expands to " + countText(n) + " runs (" +
                             std::to_string(s.scene_names.size()) + " scenes x " +
                             countText(sweepPointCount(s)) + " sweep points x " +
                             std::to_string(s.methods.size()) + " methods x " +
                             std::to_string(s.seeds.size()) + " seeds), more than the " +
                             std::to_string(kMaxRuns) + " a study may have; split it into "
                             "several studies or sweep one_at_a_time");
  }
  std::vector<RunSpec> runs;
  std::set<std::string> ids;
  struct Validated {
    std::vector<std::string> sets;  ///< `gpeio simulate --set` of the scene and its params
#if defined(GPEIO_HAVE_SIMULATOR) && GPEIO_HAVE_BACKEND
    SceneInputs inputs;
#endif
  };
  std::map<std::string, Validated> validated;  // scene + scene params -> sets
#if GPEIO_HAVE_BACKEND
  if (check_backend) checkBackendValues(s);
#else
  (void)check_backend;
#endif
  for (size_t si = 0; si < s.scene_names.size(); ++si) {
    for (const auto& point : sweepPoints(s)) {
      std::vector<Param> all = s.fixed;
      all.insert(all.end(), point.begin(), point.end());
      std::vector<std::string> sim_sets, run_sets;
      double imu_scale = 1.0;
      bool has_scale = false;
      for (const Param& q : all) {
        for (const std::string& name : splitPlus(q.name)) {
          const ParamKind k = paramKind(name);
          if (k == ParamKind::Scene) sim_sets.push_back(name + "=" + q.value);
          else if (k == ParamKind::Backend) run_sets.push_back(backendKey(name) + "=" + q.value);
          else imu_scale = std::stod(q.value), has_scale = true;
        }
      }
      std::string vkey = s.scene_paths[si];
      for (const auto& kv : sim_sets) vkey += "\n" + kv;
      vkey += "\nimu_scale=" + (has_scale ? fmt17(imu_scale) : std::string("none"));
      auto it = validated.find(vkey);
      if (it == validated.end()) {
#ifdef GPEIO_HAVE_SIMULATOR
        sim::SceneLoadOptions opt;
        for (const auto& kv : sim_sets) {
          const size_t eq = kv.find('=');
          opt.overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
        }
        sim::SceneConfig sc;
        try {
          sc = sim::loadScene(s.scene_paths[si], opt);
        } catch (const std::exception& e) {
          throw std::runtime_error(s.file + ": scene '" + s.scene_names[si] + "': " + e.what());
        }
        Validated v;
        v.sets = sim_sets;
        ImuNoise n = sc.imu.noise;
        if (has_scale) {
          n.accel_noise_density *= imu_scale;
          n.accel_random_walk *= imu_scale;
          n.gyro_noise_density *= imu_scale;
          n.gyro_random_walk *= imu_scale;
          v.sets.push_back("imu.accelerometer_noise_density=" + fmt17(n.accel_noise_density));
          v.sets.push_back("imu.accelerometer_random_walk=" + fmt17(n.accel_random_walk));
          v.sets.push_back("imu.gyroscope_noise_density=" + fmt17(n.gyro_noise_density));
          v.sets.push_back("imu.gyroscope_random_walk=" + fmt17(n.gyro_random_walk));
        }
#if GPEIO_HAVE_BACKEND
        v.inputs = {sc.calib, n};
#endif
        it = validated.emplace(vkey, v).first;
#else
        throw std::runtime_error("gpeio montecarlo: this build has no simulator");
#endif
      }
#if defined(GPEIO_HAVE_SIMULATOR) && GPEIO_HAVE_BACKEND
      if (check_backend)
        for (const std::string& method : s.methods)
          checkBackendConfig(s, s.scene_names[si], method, it->second.inputs, all, run_sets);
#endif
      for (const std::string& method : s.methods) {
        for (const std::uint64_t seed : s.seeds) {
          RunSpec r;
          r.index = runs.size();
          r.scene = s.scene_names[si];
          r.scene_path = s.scene_paths[si];
          r.method = method;
          r.input = s.input;
          r.init = s.init;
          r.seed = seed;
          r.duration_s = s.scene_duration_s.at(si);
          r.swept = point;
          r.simulate_sets = it->second.sets;
          r.run_sets = run_sets;
          std::string c = "scene=" + r.scene + ";duration_s=" + fmt17(r.duration_s) +
                          ";input=" + r.input + ";init=" + r.init + ";method=" + method +
                          ";seed=" + std::to_string(seed);
          for (const Param& p : all) c += ";" + p.name + "=" + p.value;
          r.canonical = c;
          std::string readable = r.scene + "_" + method;
          for (const Param& p : point) {
            const std::string leaf = p.name.substr(p.name.rfind('.') + 1);
            readable += "_" + leaf + p.value;
          }
          r.id = sanitize(readable) + "_s" + std::to_string(seed) + "_" + hex(fnv1a64(c), 8);
          if (!ids.insert(r.id).second) {
            throw std::runtime_error(s.file + ": two runs have the same id '" + r.id +
                                     "' (duplicate scene?)");
          }
          runs.push_back(r);
        }
      }
    }
  }
  return runs;
}

std::string studyHash(const Study& s, const std::vector<RunSpec>& runs) {
  std::string c = "study=" + s.name + "\n";
  for (const auto& r : runs) c += r.canonical + "\n";
  return hex(fnv1a64(c), 16);
}

std::vector<RunSpec> shardRuns(const std::vector<RunSpec>& runs, int i, int n) {
  std::vector<RunSpec> out;
  for (const auto& r : runs) {
    if (static_cast<int>(r.index % static_cast<size_t>(n)) == i) out.push_back(r);
  }
  return out;
}

std::pair<int, int> parseShard(const std::string& text) {
  const auto refuse = [&](const std::string& why) -> std::pair<int, int> {
    throw std::runtime_error("--shard expects I/N with 0 <= I < N <= " + std::to_string(kMaxShards) +
                             " (0-based I, like SLURM_ARRAY_TASK_ID), got '" + text + "': " + why);
  };
  // Digits only: no sign, space, "0x" or trailing text (sscanf's %d accepted "1/2x", " 1/2").
  const auto number = [&](const std::string& part, const char* name) {
    if (part.empty() || part.size() > 9 ||
        part.find_first_not_of("0123456789") != std::string::npos) {
      refuse(std::string(name) + " is not a non-negative integer");
    }
    return std::stoi(part);
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return refuse("no '/'");
  const int i = number(text.substr(0, slash), "I");
  const int n = number(text.substr(slash + 1), "N");
  if (n < 1) return refuse("N must be >= 1");
  if (n > kMaxShards) return refuse("N is above " + std::to_string(kMaxShards));
  if (i >= n) return refuse("I must be < N");
  return {i, n};
}

std::size_t sweepPointCount(const Study& s) {
  if (s.sweeps.empty()) return 1;
  std::size_t points = s.sweep_mode == "one_at_a_time" ? 0 : 1;
  for (const auto& sw : s.sweeps) {
    points = s.sweep_mode == "one_at_a_time" ? saturatingAdd(points, sw.second.size())
                                             : saturatingMul(points, sw.second.size());
  }
  return points;
}

std::size_t plannedRunCount(const Study& s) {
  return saturatingMul(saturatingMul(saturatingMul(s.scene_names.size(), sweepPointCount(s)),
                                     s.methods.size()),
                       s.seeds.size());
}

}  // namespace gpeio::tools::study

// Monte-Carlo study files and their expansion into a deterministic run list (gpeio montecarlo).
//
// Study file (YAML; reports/studies/README.md has the full reference and examples):
//   name: <text>                  required; identifies the study (merge checks it)
//   description: <text>
//   scene_dir: <dir>              where scene names are looked up (relative to the study
//                                 file; default: <source tree>/scenes)
//   scenes: [shapes, boxes]       required; a name (scene_dir/<name>.yaml) or a .yaml path
//                                 (relative to the study file)
//   duration_s: 2                 required; simulated seconds per run, or one value per
//                                 scene: {poster: 59.5, room: 40} (every scene listed)
//   methods: [ct-imu, gp-imu]     required; passed to `gpeio run --method`
//   seeds: [1, 2, 3]              required; or {first: 1, count: 5}
//   input: ideal | events         ideal (default): `simulate --no-render` and the back-end
//                                 reads tracks_ideal.txt; events: full rendering, the run
//                                 uses its own front-end on the events
//   init: auto | gt               `gpeio run --init` (default auto)
//   execution: processes | in_process   processes (default): `gpeio simulate` and `gpeio run`
//                                 as two child processes over the dataset folder in text;
//                                 in_process: one child process simulates and runs, the
//                                 events and frames in memory (same metrics, tools/harness/README.md)
//   sweep_mode: grid | one_at_a_time   grid (default): cartesian product of all sweeps;
//                                 one_at_a_time: each sweep varies alone (others at the
//                                 scene / back-end defaults)
//   sweeps: {<param>: [values...]}     see "parameters" below
//   set: {<param>: value}        fixed overrides applied to every run
//   timeout_s: 900                per child process (simulate, run, eval)
//   diverge_threshold_m: 10       windowed position RMSE above this (or non-finite) =>
//                                 status "diverged"
//   report: [<command>, ...]      the shell commands that make the committed tables from
//                                 the study's folder (reports/regenerate.sh); not run here
// Parameters:
//   imu_noise_scale               multiplies the scene's four Kalibr IMU densities
//   <section>.<key>               a scene key (e.g. events.C_pos, events.sigma_C,
//                                 events.leak_rate_hz, tracks.pixel_sigma), passed as
//                                 `gpeio simulate --set`; validated against the scene loader
//   backend.<key> or one of knot_dt_s, window_knots, qc_scale, max_iterations (the study
//                                 shortcuts of backend_settings.h; a bare pixel_sigma is refused)
//                                 passed as `gpeio run --set <key>=<value>`
//   a+b                           one value for several parameters, e.g.
//                                 events.C_pos+events.C_neg: [0.2, 0.3, 0.5]
// Errors name "<study file>:<line>: key '<key>': <what>". The whole plan is checked before
// anything runs (so `--list` refuses a bad study): each scene with its overrides by the scene
// loader, each back-end value by the parser of `gpeio run --set`, and the effective back-end
// configuration of every planned run (the scene's camera and IMU noise, the method, the
// overrides) by BackendConfig::validate().
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace gpeio::tools::study {

struct Param {
  std::string name, value;  ///< value: the YAML scalar text as written in the study file
};

enum class ParamKind { ImuNoiseScale, Scene, Backend };
/// Throws std::invalid_argument for a name that is none of the kinds above.
ParamKind paramKind(const std::string& name);
/// Backend key of a Backend parameter ("backend.qc_scale" and "qc_scale" -> "qc_scale").
std::string backendKey(const std::string& name);

struct Study {
  std::string file, name, description;
  std::vector<std::string> scene_names, scene_paths;
  std::vector<std::string> methods;
  std::vector<std::uint64_t> seeds;
  double duration_s = 0;
  std::vector<double> scene_duration_s;  ///< per scene (same order as scene_names)
  std::string input = "ideal", init = "auto", sweep_mode = "grid";
  std::string execution = "processes";  ///< processes | in_process (not in the study hash)
  std::vector<std::pair<std::string, std::vector<std::string>>> sweeps;  ///< file order
  std::vector<Param> fixed;
  double timeout_s = 900, diverge_threshold_m = 10;
  /// "<param>=<value>" of each sweep value and fixed setting -> its line in the file.
  std::map<std::string, long> value_lines;
};

struct RunSpec {
  std::size_t index = 0;  ///< position in the full (unsharded) expanded list
  std::string id;         ///< stable: derived from the parameters below only
  std::string scene, scene_path, method, input, init;
  std::uint64_t seed = 0;
  double duration_s = 0;
  std::vector<Param> swept;              ///< this run's swept values (sweep order)
  std::vector<std::string> simulate_sets;  ///< key=value for `gpeio simulate --set`
  std::vector<std::string> run_sets;       ///< key=value for `gpeio run --set`
  std::string canonical;                 ///< the text the id is hashed from
};

/// default_scene_dir is used when the study has no scene_dir.
Study loadStudy(const std::string& path, const std::string& default_scene_dir);

/// Order: scene, sweep point, method, seed (all in file order). Refuses a study of more than
/// kMaxRuns runs (before expanding it). Validates every scene with
/// its overrides (throws naming the key) and resolves imu_noise_scale into scene densities.
/// check_backend: also validate each run's effective back-end configuration (false when
/// another executable runs the back-end step and its keys are its own).
std::vector<RunSpec> expandStudy(const Study& s, bool check_backend = true);

/// Hash of the study's identity (name and every run's canonical text), 16 hex digits.
std::string studyHash(const Study& s, const std::vector<RunSpec>& runs);

/// Most runs a study may expand to (expandStudy refuses more, naming the factors).
constexpr std::size_t kMaxRuns = 100000;
/// Most shards of --shard I/N.
constexpr int kMaxShards = 100000;
/// Sweep points of the study (grid: the product of the value counts; one_at_a_time: their
/// sum), and its runs (scenes x points x methods x seeds); both saturate at SIZE_MAX.
std::size_t sweepPointCount(const Study& s);
std::size_t plannedRunCount(const Study& s);

/// Runs with index % n == i (0 <= i < n).
std::vector<RunSpec> shardRuns(const std::vector<RunSpec>& runs, int i, int n);
/// "I/N" of --shard: decimal digits only, 0 <= I < N <= kMaxShards; anything else throws
/// std::runtime_error naming the text and what is wrong.
std::pair<int, int> parseShard(const std::string& text);

/// FNV-1a 64 followed by a splitmix64 finalizer.
std::uint64_t fnv1a64(const std::string& s);
std::string hex(std::uint64_t v, int digits);

}  // namespace gpeio::tools::study

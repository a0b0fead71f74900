// gpeio demo: the README's main job. It runs, as child processes of this same binary (exactly
// the commands a user would type), and writes everything into --out:
//   1. gpeio simulate --scene <scenes>/shapes.yaml --duration 3 --seed 1 --out OUT/shapes
//      (rendered: events, frames, IMU, ground truth), then gpeio inspect OUT/shapes
//   2. gpeio montecarlo --study OUT/demo_study.yaml --out OUT/study: both twins (CT-IMU and
//      GP-IMU) on the shapes scene's ideal feature tracks (simulate --no-render, run, eval)
//   3. gpeio report OUT/study: report.md with the plots and the Table-I-style accuracy table
#include <fstream>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "gpeio/core/io/output_file.h"

extern char** environ;

namespace gpeio::tools {

namespace {

int runSelf(const std::vector<std::string>& args) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(self.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::cerr << "gpeio demo: running gpeio";
  for (const std::string& a : args) std::cerr << ' ' << a;
  std::cerr << "\n";
  pid_t pid = 0;
  if (posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

/// scenes/ next to the source tree, found from the binary's location or the working directory.
std::filesystem::path findScenes(const std::string& given) {
  namespace fs = std::filesystem;
  if (!given.empty()) return given;
  std::vector<fs::path> candidates = {fs::current_path() / "scenes"};
  fs::path p = fs::read_symlink("/proc/self/exe").parent_path();
  for (int i = 0; i < 4; ++i, p = p.parent_path()) candidates.push_back(p / "scenes");
  for (const fs::path& c : candidates)
    if (fs::exists(c / "shapes.yaml")) return c;
  return {};
}

}  // namespace

void registerDemo(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "demo", "End-to-end demo into --out: simulate the shapes scene, run both twins, report");
  auto out = std::make_shared<std::string>("demo_out");
  auto scenes = std::make_shared<std::string>();
  auto duration = std::make_shared<double>(3.0);
  auto est_duration = std::make_shared<double>(10.0);
  auto force = std::make_shared<bool>(false);
  cmd->add_option("--out", *out, "Output directory (must not exist unless --force)");
  cmd->add_option("--scenes", *scenes, "Folder with the scene files (default: found beside the binary)");
  cmd->add_option("--duration", *duration, "Seconds of the rendered (events) simulation")
      ->check(CLI::Range(0.1, 600.0));
  cmd->add_option("--estimate-duration", *est_duration,
                  "Seconds of data for the two back-end runs (10)")
      ->check(CLI::Range(1.0, 600.0));
  cmd->add_flag("--force", *force, "Allow writing into an existing output directory");
  cmd->callback([=] {
    namespace fs = std::filesystem;
    if (fs::exists(*out) && !*force) {
      std::cerr << "gpeio demo: output directory '" << *out
                << "' exists; pass --force to write into it\n";
      result->exit_code = 2;
      return;
    }
    const fs::path sc = findScenes(*scenes);
    if (sc.empty()) {
      std::cerr << "gpeio demo: cannot find scenes/shapes.yaml; pass --scenes DIR\n";
      result->exit_code = 2;
      return;
    }
    fs::create_directories(*out);
    const std::string sim_dir = (fs::path(*out) / "shapes").string();
    std::vector<std::string> sim = {"simulate", "--scene", (sc / "shapes.yaml").string(),
                                    "--duration", std::to_string(*duration), "--seed", "1",
                                    "--out", sim_dir};
    if (*force) sim.push_back("--force");
    int rc = runSelf(sim);
    if (rc == 0) rc = runSelf({"inspect", sim_dir});
    const fs::path study = fs::path(*out) / "demo_study.yaml";
    const fs::path study_dir = fs::path(*out) / "study";
    if (rc == 0) {
      io::OutputFile file(study.string());
      std::ostream& f = file.stream();
      f << "# Written by gpeio demo: both twins on the shapes scene's ideal tracks.\n"
        << "name: demo\n"
        << "description: gpeio demo, CT-IMU and GP-IMU on ideal feature tracks\n"
        << "scene_dir: " << fs::absolute(sc).string() << "\n"
        << "scenes: [shapes]\n"
        << "duration_s: " << *est_duration << "\n"
        << "methods: [ct-imu, gp-imu]\n"
        << "seeds: [1]\n"
        << "input: ideal\n"
        << "set:\n  tracks.num_landmarks: 80\n  tracks.max_rate_hz: 60\n"
        << "timeout_s: 600\n"
        << "diverge_threshold_m: 5\n";
      file.commit();  // throws naming the file when it cannot be written
    }
    std::vector<std::string> mc = {"montecarlo", "--study", study.string(), "--out",
                                   study_dir.string(), "--jobs", "2"};
    if (*force) mc.push_back("--force");
    if (rc == 0) rc = runSelf(mc);
    std::vector<std::string> rep = {"report", study_dir.string()};
    if (*force) rep.push_back("--force");
    if (rc == 0) rc = runSelf(rep);
    if (rc != 0) {
      std::cerr << "gpeio demo: a step failed (exit " << rc << ")\n";
      result->exit_code = rc;
      return;
    }
    std::cout << "gpeio demo: rendered dataset in " << fs::absolute(sim_dir).string()
              << "\ngpeio demo: report (both twins, plots, accuracy table): "
              << fs::absolute(study_dir / "report" / "report.md").string() << "\n";
    result->exit_code = 0;
  });
}

}  // namespace gpeio::tools

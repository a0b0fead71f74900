#include "fuzz_loaders.h"


#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "fuzz_entry.h"
#include "fuzz_scratch.h"
#include "gpeio/sim/scene.h"
#include "gpeio/harness/study_plan.h"

namespace gpeio::fuzz {

namespace {

namespace fs = std::filesystem;

// A valid scene for the studies to name: one plane, a shake trajectory.
const char* const kBasicScene =
    "camera: {width: 240, height: 180, intrinsics: [200, 199, 132, 110]}\n"
    "meshes:\n  - {mesh: ../assets/plane.obj, texture: procedural:shapes:1}\n"
    "trajectory: {type: shake, duration_s: 1}\n";

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  if (!f) throw std::logic_error("fuzz sandbox: cannot write " + p.string());
}

/// Scratch folder (one per process, removed at exit: fuzz_scratch.h) with the files inputs may reference:
/// assets/plane.obj, assets/texture.png, trajectory.csv (also as ${GPEIO_SHARED_DATA}/...),
/// scenes/basic.yaml. The loaders check that these exist; only a cpu_planar scene reads the mesh.
class LoaderSandbox {
 public:
  LoaderSandbox() : scratch_("loaders"), dir_(scratch_.path()) {
    fs::create_directories(dir_ / "assets");
    fs::create_directories(dir_ / "scenes");
    // The unit square with UVs (scenes/assets/plane.obj): cpu_planar scenes load it.
    writeFile(dir_ / "assets" / "plane.obj",
              "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\n"
              "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
    writeFile(dir_ / "assets" / "texture.png", "");
    writeFile(dir_ / "trajectory.csv", "");
    writeFile(dir_ / "scenes" / "basic.yaml", kBasicScene);
  }
  const fs::path& dir() const { return dir_; }

 private:
  ScratchPath scratch_;
  fs::path dir_;
};

const LoaderSandbox& sandbox() {
  static const LoaderSandbox s;
  return s;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::logic_error("fuzz invariant broken: " + what);
}

/// The first line where a and b differ, as "'<line of a>' -> '<line of b>'".
std::string firstDifference(const std::string& a, const std::string& b) {
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  const auto line = [i](const std::string& s) {
    const std::size_t from = s.rfind('\n', i == 0 ? 0 : i - 1);
    const std::size_t b0 = from == std::string::npos || i == 0 ? 0 : from + 1;
    return "'" + s.substr(b0, s.find('\n', b0) - b0) + "'";
  };
  return line(a) + " -> " + line(b);
}

/// Equal texts, except that numbers may differ in their last bits (the loader re-normalizes
/// quaternions, so a dumped rotation comes back within a few ulps, not bit for bit).
bool sameUpToRounding(const std::string& a, const std::string& b) {
  const auto tokens = [](const std::string& s) {
    std::vector<std::string> out(1);
    for (char c : s) {
      if (std::string(" \n[],:{}").find(c) != std::string::npos) {
        if (!out.back().empty()) out.emplace_back();
        out.emplace_back(1, c);
        out.emplace_back();
      } else {
        out.back() += c;
      }
    }
    return out;
  };
  const std::vector<std::string> ta = tokens(a), tb = tokens(b);
  if (ta.size() != tb.size()) return false;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    if (ta[i] == tb[i]) continue;
    char* ea = nullptr;
    char* eb = nullptr;
    const double x = std::strtod(ta[i].c_str(), &ea), y = std::strtod(tb[i].c_str(), &eb);
    if (*ea || *eb || ta[i].empty() || tb[i].empty()) return false;
    if (!(std::abs(x - y) <= 1e-14 * std::max({1.0, std::abs(x), std::abs(y)}))) return false;
  }
  return true;
}

/// "#set k=v" lines of the input, in order.
std::vector<std::pair<std::string, std::string>> overrideLines(const std::string& s) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::string tag = "#set ";
  for (std::size_t b = 0; b < s.size();) {
    std::size_t e = s.find('\n', b);
    if (e == std::string::npos) e = s.size();
    const std::string line = s.substr(b, e - b);
    const std::size_t eq = line.find('=');
    if (line.rfind(tag, 0) == 0 && eq != std::string::npos) {
      out.emplace_back(line.substr(tag.size(), eq - tag.size()), line.substr(eq + 1));
    }
    b = e + 1;
  }
  return out;
}

}  // namespace

int runSceneTarget(const std::uint8_t* data, std::size_t size, std::string* why) {
  const std::string s(reinterpret_cast<const char*>(data), size);
  const fs::path path = sandbox().dir() / "input_scene.yaml";
  writeFile(path, s);
  return acceptOrReject([&] {
    sim::SceneLoadOptions opt;
    opt.shared_data_dir = sandbox().dir().string();
    opt.overrides = overrideLines(s);
    const sim::SceneConfig scene = sim::loadScene(path.string(), opt);
    // scene.h: loading sceneToYaml's output again gives the same configuration.
    const std::string dumped = sim::sceneToYaml(scene);
    const fs::path again = sandbox().dir() / "input_scene_effective.yaml";
    writeFile(again, dumped);
    sim::SceneLoadOptions plain;
    plain.shared_data_dir = opt.shared_data_dir;
    sim::SceneConfig reloaded;
    try {
      reloaded = sim::loadScene(again.string(), plain);
    } catch (const std::runtime_error& e) {
      require(false, std::string("sceneToYaml output rejected: ") + e.what() + "\n" + dumped);
    }
    const std::string again_dumped = sim::sceneToYaml(reloaded);
    require(sameUpToRounding(dumped, again_dumped),
            "sceneToYaml round trip changes " + firstDifference(dumped, again_dumped));
  }, why);
}

int runStudyTarget(const std::uint8_t* data, std::size_t size, std::string* why) {
  const std::string s(reinterpret_cast<const char*>(data), size);
  const fs::path path = sandbox().dir() / "input_study.yaml";
  writeFile(path, s);
  return acceptOrReject([&] {
    namespace st = tools::study;
    const st::Study study = st::loadStudy(path.string(), (sandbox().dir() / "scenes").string());
    const std::vector<st::RunSpec> runs = st::expandStudy(study);
    require(!runs.empty(), "an accepted study has runs");
    for (std::size_t i = 0; i < runs.size(); ++i) require(runs[i].index == i, "run index");
    st::studyHash(study, runs);
  }, why);
}

}  // namespace gpeio::fuzz

// gpeio::harness study plans: expansion (seeds x scenes x twins, overrides), the run cap, the
// shard selection and the strict --shard parse.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "gpeio/harness/study_plan.h"
#include "test_support.h"

namespace gpeio::tools::study {
namespace {

namespace fs = std::filesystem;

/// A study file in a fresh folder; the scenes come from the source tree.
std::string writeStudy(const std::string& tag, const std::string& body) {
  const fs::path dir = test::makeTempDir(tag);
  const fs::path p = dir / (tag + ".yaml");
  std::ofstream(p) << "name: " << tag << "\nscene_dir: " << test::sourceDir() << "/scenes\n"
                   << "duration_s: 1\n" << body;
  return p.string();
}

Study load(const std::string& tag, const std::string& body) {
  return loadStudy(writeStudy(tag, body), test::sourceDir() + "/scenes");
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(StudyPlan, ExpandsEverySceneTwinAndSeedInFileOrder) {
  const Study s = load("grid", "scenes: [shapes, boxes]\nmethods: [ct-imu, gp-imu]\n"
                               "seeds: {first: 4, count: 3}\n");
  const std::vector<RunSpec> runs = expandStudy(s, false);
  ASSERT_EQ(runs.size(), 2u * 2u * 3u);
  std::set<std::string> ids;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    EXPECT_EQ(runs[k].index, k);
    ids.insert(runs[k].id);
  }
  EXPECT_EQ(ids.size(), runs.size()) << "run ids must be unique";
  // order: scene, (sweep point), method, seed
  EXPECT_EQ(runs[0].scene, "shapes");
  EXPECT_EQ(runs[0].method, "ct-imu");
  EXPECT_EQ(runs[0].seed, 4u);
  EXPECT_EQ(runs[2].seed, 6u);
  EXPECT_EQ(runs[3].method, "gp-imu");
  EXPECT_EQ(runs[6].scene, "boxes");
  EXPECT_EQ(plannedRunCount(s), runs.size());
  // the same file expands the same way
  const std::vector<RunSpec> again = expandStudy(s, false);
  for (std::size_t k = 0; k < runs.size(); ++k) EXPECT_EQ(runs[k].canonical, again[k].canonical);
}

TEST(StudyPlan, PassesFixedAndSweptOverridesToTheirSteps) {
  const Study s = load("over", "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1]\n"
                               "set:\n  events.C_pos+events.C_neg: 0.25\n"
                               "sweeps:\n  qc_scale: [1, 2]\n  imu_noise_scale: [1, 3]\n");
  const std::vector<RunSpec> runs = expandStudy(s, false);
  ASSERT_EQ(runs.size(), 4u);
  for (const RunSpec& r : runs) {
    EXPECT_TRUE(contains(r.simulate_sets, "events.C_pos=0.25")) << r.canonical;
    EXPECT_TRUE(contains(r.simulate_sets, "events.C_neg=0.25")) << r.canonical;
    ASSERT_EQ(r.swept.size(), 2u);
    EXPECT_TRUE(contains(r.run_sets, "qc_scale=" + r.swept[0].value)) << r.canonical;
    // imu_noise_scale becomes the four scene densities
    int densities = 0;
    for (const std::string& kv : r.simulate_sets) densities += kv.rfind("imu.", 0) == 0;
    EXPECT_EQ(densities, 4) << r.canonical;
  }
  EXPECT_NE(runs[0].id, runs[1].id);
}

TEST(StudyPlan, OneAtATimeVariesEachSweepAlone) {
  const Study s = load("oat", "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1, 2]\n"
                              "sweep_mode: one_at_a_time\n"
                              "sweeps:\n  qc_scale: [1, 2, 4]\n  window_knots: [10, 20]\n");
  EXPECT_EQ(sweepPointCount(s), 5u);
  const std::vector<RunSpec> runs = expandStudy(s, false);
  ASSERT_EQ(runs.size(), 5u * 2u);
  for (const RunSpec& r : runs) EXPECT_EQ(r.swept.size(), 1u) << r.canonical;
}

TEST(StudyPlan, RefusesAStudyOfMoreRunsThanTheCapNamingItsFactors) {
  const Study s = load("many", "scenes: [shapes, boxes]\nmethods: [ct-imu, gp-imu]\n"
                               "seeds: {first: 1, count: 30000}\n");
  EXPECT_EQ(plannedRunCount(s), 120000u);
  try {
    expandStudy(s, false);
    FAIL() << "a study of 120000 runs was expanded";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("many.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("expands to 120000 runs (2 scenes x 1 sweep points x 2 methods x 30000 seeds)"),
              std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(kMaxRuns)), std::string::npos) << m;
  }
}

TEST(StudyPlan, RefusesAnAbsurdGridWithoutExpandingIt) {
  std::string sweeps = "sweeps:\n";
  const char* keys[] = {"qc_scale", "window_knots", "backend.assumed_pixel_sigma", "knot_dt_s", "max_iterations",
                        "events.C_pos", "events.C_neg", "events.sigma_C", "tracks.pixel_sigma",
                        "imu_noise_scale"};
  for (const char* k : keys) sweeps += std::string("  ") + k + ": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n";
  const Study s = load("absurd", "scenes: [shapes]\nmethods: [gp-imu]\nseeds: [1]\n" + sweeps);
  EXPECT_EQ(sweepPointCount(s), 10000000000u);
  EXPECT_THROW(
      {
        try {
          expandStudy(s, false);
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("expands to 10000000000 runs"), std::string::npos)
              << e.what();
          throw;
        }
      },
      std::runtime_error);
}

TEST(StudyPlan, ShardsPartitionTheRunListByIndex) {
  const Study s = load("shards", "scenes: [shapes, boxes]\nmethods: [ct-imu, gp-imu]\n"
                                 "seeds: {first: 1, count: 5}\n");
  const std::vector<RunSpec> runs = expandStudy(s, false);
  std::vector<int> owner(runs.size(), -1);
  for (int i = 0; i < 3; ++i) {
    for (const RunSpec& r : shardRuns(runs, i, 3)) {
      EXPECT_EQ(owner[r.index], -1) << "run " << r.index << " in two shards";
      EXPECT_EQ(static_cast<int>(r.index % 3), i);
      owner[r.index] = i;
    }
  }
  for (std::size_t k = 0; k < owner.size(); ++k) EXPECT_NE(owner[k], -1) << "run " << k << " in no shard";
  EXPECT_EQ(shardRuns(runs, 0, 1).size(), runs.size());
}

TEST(StudyPlan, ParsesAValidShard) {
  EXPECT_EQ(parseShard("0/1"), std::make_pair(0, 1));
  EXPECT_EQ(parseShard("2/3"), std::make_pair(2, 3));
  EXPECT_EQ(parseShard("15/16"), std::make_pair(15, 16));
}

TEST(StudyPlan, RefusesAMalformedShardByName) {
  for (const char* bad : {"3/2", "2/2", "1/0", "x/y", "1/2x", " 1/2", "1/ 2", "-1/2", "+1/2", "1",
                          "/2", "1/", "1/2/3", "0x1/2", "0/9999999999", "0/100001"}) {
    try {
      parseShard(bad);
      ADD_FAILURE() << "--shard '" << bad << "' was accepted";
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("--shard"), std::string::npos) << m;
      EXPECT_NE(m.find(std::string("'") + bad + "'"), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace gpeio::tools::study

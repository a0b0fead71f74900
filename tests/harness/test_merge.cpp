// gpeio::harness results files and merge: shard results joined in index order, a run in
// several shards kept once, another study refused, a damaged row dropped and redone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gpeio/harness/merge.h"
#include "gpeio/harness/study_exec.h"
#include "test_support.h"

namespace gpeio::harness {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

json row(int index, const std::string& status, const std::string& hash = "h1") {
  return {{"index", index}, {"id", "run" + std::to_string(index)}, {"status", status},
          {"study_hash", hash}, {"metrics", {{"trans_rmse_m", 0.01 * index}}}};
}

/// A shard folder as gpeio montecarlo leaves it: study.json (its run specs) and results.jsonl.
std::string shard(const fs::path& root, const std::string& name, const std::vector<json>& rows,
                  const std::string& hash = "h1") {
  const fs::path d = root / name;
  fs::create_directories(d / "runs");
  json runs = json::array();
  for (const json& r : rows) runs.push_back({{"index", r["index"]}, {"id", r["id"]}});
  std::ofstream(d / "study.json") << json{{"name", "s"}, {"study_hash", hash}, {"n_runs_total", 6},
                                          {"shard", name}, {"runs", runs}}.dump(2);
  std::ofstream f(d / "results.jsonl");
  for (const json& r : rows) f << r.dump() << "\n";
  return d.string();
}

std::string readAll(const fs::path& p) {
  std::ostringstream s;
  s << std::ifstream(p).rdbuf();
  return s.str();
}

TEST(Merge, JoinsShardResultsInRunIndexOrder) {
  const fs::path root = test::makeTempDir("merge_order");
  // rows appended in completion order, shards given in any order
  const std::string a = shard(root, "a", {row(3, "ok"), row(0, "ok")});
  const std::string b = shard(root, "b", {row(4, "ok"), row(1, "failed")});
  const std::string c = shard(root, "c", {row(2, "ok"), row(5, "diverged")});
  const MergedStudy m = mergeShards({c, a, b});
  ASSERT_EQ(m.rows.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(m.rows[k]["index"], k);
  EXPECT_EQ(m.duplicates, 0u);
  EXPECT_EQ(m.study["shard"], "merged");
  EXPECT_EQ(m.study["runs"].size(), 6u);
  EXPECT_EQ(m.rows[1]["status"], "failed");
  EXPECT_EQ(m.rows[0]["merged_from"], fs::absolute(a).lexically_normal().string());
  // the written merge does not depend on the order of the shards
  writeMergedStudy(m, (root / "m1").string());
  writeMergedStudy(mergeShards({a, b, c}), (root / "m2").string());
  EXPECT_EQ(readAll(root / "m1" / "results.csv"), readAll(root / "m2" / "results.csv"));
  EXPECT_FALSE(fs::exists(root / "m1.partial"));
}

TEST(Merge, KeepsTheOkRowOfARunFoundInSeveralShards) {
  const fs::path root = test::makeTempDir("merge_dup");
  const std::string a = shard(root, "a", {row(0, "failed"), row(1, "ok")});
  const std::string b = shard(root, "b", {row(0, "ok"), row(1, "failed")});
  const MergedStudy m = mergeShards({a, b});
  ASSERT_EQ(m.rows.size(), 2u);
  EXPECT_EQ(m.duplicates, 2u);
  EXPECT_EQ(m.rows[0]["status"], "ok");
  EXPECT_EQ(m.rows[0]["merged_from"], fs::absolute(b).lexically_normal().string());
  EXPECT_EQ(m.rows[1]["merged_from"], fs::absolute(a).lexically_normal().string());
}

TEST(Merge, RefusesAShardOfAnotherStudyNamingIt) {
  const fs::path root = test::makeTempDir("merge_other");
  const std::string a = shard(root, "a", {row(0, "ok")});
  const std::string b = shard(root, "b", {row(1, "ok", "h2")}, "h2");
  try {
    mergeShards({a, b});
    FAIL() << "two studies were merged";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'" + b + "' belongs to study"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not the same study"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mergeShards({a, (root / "nothing").string()}), std::runtime_error);
}

TEST(Merge, DropsADamagedRowAndRepairsTheResultsFile) {
  const fs::path root = test::makeTempDir("merge_damaged");
  const std::string a = shard(root, "a", {row(0, "ok"), row(1, "ok"), row(2, "ok")});
  const fs::path results = fs::path(a) / "results.jsonl";
  std::string text = readAll(results);
  const std::size_t second = text.find('\n') + 1;
  text.erase(second + 20, text.find('\n', second) - second - 20);  // row 1 cut by a crash
  std::ofstream(results) << text;
  EXPECT_EQ(mergeShards({a}).rows.size(), 2u) << "the damaged row is dropped, the others kept";
  const std::vector<json> rows = tools::study::readResults(results.string(), true);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["index"], 0);
  EXPECT_EQ(rows[1]["index"], 2);
  std::ifstream f(results);
  int lines = 0;
  for (std::string l; std::getline(f, l);) {
    ++lines;
    EXPECT_NO_THROW(json::parse(l)) << l;
  }
  EXPECT_EQ(lines, 2) << "repair rewrites the file without the damaged row";
}

}  // namespace
}  // namespace gpeio::harness

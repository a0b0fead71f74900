// The merge of gpeio merge (see merge.h): join the output folders of montecarlo shards (or
// resumed partial copies) of ONE study into a single study folder: results.jsonl / results.csv sorted by run index,
// study.json, and runs/<id> as symlinks to the shard run folders.
// All inputs must carry the same study hash. A run present in several inputs is kept once,
// deterministically: the first "ok" row in argument order, else the first row in argument order.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>

#include "gpeio/core/io/output_file.h"
#include "gpeio/harness/merge.h"
#include "gpeio/harness/study_exec.h"
#include "run_provenance.h"

namespace gpeio::harness {

namespace fs = std::filesystem;
using json = nlohmann::json;

MergedStudy mergeShards(const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw std::runtime_error("no shard folders given");
  MergedStudy m;
  std::map<long long, json> specs;  // index -> run spec
  std::map<std::string, json> chosen;  // id -> row
  json shard_versions = json::array();
  for (const std::string& in : inputs) {
    const fs::path sj = fs::path(in) / "study.json";
    if (!fs::is_regular_file(sj))
      throw std::runtime_error("'" + in + "' is not a montecarlo output (no study.json)");
    json s;
    try {
      s = json::parse(std::ifstream(sj));
    } catch (const std::exception& e) {
      throw std::runtime_error(sj.string() + ": " + e.what());
    }
    shard_versions.push_back(s.value("source_version", "unknown"));
    if (m.study.is_null()) {
      m.study = s;
    } else if (s.value("study_hash", "") != m.study.value("study_hash", "")) {
      throw std::runtime_error("'" + in + "' belongs to study '" + s.value("name", "?") + "' (hash " +
                               s.value("study_hash", "?") + "), but '" + inputs[0] + "' to '" +
                               m.study.value("name", "?") + "' (hash " +
                               m.study.value("study_hash", "?") + "): not the same study");
    }
    if (s.contains("runs") && s["runs"].is_array())
      for (const json& r : s["runs"]) specs[r.value("index", -1LL)] = r;
    for (json& row : tools::study::readResults((fs::path(in) / "results.jsonl").string(), false)) {
      if (row.value("study_hash", "") != m.study.value("study_hash", ""))
        throw std::runtime_error(in + "/results.jsonl: row '" + row.value("id", "?") +
                                 "' has another study hash");
      const std::string id = row["id"].is_string() ? row["id"].get<std::string>() : row["id"].dump();
      auto it = chosen.find(id);
      if (it != chosen.end()) {
        ++m.duplicates;
        if (it->second.value("status", "") == "ok" || row.value("status", "") != "ok") continue;
      }
      row["merged_from"] = fs::absolute(in).lexically_normal().string();
      chosen[id] = row;
    }
  }
  for (auto& [id, row] : chosen) m.rows.push_back(row);
  std::stable_sort(m.rows.begin(), m.rows.end(), [](const json& a, const json& b) {
    return a.value("index", 0LL) < b.value("index", 0LL);
  });
  m.study["shard"] = "merged";
  m.study["source_version"] = tools::sourceVersion();  // of this merge; the shards' are listed below
  m.study["shard_source_versions"] = shard_versions;
  m.study["merged_from"] = json::array();
  for (const auto& in : inputs)
    m.study["merged_from"].push_back(fs::absolute(in).lexically_normal().string());
  m.study["runs"] = json::array();
  for (const auto& [idx, r] : specs) m.study["runs"].push_back(r);
  return m;
}

void writeMergedStudy(const MergedStudy& m, const std::string& out) {
  // built in OUT.partial and swapped in when complete (an existing OUT stays until then)
  const fs::path part = out + ".partial";
  fs::remove_all(part);
  fs::create_directories(part / "runs");
  for (const json& row : m.rows) {
    const std::string id = row.value("id", "");
    const fs::path target = fs::path(row.value("merged_from", "")) / "runs" / id;
    if (fs::exists(target)) fs::create_directory_symlink(target, part / "runs" / id);
  }
  tools::study::writeFileAtomic((part / "study.json").string(), m.study.dump(2) + "\n");
  tools::study::writeResultsJsonl((part / "results.jsonl").string(), m.rows);
  tools::study::writeResultsCsv((part / "results.csv").string(), m.rows);
  io::commitDirectory(part.string(), out);
}

int mergeStudy(const std::string& out, const std::vector<std::string>& inputs, bool force) {
  if (fs::exists(out) && !force) {
    std::cerr << "gpeio merge: '" << out << "' exists; pass --force to replace it\n";
    return 2;
  }
  MergedStudy m;
  try {
    m = mergeShards(inputs);
  } catch (const std::runtime_error& e) {
    std::cerr << "gpeio merge: " << e.what() << "\n";
    return 2;
  }
  writeMergedStudy(m, out);
  const std::size_t total = m.study.value("n_runs_total", std::size_t{0});
  std::cout << "gpeio merge: " << m.rows.size() << " of " << total << " runs of study '"
            << m.study.value("name", "?") << "' from " << inputs.size() << " folders";
  if (m.duplicates) std::cout << " (" << m.duplicates << " duplicate rows dropped)";
  std::cout << " -> " << out << "\n";
  if (m.rows.size() < total)
    std::cout << "gpeio merge: " << total - m.rows.size() << " runs have no result yet\n";
  return 0;
}

}  // namespace gpeio::harness

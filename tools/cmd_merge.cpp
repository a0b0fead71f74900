// gpeio merge: join the output folders of montecarlo shards (or resumed partial copies) of
// ONE study into a single study folder: results.jsonl / results.csv sorted by run index,
// study.json, and runs/<id> as symlinks to the shard run folders.
// All inputs must carry the same study hash. A run present in several inputs is kept once,
// deterministically: the first "ok" row in argument order, else the first row in argument order.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "commands.h"
#include "gpeio/core/io/output_file.h"
#include "run_provenance.h"
#include "gpeio/harness/study_exec.h"

namespace gpeio::tools {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

int runMerge(const std::string& out, const std::vector<std::string>& inputs, bool force) {
  if (fs::exists(out) && !force) {
    std::cerr << "gpeio merge: '" << out << "' exists; pass --force to replace it\n";
    return 2;
  }
  json first;
  std::map<std::string, json> chosen;  // id -> row
  std::map<std::string, std::string> source;  // id -> shard dir
  std::map<long long, json> specs;            // index -> run spec
  std::size_t duplicates = 0;
  json shard_versions = json::array();
  for (const std::string& in : inputs) {
    const fs::path sj = fs::path(in) / "study.json";
    if (!fs::is_regular_file(sj)) {
      std::cerr << "gpeio merge: '" << in << "' is not a montecarlo output (no study.json)\n";
      return 2;
    }
    json s;
    try {
      s = json::parse(std::ifstream(sj));
    } catch (const std::exception& e) {
      std::cerr << "gpeio merge: " << sj.string() << ": " << e.what() << "\n";
      return 2;
    }
    shard_versions.push_back(s.value("source_version", "unknown"));
    if (first.is_null()) {
      first = s;
    } else if (s.value("study_hash", "") != first.value("study_hash", "")) {
      std::cerr << "gpeio merge: '" << in << "' belongs to study '" << s.value("name", "?")
                << "' (hash " << s.value("study_hash", "?") << "), but '" << inputs[0]
                << "' to '" << first.value("name", "?") << "' (hash "
                << first.value("study_hash", "?") << "): not the same study\n";
      return 2;
    }
    for (const json& r : s["runs"]) specs[r["index"].get<long long>()] = r;
    for (json& row : study::readResults((fs::path(in) / "results.jsonl").string(), false)) {
      if (row.value("study_hash", "") != first.value("study_hash", "")) {
        std::cerr << "gpeio merge: " << in << "/results.jsonl: row '" << row.value("id", "?")
                  << "' has another study hash\n";
        return 2;
      }
      const std::string id = row["id"];
      auto it = chosen.find(id);
      if (it != chosen.end()) {
        ++duplicates;
        if (it->second.value("status", "") == "ok" || row.value("status", "") != "ok") continue;
      }
      chosen[id] = row;
      source[id] = fs::absolute(in).lexically_normal().string();
    }
  }
  // built in OUT.partial and swapped in when complete (an existing OUT stays until then)
  const fs::path part = out + ".partial";
  fs::remove_all(part);
  fs::create_directories(part / "runs");
  std::vector<json> rows;
  for (auto& [id, row] : chosen) {
    const fs::path target = fs::path(source[id]) / "runs" / id;
    if (fs::exists(target)) fs::create_directory_symlink(target, part / "runs" / id);
    row["merged_from"] = source[id];
    rows.push_back(row);
  }
  json merged = first;
  merged["shard"] = "merged";
  merged["source_version"] = sourceVersion();  // of this merge; the shards' are listed below
  merged["shard_source_versions"] = shard_versions;
  merged["merged_from"] = json::array();
  for (const auto& in : inputs) merged["merged_from"].push_back(fs::absolute(in).lexically_normal().string());
  merged["runs"] = json::array();
  for (const auto& [idx, r] : specs) merged["runs"].push_back(r);
  study::writeFileAtomic((part / "study.json").string(), merged.dump(2) + "\n");
  study::writeResultsJsonl((part / "results.jsonl").string(), rows);
  study::writeResultsCsv((part / "results.csv").string(), rows);
  io::commitDirectory(part.string(), out);
  const std::size_t total = first.value("n_runs_total", std::size_t{0});
  std::cout << "gpeio merge: " << rows.size() << " of " << total << " runs of study '"
            << first.value("name", "?") << "' from " << inputs.size() << " folders";
  if (duplicates) std::cout << " (" << duplicates << " duplicate rows dropped)";
  std::cout << " -> " << out << "\n";
  if (rows.size() < total) {
    std::cout << "gpeio merge: " << total - rows.size() << " runs have no result yet\n";
  }
  return 0;
}

}  // namespace

void registerMerge(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto out = std::make_shared<std::string>();
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto force = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("merge", "Merge montecarlo shard folders of one study");
  cmd->add_option("--out", *out, "Merged study folder (must not exist unless --force)")->required();
  cmd->add_option("shards", *inputs, "Shard output folders")->required()->check(CLI::ExistingDirectory);
  cmd->add_flag("--force", *force, "Replace an existing --out");
  cmd->callback([=] { result->exit_code = runMerge(*out, *inputs, *force); });
}

}  // namespace gpeio::tools

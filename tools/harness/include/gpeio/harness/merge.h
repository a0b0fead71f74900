// The merge of montecarlo shard folders of one study (`gpeio merge`, namespace gpeio::harness).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gpeio::harness {

struct MergedStudy {
  nlohmann::json study;                ///< study.json of the merge (shard "merged", all run specs)
  std::vector<nlohmann::json> rows;    ///< one row per run, sorted by index; "merged_from" set
  std::size_t duplicates = 0;          ///< rows of a run already taken from an earlier folder
};

/// Reads the shard folders (study.json, results.jsonl; an unreadable row is dropped with a
/// warning). A run in several folders is kept once: the first "ok" row in argument order,
/// else the first row. Throws std::runtime_error naming the folder or file when one is not a
/// study folder or belongs to another study (another study hash).
MergedStudy mergeShards(const std::vector<std::string>& inputs);

/// Writes the merge to out (via out.partial): study.json, results.jsonl, results.csv and
/// runs/<id> as links to the shard run folders; throws io::OutputError naming the file.
void writeMergedStudy(const MergedStudy& m, const std::string& out);

/// `gpeio merge`: both steps, messages on stderr; returns the exit code (2: refused input, or
/// out exists without force).
int mergeStudy(const std::string& out, const std::vector<std::string>& inputs, bool force);

}  // namespace gpeio::harness

// The study runner of `gpeio montecarlo` (namespace gpeio::harness): expands a study file
// (study_plan.h) and executes the runs of one shard, N at a time, each in isolated child
// processes of the gpeio executable; one row per finished run in OUT/results.jsonl; a rerun of
// the same options resumes. Exit codes as documented in tools/README.md (0 done, 3 stopped by
// max_runs, 4 every run failed, 74 an output could not be written, 130 interrupted).
#pragma once

#include <string>

namespace gpeio::harness {

struct StudyRunOptions {
  std::string study;              ///< study file (YAML)
  std::string out;                ///< study output folder
  std::string shard;              ///< "I/N" (parseShard), empty: the whole study
  std::string run_exe;            ///< executable of the `run` step; empty: gpeio itself
  std::string default_scene_dir;  ///< scene folder when the study has no scene_dir
  int jobs = 0;                   ///< parallel runs; 0: the hardware cores
  long long max_runs = -1;        ///< start at most this many runs (< 0: no limit)
  bool list = false;              ///< print the (sharded) run list, run nothing
  bool force = false;             ///< discard the results already in out
  bool reeval = false;            ///< repeat only the eval step of the finished runs
};

/// Runs (or lists) the study; returns the process exit code. A bad study throws
/// std::runtime_error naming the file, line and key.
int runStudy(const StudyRunOptions& o);

}  // namespace gpeio::harness

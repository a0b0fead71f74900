// The data behind `gpeio report` (namespace gpeio::harness): CSV files and manifest entries
// that reports/report/gpeio_report.py draws. Needs gpeio::eval.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#if GPEIO_HAVE_EVAL
#include "gpeio/eval/evaluate.h"
#endif

namespace gpeio::harness {

/// Rewrites every string in j that is an absolute path as a path relative to base (both with
/// their symbolic links resolved), so that a manifest names no folder of the machine it was
/// made on and stays valid when its folder moves with the runs beside it.
void relativePaths(nlohmann::json* j, const std::filesystem::path& base);

#if GPEIO_HAVE_EVAL
/// One run folder (run.json naming its dataset): OUT/<tag>_errors.csv, per pose the aligned
/// estimate and ground truth, the errors, 1-sigma from the covariance and the NEES; returns the
/// manifest entry. nees (may be null) gets the run's NEES samples. Throws naming run.json when
/// its dataset has no ground truth.
nlohmann::json runSection(const std::filesystem::path& run_dir, const std::filesystem::path& out,
                          const std::string& tag, eval::AlignMethod align,
                          std::vector<eval::NeesSample>* nees = nullptr);

/// A study folder: its rows (OUT/results.jsonl sorted by index), one example run per scene x
/// method and the Monte-Carlo NEES of the first sweep point of each over its seeds
/// (OUT/mcnees_<k>.csv). An unreadable run is skipped with a message; a full disk throws.
nlohmann::json studySection(const std::filesystem::path& dir, const std::filesystem::path& out,
                            eval::AlignMethod align);
#endif

}  // namespace gpeio::harness

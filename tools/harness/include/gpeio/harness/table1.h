// The Table-I runner of `gpeio table1` (namespace gpeio::harness): finds the paper's Table-I
// sequences (six of the Event Camera Dataset, two of MVSEC) in a folder, in any container the
// datasets publish, runs each twin on each from events (`gpeio run` as a child process, with
// the calibration chosen per dataset), evaluates as the paper (RMS after an SE(3) fit on the
// first 5 s, m) and as the peers (mean error in % of the path), and writes OUT/table1.md and
// OUT/table1.csv beside the published figures (tools/harness/data/table1_published.csv).
// Rules and outputs: tools/harness/README.md, "Table I".
#pragma once

#include <string>
#include <vector>

namespace gpeio::harness {

/// One sequence of the paper's Table I.
struct Table1Sequence {
  std::string name;     ///< the dataset's name, e.g. "poster_6dof", "indoor_flying1"
  std::string dataset;  ///< "ecd" or "mvsec": the file names looked for and the calibration
};

/// The eight sequences of the paper's Table I, in its order.
const std::vector<Table1Sequence>& table1Sequences();

/// Where a sequence is in the data folder, or what was looked for.
struct SequenceLocation {
  bool found = false;
  std::string dataset_path;       ///< what `gpeio run --dataset` reads
  std::string groundtruth_path;   ///< the file the ground truth is read from
  std::string groundtruth_topic;  ///< its pose topic when a bag may hold several; "": the only one
  std::string container;          ///< "ecd-folder", "bag", "mvsec-hdf5", "mvsec-bag"
  std::vector<std::string> looked_for;  ///< every path tried, in order (relative to the folder)
  std::string problem;            ///< found but unreadable as is (e.g. a zip: "unzip it")
  std::vector<std::string> topics;  ///< `--topic` choices the container needs
};

/// Looks for the files the datasets publish, in order. ECD: NAME.bag, NAME/ (text folder, or
/// NAME/NAME/ as the zip unpacks; events.txt inside), NAME.zip (not readable: "unzip it").
/// MVSEC: NAME_data.hdf5 + NAME_gt.hdf5, NAME_data.bag + NAME_gt.bag.
SequenceLocation locateSequence(const std::string& data_dir, const Table1Sequence& s);

struct Table1Options {
  std::string data_dir;   ///< folder the user put the sequences in
  std::string out;        ///< output folder: NAME/TWIN/ runs, table1.md, table1.csv, manifest.json
  std::string calib_dir;  ///< the shipped calibrations (estimator/core/calib)
  std::string published;  ///< the published figures (table1_published.csv)
  std::string run_exe;    ///< executable of the run step (called as EXE run ...); empty: gpeio
  std::vector<std::string> twins = {"ct-imu", "gp-imu"};  ///< methods run on every sequence
  std::vector<std::string> sequences;  ///< names of table1Sequences() to run; empty: all eight
  int jobs = 1;                        ///< runs at a time
  double timeout_s = 0;                ///< per run; 0: none
  double diverge_threshold_m = 10;     ///< a position RMS above this marks the run diverged
  bool force = false;                  ///< replace an existing table in out
  std::vector<std::string> command_line;  ///< the command as typed, for the manifest
  std::string source_dir;  ///< paths inside it are recorded relative to it; "": as given
};

/// Runs the table; returns the exit code: 0 at least one sequence ran (failed runs are rows
/// with their reason), 2 bad options or an existing table without force, 4 no sequence found,
/// 74 an output could not be written, 130 interrupted (SIGINT / SIGTERM; no table written).
/// Bad options throw std::runtime_error naming the option and the value.
int runTable1(const Table1Options& o);

}  // namespace gpeio::harness

// A simulated run's dataset without the text round trip (namespace gpeio::harness): the
// simulator's small outputs (IMU, ground truth, landmarks, ideal tracks, calibration) are
// written to the dataset folder exactly as `gpeio simulate` writes them (the eval step and
// `gpeio report` read the ground truth there), while the events and APS frames go from a
// simulator thread to the reader in memory, in bounded batches. The run reads the same values
// as from the text folder: events are integers (ns, pixel), frames pass through the same 8-bit
// quantization and the same decoding as a PNG file, and the other streams come from the
// written files (README.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/ecd.h"
#if GPEIO_HAVE_PIPELINE
#include "gpeio/pipeline/run_dataset.h"
#endif

namespace gpeio::sim {
struct SceneConfig;
struct SimulationOutput;
}  // namespace gpeio::sim

namespace gpeio::harness {

/// The files of a simulated dataset folder other than events.txt and the frame images:
/// imu.txt, groundtruth.txt, groundtruth_full.txt, landmarks.txt, tracks_ideal.txt, camera.yaml
/// (calib.txt for a distorted camera), imu.yaml, scene_effective.yaml, faults.txt, and
/// images.txt listing `images` (none when in_memory_frames). Throws io::OutputError naming
/// the file that cannot be written.
void writeSimulatedDataset(const std::string& dir, const sim::SceneConfig& scene,
                           const sim::SimulationOutput& out,
                           const std::vector<io::ImageStamp>& images, bool in_memory_frames);

struct SimulatedDatasetConfig {
  std::string scene_path;          ///< scene file
  std::vector<std::string> sets;   ///< "section.key=value" scene overrides (`simulate --set`)
  long long seed = -1;             ///< master seed; < 0: the scene's own
  double duration_s = 0;           ///< simulated seconds; 0: the scene's duration_s
  bool render = true;              ///< false: no events or frames (the run reads ideal tracks)
  std::size_t max_queued_events = 1u << 20;  ///< events simulated ahead of the reader (>= 1)
};

/// Simulates the scene into dataset_dir (created via dataset_dir.partial; must not exist) and
/// returns its source: the folder's streams, plus (with render) the events and frames of a
/// simulator thread that runs while the source is read. openEvents() may be called once. The
/// thread is stopped and joined when the source is destroyed. A scene error throws
/// std::runtime_error naming the scene file and key; a simulator error is rethrown by the
/// event stream or loadFrame, naming the scene.
std::shared_ptr<const io::DatasetSource> simulateDataset(const SimulatedDatasetConfig& c,
                                                         const std::string& dataset_dir);

#if GPEIO_HAVE_PIPELINE
/// Binds a source to a dataset path for this process's next takeBoundDataset(path): an
/// in-process run of `gpeio montecarlo` (execution: in_process) hands `gpeio run` its source.
void bindDataset(const std::string& path, std::shared_ptr<const io::DatasetSource> source);
/// The source bound to path (taken, so a later call finds none), else null: `gpeio run
/// --dataset path` then opens the recording itself.
std::shared_ptr<const io::DatasetSource> takeBoundDataset(const std::string& path);
#endif

}  // namespace gpeio::harness

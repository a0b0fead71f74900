// The event front-end over an ECD folder, as a stream of time-sorted feature observations:
// frames (images.txt) and events (events.txt, streamed; read and parsed a few batches ahead
// in a reader thread) are fed in time order to a
// frontend::Pipeline; its pushed observations are held in a reorder buffer only until
// Pipeline::outputTimeBound() says no earlier one can come, then handed to `sink` sorted by
// (t_ns, feature_id) together with that bound. Used by `gpeio run` (in its own thread, beside
// the back-end) when no --tracks file is given.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/types.h"

#if GPEIO_HAVE_FRONTEND
#include "gpeio/frontend/pipeline.h"
#endif

namespace gpeio::tools {

struct FrontendStreamStats {
  std::uint64_t events = 0, frames = 0, observations = 0;
  double busy_s = 0;      ///< wall time spent inside the front-end (reading excluded)
  double cpu_s = 0;         ///< CPU time of the front-end, reader and tracker worker threads
  double reader_cpu_s = 0;  ///< of which the event reader thread (reading + parsing)
  Timestamp t_first_ns = 0, t_last_ns = 0;
};

/// Sorted observations, and the time before which all observations have been delivered.
using ObservationSink =
    std::function<void(std::vector<FeatureObservation>&& sorted, Timestamp complete_before)>;

#if GPEIO_HAVE_FRONTEND
/// Throws std::runtime_error naming the file when images.txt or the frames are missing.
/// Stops early (returning normally) when `stop` becomes true or events pass t_end_ns.
FrontendStreamStats streamFrontend(const io::EcdFolder& folder, const CameraModel& camera,
                                   const frontend::PipelineConfig& cfg, Timestamp t_end_ns,
                                   const std::atomic<bool>& stop, const ObservationSink& sink);
#endif

}  // namespace gpeio::tools

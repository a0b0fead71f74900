// The event front-end over a dataset source, as a stream of time-sorted feature
// observations: frames and events (pulled from the source in batches, read a few batches
// ahead in a reader thread) are fed in time order to a frontend::Pipeline; its pushed
// observations are held in a reorder buffer only until Pipeline::outputTimeBound() says no
// earlier one can come, then handed to `sink` sorted by (t_ns, feature_id) together with that
// bound. The live pipeline (pipeline.h) runs it in its own thread, beside the back-end.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/types.h"
#include "gpeio/frontend/pipeline.h"

namespace gpeio::pipeline {

struct FrontendStreamStats {
  std::uint64_t events = 0, frames = 0, observations = 0;
  double busy_s = 0;        ///< wall time spent inside the front-end (reading excluded)
  double cpu_s = 0;         ///< CPU time of the front-end, reader and tracker worker threads
  double reader_cpu_s = 0;  ///< of which the event reader thread (reading + parsing)
  Timestamp t_first_ns = 0, t_last_ns = 0;
};

struct FrontendStreamOptions {
  frontend::PipelineConfig frontend;  ///< tracker and feature-manager settings
  Timestamp t_end_ns = 0;             ///< events at or after this time are not read
  std::size_t event_batch = 10000;    ///< events per batch pulled from the source
  std::size_t read_ahead = 8;         ///< batches the reader thread parses ahead
};

/// Sorted observations, and the time before which all observations have been delivered.
using ObservationSink =
    std::function<void(std::vector<FeatureObservation>&& sorted, Timestamp complete_before)>;

/// The source's frames; throws std::runtime_error naming where(Frames) when there are none.
std::vector<io::FrameRef> requireFrames(const io::DatasetSource& source);

/// Runs the front-end on this thread until the events end, pass o.t_end_ns, or `stop()`
/// returns true (checked per batch here and in the reader thread). Throws std::runtime_error
/// naming the frames' location when the source has no frames, or rethrows a reader error.
FrontendStreamStats streamFrontend(const io::DatasetSource& source, const CameraModel& camera,
                                   const FrontendStreamOptions& o,
                                   const std::function<bool()>& stop, const ObservationSink& sink);

}  // namespace gpeio::pipeline

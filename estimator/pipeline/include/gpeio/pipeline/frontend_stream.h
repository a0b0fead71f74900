// The event front-end over a dataset source, as a stream of time-sorted feature
// observations: frames and events (pulled from the source in batches, read a few batches
// ahead in a reader thread) are fed in time order to a frontend::Pipeline; its pushed
// observations are held in a reorder buffer only until Pipeline::outputTimeBound() says no
// earlier one can come, then handed to `sink` sorted by (t_ns, feature_id) together with that
// bound. Events beyond the tracker's budget (FrontendBacklogConfig) are decimated and
// counted. The live pipeline (pipeline.h) runs it in its own thread, beside the back-end.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/types.h"
#include "gpeio/frontend/pipeline.h"

namespace gpeio::pipeline {

/// Keeping up with event bursts (estimator/pipeline/README.md, "Backlog"): the front-end is
/// budgeted rate_hz events per second of data; events beyond the budget build a backlog, and
/// the lag it stands for (backlog / rate_hz, seconds behind the data clock for a tracker of
/// that rate) is kept at or below max_lag_s by decimating the events that would exceed it.
/// Counted in data time, not wall time, so a run's output does not depend on the machine.
struct FrontendBacklogConfig {
  double rate_hz = 4.0e6;  ///< events per second of data the tracker is budgeted for; 0 = no limit
  double max_lag_s = 0.25; ///< modelled lag beyond which events are decimated, s (> 0)
  /// Throws std::invalid_argument naming the field and its value when a setting is invalid.
  void validate() const;
};

/// What the backlog policy did; engaged is false and the rest zero when it never decimated.
struct FrontendBacklogStats {
  bool engaged = false;               ///< some events were decimated
  double max_lag_s = 0;               ///< largest modelled lag reached, s
  std::uint64_t events_decimated = 0; ///< events not given to the tracker
  Timestamp first_ns = 0, last_ns = 0;  ///< stamps of the first and last decimated event
};

struct FrontendStreamStats {
  std::uint64_t events = 0, frames = 0, observations = 0;
  double busy_s = 0;        ///< wall time spent inside the front-end (reading excluded)
  double cpu_s = 0;         ///< CPU time of the front-end, reader and tracker worker threads
  double reader_cpu_s = 0;  ///< of which the event reader thread (reading + parsing)
  double workers_cpu_s = 0; ///< of which the tracker's worker threads beside the front-end's own
  Timestamp t_first_ns = 0, t_last_ns = 0;
  FrontendBacklogStats backlog;
};

struct FrontendStreamOptions {
  frontend::PipelineConfig frontend;  ///< tracker and feature-manager settings
  Timestamp t_end_ns = 0;             ///< events at or after this time are not read
  std::size_t event_batch = 10000;    ///< events per batch pulled from the source
  std::size_t read_ahead = 8;         ///< batches the reader thread parses ahead
  std::size_t slice_events = 10000;   ///< stream events (before decimation) per feature-manager pass
  FrontendBacklogConfig backlog;      ///< decimation when events outrun the tracker's budget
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

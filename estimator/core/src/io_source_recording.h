// The DatasetSource of a binary recording (AEDAT4, ROS1 bag): what both containers share.
// Each stream is read by its own reader (the readers deliver one kind of record each, see
// README.md), so a container only says how to open a reader for a stream, where the stream
// is, and what calibration it holds.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/recording.h"

namespace gpeio::io::detail {

/// One reader of a recording, serving the record kind it was opened for.
class RecordReader {
 public:
  virtual ~RecordReader() = default;
  virtual bool nextEvents(std::vector<Event>& batch, std::size_t max) = 0;
  virtual bool nextImu(std::vector<ImuSample>& batch, std::size_t max) = 0;
  virtual bool nextFrame(RecordedFrame& frame) = 0;
  /// Containers without poses have none.
  virtual bool nextPoses(std::vector<StampedPose>&, std::size_t) { return false; }
};

/// Forwards to a reader class with the batch-pull API of aedat4.h / rosbag.h.
template <class Reader>
class RecordReaderOf : public RecordReader {
 public:
  template <class Config>
  RecordReaderOf(const std::string& path, const Config& cfg) : r_(path, cfg) {}
  bool nextEvents(std::vector<Event>& b, std::size_t max) override { return r_.nextEvents(b, max); }
  bool nextImu(std::vector<ImuSample>& b, std::size_t max) override { return r_.nextImu(b, max); }
  bool nextFrame(RecordedFrame& f) override { return r_.nextFrame(f); }

 protected:
  Reader r_;
};

/// Events pulled by `pull(batch, max)` (a reader's nextEvents), at most o.batch_size at a
/// time, checked against the caller's sensor size when given: the events before an outside
/// one are returned first, the error (naming `where` and the event's index) on the next call.
class CheckedEventStream final : public EventStream {
 public:
  using Pull = std::function<bool(std::vector<Event>&, std::size_t)>;
  CheckedEventStream(Pull pull, const EventStreamOptions& o, std::string where);
  bool next(std::vector<Event>& batch) override;

 private:
  Pull pull_;
  EventStreamOptions o_;
  std::string where_;
  std::uint64_t count_ = 0;
  std::string pending_;  ///< the error found after the last batch returned
};

/// A recording's gray intensity image in [0, 1]: mono8 / 255, colour as Rec. 601 luma.
ImageF intensityOf(const RecordedFrame& f);

/// The streams (events, IMU, frames, ground-truth poses) of a recording read through
/// RecordReaders; the simulator's streams (states, landmarks) are absent.
class RecordingSource : public DatasetSource {
 public:
  explicit RecordingSource(std::string path) : path_(std::move(path)) {}
  const std::string& path() const override { return path_; }
  std::unique_ptr<EventStream> openEvents(const EventStreamOptions& o) const override;
  std::vector<ImuSample> imu() const override;
  /// Reads every frame once (one in memory at a time) for the stamps.
  std::vector<FrameRef> frames() const override;
  /// Frames asked in time order are read in one pass; an earlier one reopens the stream.
  ImageF loadFrame(const FrameRef& f) const override;
  std::vector<StampedPose> groundTruthPoses() const override;
  std::vector<GroundTruthState> groundTruthStates() const override { return {}; }
  std::vector<Landmark> landmarks() const override { return {}; }

 protected:
  /// A new reader positioned at the start of stream s (Events, Imu, Frames or GroundTruth);
  /// throws naming where(s) when the stream cannot be chosen.
  virtual std::unique_ptr<RecordReader> openReader(DatasetStream s) const = 0;

 private:
  std::string path_;
  // loadFrame's reader and the index of the frame it returns next.
  mutable std::mutex frame_mutex_;
  mutable std::unique_ptr<RecordReader> frame_reader_;
  mutable RecordedFrame frame_;
  mutable bool frame_valid_ = false;
};

/// Candidates of a stream in a recording, resolved once when it is opened: the chosen one,
/// or why there is none to choose (several candidates and no choice given).
struct StreamChoice {
  std::string name;       ///< topic or stream name; empty when absent or ambiguous
  std::string ambiguous;  ///< the error to throw when the stream is asked for; empty if none
  bool present() const { return !name.empty() || !ambiguous.empty(); }
};

/// Picks among `candidates` (names of the type wanted): the one named by o.topics[key] (which
/// must be among `all`, else std::runtime_error naming the path, the key and `all`), the only
/// one, or none; several without a choice leave an error naming the option to give.
StreamChoice chooseStream(const std::string& path, const DatasetOpenOptions& o, const std::string& key,
                          const std::vector<std::string>& candidates, const std::vector<std::string>& all);

}  // namespace gpeio::io::detail

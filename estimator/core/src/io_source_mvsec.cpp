// MVSEC's HDF5 files as a DatasetSource (mvsec.h): the data file's davis/left events, IMU and
// frames, the ground-truth file's davis/left/pose. Each stream call opens its own reader; the
// frames' reader is kept for loadFrame. MVSEC's calibration is a separate yaml (give it as
// DatasetOpenOptions::calibration), so calibration() has has_camera = false.
#include <algorithm>
#include <filesystem>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/mvsec.h"
#include "io_source_recording.h"

namespace gpeio::io {

namespace {

namespace fs = std::filesystem;

class MvsecSource final : public DatasetSource {
 public:
  MvsecSource(const std::string& path, const DatasetOpenOptions& o) : path_(path) {
    MvsecReader r(path);
    const bool data = r.has("events") || r.has("imu") || r.has("image_raw");
    if (data) {
      data_ = path;
      events_ = r.has("events");
      imu_ = r.has("imu");
      frames_ = r.has("image_raw");
      gt_ = o.groundtruth_file;
      const std::string name = fs::path(path).filename().string(), suffix = "_data.hdf5";
      if (gt_.empty() && name.size() > suffix.size() &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        const fs::path sibling =
            fs::path(path).parent_path() / (name.substr(0, name.size() - suffix.size()) + "_gt.hdf5");
        std::error_code ec;
        if (fs::is_regular_file(sibling, ec)) gt_ = sibling.string();
      }
    } else if (r.has("pose")) {
      gt_ = path;  // a ground-truth file alone
    } else {
      throw std::runtime_error(path + ": an HDF5 file without davis/left/events, imu, image_raw or "
                               "pose: not an MVSEC data or ground-truth file");
    }
    if (!gt_.empty() && gt_ != path && !MvsecReader(gt_).has("pose"))
      throw std::runtime_error(gt_ + ": MVSEC ground-truth file without davis/left/pose");
  }

  std::string format() const override { return formatName(FileFormat::MvsecHdf5); }
  const std::string& path() const override { return path_; }
  bool has(DatasetStream s) const override {
    switch (s) {
      case DatasetStream::Events: return events_;
      case DatasetStream::Imu: return imu_;
      case DatasetStream::Frames: return frames_;
      case DatasetStream::GroundTruth: return !gt_.empty();
      default: return false;
    }
  }
  std::string where(DatasetStream s) const override {
    switch (s) {
      case DatasetStream::Events: return (data_.empty() ? path_ : data_) + " davis/left/events";
      case DatasetStream::Imu: return (data_.empty() ? path_ : data_) + " davis/left/imu";
      case DatasetStream::Frames: return (data_.empty() ? path_ : data_) + " davis/left/image_raw";
      case DatasetStream::GroundTruth:
        return gt_.empty() ? path_ + " (no ground-truth file: NAME_gt.hdf5 beside NAME_data.hdf5)"
                           : gt_ + " davis/left/pose";
      default: return path_ + " (no " + std::string(datasetStreamName(s)) + " in MVSEC)";
    }
  }

  std::unique_ptr<EventStream> openEvents(const EventStreamOptions& o) const override {
    if (!events_) throw std::runtime_error(where(DatasetStream::Events) + ": missing");
    auto r = std::make_shared<MvsecReader>(data_);
    if (o.width > 0 && r->width() > 0 && (o.width != r->width() || o.height != r->height()))
      throw std::runtime_error(where(DatasetStream::Events) + ": the caller's sensor is " + std::to_string(o.width) +
                               "x" + std::to_string(o.height) + " but image_raw is " +
                               std::to_string(r->width()) + "x" + std::to_string(r->height()));
    return std::make_unique<detail::CheckedEventStream>(
        [r](std::vector<Event>& b, std::size_t max) { return r->nextEvents(b, max); }, o,
        where(DatasetStream::Events));
  }
  std::vector<ImuSample> imu() const override {
    return imu_ ? MvsecReader(data_).readImu() : std::vector<ImuSample>{};
  }
  std::vector<FrameRef> frames() const override {
    std::vector<FrameRef> out;
    if (!frames_) return out;
    MvsecReader r(data_);
    for (Timestamp t : r.frameStamps())
      out.push_back({t, where(DatasetStream::Frames) + " frame " + std::to_string(out.size())});
    return out;
  }
  ImageF loadFrame(const FrameRef& f) const override {
    std::lock_guard<std::mutex> lock(frame_mutex_);
    if (!frame_reader_) {
      if (!frames_) throw std::runtime_error(where(DatasetStream::Frames) + ": missing");
      frame_reader_.emplace(data_);
    }
    const std::vector<Timestamp>& t = frame_reader_->frameStamps();
    const auto it = std::lower_bound(t.begin(), t.end(), f.t_ns);
    if (it == t.end() || *it != f.t_ns)
      throw std::runtime_error(f.location + ": no frame stamped " + std::to_string(f.t_ns) + " ns in " +
                               where(DatasetStream::Frames));
    return detail::intensityOf(frame_reader_->readFrame(static_cast<std::size_t>(it - t.begin())));
  }
  std::vector<StampedPose> groundTruthPoses() const override {
    return gt_.empty() ? std::vector<StampedPose>{} : MvsecReader(gt_).readPoses();
  }
  std::vector<GroundTruthState> groundTruthStates() const override { return {}; }
  std::vector<Landmark> landmarks() const override { return {}; }
  DatasetCalibration calibration() const override { return {}; }

 private:
  std::string path_, data_, gt_;
  bool events_ = false, imu_ = false, frames_ = false;
  mutable std::mutex frame_mutex_;
  mutable std::optional<MvsecReader> frame_reader_;
};

}  // namespace

std::unique_ptr<DatasetSource> openMvsecDataset(const std::string& path, const DatasetOpenOptions& o) {
  return std::make_unique<MvsecSource>(path, o);
}

}  // namespace gpeio::io

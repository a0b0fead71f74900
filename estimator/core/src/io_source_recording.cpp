// See io_source_recording.h.
#include "io_source_recording.h"

#include <stdexcept>

namespace gpeio::io::detail {

namespace {

std::string listOf(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

}  // namespace

CheckedEventStream::CheckedEventStream(Pull pull, const EventStreamOptions& o, std::string where)
    : pull_(std::move(pull)), o_(o), where_(std::move(where)) {
  if (o_.batch_size == 0) throw std::invalid_argument(where_ + ": event batch_size must be positive");
}

bool CheckedEventStream::next(std::vector<Event>& batch) {
  if (!pending_.empty()) throw std::runtime_error(pending_);
  if (!pull_(batch, o_.batch_size)) return false;
  if (o_.width > 0 && o_.height > 0)
    for (std::size_t i = 0; i < batch.size(); ++i)
      if (batch[i].x >= o_.width || batch[i].y >= o_.height) {
        pending_ = where_ + ": event " + std::to_string(count_ + i) + " at pixel (" + std::to_string(batch[i].x) +
                   ", " + std::to_string(batch[i].y) + ") outside the " + std::to_string(o_.width) + "x" +
                   std::to_string(o_.height) + " sensor";
        if (i == 0) throw std::runtime_error(pending_);
        batch.resize(i);
        break;
      }
  count_ += batch.size();
  return true;
}

ImageF intensityOf(const RecordedFrame& f) {
  ImageF img(f.width, f.height);
  const std::size_t n = std::size_t(f.width) * std::size_t(f.height);
  if (f.pixels.size() < n * std::size_t(f.channels))
    throw std::logic_error("intensityOf: frame of " + std::to_string(f.pixels.size()) + " bytes for " +
                           std::to_string(f.width) + "x" + std::to_string(f.height) + "x" +
                           std::to_string(f.channels));
  const std::uint8_t* p = f.pixels.data();
  // Rec. 601 luma, the weights of OpenCV's gray conversion (the front-end's image files).
  const bool rgb = f.encoding == "rgb8";
  for (std::size_t i = 0; i < n; ++i, p += f.channels) {
    if (f.channels == 1) {
      img.data[i] = p[0] / 255.f;
    } else {
      const float r = rgb ? p[0] : p[2], g = p[1], b = rgb ? p[2] : p[0];
      img.data[i] = (0.299f * r + 0.587f * g + 0.114f * b) / 255.f;
    }
  }
  return img;
}

std::unique_ptr<EventStream> RecordingSource::openEvents(const EventStreamOptions& o) const {
  if (!has(DatasetStream::Events))
    throw std::runtime_error(where(DatasetStream::Events) + ": the recording has no events");
  std::shared_ptr<RecordReader> r = openReader(DatasetStream::Events);
  return std::make_unique<CheckedEventStream>(
      [r](std::vector<Event>& b, std::size_t max) { return r->nextEvents(b, max); }, o,
      where(DatasetStream::Events));
}

std::vector<ImuSample> RecordingSource::imu() const {
  std::vector<ImuSample> all, b;
  if (!has(DatasetStream::Imu)) return all;
  const auto r = openReader(DatasetStream::Imu);
  while (r->nextImu(b, 1 << 12)) all.insert(all.end(), b.begin(), b.end());
  return all;
}

std::vector<FrameRef> RecordingSource::frames() const {
  std::vector<FrameRef> out;
  if (!has(DatasetStream::Frames)) return out;
  const auto r = openReader(DatasetStream::Frames);
  RecordedFrame f;
  while (r->nextFrame(f))
    out.push_back({f.t_ns, where(DatasetStream::Frames) + " frame " + std::to_string(out.size())});
  return out;
}

ImageF RecordingSource::loadFrame(const FrameRef& f) const {
  std::lock_guard<std::mutex> lock(frame_mutex_);
  if (!frame_reader_ || (frame_valid_ && frame_.t_ns > f.t_ns)) {
    frame_reader_ = openReader(DatasetStream::Frames);
    frame_valid_ = frame_reader_->nextFrame(frame_);
  }
  while (frame_valid_ && frame_.t_ns < f.t_ns) frame_valid_ = frame_reader_->nextFrame(frame_);
  if (!frame_valid_ || frame_.t_ns != f.t_ns)
    throw std::runtime_error(f.location + ": no frame stamped " + std::to_string(f.t_ns) + " ns in " +
                             where(DatasetStream::Frames));
  return intensityOf(frame_);
}

std::vector<StampedPose> RecordingSource::groundTruthPoses() const {
  std::vector<StampedPose> all, b;
  if (!has(DatasetStream::GroundTruth)) return all;
  const auto r = openReader(DatasetStream::GroundTruth);
  while (r->nextPoses(b, 1 << 12)) all.insert(all.end(), b.begin(), b.end());
  return all;
}

StreamChoice chooseStream(const std::string& path, const DatasetOpenOptions& o, const std::string& key,
                          const std::vector<std::string>& candidates, const std::vector<std::string>& all) {
  StreamChoice c;
  if (const auto it = o.topics.find(key); it != o.topics.end()) {
    for (const std::string& n : all)
      if (n == it->second) c.name = n;
    if (c.name.empty())
      throw std::runtime_error(path + ": topic choice " + key + "=" + it->second +
                               " names no topic or stream of the recording (it has: " + listOf(all) + ")");
    return c;
  }
  if (candidates.size() == 1) c.name = candidates.front();
  if (candidates.size() > 1)
    c.ambiguous = path + ": several candidates for the " + key + " stream (" + listOf(candidates) +
                  "); choose one with the topic option " + key + "=NAME (gpeio: --topic " + key + "=NAME)";
  return c;
}

}  // namespace gpeio::io::detail

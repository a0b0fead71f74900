// The AEDAT4 recording as a DatasetSource: the EVTS, IMUS and FRME streams of the file
// (aedat4.h, one Aedat4Reader per stream). AEDAT4 holds neither a camera calibration nor
// ground truth, so calibration() has has_camera = false.
#include <stdexcept>

#include "gpeio/core/io/aedat4.h"
#include "gpeio/core/io/detect.h"
#include "io_source_recording.h"

namespace gpeio::io {

namespace {

using detail::StreamChoice;

class Aedat4Source final : public detail::RecordingSource {
 public:
  Aedat4Source(const std::string& path, const DatasetOpenOptions& o) : RecordingSource(path) {
    const Aedat4Reader header(path);
    streams_ = header.streams();
    // A stream is chosen by id or by its output name; choices are resolved to ids.
    DatasetOpenOptions ids = o;
    std::vector<std::string> all;
    for (const Aedat4Stream& s : streams_) {
      all.push_back(std::to_string(s.id));
      for (auto& [key, value] : ids.topics)
        if (value == s.name) value = std::to_string(s.id);
    }
    auto choose = [&](const char* key, const char* type) {
      std::vector<std::string> cands;
      for (const Aedat4Stream& s : streams_)
        if (s.type == type) cands.push_back(std::to_string(s.id));
      return detail::chooseStream(path, ids, key, cands, all);
    };
    events_ = choose("events", "EVTS");
    imu_ = choose("imu", "IMUS");
    frames_ = choose("frames", "FRME");
  }

  std::string format() const override { return formatName(FileFormat::Aedat4); }
  bool has(DatasetStream s) const override {
    const StreamChoice* c = choice(s);
    return c && c->present();
  }
  std::string where(DatasetStream s) const override {
    const StreamChoice* c = choice(s);
    if (!c || c->name.empty()) return path() + " (no " + datasetStreamName(s) + " stream)";
    for (const Aedat4Stream& st : streams_)
      if (std::to_string(st.id) == c->name)
        return path() + " stream " + c->name + " (" + st.name + ", " + st.type + ")";
    return path() + " stream " + c->name;
  }
  DatasetCalibration calibration() const override { return {}; }

 protected:
  std::unique_ptr<detail::RecordReader> openReader(DatasetStream s) const override {
    const StreamChoice* c = choice(s);
    if (!c || !c->present()) throw std::runtime_error(where(s) + ": not in the recording");
    if (!c->ambiguous.empty()) throw std::runtime_error(c->ambiguous);
    Aedat4ReaderConfig cfg;
    cfg.stream_id = std::stoi(c->name);
    return std::make_unique<detail::RecordReaderOf<Aedat4Reader>>(path(), cfg);
  }

 private:
  const StreamChoice* choice(DatasetStream s) const {
    switch (s) {
      case DatasetStream::Events: return &events_;
      case DatasetStream::Imu: return &imu_;
      case DatasetStream::Frames: return &frames_;
      default: return nullptr;
    }
  }
  std::vector<Aedat4Stream> streams_;
  StreamChoice events_, imu_, frames_;
};

}  // namespace

std::unique_ptr<DatasetSource> openAedat4Dataset(const std::string& path, const DatasetOpenOptions& o) {
  return std::make_unique<Aedat4Source>(path, o);
}

}  // namespace gpeio::io

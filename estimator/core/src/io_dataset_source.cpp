// See dataset_source.h: the format registry (openDataset), the calibration override and the
// ECD text folder's source, a thin layer over the readers of ecd.h and kalibr.h (their parsing
// is unchanged). The binary containers' sources are in io_source_*.cpp.
#include "gpeio/core/io/dataset_source.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/text.h"

namespace gpeio::io {

namespace fs = std::filesystem;

const char* datasetStreamName(DatasetStream s) {
  switch (s) {
    case DatasetStream::Events: return "events";
    case DatasetStream::Imu: return "IMU";
    case DatasetStream::Frames: return "frames";
    case DatasetStream::GroundTruth: return "ground-truth poses";
    case DatasetStream::GroundTruthStates: return "ground-truth states";
    case DatasetStream::Landmarks: return "landmarks";
  }
  return "unknown";
}

namespace {

class EcdEventStream final : public EventStream {
 public:
  EcdEventStream(const std::string& path, const EventStreamOptions& o)
      : reader_(path, readerConfig(o)) {}
  bool next(std::vector<Event>& batch) override { return reader_.next(batch); }

 private:
  static EventReaderConfig readerConfig(const EventStreamOptions& o) {
    EventReaderConfig rc;
    rc.batch_size = o.batch_size;
    rc.width = o.width;
    rc.height = o.height;
    return rc;
  }
  EventReader reader_;
};

class EcdSource final : public DatasetSource {
 public:
  EcdSource(const std::string& dir, const DatasetOpenOptions& o)
      : path_(dir), folder_(findEcdFolder(dir)), decode_(o.decode_image) {}

  std::string format() const override { return formatName(FileFormat::EcdFolder); }
  const std::string& path() const override { return path_; }
  bool has(DatasetStream s) const override { return !file(s).empty(); }
  std::string where(DatasetStream s) const override {
    const std::string& f = file(s);
    return f.empty() ? (fs::path(folder_.root) / fileName(s)).string() : f;
  }

  std::unique_ptr<EventStream> openEvents(const EventStreamOptions& o) const override {
    return std::make_unique<EcdEventStream>(folder_.events, o);
  }
  std::vector<ImuSample> imu() const override {
    return folder_.imu.empty() ? std::vector<ImuSample>{} : readEcdImu(folder_.imu);
  }
  std::vector<FrameRef> frames() const override {
    std::vector<FrameRef> out;
    if (folder_.images.empty()) return out;
    const fs::path dir = fs::path(folder_.images).parent_path();
    for (const ImageStamp& s : readEcdImages(folder_.images, true))
      out.push_back({s.t_ns, (dir / s.path).string()});
    return out;
  }
  ImageF loadFrame(const FrameRef& f) const override {
    if (!decode_)
      throw std::runtime_error(f.location + ": no image decoder given to openDataset (the "
                               "front-end's readIntensityImage reads frame files)");
    return decode_(f.location);
  }
  std::vector<StampedPose> groundTruthPoses() const override {
    return folder_.groundtruth.empty() ? std::vector<StampedPose>{}
                                       : readEcdGroundTruth(folder_.groundtruth);
  }
  std::vector<GroundTruthState> groundTruthStates() const override {
    return folder_.groundtruth_full.empty() ? std::vector<GroundTruthState>{}
                                            : readGroundTruthFull(folder_.groundtruth_full);
  }
  std::vector<Landmark> landmarks() const override {
    return folder_.landmarks.empty() ? std::vector<Landmark>{} : readLandmarks(folder_.landmarks);
  }
  DatasetCalibration calibration() const override {
    DatasetCalibration c;
    if (const auto cam = loadEcdCamera(folder_)) {
      c.camera_imu = *cam;
      c.has_camera = true;
      c.extrinsics_known = !folder_.camera_yaml.empty();  // calib.txt holds intrinsics only
    }
    if (!folder_.imu_yaml.empty()) {
      c.imu_noise = readKalibrImu(folder_.imu_yaml);
      c.imu_noise_known = true;
    }
    return c;
  }

 private:
  const std::string& file(DatasetStream s) const {
    switch (s) {
      case DatasetStream::Events: return folder_.events;
      case DatasetStream::Imu: return folder_.imu;
      case DatasetStream::Frames: return folder_.images;
      case DatasetStream::GroundTruth: return folder_.groundtruth;
      case DatasetStream::GroundTruthStates: return folder_.groundtruth_full;
      case DatasetStream::Landmarks: return folder_.landmarks;
    }
    return folder_.events;
  }
  static const char* fileName(DatasetStream s) {
    switch (s) {
      case DatasetStream::Events: return "events.txt";
      case DatasetStream::Imu: return "imu.txt";
      case DatasetStream::Frames: return "images.txt";
      case DatasetStream::GroundTruth: return "groundtruth.txt";
      case DatasetStream::GroundTruthStates: return "groundtruth_full.txt";
      case DatasetStream::Landmarks: return "landmarks.txt";
    }
    return "";
  }
  std::string path_;
  EcdFolder folder_;
  ImageDecoder decode_;
};

}  // namespace

std::unique_ptr<DatasetSource> openEcdDataset(const std::string& dir, const DatasetOpenOptions& o) {
  return std::make_unique<EcdSource>(dir, o);
}

const std::vector<std::string>& datasetTopicKeys() {
  static const std::vector<std::string> keys = {"events", "imu", "frames", "camera_info", "groundtruth"};
  return keys;
}

namespace {

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

void checkTopicKey(const std::string& key, const std::string& text) {
  const auto& keys = datasetTopicKeys();
  if (std::find(keys.begin(), keys.end(), key) == keys.end())
    throw std::invalid_argument("topic choice '" + text + "': unknown stream '" + key +
                                "' (allowed: " + joined(keys, ", ") + ")");
}

/// Forwards every stream to the wrapped source; only the calibration is its own.
class CalibratedSource final : public DatasetSource {
 public:
  CalibratedSource(std::shared_ptr<const DatasetSource> s, const DatasetCalibration& c)
      : s_(std::move(s)), calib_(c) {}
  std::string format() const override { return s_->format(); }
  const std::string& path() const override { return s_->path(); }
  bool has(DatasetStream s) const override { return s_->has(s); }
  std::string where(DatasetStream s) const override { return s_->where(s); }
  std::unique_ptr<EventStream> openEvents(const EventStreamOptions& o) const override {
    return s_->openEvents(o);
  }
  std::vector<ImuSample> imu() const override { return s_->imu(); }
  std::vector<FrameRef> frames() const override { return s_->frames(); }
  ImageF loadFrame(const FrameRef& f) const override { return s_->loadFrame(f); }
  std::vector<StampedPose> groundTruthPoses() const override { return s_->groundTruthPoses(); }
  std::vector<GroundTruthState> groundTruthStates() const override { return s_->groundTruthStates(); }
  std::vector<Landmark> landmarks() const override { return s_->landmarks(); }
  DatasetCalibration calibration() const override { return calib_; }

 private:
  std::shared_ptr<const DatasetSource> s_;
  DatasetCalibration calib_;
};

}  // namespace

void addTopicChoice(DatasetOpenOptions& o, const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument("topic choice '" + text + "': expected STREAM=TOPIC, STREAM one of " +
                                joined(datasetTopicKeys(), ", "));
  const std::string key = text.substr(0, eq);
  checkTopicKey(key, text);
  o.topics[key] = text.substr(eq + 1);
}

DatasetCalibration calibrationFromFile(const std::string& path, const DatasetCalibration& base) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error(path + ": no such calibration file");
  DatasetCalibration c = base;
  applyCalibrationFiles(c, "", CalibrationFiles{path, ""});
  return c;
}

std::unique_ptr<DatasetSource> withCalibration(std::shared_ptr<const DatasetSource> source,
                                               const DatasetCalibration& calib) {
  if (!source) throw std::invalid_argument("withCalibration: no dataset source");
  return std::make_unique<CalibratedSource>(std::move(source), calib);
}

std::vector<std::string> knownDatasetFormats() {
  return {std::string(formatName(FileFormat::EcdFolder)) +
              " (a directory with events.txt, imu.txt, images.txt, camera.yaml or calib.txt)",
          std::string(formatName(FileFormat::Aedat4)) + " (a file starting with #!AER-DAT4.0)",
          std::string(formatName(FileFormat::Rosbag)) + " (a file starting with #ROSBAG V2.0)",
          std::string(formatName(FileFormat::MvsecHdf5)) +
              " (an HDF5 file with davis/left/events or davis/left/pose)"};
}

std::unique_ptr<DatasetSource> openDataset(const std::string& path, const DatasetOpenOptions& o) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error(path + ": no such dataset file or folder");
  for (const auto& [key, topic] : o.topics) checkTopicKey(key, key + "=" + topic);
  const FileFormat f = detectFormat(path);
  std::unique_ptr<DatasetSource> s;
  if (f == FileFormat::EcdFolder) s = openEcdDataset(path, o);
  else if (f == FileFormat::Aedat4) s = openAedat4Dataset(path, o);
  else if (f == FileFormat::Rosbag) s = openRosbagDataset(path, o);
  else if (f == FileFormat::MvsecHdf5) s = openMvsecDataset(path, o);
  if (!s) {
    const std::string looks =
        f == FileFormat::Unknown ? "" : std::string(" (detected: ") + formatName(f) + ")";
    throw std::runtime_error(path + looks + ": not a dataset this build reads (known: " +
                             joined(knownDatasetFormats(), "; ") + ")");
  }
  const bool files = !o.calibration.camchain.empty() || !o.calibration.imu.empty();
  if (!files && !o.calibration_sources) return s;
  for (const std::string& f : {o.calibration.camchain, o.calibration.imu})
    if (!f.empty() && !fs::is_regular_file(f, ec)) throw std::runtime_error(f + ": no such calibration file");
  DatasetCalibration c = s->calibration();
  const std::string sources = applyCalibrationFiles(c, path, o.calibration);
  if (o.calibration_sources) *o.calibration_sources = sources;
  if (!files) return s;
  return withCalibration(std::move(s), c);
}

}  // namespace gpeio::io

// See dataset_source.h: the format registry (openDataset) and the ECD text folder's source,
// a thin layer over the readers of ecd.h and kalibr.h (their parsing is unchanged).
#include "gpeio/core/io/dataset_source.h"

#include <filesystem>
#include <stdexcept>

#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/kalibr.h"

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

std::vector<std::string> knownDatasetFormats() {
  return {std::string(formatName(FileFormat::EcdFolder)) +
          " (a directory with events.txt, imu.txt, images.txt, camera.yaml or calib.txt)"};
}

std::unique_ptr<DatasetSource> openDataset(const std::string& path, const DatasetOpenOptions& o) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error(path + ": no such dataset file or folder");
  const FileFormat f = detectFormat(path);
  if (f == FileFormat::EcdFolder) return openEcdDataset(path, o);
  std::string known;
  for (const std::string& k : knownDatasetFormats()) known += (known.empty() ? "" : "; ") + k;
  const std::string looks =
      f == FileFormat::Unknown ? "" : std::string(" (detected: ") + formatName(f) + ")";
  throw std::runtime_error(path + looks + ": not a dataset this build reads (known: " + known +
                           ")");
}

}  // namespace gpeio::io

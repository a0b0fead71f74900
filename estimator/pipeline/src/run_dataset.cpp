// See run_dataset.h.
#include "gpeio/pipeline/run_dataset.h"

#include <stdexcept>

#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/frontend/image_io.h"
#include "gpeio/pipeline/frontend_stream.h"

namespace gpeio::pipeline {

RunDataset loadRunDataset(const std::string& path) {
  io::DatasetOpenOptions o;
  o.decode_image = frontend::readIntensityImage;
  return loadRunDataset(io::openDataset(path, o));
}

RunDataset loadRunDataset(std::shared_ptr<const io::DatasetSource> source) {
  using io::DatasetStream;
  if (!source) throw std::invalid_argument("loadRunDataset: no dataset source");
  const std::string& dir = source->path();
  RunDataset d;
  if (!source->has(DatasetStream::Imu))
    throw std::runtime_error(dir + ": no imu.txt (gpeio run needs the IMU of the recording)");
  d.calib = source->calibration();
  if (!d.calib.has_camera)
    throw std::runtime_error(dir + ": no camera.yaml or calib.txt (camera calibration needed)");
  // An ECD imu.txt is read with its repairs counted (duplicates, swapped pairs); other
  // containers go through the source, which refuses any disorder.
  if (source->format() == io::formatName(io::FileFormat::EcdFolder))
    d.imu = io::readEcdImu(source->where(DatasetStream::Imu), &d.imu_repairs);
  else
    d.imu = source->imu();
  if (d.imu.size() < 100)
    throw std::runtime_error(source->where(DatasetStream::Imu) + ": fewer than 100 IMU samples");
  d.groundtruth = source->groundTruthPoses();
  if (source->has(DatasetStream::GroundTruthStates)) {
    const auto rows = source->groundTruthStates();
    // The first state at least 0.1 s into the IMU (the GP-IMU twin needs IMU before it).
    d.first_gt = groundTruthStateAt(rows, d.imu.front().t_ns + 100'000'000);
  }
  d.source = std::move(source);
  return d;
}

std::optional<NavState> groundTruthStateAt(const std::vector<io::GroundTruthState>& rows,
                                           Timestamp t_ns) {
  for (const auto& r : rows)
    if (r.state.t_ns >= t_ns) return r.state;
  return std::nullopt;
}

backend::BackendConfig backendConfigFor(const RunDataset& data, const std::string& method) {
  backend::BackendConfig cfg;
  cfg.method = backend::methodFromName(method);
  cfg.calib = data.calib.camera_imu;
  cfg.inertial.preintegration.noise = data.calib.imu_noise;
  return cfg;
}

CameraModel frontendCamera(const RunDataset& data, const CameraModel& calibrated) {
  CameraModel cam = calibrated;
  if (cam.width > 0 && cam.height > 0) return cam;
  const auto frames = requireFrames(*data.source);
  const ImageF first = data.source->loadFrame(frames.front());
  cam.width = first.width;
  cam.height = first.height;
  return cam;
}

}  // namespace gpeio::pipeline

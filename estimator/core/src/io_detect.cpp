#include "gpeio/core/io/detect.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "gpeio/core/io/text.h"
#include "gpeio/core/io/tracks.h"

namespace gpeio::io {

namespace fs = std::filesystem;

const char* formatName(FileFormat f) {
  switch (f) {
    case FileFormat::Unknown: return "unknown";
    case FileFormat::EcdFolder: return "ECD folder";
    case FileFormat::EurocFolder: return "EuRoC folder";
    case FileFormat::EcdEvents: return "ECD events.txt";
    case FileFormat::EcdImu: return "ECD imu.txt";
    case FileFormat::EcdGroundTruth: return "ECD groundtruth.txt";
    case FileFormat::EcdImages: return "ECD images.txt";
    case FileFormat::EcdCalib: return "ECD calib.txt";
    case FileFormat::GroundTruthFull: return "gpeio groundtruth_full.txt";
    case FileFormat::Landmarks: return "gpeio landmarks.txt";
    case FileFormat::TumTrajectory: return "TUM trajectory";
    case FileFormat::CsvTrajectory: return "CSV trajectory (ESIM, ns)";
    case FileFormat::EurocImuCsv: return "EuRoC IMU csv";
    case FileFormat::EurocGroundTruthCsv: return "EuRoC ground-truth csv";
    case FileFormat::EurocSensorYaml: return "EuRoC sensor.yaml";
    case FileFormat::Tracks: return "gpeio tracks v1";
    case FileFormat::KalibrCamchain: return "Kalibr camchain yaml";
    case FileFormat::KalibrImu: return "Kalibr IMU yaml";
    case FileFormat::Aedat4: return "AEDAT4 recording";
    case FileFormat::Rosbag: return "ROS1 bag";
    case FileFormat::MvsecHdf5: return "MVSEC HDF5";
  }
  return "unknown";
}

namespace {

std::string head(const std::string& path, std::size_t n) {
  std::ifstream f(path, std::ios::binary);
  std::string s(n, '\0');
  f.read(&s[0], static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(f.gcount()));
  return s;
}

}  // namespace

FileFormat detectFormat(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (!fs::exists(p, ec)) throw std::runtime_error(path + ": does not exist");
  if (fs::is_directory(p, ec)) {
    if (fs::is_regular_file(p / "events.txt", ec)) return FileFormat::EcdFolder;
    const fs::path m = fs::is_directory(p / "mav0", ec) ? p / "mav0" : p;
    if (fs::is_directory(m / "imu0", ec) || fs::is_directory(m / "state_groundtruth_estimate0", ec))
      return FileFormat::EurocFolder;
    return FileFormat::Unknown;
  }
  // Binary recordings by their magic first: their first bytes can look like a text line.
  const std::string magic = head(path, 16);
  if (magic.rfind("#!AER-DAT4.0", 0) == 0) return FileFormat::Aedat4;
  if (magic.rfind("#ROSBAG V2.0", 0) == 0) return FileFormat::Rosbag;
  if (magic.rfind(std::string("\x89HDF\r\n\x1a\n", 8), 0) == 0) return FileFormat::MvsecHdf5;
  const std::string name = p.filename().string();
  const std::string parent = p.parent_path().filename().string();
  if (name == "events.txt") return FileFormat::EcdEvents;
  if (name == "imu.txt") return FileFormat::EcdImu;
  if (name == "groundtruth.txt") return FileFormat::EcdGroundTruth;
  if (name == "images.txt") return FileFormat::EcdImages;
  if (name == "calib.txt") return FileFormat::EcdCalib;
  if (name == "groundtruth_full.txt") return FileFormat::GroundTruthFull;
  if (name == "landmarks.txt") return FileFormat::Landmarks;
  if (name == "data.csv" && parent == "imu0") return FileFormat::EurocImuCsv;
  if (name == "data.csv" && parent == "state_groundtruth_estimate0")
    return FileFormat::EurocGroundTruthCsv;
  if (name == "sensor.yaml") return FileFormat::EurocSensorYaml;

  const std::string text = head(path, 1 << 16);
  const std::string ext = p.extension().string();
  if (ext == ".yaml" || ext == ".yml") {
    if (text.find("cameras:") != std::string::npos || text.find("cam0:") != std::string::npos)
      return FileFormat::KalibrCamchain;
    if (text.find("sensor_type") != std::string::npos) return FileFormat::EurocSensorYaml;
    if (text.find("accelerometer_noise_density") != std::string::npos) return FileFormat::KalibrImu;
    return FileFormat::Unknown;
  }
  LineReader lr = LineReader::fromMemory(text, path);
  std::string_view line;
  bool first = true;
  while (lr.next(line)) {
    if (first && line.rfind(kTracksHeader, 0) == 0) return FileFormat::Tracks;
    first = false;
    if (line.rfind("# t_ns px py pz", 0) == 0) return FileFormat::GroundTruthFull;
    if (line.rfind("# id x y z", 0) == 0) return FileFormat::Landmarks;
    if (isBlankOrComment(line)) continue;
    if (lr.lastLineUnterminated() && text.size() >= (1u << 16)) break;  // cut by head()
    std::string_view f[4];
    const bool comma = line.find(',') != std::string_view::npos;
    const int n = splitFields(line, comma ? ',' : ' ', f, 4);
    if (comma) {
      if (n == 7) return FileFormat::EurocImuCsv;
      if (n == 8) return FileFormat::CsvTrajectory;
      if (n == 17) return FileFormat::EurocGroundTruthCsv;
      return FileFormat::Unknown;
    }
    if (n == 4) return (f[3] == "0" || f[3] == "1") ? FileFormat::EcdEvents : FileFormat::Landmarks;
    if (n == 7) return FileFormat::EcdImu;
    if (n == 8) return FileFormat::TumTrajectory;
    if (n == 20) return FileFormat::GroundTruthFull;
    if (n == 2) return FileFormat::EcdImages;
    return FileFormat::Unknown;
  }
  return FileFormat::Unknown;
}

}  // namespace gpeio::io

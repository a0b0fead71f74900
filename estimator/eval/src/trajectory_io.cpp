// Pose trajectories through gpeio::io; the covariance file format of gpeio::eval.
#include "gpeio/eval/trajectory_io.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/euroc.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/core/io/rosbag.h"
#include "gpeio/core/io/tum.h"

namespace gpeio::eval {
namespace {

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string> splitTokens(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      if (!cur.empty()) out.push_back(cur), cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool isCommentOrBlank(const std::string& line) {
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == '\r') continue;
    return c == '#';
  }
  return true;
}

double parseDouble(const std::string& tok, const std::string& path, std::size_t line) {
  const char* b = tok.c_str();
  char* e = nullptr;
  const double v = std::strtod(b, &e);
  if (e == b || *e != '\0' || !std::isfinite(v))
    fail(path, line, "not a finite number: '" + tok + "'");
  return v;
}

Timestamp parseIntNs(const std::string& tok, const std::string& path, std::size_t line) {
  const char* b = tok.c_str();
  char* e = nullptr;
  errno = 0;
  const long long v = std::strtoll(b, &e, 10);
  if (e == b || *e != '\0' || errno == ERANGE)
    fail(path, line, "not an integer nanosecond timestamp: '" + tok + "'");
  return static_cast<Timestamp>(v);
}

}  // namespace

std::pair<std::string, std::string> bagPathAndTopic(const std::string& path) {
  // "run.bag:/optitrack/davis": a ':' after ".bag" starts the topic (a path itself may hold ':').
  const auto at = path.rfind(".bag:");
  if (at == std::string::npos) return {path, ""};
  return {path.substr(0, at + 4), path.substr(at + 5)};
}

PoseFrame parsePoseFrame(const std::string& name, const std::string& what) {
  if (name == "body") return PoseFrame::Body;
  if (name == "camera") return PoseFrame::Camera;
  throw std::runtime_error(what + " must be body or camera, got '" + name + "'");
}

const char* toString(PoseFrame f) { return f == PoseFrame::Body ? "body" : "camera"; }

std::vector<StampedPose> changePoseFrame(const std::vector<StampedPose>& poses, const SE3d& T_x_y) {
  std::vector<StampedPose> out;
  out.reserve(poses.size());
  for (const StampedPose& p : poses) out.push_back({p.t_ns, p.T_w_b * T_x_y});
  return out;
}

std::vector<StampedCovariance> changeCovarianceFrame(const std::vector<StampedCovariance>& covs,
                                                     const SE3d& T_x_y) {
  // T_w_x Exp(xi) T_x_y = T_w_y Exp(Ad(T_x_y^-1) xi).
  const Mat6 A = T_x_y.inverse().Adj();
  std::vector<StampedCovariance> out;
  out.reserve(covs.size());
  for (const StampedCovariance& c : covs) out.push_back({c.t_ns, A * c.P * A.transpose()});
  return out;
}

PoseFileFormat parsePoseFileFormat(const std::string& name) {
  if (name == "auto") return PoseFileFormat::Auto;
  if (name == "tum") return PoseFileFormat::Tum;
  if (name == "csv") return PoseFileFormat::Csv;
  if (name == "euroc") return PoseFileFormat::Euroc;
  if (name == "full") return PoseFileFormat::GroundTruthFull;
  if (name == "bag") return PoseFileFormat::Bag;
  throw std::runtime_error("unknown pose file format '" + name + "' (auto|tum|csv|euroc|full|bag)");
}

const char* toString(PoseFileFormat f) {
  switch (f) {
    case PoseFileFormat::Auto: return "auto";
    case PoseFileFormat::Tum: return "tum";
    case PoseFileFormat::Csv: return "csv";
    case PoseFileFormat::Euroc: return "euroc";
    case PoseFileFormat::GroundTruthFull: return "full";
    case PoseFileFormat::Bag: return "bag";
  }
  return "?";
}

PoseFileFormat detectPoseFileFormat(const std::string& path_or_topic) {
  const std::string path = bagPathAndTopic(path_or_topic).first;
  const io::FileFormat f = io::detectFormat(path);
  switch (f) {
    case io::FileFormat::TumTrajectory:
    case io::FileFormat::EcdGroundTruth: return PoseFileFormat::Tum;
    case io::FileFormat::CsvTrajectory: return PoseFileFormat::Csv;
    case io::FileFormat::EurocGroundTruthCsv: return PoseFileFormat::Euroc;
    case io::FileFormat::GroundTruthFull: return PoseFileFormat::GroundTruthFull;
    case io::FileFormat::Rosbag: return PoseFileFormat::Bag;
    default: break;
  }
  throw std::runtime_error(path + ": not a pose trajectory (detected: " + io::formatName(f) +
                           "); pass the format explicitly (tum|csv|euroc|full)");
}

std::vector<StampedPose> readPoseFile(const std::string& path, PoseFileFormat format) {
  if (format == PoseFileFormat::Auto) format = detectPoseFileFormat(path);
  std::vector<StampedPose> out;
  switch (format) {
    case PoseFileFormat::Bag: {
      const auto [bag, topic] = bagPathAndTopic(path);
      io::RosbagReaderConfig cfg;
      cfg.topic = topic;
      io::RosbagReader reader(bag, cfg);
      std::vector<StampedPose> batch;
      while (reader.nextPoses(batch, 1 << 14)) out.insert(out.end(), batch.begin(), batch.end());
      break;
    }
    case PoseFileFormat::Tum: out = io::readTum(path); break;
    case PoseFileFormat::Csv: out = io::readCsvTrajectory(path); break;
    case PoseFileFormat::Euroc:
      for (const NavState& s : io::readEurocGroundTruth(path)) out.push_back({s.t_ns, s.T_w_b});
      break;
    case PoseFileFormat::GroundTruthFull:
      for (const auto& r : io::readGroundTruthFull(path)) out.push_back({r.state.t_ns, r.state.T_w_b});
      break;
    case PoseFileFormat::Auto: break;
  }
  if (out.empty()) throw std::runtime_error(path + ": no poses in file");
  return out;
}

GroundTruthTrajectory readGroundTruthFile(const std::string& path, PoseFileFormat format) {
  if (format == PoseFileFormat::Auto) format = detectPoseFileFormat(path);
  GroundTruthTrajectory out;
  if (format != PoseFileFormat::GroundTruthFull) {
    out.poses = readPoseFile(path, format);
    return out;
  }
  for (const auto& r : io::readGroundTruthFull(path)) {
    out.poses.push_back({r.state.t_ns, r.state.T_w_b});
    out.rates.push_back({r.state.v_w, r.omega_b});
  }
  if (out.poses.empty()) throw std::runtime_error(path + ": no poses in file");
  return out;
}

std::vector<StampedCovariance> readCovarianceFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::vector<StampedCovariance> out;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (isCommentOrBlank(line)) continue;
    const auto tok = splitTokens(line);
    if (tok.size() != 22)
      fail(path, line_no, "expected 22 columns (t_ns + 21 upper-triangular entries), got " +
                              std::to_string(tok.size()));
    StampedCovariance c;
    c.t_ns = parseIntNs(tok[0], path, line_no);
    int k = 1;
    for (int r = 0; r < 6; ++r) {
      for (int col = r; col < 6; ++col) {
        const double v = parseDouble(tok[k++], path, line_no);
        c.P(r, col) = v;
        c.P(col, r) = v;
      }
      if (!(c.P(r, r) > 0.0))
        fail(path, line_no, "diagonal entry P(" + std::to_string(r) + "," + std::to_string(r) +
                                ") must be > 0");
    }
    if (!out.empty() && c.t_ns <= out.back().t_ns)
      fail(path, line_no, "timestamp " + std::to_string(c.t_ns) + " ns not after previous");
    out.push_back(c);
  }
  if (out.empty()) throw std::runtime_error(path + ": no covariance lines in file");
  return out;
}

void writeCovarianceFile(const std::string& path, const std::vector<StampedCovariance>& covs,
                         bool overwrite) {
  if (!overwrite && std::filesystem::exists(path))
    throw std::runtime_error(path + ": exists (refusing to overwrite)");
  io::OutputFile file(path);
  std::ostream& out = file.stream();
  out << "# gpeio pose covariance v1\n"
      << "# t_ns, then the upper triangle (row by row) of the 6x6 covariance of xi = [rho; phi],"
         " T_true = T_est * Exp(xi)\n"
      << std::setprecision(17);
  for (const auto& c : covs) {
    out << c.t_ns;
    for (int r = 0; r < 6; ++r)
      for (int col = r; col < 6; ++col) out << ' ' << c.P(r, col);
    out << '\n';
  }
  file.commit();
}

}  // namespace gpeio::eval

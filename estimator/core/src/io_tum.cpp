// TUM and ESIM-CSV trajectory files; feature-track files.
#include <algorithm>
#include <limits>

#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/core/io/tum.h"
#include "io_util.h"

namespace gpeio::io {

using namespace detail;

std::vector<StampedPose> readTum(LineReader& lr) { return readEcdGroundTruth(lr); }
std::vector<StampedPose> readTum(const std::string& path) { return readEcdGroundTruth(path); }

void writeTum(const std::string& path, const std::vector<StampedPose>& poses, bool overwrite) {
  TextOut o(path, overwrite);
  o.str("# timestamp tx ty tz qx qy qz qw\n");
  for (const StampedPose& s : poses)
    o.sec(s.t_ns).vec(s.T_w_b.translation()).vec(s.T_w_b.quat().coeffs()).ch('\n');
  o.close();
}

std::vector<StampedPose> readCsvTrajectory(LineReader& lr) {
  std::vector<StampedPose> out;
  Timestamp last = 0;
  forEachRecord(lr, [&](std::string_view line) {
    std::string_view f[8];
    requireFields(lr, line, ',', f, 8, "timestamp_ns, x, y, z, qx, qy, qz, qw");
    StampedPose s;
    s.t_ns = fieldInt(lr, f[0], "timestamp (integer ns)");
    const Vec3 p(fieldDouble(lr, f[1], "x"), fieldDouble(lr, f[2], "y"), fieldDouble(lr, f[3], "z"));
    checkBounded(lr, p, kMaxAbsPosition, "position", "m");
    s.T_w_b = SE3d(fieldQuat(lr, fieldDouble(lr, f[4], "qx"), fieldDouble(lr, f[5], "qy"),
                             fieldDouble(lr, f[6], "qz"), fieldDouble(lr, f[7], "qw")),
                   p);
    checkTimeOrder(lr, s.t_ns, &last, true, out.empty());
    out.push_back(s);
  });
  return out;
}

std::vector<StampedPose> readCsvTrajectory(const std::string& path) {
  LineReader lr(path);
  return readCsvTrajectory(lr);
}

void writeCsvTrajectory(const std::string& path, const std::vector<StampedPose>& poses,
                        bool overwrite) {
  TextOut o(path, overwrite);
  o.str("# timestamp, x, y, z, qx, qy, qz, qw\n");
  for (const StampedPose& s : poses)
    o.integer(s.t_ns).vec(s.T_w_b.translation(), ',').vec(s.T_w_b.quat().coeffs(), ',').ch('\n');
  o.close();
}

std::vector<StampedPose> readTrajectory(const std::string& path) {
  bool csv = false;
  {
    LineReader lr(path);
    std::string_view line;
    while (lr.next(line)) {
      if (isBlankOrComment(line)) continue;
      csv = line.find(',') != std::string_view::npos;
      break;
    }
  }
  return csv ? readCsvTrajectory(path) : readTum(path);
}

// ------------------------------------------------------------------------------ tracks

namespace {

constexpr std::string_view kErrorModelPrefix = "# error model:";

bool validErrorModel(const TrackErrorModel& m) {
  return m.sigma_px > 0 && m.sigma_px < 1e3 && m.corr_share >= 0 && m.corr_share < 1 &&
         m.corr_time_s > 0 && m.corr_time_s <= 1e3;
}

/// Parses `# error model: sigma_px S corr_share C corr_time_s T` (lr names the line).
TrackErrorModel parseErrorModel(const LineReader& lr, std::string_view line) {
  line.remove_prefix(kErrorModelPrefix.size());
  std::string_view f[6];
  while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
  requireFields(lr, line, ' ', f, 6, "sigma_px S corr_share C corr_time_s T");
  if (f[0] != "sigma_px" || f[2] != "corr_share" || f[4] != "corr_time_s")
    lr.fail("error model must read 'sigma_px S corr_share C corr_time_s T'");
  TrackErrorModel m;
  m.sigma_px = fieldDouble(lr, f[1], "sigma_px");
  m.corr_share = fieldDouble(lr, f[3], "corr_share");
  m.corr_time_s = fieldDouble(lr, f[5], "corr_time_s");
  if (!validErrorModel(m))
    lr.fail("error model out of range (sigma_px in (0, 1000), corr_share in [0, 1), "
            "corr_time_s in (0, 1000])");
  return m;
}

}  // namespace

std::string formatTrackErrorModel(const TrackErrorModel& m) {
  if (!validErrorModel(m))
    throw std::invalid_argument("track error model out of range: sigma_px " +
                                formatDouble(m.sigma_px) + ", corr_share " +
                                formatDouble(m.corr_share) + ", corr_time_s " +
                                formatDouble(m.corr_time_s));
  return std::string(kErrorModelPrefix) + " sigma_px " + formatDouble(m.sigma_px) +
         " corr_share " + formatDouble(m.corr_share) + " corr_time_s " +
         formatDouble(m.corr_time_s);
}

void writeTracks(const std::string& path, const std::vector<FeatureObservation>& obs, bool overwrite,
                 const TrackErrorModel* model) {
  std::vector<std::size_t> order(obs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return obs[a].t_ns < obs[b].t_ns; });
  for (const FeatureObservation& o : obs) {
    if (o.feature_id < 0)
      throw std::invalid_argument(path + ": feature_id " + std::to_string(o.feature_id) + " < 0");
    if (!o.pixel.allFinite()) throw std::invalid_argument(path + ": non-finite pixel");
  }
  TextOut out(path, overwrite);
  out.str(kTracksHeader).str("\n# t_ns feature_id u v  (u v distorted pixels)\n");
  if (model) out.str(formatTrackErrorModel(*model)).ch('\n');
  for (std::size_t i : order) {
    const FeatureObservation& o = obs[i];
    out.integer(o.t_ns).ch(' ').integer(o.feature_id).vec(o.pixel).ch('\n');
  }
  out.close();
}

TrackReader::TrackReader(const std::string& path, const CameraModel* camera)
    : TrackReader(LineReader(path), camera) {}

TrackReader::TrackReader(LineReader lines, const CameraModel* camera)
    : lines_(std::move(lines)), camera_(camera) {
  if (camera_) requireInImage(camera_->width, camera_->height);
}

void TrackReader::requireInImage(int width, int height) {
  width_ = width;
  height_ = height;
}

void TrackReader::readHeader() {
  header_done_ = true;
  std::string_view line;
  if (!lines_.next(line)) throw ParseError(lines_.name(), 1, "empty file (expected '# gpeio tracks v1')");
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
  if (line != kTracksHeader)
    lines_.fail("first line must be '" + std::string(kTracksHeader) + "' (not a gpeio tracks v1 file)");
}

bool TrackReader::next(FeatureObservation& obs) {
  if (!header_done_) readHeader();
  std::string_view line;
  while (lines_.next(line)) {
    if (isBlankOrComment(line)) {
      if (!any_ && line.rfind(kErrorModelPrefix, 0) == 0) error_model_ = parseErrorModel(lines_, line);
      continue;
    }
    std::string_view f[4];
    requireFields(lines_, line, ' ', f, 4, "t_ns feature_id u v");
    FeatureObservation o;
    o.t_ns = fieldInt(lines_, f[0], "t_ns");
    o.feature_id = fieldInt(lines_, f[1], "feature_id");
    if (o.feature_id < 0) lines_.fail("feature_id must be >= 0");
    o.pixel = Eigen::Vector2d(fieldDouble(lines_, f[2], "u"), fieldDouble(lines_, f[3], "v"));
    if (width_ > 0 && height_ > 0 &&
        !(o.pixel.x() >= -0.5 && o.pixel.x() < width_ - 0.5 && o.pixel.y() >= -0.5 &&
          o.pixel.y() < height_ - 0.5))
      lines_.fail("pixel (" + formatDouble(o.pixel.x()) + ", " + formatDouble(o.pixel.y()) +
                  ") outside the " + std::to_string(width_) + "x" + std::to_string(height_) +
                  " image (u must be in [-0.5, " + formatDouble(width_ - 0.5) + "), v in [-0.5, " +
                  formatDouble(height_ - 0.5) + "))");
    checkTimeOrder(lines_, o.t_ns, &last_t_, false, !any_);
    any_ = true;
    if (camera_) {
      try {
        o.normalized = camera_->undistortToNormalized(o.pixel);
      } catch (const std::runtime_error& e) {
        lines_.fail(e.what());
      }
    } else {
      o.normalized.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    obs = o;
    return true;
  }
  return false;
}

std::vector<FeatureObservation> readTracks(const std::string& path, const CameraModel* camera) {
  TrackReader r(path, camera);
  std::vector<FeatureObservation> out;
  FeatureObservation o;
  while (r.next(o)) out.push_back(o);
  return out;
}

}  // namespace gpeio::io

namespace gpeio::io {

std::optional<TrackErrorModel> readTrackErrorModel(const std::string& path) {
  LineReader lines(path);
  std::string_view line;
  if (!lines.next(line)) return std::nullopt;
  while (lines.next(line) && isBlankOrComment(line))
    if (line.rfind(kErrorModelPrefix, 0) == 0) return parseErrorModel(lines, line);
  return std::nullopt;
}

}  // namespace gpeio::io

// Feature-track text file (format: README.md, "Feature-track files"), namespace gpeio::io:
//   line 1: `# gpeio tracks v1`; then optional '#' comment lines (and blank lines);
//   then one observation per line `t_ns feature_id u v` (t_ns integer ns, feature_id
//   integer >= 0, u v distorted pixel coordinates, finite decimals), t_ns non-decreasing.
//   A pixel is a measurement on the sensor, so when the image size is known (a sized camera,
//   or requireInImage) an observation outside it is an error, not a point to drop:
//   -0.5 <= u < width - 0.5 and -0.5 <= v < height - 0.5 (CameraModel::inImage).
// Errors (missing/other header, bad columns, decreasing time, ...) throw ParseError
// "<file>:<line>: <what>".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/core/io/text.h"
#include "gpeio/core/types.h"

namespace gpeio::io {

constexpr const char* kTracksHeader = "# gpeio tracks v1";

/// What the source of a track file declares about its pixel errors, in an optional header line
/// `# error model: sigma_px S corr_share C corr_time_s T` (before the first observation): per
/// axis a standard deviation S, and a correlation C exp(-dt / T) between two observations of
/// one track dt apart (C = 0: independent). The back-end's observation model
/// (BackendConfig::pixel_sigma, obs_corr_share, obs_corr_time_s) follows it unless set.
struct TrackErrorModel {
  double sigma_px = 0.5;     ///< px per axis
  double corr_share = 0;     ///< in [0, 1)
  double corr_time_s = 0.2;  ///< s, > 0
};
/// The header line for m, without the newline; throws std::invalid_argument when m is invalid.
std::string formatTrackErrorModel(const TrackErrorModel& m);

/// Writes the observations sorted by t_ns (stable: equal times keep their order; the input
/// need not be sorted). Throws std::invalid_argument on a negative id or non-finite pixel.
/// u v are written as shortest round-trip decimals, so reading gives the same doubles.
void writeTracks(const std::string& path, const std::vector<FeatureObservation>& obs,
                 bool overwrite = false, const TrackErrorModel* model = nullptr);

/// Streaming reader. With a camera, `normalized` is filled by camera->undistortToNormalized
/// (the camera must outlive the reader); without one it is set to NaN.
class TrackReader {
 public:
  explicit TrackReader(const std::string& path, const CameraModel* camera = nullptr);
  explicit TrackReader(LineReader lines, const CameraModel* camera = nullptr);
  bool next(FeatureObservation& obs);
  const std::string& name() const { return lines_.name(); }
  /// Refuse pixels outside a width x height image (also set from a camera with a size).
  void requireInImage(int width, int height);
  /// The header's error model once the first observation was read (or the file ended);
  /// empty when the file declares none.
  const std::optional<TrackErrorModel>& errorModel() const { return error_model_; }

 private:
  void readHeader();
  LineReader lines_;
  const CameraModel* camera_;
  int width_ = 0, height_ = 0;  ///< image bounds checked when both > 0
  Timestamp last_t_ = 0;
  bool any_ = false;
  bool header_done_ = false;
  std::optional<TrackErrorModel> error_model_;
};

/// The error model a track file declares in its header (empty when none); reads only the
/// header. Throws ParseError naming the file and line on a malformed error-model line.
std::optional<TrackErrorModel> readTrackErrorModel(const std::string& path);

/// All observations of a track file.
std::vector<FeatureObservation> readTracks(const std::string& path,
                                           const CameraModel* camera = nullptr);

}  // namespace gpeio::io

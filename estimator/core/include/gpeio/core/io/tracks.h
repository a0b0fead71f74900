// Feature-track text file (shared_specs item 2), namespace gpeio::io:
//   line 1: `# gpeio tracks v1`; then optional '#' comment lines (and blank lines);
//   then one observation per line `t_ns feature_id u v` (t_ns integer ns, feature_id
//   integer >= 0, u v distorted pixel coordinates, finite decimals), t_ns non-decreasing.
//   A pixel is a measurement on the sensor, so when the image size is known (a sized camera,
//   or requireInImage) an observation outside it is an error, not a point to drop:
//   -0.5 <= u < width - 0.5 and -0.5 <= v < height - 0.5 (CameraModel::inImage).
// Errors (missing/other header, bad columns, decreasing time, ...) throw ParseError
// "<file>:<line>: <what>".
#pragma once

#include <string>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/core/io/text.h"
#include "gpeio/core/types.h"

namespace gpeio::io {

constexpr const char* kTracksHeader = "# gpeio tracks v1";

/// Writes the observations sorted by t_ns (stable: equal times keep their order; the input
/// need not be sorted). Throws std::invalid_argument on a negative id or non-finite pixel.
/// u v are written as shortest round-trip decimals, so reading gives the same doubles.
void writeTracks(const std::string& path, const std::vector<FeatureObservation>& obs,
                 bool overwrite = false);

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

 private:
  void readHeader();
  LineReader lines_;
  const CameraModel* camera_;
  int width_ = 0, height_ = 0;  ///< image bounds checked when both > 0
  Timestamp last_t_ = 0;
  bool any_ = false;
  bool header_done_ = false;
};

/// All observations of a track file.
std::vector<FeatureObservation> readTracks(const std::string& path,
                                           const CameraModel* camera = nullptr);

}  // namespace gpeio::io

// Frame reading and track visualisation for the front-end tools (OpenCV stays private).
// These are explicit reader/writer APIs: the library writes only when a tool calls them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "gpeio/core/image.h"

namespace gpeio::frontend {

/// Reads an image file (PNG/JPEG/..., gray or colour, 8 or 16 bit) as gray intensity in
/// [0, 1] (8 bit: /255, 16 bit: /65535). Throws std::runtime_error naming the file if it is
/// missing or cannot be decoded.
ImageF readIntensityImage(const std::string& path);

/// One track tail to draw: points oldest first.
struct VizTrack {
  std::int64_t id = 0;
  std::vector<Eigen::Vector2d> tail;
};

/// Writes `frame` (gray, [0, 1]) as a colour PNG with each tail drawn as a polyline and its
/// newest point as a small circle (colour from the id), scaled up by `scale`. Refuses to
/// replace an existing file unless overwrite; throws std::runtime_error on failure.
void writeTrackOverlayPng(const std::string& path, const ImageF& frame,
                          const std::vector<VizTrack>& tracks, int scale = 2,
                          bool overwrite = false);

}  // namespace gpeio::frontend

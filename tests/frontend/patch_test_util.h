// Shared by the patch-cost tests: the patch geometry and a textured test frame.
#pragma once

#include <cstdint>

#include "gpeio/core/image.h"
#include "gpeio/frontend/synthetic_events.h"

namespace gpeio::frontend::test_util {

constexpr int kHalf = 12;
constexpr int kP = 2 * kHalf + 1;

/// A w x h frame of the synthetic texture (seeded), sampled off the pixel grid.
inline ImageF textureFrame(int w, int h, std::uint64_t seed) {
  SyntheticTexture::Config tc;
  tc.seed = seed;
  SyntheticTexture tex(tc);
  ImageF img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = tex.sample(x + 0.3, y + 0.7);
  return img;
}

}  // namespace gpeio::frontend::test_util

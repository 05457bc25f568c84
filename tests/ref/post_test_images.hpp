#pragma once
// Input images for the post-processing tests of both paths (tests/ref/fxaa_test.cpp,
// tests/parity/post_parity_test.cpp). Values are linear; the post pass encodes them to sRGB.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "core/image.hpp"

namespace moire::test {

// Left of column `edgeX` black, the rest white: one hard vertical edge.
inline ImageF verticalEdgeImage(int w, int h, int edgeX) {
  ImageF img(w, h, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  for (int y = 0; y < h; ++y)
    for (int x = edgeX; x < w; ++x) img.set(x, y, glm::vec4(1.0f));
  return img;
}

// A checkerboard of two colours given sRGB-encoded (so their luma difference is known exactly).
inline ImageF checkerImage(int w, int h, float encodedA, float encodedB) {
  const float a = srgbToLinear(encodedA), b = srgbToLinear(encodedB);
  ImageF img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = ((x + y) & 1) ? a : b;
      img.set(x, y, glm::vec4(v, v, v, 1.0f));
    }
  return img;
}

// White below the line y = y0 + slope * x (pixel centres), black above: an aliased edge.
inline ImageF slopeImage(int w, int h, float y0, float slope) {
  ImageF img(w, h, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (static_cast<float>(y) + 0.5f > y0 + slope * (static_cast<float>(x) + 0.5f))
        img.set(x, y, glm::vec4(1.0f));
  return img;
}

// Random axis-aligned and diagonal shapes of random colours over noise: hard edges of every
// contrast, plus low-contrast regions. Deterministic for a seed.
inline ImageF randomShapesImage(int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ImageF img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float n = 0.4f + 0.05f * u(rng);
      img.set(x, y, glm::vec4(n, n, n, 1.0f));
    }
  for (int k = 0; k < 24; ++k) {
    const glm::vec4 c(u(rng), u(rng), u(rng), 1.0f);
    const float cx = u(rng) * static_cast<float>(w), cy = u(rng) * static_cast<float>(h);
    const float r = 3.0f + u(rng) * static_cast<float>(std::min(w, h)) * 0.25f;
    const float sx = u(rng) * 2.0f - 1.0f, sy = u(rng) * 2.0f - 1.0f;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float dx = static_cast<float>(x) + 0.5f - cx, dy = static_cast<float>(y) + 0.5f - cy;
        // Alternate rectangles and tilted half-plane wedges (diagonal staircases).
        const bool in = (k % 2 == 0) ? (std::abs(dx) < r && std::abs(dy) < 0.6f * r)
                                     : (dx * sx + dy * sy > 0.0f && dx * dx + dy * dy < r * r);
        if (in) img.set(x, y, c);
      }
  }
  return img;
}

}  // namespace moire::test

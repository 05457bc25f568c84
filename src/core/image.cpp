#include "core/image.hpp"

#include <cmath>

namespace moire {

ImageF::ImageF(int w, int h, glm::vec4 fill)
    : width(w), height(h), pixels(static_cast<size_t>(w) * static_cast<size_t>(h) * 4) {
  for (size_t i = 0; i < pixels.size(); i += 4) {
    pixels[i + 0] = fill.r;
    pixels[i + 1] = fill.g;
    pixels[i + 2] = fill.b;
    pixels[i + 3] = fill.a;
  }
}

glm::vec4 ImageF::at(int x, int y) const {
  const size_t i =
      (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4;
  return {pixels[i], pixels[i + 1], pixels[i + 2], pixels[i + 3]};
}

void ImageF::set(int x, int y, glm::vec4 v) {
  const size_t i =
      (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4;
  pixels[i] = v.r;
  pixels[i + 1] = v.g;
  pixels[i + 2] = v.b;
  pixels[i + 3] = v.a;
}

const char* toString(PixelFormat f) {
  switch (f) {
    case PixelFormat::RGBA8_UNORM:
      return "RGBA8_UNORM";
    case PixelFormat::RGBA8_SRGB:
      return "RGBA8_SRGB";
    case PixelFormat::RGBA32_SFLOAT:
      return "RGBA32_SFLOAT";
  }
  return "?";
}

int bytesPerPixel(PixelFormat f) {
  return f == PixelFormat::RGBA32_SFLOAT ? 16 : 4;
}

float srgbToLinear(float s) {
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float l) {
  if (!(l > 0.0f)) return 0.0f;  // also maps NaN to 0
  if (l >= 1.0f) return 1.0f;
  return l <= 0.0031308f ? l * 12.92f : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f;
}

}  // namespace moire

#pragma once
// Images: the float RGBA render target both renderers return, and the 8-bit texture images that
// scenes carry.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

namespace moire {

// Linear float RGBA, row-major, row 0 at the top (framebuffer orientation, as Vulkan writes it).
struct ImageF {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;  // width * height * 4

  ImageF() = default;
  ImageF(int w, int h, glm::vec4 fill = glm::vec4(0.0f));
  glm::vec4 at(int x, int y) const;
  void set(int x, int y, glm::vec4 v);
  bool empty() const { return width == 0 || height == 0; }
};

// Texel formats a texture image can have. The colour space is part of the format, as in Vulkan:
// an sRGB texture is decoded to linear before filtering (Vulkan spec, "Texel Input Operations").
enum class PixelFormat { RGBA8_UNORM, RGBA8_SRGB, RGBA32_SFLOAT };

const char* toString(PixelFormat f);
int bytesPerPixel(PixelFormat f);

// A decoded texture image: always four channels, tightly packed, row 0 at the top.
struct Image {
  std::string name;  // source file or glTF image name, for messages
  int width = 0;
  int height = 0;
  PixelFormat format = PixelFormat::RGBA8_UNORM;
  std::vector<uint8_t> data;
};

// The exact sRGB transfer functions (IEC 61966-2-1, as in the Khronos Data Format spec, 13.3).
float srgbToLinear(float s);
float linearToSrgb(float l);

}  // namespace moire

#pragma once
// Pixels as a decoder hands them over (all channels of the file, its own sample type), before
// image_io expands them to RGBA8 or linear float RGBA.
#include <cstdint>
#include <string>
#include <vector>

namespace moire {

struct DecodedPixels {
  enum class Base { U8, U16, F32 };
  int width = 0, height = 0, channels = 0;
  Base base = Base::U8;
  // Integer samples hold sRGB-encoded colour by convention (PNG, JPEG); float files linear.
  bool encoded = true;
  std::vector<uint8_t> u8;
  std::vector<uint16_t> u16;
  std::vector<float> f32;
};

// Refuses, before a byte is allocated, a header whose size is over the load limits: each side
// within --max-image-size, width x height x channels floats within --max-asset-memory (a
// 40-byte PNG may claim 65536 x 65536, 16 GiB as RGBA8), and an image without pixels. Throws
// InputError naming `name`.
void checkDecodeSize(int width, int height, int channels, const std::string& name);

}  // namespace moire

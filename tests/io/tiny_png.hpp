#pragma once
// A minimal PNG encoder for test inputs (uncompressed "stored" deflate blocks, filter 0), written
// from the PNG spec (ISO/IEC 15948) so that texture-decoding tests do not depend on the encoder
// under test. Supports colour types 0 (grey), 4 (grey+alpha), 2 (RGB), 6 (RGBA), 8 or 16 bits.
#include <cstdint>
#include <string>
#include <vector>

namespace moire::test {

inline uint32_t pngCrc(const uint8_t* p, size_t n, uint32_t crc = 0xFFFFFFFFu) {
  for (size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc;
}

inline void putBe32(std::vector<uint8_t>& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<uint8_t>(v >> s));
}

inline void pngChunk(std::vector<uint8_t>& out, const char* type,
                     const std::vector<uint8_t>& data) {
  putBe32(out, static_cast<uint32_t>(data.size()));
  std::vector<uint8_t> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  out.insert(out.end(), body.begin(), body.end());
  putBe32(out, pngCrc(body.data(), body.size()) ^ 0xFFFFFFFFu);
}

// `samples`: width * height * channels values, row-major, top row first; each is written with
// `bitDepth` bits (8 or 16, big-endian as PNG requires).
inline std::vector<uint8_t> encodePng(int width, int height, int colorType, int bitDepth,
                                      const std::vector<uint16_t>& samples) {
  const int channels = colorType == 0 ? 1 : colorType == 4 ? 2 : colorType == 2 ? 3 : 4;
  std::vector<uint8_t> raw;  // filter byte 0 + scanline, per row
  size_t i = 0;
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    for (int x = 0; x < width * channels; ++x, ++i) {
      if (bitDepth == 16) raw.push_back(static_cast<uint8_t>(samples[i] >> 8));
      raw.push_back(static_cast<uint8_t>(samples[i] & 0xFF));
    }
  }
  std::vector<uint8_t> z{0x78, 0x01};  // zlib: deflate, 32K window, no dictionary
  for (size_t off = 0; off < raw.size() || off == 0; off += 65535) {
    const size_t n = std::min<size_t>(65535, raw.size() - off);
    z.push_back(off + n >= raw.size() ? 1 : 0);  // BFINAL, BTYPE=00 (stored)
    z.push_back(static_cast<uint8_t>(n));
    z.push_back(static_cast<uint8_t>(n >> 8));
    z.push_back(static_cast<uint8_t>(~n));
    z.push_back(static_cast<uint8_t>(~n >> 8));
    z.insert(z.end(), raw.begin() + static_cast<long>(off),
             raw.begin() + static_cast<long>(off + n));
    if (raw.empty()) break;
  }
  uint32_t a = 1, b = 0;  // Adler-32 of the uncompressed data
  for (uint8_t v : raw) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  putBe32(z, (b << 16) | a);

  std::vector<uint8_t> png{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  putBe32(ihdr, static_cast<uint32_t>(width));
  putBe32(ihdr, static_cast<uint32_t>(height));
  ihdr.insert(ihdr.end(),
              {static_cast<uint8_t>(bitDepth), static_cast<uint8_t>(colorType), 0, 0, 0});
  pngChunk(png, "IHDR", ihdr);
  pngChunk(png, "IDAT", z);
  pngChunk(png, "IEND", {});
  return png;
}

}  // namespace moire::test

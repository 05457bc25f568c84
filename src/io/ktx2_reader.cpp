#include "io/ktx2_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/error.hpp"

namespace moire {

namespace {

// KTX 2.0 spec, section 3.1 "Identifier": «KTX 20»\r\n\x1A\n.
constexpr uint8_t kIdentifier[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32,
                                     0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
// Section 3: the 12-byte identifier, nine uint32 header fields, the index (four uint32, two
// uint64), then the level index of three uint64 per level.
constexpr size_t kHeaderEnd = 12 + 9 * 4;
constexpr size_t kIndexEnd = kHeaderEnd + 4 * 4 + 2 * 8;
constexpr size_t kLevelEntry = 3 * 8;

// Every field is little-endian (section 3: "all multi-byte values are little endian").
class Bytes {
 public:
  Bytes(const std::vector<uint8_t>& b, const std::string& name) : b_(b), name_(name) {}
  uint64_t u(size_t offset, size_t width, const char* field) const {
    if (offset + width > b_.size())
      throw InputError(name_, field, "the file ends at byte " + std::to_string(b_.size()));
    uint64_t v = 0;
    for (size_t i = 0; i < width; ++i) v |= uint64_t(b_[offset + i]) << (8 * i);
    return v;
  }
  uint32_t u32(size_t offset, const char* field) const { return uint32_t(u(offset, 4, field)); }
  uint64_t u64(size_t offset, const char* field) const { return u(offset, 8, field); }
  const uint8_t* at(size_t offset) const { return b_.data() + offset; }
  size_t size() const { return b_.size(); }

 private:
  const std::vector<uint8_t>& b_;
  const std::string& name_;
};

// IEEE 754 binary16 to float (VK_FORMAT_R16G16B16A16_SFLOAT's components).
float halfToFloat(uint16_t h) {
  const int sign = (h >> 15) & 1, exponent = (h >> 10) & 0x1F, mantissa = h & 0x3FF;
  float v;
  if (exponent == 0)
    v = std::ldexp(float(mantissa), -24);  // zero and subnormals
  else if (exponent == 31)
    v = mantissa ? std::nanf("") : INFINITY;
  else
    v = std::ldexp(float(mantissa | 0x400), exponent - 25);
  return sign ? -v : v;
}

// Section 3.11 "Key/Value Data": the KTXorientation value, when present, must be the default
// ("rd": s to the right, t down), the orientation EnvMap's rows have.
void checkOrientation(const Bytes& b, size_t offset, size_t length, const std::string& name) {
  size_t p = offset;
  while (p + 4 <= offset + length) {
    const uint32_t n = b.u32(p, "kvdByteLength");
    const size_t kv = p + 4;
    if (kv + n > offset + length)
      throw InputError(name, "kvdByteLength", "a key/value pair runs past the key/value data");
    const char* s = reinterpret_cast<const char*>(b.at(kv));
    const size_t keyLen = strnlen(s, n);
    if (std::string(s, keyLen) == "KTXorientation" && keyLen + 1 < n) {
      const std::string value(s + keyLen + 1, strnlen(s + keyLen + 1, n - keyLen - 1));
      if (value.rfind("rd", 0) != 0)
        throw InputError(name, "KTXorientation",
                         "'" + value + "' is not the default orientation 'rd' (rows top first)");
    }
    p = kv + ((n + 3u) & ~size_t(3));  // each pair is padded to 4 bytes
  }
}

EnvMap readLevel(const Bytes& b, size_t offset, int size, uint32_t typeSize) {
  EnvMap level;
  level.type = EnvMapType::Cube;
  level.faces.assign(6, ImageF(size, size));
  size_t p = offset;
  for (ImageF& face : level.faces)
    for (size_t i = 0; i < face.pixels.size(); ++i, p += typeSize) {
      if (typeSize == 4) {
        std::memcpy(&face.pixels[i], b.at(p), 4);
      } else {
        uint16_t h;
        std::memcpy(&h, b.at(p), 2);
        face.pixels[i] = halfToFloat(h);
      }
    }
  return level;
}

}  // namespace

Ktx2Cube parseKtx2Cube(const std::vector<uint8_t>& bytes, const std::string& name) {
  const Bytes b(bytes, name);
  if (bytes.size() < kIndexEnd || std::memcmp(bytes.data(), kIdentifier, 12) != 0)
    throw InputError(name, "identifier", "not a KTX 2.0 file");
  Ktx2Cube out;
  out.vkFormat = b.u32(12, "vkFormat");
  const uint32_t typeSize = b.u32(16, "typeSize"), width = b.u32(20, "pixelWidth"),
                 height = b.u32(24, "pixelHeight"), depth = b.u32(28, "pixelDepth"),
                 layers = b.u32(32, "layerCount"), faces = b.u32(36, "faceCount"),
                 levelCount = b.u32(40, "levelCount"), scheme = b.u32(44, "supercompressionScheme");
  if (out.vkFormat != kVkFormatR32G32B32A32Sfloat && out.vkFormat != kVkFormatR16G16B16A16Sfloat)
    throw InputError(name, "vkFormat",
                     std::to_string(out.vkFormat) +
                         " is not VK_FORMAT_R32G32B32A32_SFLOAT (109) or "
                         "VK_FORMAT_R16G16B16A16_SFLOAT (97)");
  const uint32_t wantTypeSize = out.vkFormat == kVkFormatR32G32B32A32Sfloat ? 4 : 2;
  if (typeSize != wantTypeSize)
    throw InputError(name, "typeSize",
                     std::to_string(typeSize) + ", the format's component size is " +
                         std::to_string(wantTypeSize));
  if (scheme != 0)
    throw InputError(name, "supercompressionScheme",
                     std::to_string(scheme) + ": only 0 (none) is read");
  if (faces != 6)
    throw InputError(name, "faceCount", std::to_string(faces) + ": not a cube map (6 faces)");
  if (layers != 0)
    throw InputError(name, "layerCount", std::to_string(layers) + ": cube map arrays are not read");
  if (depth != 0) throw InputError(name, "pixelDepth", std::to_string(depth) + ": must be 0");
  if (width == 0 || width != height || width > (1u << 16))
    throw InputError(name, "pixelWidth",
                     std::to_string(width) + " x " + std::to_string(height) +
                         ": cube faces are square, 1 to 65536 texels");
  // Section 3.1: levelCount 0 means one level is stored (the loader may generate the rest).
  const uint32_t levels = std::max(levelCount, 1u);
  if (levels > 1 + uint32_t(std::floor(std::log2(double(width)))))
    throw InputError(name, "levelCount",
                     std::to_string(levels) + " levels: more than a " + std::to_string(width) +
                         "-wide face has");
  const uint64_t dfdOffset = b.u32(48, "dfdByteOffset"), dfdLength = b.u32(52, "dfdByteLength");
  const uint64_t kvdOffset = b.u32(56, "kvdByteOffset"), kvdLength = b.u32(60, "kvdByteLength");
  if (dfdOffset + dfdLength > bytes.size())
    throw InputError(name, "dfdByteOffset", "the data format descriptor runs past the file");
  if (kvdOffset + kvdLength > bytes.size())
    throw InputError(name, "kvdByteOffset", "the key/value data runs past the file");
  checkOrientation(b, kvdOffset, kvdLength, name);

  const uint64_t texel = 4ull * typeSize;
  // Section 3.9.7: without supercompression each level starts at a multiple of
  // lcm(texel block size, 4), here the texel size (8 or 16).
  for (uint32_t l = 0; l < levels; ++l) {
    const size_t entry = kIndexEnd + l * kLevelEntry;
    const std::string field = "levelIndex[" + std::to_string(l) + "]";
    const uint64_t offset = b.u64(entry, "levelIndex"), length = b.u64(entry + 8, "levelIndex"),
                   uncompressed = b.u64(entry + 16, "levelIndex");
    const int size = std::max(1, int(width >> l));
    const uint64_t want = 6ull * uint64_t(size) * uint64_t(size) * texel;
    if (length != want || uncompressed != want)
      throw InputError(name, field + ".byteLength",
                       std::to_string(length) + " bytes, a level of six " + std::to_string(size) +
                           "^2 faces holds " + std::to_string(want));
    if (offset % texel != 0)
      throw InputError(
          name, field + ".byteOffset",
          std::to_string(offset) + " is not a multiple of the texel size " + std::to_string(texel));
    // Written so that a crafted offset near 2^64 cannot wrap offset + length into the file.
    if (offset < kIndexEnd + levels * kLevelEntry || offset > bytes.size() ||
        length > bytes.size() - offset)
      throw InputError(name, field + ".byteOffset",
                       std::to_string(offset) + " + " + std::to_string(length) +
                           " lies outside the file's data (" + std::to_string(bytes.size()) +
                           " bytes)");
    out.levels.push_back(readLevel(b, size_t(offset), size, typeSize));
  }
  return out;
}

Ktx2Cube readKtx2Cube(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  return parseKtx2Cube(bytes, path);
}

}  // namespace moire

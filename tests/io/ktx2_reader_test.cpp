// The KTX2 cube-map reader (src/io/ktx2_reader): files written here byte by byte from the KTX 2.0
// specification (section 3: identifier, header, index, level index; levels stored smallest first
// as the spec lays them out, found through the level index; faces +X, -X, +Y, -Y, +Z, -Z within a
// level) read back texel for texel, in both float formats; a malformed or unsupported file is
// refused with an InputError naming the file and the header field.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "expect_input_error.hpp"
#include "io/ktx2_reader.hpp"
#include "io_test_util.hpp"

using namespace moire;

namespace {

// A KTX2 file under construction: the header fields the tests change, the levels' bytes.
struct Ktx2Spec {
  uint32_t vkFormat = 109;  // VK_FORMAT_R32G32B32A32_SFLOAT
  uint32_t typeSize = 4;
  uint32_t width = 4, height = 4, depth = 0, layers = 0, faces = 6, levelCount = 3, scheme = 0;
  std::vector<std::vector<uint8_t>> levels;  // level 0 first, six faces each
  std::string kvd;                           // raw key/value data (already padded)
  int64_t lengthDelta = 0;                   // added to level 0's byteLength field
};

void put32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + size_t(i)] = uint8_t(v >> (8 * i));
}
void put64(std::vector<uint8_t>& b, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + size_t(i)] = uint8_t(v >> (8 * i));
}

// KTX 2.0 section 3: 12-byte identifier, 9 uint32 header fields, index (dfd offset/length, kvd
// offset/length as uint32, sgd offset/length as uint64), level index (3 uint64 per level), the
// key/value data, then the levels from the smallest to the largest, each 16-byte aligned.
std::vector<uint8_t> build(const Ktx2Spec& s) {
  const uint8_t id[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
  const size_t n = s.levels.size();
  const size_t kvdAt = 80 + 24 * n;
  std::vector<uint8_t> b(kvdAt + s.kvd.size());
  std::memcpy(b.data(), id, 12);
  const uint32_t header[9] = {s.vkFormat, s.typeSize, s.width,      s.height, s.depth,
                              s.layers,   s.faces,    s.levelCount, s.scheme};
  for (int i = 0; i < 9; ++i) put32(b, 12 + 4 * size_t(i), header[i]);
  put32(b, 56, s.kvd.empty() ? 0 : uint32_t(kvdAt));
  put32(b, 60, uint32_t(s.kvd.size()));
  std::memcpy(b.data() + kvdAt, s.kvd.data(), s.kvd.size());
  for (size_t l = n; l-- > 0;) {
    while (b.size() % 16) b.push_back(0);
    const size_t at = b.size();
    b.insert(b.end(), s.levels[l].begin(), s.levels[l].end());
    const uint64_t len = s.levels[l].size() + uint64_t(l == 0 ? s.lengthDelta : 0);
    put64(b, 80 + 24 * l, at);
    put64(b, 80 + 24 * l + 8, len);
    put64(b, 80 + 24 * l + 16, len);
  }
  return b;
}

// The value written to channel c of texel (x, y) of face f of level l: distinct everywhere, exact
// in float.
float code(int l, int f, int x, int y, int c) {
  return float(1000 * l + 100 * f + 10 * y + x) + 0.25f * float(c);
}

std::vector<uint8_t> floatLevel(int l, int size) {
  std::vector<uint8_t> out;
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        for (int c = 0; c < 4; ++c) {
          const float v = code(l, f, x, y, c);
          uint8_t bytes[4];
          std::memcpy(bytes, &v, 4);
          out.insert(out.end(), bytes, bytes + 4);
        }
  return out;
}

Ktx2Spec floatCube() {
  Ktx2Spec s;
  for (int l = 0; l < 3; ++l) s.levels.push_back(floatLevel(l, 4 >> l));
  return s;
}

std::string writeFile(const test::TempDir& dir, const std::string& name,
                      const std::vector<uint8_t>& bytes) {
  const std::string path = dir.file(name);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return path;
}

// A key/value pair (section 3.11): uint32 length of key + NUL + value, padded to 4 bytes.
std::string keyValue(const std::string& key, const std::string& value) {
  std::string kv = key + '\0' + value + '\0';
  std::string out(4, '\0');
  for (int i = 0; i < 4; ++i) out[size_t(i)] = char(kv.size() >> (8 * i));
  out += kv;
  while (out.size() % 4) out += '\0';
  return out;
}

}  // namespace

TEST(Ktx2Reader, ReadsEveryLevelAndFaceOfAFloatCube) {
  test::TempDir dir;
  Ktx2Spec s = floatCube();
  s.kvd = keyValue("KTXwriter", "moire test") + keyValue("KTXorientation", "rd");
  const Ktx2Cube k = readKtx2Cube(writeFile(dir, "f32.ktx2", build(s)));
  EXPECT_EQ(k.vkFormat, 109u);
  ASSERT_EQ(k.levels.size(), 3u);
  for (int l = 0; l < 3; ++l) {
    const EnvMap& m = k.levels[size_t(l)];
    EXPECT_EQ(m.type, EnvMapType::Cube);
    ASSERT_EQ(m.faces.size(), 6u);
    for (int f = 0; f < 6; ++f) {
      const ImageF& img = m.faces[size_t(f)];
      ASSERT_EQ(img.width, 4 >> l);
      ASSERT_EQ(img.height, 4 >> l);
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
          for (int c = 0; c < 4; ++c)
            ASSERT_EQ(img.at(x, y)[c], code(l, f, x, y, c))
                << "level " << l << " face " << f << " texel " << x << "," << y << " c " << c;
    }
  }
}

TEST(Ktx2Reader, DecodesHalfFloats) {
  test::TempDir dir;
  Ktx2Spec s;
  s.vkFormat = 97;  // VK_FORMAT_R16G16B16A16_SFLOAT
  s.typeSize = 2;
  s.width = s.height = 1;
  s.levelCount = 1;
  // IEEE 754 binary16: 1.0, -2.0, the largest finite 65504, the smallest subnormal 2^-24, and
  // 0x3555 = 1365 / 4096 = 0.333251953125, per face the four in a rotated order.
  const uint16_t bits[4] = {0x3C00, 0xC000, 0x7BFF, 0x0001};
  const float want[4] = {1.0f, -2.0f, 65504.0f, 5.9604644775390625e-8f};
  std::vector<uint8_t> level;
  for (int f = 0; f < 6; ++f)
    for (int c = 0; c < 4; ++c) {
      const uint16_t h = f == 5 && c == 3 ? uint16_t(0x3555) : bits[(c + f) % 4];
      level.push_back(uint8_t(h & 0xFF));
      level.push_back(uint8_t(h >> 8));
    }
  s.levels.push_back(level);
  const Ktx2Cube k = readKtx2Cube(writeFile(dir, "f16.ktx2", build(s)));
  ASSERT_EQ(k.levels.size(), 1u);
  for (int f = 0; f < 6; ++f)
    for (int c = 0; c < 4; ++c) {
      const float expected = f == 5 && c == 3 ? 0.333251953125f : want[(c + f) % 4];
      EXPECT_EQ(k.levels[0].faces[size_t(f)].at(0, 0)[c], expected) << "face " << f << " c " << c;
    }
}

TEST(Ktx2Reader, LevelCountZeroMeansOneStoredLevel) {
  test::TempDir dir;
  Ktx2Spec s = floatCube();
  s.levelCount = 0;
  s.levels.resize(1);
  const Ktx2Cube k = readKtx2Cube(writeFile(dir, "l0.ktx2", build(s)));
  ASSERT_EQ(k.levels.size(), 1u);
  EXPECT_EQ(k.levels[0].faces[3].at(2, 1).x, code(0, 3, 2, 1, 0));
}

TEST(Ktx2Reader, RefusesWhatItDoesNotRead) {
  test::TempDir dir;
  const auto expectRefused = [&](const std::string& name, Ktx2Spec s, const char* field) {
    const std::string path = writeFile(dir, name, build(s));
    EXPECT_INPUT_ERROR(readKtx2Cube(path), field, name);
  };
  Ktx2Spec s = floatCube();
  s.vkFormat = 37;  // VK_FORMAT_R8G8B8A8_UNORM
  expectRefused("rgba8.ktx2", s, "vkFormat");
  s = floatCube();
  s.typeSize = 2;
  expectRefused("typesize.ktx2", s, "typeSize");
  s = floatCube();
  s.scheme = 2;  // Zstandard
  expectRefused("zstd.ktx2", s, "supercompressionScheme");
  s = floatCube();
  s.faces = 1;
  expectRefused("2d.ktx2", s, "faceCount");
  s = floatCube();
  s.layers = 2;
  expectRefused("array.ktx2", s, "layerCount");
  s = floatCube();
  s.height = 2;
  expectRefused("oblong.ktx2", s, "pixelWidth");
  s = floatCube();
  s.levelCount = 4;  // a 4-wide face has 3 levels
  expectRefused("levels.ktx2", s, "levelCount");
  s = floatCube();
  s.lengthDelta = -16;
  expectRefused("short-level.ktx2", s, "levelIndex[0].byteLength");
  s = floatCube();
  s.kvd = keyValue("KTXorientation", "ru");
  expectRefused("flipped.ktx2", s, "KTXorientation");

  // Truncated: level 0 (stored last) runs past the end of the file.
  std::vector<uint8_t> cut = build(floatCube());
  cut.resize(cut.size() - 64);
  EXPECT_INPUT_ERROR(readKtx2Cube(writeFile(dir, "cut.ktx2", cut)), "levelIndex[0].byteOffset",
                     "cut.ktx2");
  // An offset near 2^64 (a multiple of the texel size) whose sum with the length wraps around
  // into the file must not pass the bounds check.
  std::vector<uint8_t> wrap = build(floatCube());
  put64(wrap, 80, ~uint64_t{0} - 15);
  EXPECT_INPUT_ERROR(readKtx2Cube(writeFile(dir, "wrap.ktx2", wrap)), "levelIndex[0].byteOffset",
                     "wrap.ktx2");
  std::vector<uint8_t> notKtx = build(floatCube());
  notKtx[5] = '1';  // «KTX 11»
  EXPECT_INPUT_ERROR(readKtx2Cube(writeFile(dir, "ktx1.ktx2", notKtx)), "identifier", "ktx1.ktx2");
  EXPECT_INPUT_ERROR(readKtx2Cube(dir.file("missing.ktx2")), "", "missing.ktx2");
}

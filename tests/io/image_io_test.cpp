// Image IO: texture decoding (channel expansion, 16-bit rounding, straight alpha), linear reads,
// and atomic PNG/EXR output. PNG inputs come from tiny_png.hpp, output PNGs are decoded with
// stb_image, so neither side of a check is the code under test.
#include "io/image_io.hpp"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <stb_image.h>

#include "core/limits.hpp"
#include "expect_input_error.hpp"
#include "io_test_util.hpp"
#include "tiny_png.hpp"

namespace moire {
namespace {

using test::encodePng;
using test::TempDir;

std::vector<uint8_t> bytesOf(const Image& img) {
  return img.data;
}

// The fuzzer's first finding (docs/TESTING.md): a 1x1 PNG whose iCCP chunk made OpenImageIO
// 2.4's ICC decoder read 26 bytes past its buffer. The chunk is dropped before decoding, so the
// image decodes; under the asan preset this test fails if the over-read comes back.
TEST(IoImage, MalformedIccProfileIsIgnored) {
  const std::vector<uint8_t> bytes =
      test::readBytes(std::string(MOIRE_SOURCE_DIR) + "/tests/data/fuzz/oiio_icc_overflow.png");
  ASSERT_GT(bytes.size(), 100u);
  const Image img = decodeImage8(bytes, "oiio_icc_overflow.png");
  EXPECT_EQ(img.width, 1);
  EXPECT_EQ(img.height, 1);
}

// The CI fuzz run's finding: a 10 KB PNG whose chunk claims 1.7 GB; libpng allocated the claimed
// length before reading (out of memory under the fuzzer's 2 GB limit). The copy handed to
// OpenImageIO now stops before a chunk that runs past the data, so the decode fails as a
// truncated file: one InputError. This test only pins the error; the allocation itself is
// guarded by the fuzz target, whose -rss_limit_mb fails on it (tools/dev fuzz reads
// tests/data/fuzz as seeds, so this input is replayed on every CI run).
TEST(IoImage, LyingChunkLengthIsATruncatedPng) {
  const std::vector<uint8_t> bytes = test::readBytes(std::string(MOIRE_SOURCE_DIR) +
                                                     "/tests/data/fuzz/png_lying_chunk_length.png");
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_THROW(decodeImage8(bytes, "png_lying_chunk_length.png"), InputError);
}

// The next CI fuzz run's finding: a 1.7 KB OpenEXR header whose "capDate" string attribute
// claims 0x7b000000 bytes; OpenEXR allocated a 2 GB std::string before reading it. The header
// walk (checkExrHeader) refuses an attribute larger than the rest of the file, naming it, before
// OpenEXR sees the bytes, from memory and from a file alike. tools/dev fuzz replays the input.
TEST(IoImage, LyingExrAttributeSizeIsRefusedBeforeOpenExrAllocates) {
  const std::string path =
      std::string(MOIRE_SOURCE_DIR) + "/tests/data/fuzz/exr_lying_attribute_size.exr";
  const std::vector<uint8_t> bytes = test::readBytes(path);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_INPUT_ERROR(decodeImage8(bytes, "lying.exr"), "",
                     "OpenEXR header attribute \"capDate\" (string) claims 2063597568 bytes");
  EXPECT_INPUT_ERROR(readImageLinear(path), "", "attribute \"capDate\"");
}

// OpenEXR bytes built here from the file layout (openexr.com "OpenEXR File Layout": magic
// 76 2f 31 01, version 2 with flags, attributes of name, type, size, value, an empty name, the
// chunk offset table, then chunks of int y, int size and the lines' channels in name order).
namespace exr {
void put32(std::vector<uint8_t>& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void attr(std::vector<uint8_t>& b, const std::string& name, const std::string& type,
          const std::vector<uint8_t>& value) {
  b.insert(b.end(), name.begin(), name.end());
  b.push_back(0);
  b.insert(b.end(), type.begin(), type.end());
  b.push_back(0);
  put32(b, static_cast<uint32_t>(value.size()));
  b.insert(b.end(), value.begin(), value.end());
}
std::vector<uint8_t> ints(std::initializer_list<int32_t> v) {
  std::vector<uint8_t> b;
  for (int32_t x : v) put32(b, static_cast<uint32_t>(x));
  return b;
}
struct Header {
  int32_t width = 1, height = 1;
  std::vector<std::string> channels{"B", "G", "R"};
  int32_t pixelType = 2;          // FLOAT
  uint8_t compression = 0;        // NONE
  uint32_t tileX = 0, tileY = 0;  // 0: scan lines
  bool dataWindow = true;         // false: the attribute is left out
  bool channelListEnd = true;     // false: the list's empty name is left out
  std::vector<uint8_t> extra;     // more attributes, as bytes (exr::attr), before the end
};
// The header and its empty-name end; `body` appends the offset table and one uncompressed chunk
// per line of FLOAT values v(x, y, channel index).
std::vector<uint8_t> file(const Header& h, bool body) {
  std::vector<uint8_t> b{0x76, 0x2f, 0x31, 0x01};
  put32(b, 2u | (h.tileX ? 0x200u : 0u));
  std::vector<uint8_t> ch;
  for (const std::string& c : h.channels) {
    ch.insert(ch.end(), c.begin(), c.end());
    ch.push_back(0);
    put32(ch, static_cast<uint32_t>(h.pixelType));
    ch.insert(ch.end(), {0, 0, 0, 0});  // pLinear, reserved
    put32(ch, 1);
    put32(ch, 1);
  }
  if (h.channelListEnd) ch.push_back(0);
  attr(b, "channels", "chlist", ch);
  attr(b, "compression", "compression", {h.compression});
  if (h.dataWindow) attr(b, "dataWindow", "box2i", ints({0, 0, h.width - 1, h.height - 1}));
  attr(b, "displayWindow", "box2i", ints({0, 0, h.width - 1, h.height - 1}));
  attr(b, "lineOrder", "lineOrder", {0});
  attr(b, "pixelAspectRatio", "float", ints({0x3f800000}));
  attr(b, "screenWindowCenter", "v2f", ints({0, 0}));
  attr(b, "screenWindowWidth", "float", ints({0x3f800000}));
  if (h.tileX) {
    std::vector<uint8_t> t = ints({static_cast<int32_t>(h.tileX), static_cast<int32_t>(h.tileY)});
    t.push_back(0);  // ONE_LEVEL, round down
    attr(b, "tiles", "tiledesc", t);
  }
  b.insert(b.end(), h.extra.begin(), h.extra.end());
  b.push_back(0);
  if (!body) return b;
  const size_t lineBytes = 4 * h.channels.size() * static_cast<size_t>(h.width);
  for (int32_t y = 0; y < h.height; ++y) {
    const uint64_t offset =
        b.size() + 8 * static_cast<size_t>(h.height - y) + static_cast<size_t>(y) * (8 + lineBytes);
    put32(b, static_cast<uint32_t>(offset));
    put32(b, static_cast<uint32_t>(offset >> 32));
  }
  for (int32_t y = 0; y < h.height; ++y) {
    put32(b, static_cast<uint32_t>(y));
    put32(b, static_cast<uint32_t>(lineBytes));
    for (size_t c = 0; c < h.channels.size(); ++c)
      for (int32_t x = 0; x < h.width; ++x) {
        const float v = 0.25f * static_cast<float>(x + 1) + static_cast<float>(y * 10 + c);
        uint32_t u;
        std::memcpy(&u, &v, 4);
        put32(b, u);
      }
  }
  return b;
}
// A header without pixels passes the channel-buffer check: its decode fails later, on anything
// but "channels".
void expectFailsButNotOnChannels(const std::vector<uint8_t>& bytes) {
  try {
    (void)decodeImage8(bytes, "no_pixels.exr");
    ADD_FAILURE() << "a header without pixels decoded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("\"channels\""), std::string::npos) << e.what();
  }
}
}  // namespace exr

// The builder is right and the header checks pass a well-formed file: a 3 x 2 FLOAT BGR file
// decodes to the values written (channels are stored in name order B, G, R).
TEST(IoImage, HandBuiltExrDecodes) {
  TempDir dir;
  exr::Header h;
  h.width = 3;
  h.height = 2;
  // Attributes of the types whose lengths are checked, well formed: two strings, a 1 x 1
  // preview, two floats.
  std::vector<uint8_t> names = exr::ints({2});
  names.insert(names.end(), {'h', 'i', 3, 0, 0, 0, 'a', 'b', 'c'});
  exr::attr(h.extra, "names", "stringvector", names);
  std::vector<uint8_t> preview = exr::ints({1, 1});
  preview.insert(preview.end(), {1, 2, 3, 4});
  exr::attr(h.extra, "preview", "preview", preview);
  exr::attr(h.extra, "weights", "floatvector", exr::ints({0x3f800000, 0x40000000}));
  test::writeBytes(dir.file("ok.exr"), exr::file(h, true));
  const ImageF img = readImageLinear(dir.file("ok.exr"));
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      const float* px = &img.pixels[4 * static_cast<size_t>(y * 3 + x)];
      const float base = 0.25f * static_cast<float>(x + 1) + static_cast<float>(y * 10);
      EXPECT_FLOAT_EQ(px[0], base + 2) << x << "," << y;  // R: channel index 2
      EXPECT_FLOAT_EQ(px[1], base + 1);
      EXPECT_FLOAT_EQ(px[2], base + 0);
      EXPECT_FLOAT_EQ(px[3], 1.0f);
    }
}

// The CI fuzz run's third finding: OpenEXR's scan-line reader allocated over 2 GB in
// newCompressor for a small file, one buffer of (dataWindow width x all channels' bytes) x the
// lines of a chunk (32 for PIZ), made before any pixel is read. A 4194304 x 1 RGBA HALF PIZ
// header (1 GiB of buffers before this check, tests/data/fuzz/exr_wide_data_window.exr, replayed
// by tools/dev fuzz) is refused by its dataWindow, from memory and from a file.
TEST(IoImage, ExrDataWindowOverTheImageLimitIsRefusedBeforeOpenExrAllocates) {
  exr::Header h;
  h.width = 1 << 22;
  h.channels = {"A", "B", "G", "R"};
  h.pixelType = 1;    // HALF
  h.compression = 4;  // PIZ
  const std::vector<uint8_t> bytes = exr::file(h, false);
  EXPECT_INPUT_ERROR(decodeImage8(bytes, "wide.exr"), "",
                     "OpenEXR header attribute \"dataWindow\" is 4194304 x 1, larger than "
                     "--max-image-size 16384");
  const std::string seed =
      std::string(MOIRE_SOURCE_DIR) + "/tests/data/fuzz/exr_wide_data_window.exr";
  EXPECT_EQ(test::readBytes(seed), bytes);
  EXPECT_INPUT_ERROR(readImageLinear(seed), "", "\"dataWindow\" is 4194304 x 1");
  h.width = 1;
  h.height = 1 << 22;
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, false), "tall.exr"), "",
                     "\"dataWindow\" is 1 x 4194304");
}

// Within the image limit, many channels make the chunk buffer large: 512 wide x 40 FLOAT channels
// x 256 lines (DWAB) is 20 MiB. Over a 16 MiB --max-asset-memory (the fuzz target's) that is
// refused naming "channels"; the same header with one-line ZIPS chunks (80 KiB) passes the check
// and fails later only for its missing pixels.
TEST(IoImage, ExrChunkBufferOverTheAssetLimitIsRefused) {
  LoadLimits l;
  l.maxAssetMemory = 16u << 20;
  const ScopedLoadLimits scoped(l);
  exr::Header h;
  h.width = 512;
  h.channels.clear();
  for (int i = 10; i < 50; ++i) {  // c10 .. c49, in name order as the file needs them
    const char name[4] = {'c', static_cast<char>('0' + i / 10), static_cast<char>('0' + i % 10), 0};
    h.channels.emplace_back(name);
  }
  h.compression = 9;  // DWAB
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, false), "dwab.exr"), "",
                     "OpenEXR header attribute \"channels\": 40 channels of 512 x 256 pixels (one "
                     "chunk) are 20971520 bytes as floats, more than --max-asset-memory 16777216");
  h.compression = 2;  // ZIPS
  exr::expectFailsButNotOnChannels(exr::file(h, false));
}

// Tiled parts: a tile larger than the image limit, and 1 x 1 tiles over 16384 x 16384, whose
// offset table alone (2 GiB, allocated by OpenEXR before reading it) cannot be in a 400-byte file.
TEST(IoImage, ExrTilesAndOffsetTableAreChecked) {
  exr::Header h;
  h.tileX = h.tileY = 1u << 20;
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, false), "tile.exr"), "",
                     "\"tiles\" is 1048576 x 1048576 pixels a tile, larger than --max-image-size");
  h.width = h.height = 16384;
  h.tileX = h.tileY = 1;
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, false), "tiny_tiles.exr"), "",
                     "\"tiles\" makes 268435456 chunks, whose offset table alone (2147483648 "
                     "bytes) is larger than the file");
  // Scan lines: 16384 one-line chunks need a 128 KiB table.
  h.tileX = h.tileY = 0;
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, false), "lines.exr"), "",
                     "\"dataWindow\" makes 16384 chunks");
  // The fuzzer's later finding: no dataWindow (its name mutated; OpenEXR keeps its 64 x 64
  // default) and 3145792 x 64 tiles, for which OpenImageIO allocated 3 GB in read_tiles. The
  // tile size is checked without the data window.
  h.dataWindow = false;
  h.tileX = 3145792;
  h.tileY = 64;
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, false), "no_window.exr"), "",
                     "\"tiles\" is 3145792 x 64 pixels a tile, larger than --max-image-size");
  const std::string seed =
      std::string(MOIRE_SOURCE_DIR) + "/tests/data/fuzz/exr_tiles_without_data_window.exr";
  EXPECT_INPUT_ERROR(decodeImage8(test::readBytes(seed), "finding.exr"), "",
                     "\"tiles\" is 3145792 x 64 pixels a tile");
}

// OpenEXR reads a predefined type by its type, not by the size field (a fuzz finding: a chlist
// without its end, after which OpenEXR read attributes the header walk never saw and allocated a
// 1.7 GB string, tests/data/fuzz/exr_chlist_without_end.exr). A value whose size disagrees with
// its type, or a stringvector whose strings do not fit it, is refused, naming the attribute.
TEST(IoImage, ExrAttributeOfTheWrongLengthForItsTypeIsRefused) {
  const std::string seed =
      std::string(MOIRE_SOURCE_DIR) + "/tests/data/fuzz/exr_chlist_without_end.exr";
  EXPECT_INPUT_ERROR(decodeImage8(test::readBytes(seed), "finding.exr"), "",
                     "OpenEXR header attribute \"channels\" (chlist) is 73 bytes; its list of "
                     "channels does not end on its last byte");
  exr::Header h;
  h.channelListEnd = false;
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, true), "no_end.exr"), "",
                     "\"channels\" (chlist) is 54 bytes; its list of channels does not end");
  h.channelListEnd = true;
  std::vector<uint8_t> box = exr::ints({0, 0, 0, 0, 0});
  exr::attr(h.extra, "oddWindow", "box2i", box);
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, true), "box.exr"), "",
                     "\"oddWindow\" (box2i) is 20 bytes; a box2i is 16");
  h.extra.clear();
  std::vector<uint8_t> names = exr::ints({2});
  names.insert(names.end(), {'h', 'i'});
  names.insert(names.end(), {0x00, 0x00, 0x00, 0x70, 'x'});  // claims 0x70000000 bytes
  exr::attr(h.extra, "names", "stringvector", names);
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, true), "strings.exr"), "",
                     "\"names\" (stringvector) is 11 bytes; a string at byte 6 claims "
                     "1879048192 bytes");
  h.extra.clear();
  std::vector<uint8_t> preview = exr::ints({2, 2});
  preview.insert(preview.end(), {1, 2, 3, 4});
  exr::attr(h.extra, "preview", "preview", preview);
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, true), "preview.exr"), "",
                     "\"preview\" (preview) is 12 bytes; a preview of 2 x 2 is 24");
}

// A fuzz finding: an EXR decoded from memory whose chunk offset table says -1. OIIO 2.4's
// IOMemReader::pread checks the range in size_t, so the offset wraps and it copied from before the
// buffer (heap-buffer-overflow read). moire's reader clamps in signed terms: the read comes back
// short and the file is reported as unreadable. The over-read itself is caught by ASan (the asan
// preset) and by valgrind (Corpus.NoOverReadFromMemory runs these tests under memcheck).
TEST(IoImage, FuzzFindingsFromMemoryReadNoByteOutsideTheInput) {
  const std::string seed =
      std::string(MOIRE_SOURCE_DIR) + "/tests/data/fuzz/exr_negative_chunk_offset.exr";
  const std::vector<uint8_t> bytes = test::readBytes(seed);
  ASSERT_EQ(bytes.size(), 195u);
  EXPECT_INPUT_ERROR(decodeImage8(bytes, "offset.exr"), "", "cannot decode image");
}

// OpenImageIO reads a tiled file a row of tiles at a time, as floats: a 100 x 100 image in
// 512 x 512 tiles of 20 channels is one 512 x 512 x 20 x 4 = 20 MiB buffer, refused over a
// 16 MiB --max-asset-memory; 512 x 64 tiles (2.5 MiB) pass the check.
TEST(IoImage, ExrRowOfTilesOverTheAssetLimitIsRefused) {
  LoadLimits l;
  l.maxAssetMemory = 16u << 20;
  const ScopedLoadLimits scoped(l);
  exr::Header h;
  h.width = h.height = 100;
  h.channels.clear();
  for (int i = 10; i < 30; ++i) {
    const char name[4] = {'c', static_cast<char>('0' + i / 10), static_cast<char>('0' + i % 10), 0};
    h.channels.emplace_back(name);
  }
  h.pixelType = 1;  // HALF: counted as floats all the same
  h.tileX = h.tileY = 512;
  EXPECT_INPUT_ERROR(decodeImage8(exr::file(h, false), "big_tiles.exr"), "",
                     "\"channels\": 20 channels of 512 x 512 pixels (one row of tiles) are "
                     "20971520 bytes as floats, more than --max-asset-memory 16777216");
  h.tileY = 64;
  exr::expectFailsButNotOnChannels(exr::file(h, false));
}

// Every by-path reader goes through the same pre-pass: the two fuzz findings read from files
// (moire compare, moire post and environment maps read that way) behave as from memory.
TEST(IoImage, FilesGetTheSamePrePassAsMemory) {
  const std::string dir = std::string(MOIRE_SOURCE_DIR) + "/tests/data/fuzz/";
  const Image png = readImage8(dir + "oiio_icc_overflow.png");
  EXPECT_EQ(png.width, 1);
  const ImageF linear = readImageLinear(dir + "oiio_icc_overflow.png");
  EXPECT_EQ(linear.width, 1);
  EXPECT_INPUT_ERROR(readImageLinear(dir + "png_lying_chunk_length.png"), "",
                     "png_lying_chunk_length.png");
  // The same malformed profile in a JPEG's APP2 segment (docs/TESTING.md says how the file was
  // made): OIIO's JPEG reader hands it to the same decode_icc_profile.
  const Image jpg = readImage8(dir + "oiio_icc_overflow.jpg");
  EXPECT_EQ(jpg.width, 8);
  EXPECT_EQ(jpg.height, 8);
  EXPECT_EQ(decodeImage8(test::readBytes(dir + "oiio_icc_overflow.jpg"), "x.jpg").data, jpg.data);
}

// The fuzzer's finding of a profile after the first SOS: a 130 x 130 progressive JPEG (GIMP)
// whose APP2 ICC segment sits between two scans. OIIO's JPEG reader segfaulted in
// decode_icc_profile on it (release build, and ASan in the fuzz target); it now decodes, from
// memory and by path, to the same pixels. Under valgrind: Corpus.NoIccOverReadFromFiles.
TEST(IoImage, IccProfileBetweenScansIsDropped) {
  const std::string path =
      std::string(MOIRE_SOURCE_DIR) + "/tests/data/fuzz/oiio_icc_after_sos.jpg";
  const Image fromMemory = decodeImage8(test::readBytes(path), "after_sos.jpg");
  EXPECT_EQ(fromMemory.width, 130);
  EXPECT_EQ(fromMemory.height, 130);
  EXPECT_EQ(readImage8(path).data, fromMemory.data);
}

// The fuzzer's next JPEG finding (a fresh-clone CI run): the same image with a COM segment of
// length 0 before the profile. The marker walk of the time stopped there and copied the rest,
// profile included, while libjpeg reads a length below 2 as an empty segment and goes on: the
// same segfault. The signature is now renamed wherever it stands (jpegWithoutIccProfile).
TEST(IoImage, IccProfileAfterABadSegmentLengthIsDropped) {
  const std::string path =
      std::string(MOIRE_SOURCE_DIR) + "/tests/data/fuzz/oiio_icc_after_bad_length.jpg";
  const std::vector<uint8_t> bytes = test::readBytes(path);
  ASSERT_EQ(bytes.size(), 6567u);
  const Image fromMemory = decodeImage8(bytes, "after_bad_length.jpg");
  EXPECT_EQ(fromMemory.width, 130);
  EXPECT_EQ(readImage8(path).data, fromMemory.data);
}

// An image fuzz finding: a 525-byte progressive JPEG whose SOF2 claims 65405 x 64893. OIIO's open
// runs jpeg_start_decompress, which for a progressive JPEG allocates every DCT coefficient of the
// image first (25 GB). libjpeg's own jpeg_read_header gives the frame size before OIIO opens the
// file, and the load limits refuse it, from memory and by path; within the limits the 8 x 8 JPEG
// decodes, and one byte less of --max-asset-memory than its 8 x 8 x 3 floats refuses it.
TEST(IoImage, JpegFrameOverTheLimitsIsRefusedBeforeLibjpegAllocates) {
  const std::string dir = std::string(MOIRE_SOURCE_DIR) + "/tests/data/fuzz/";
  const std::vector<uint8_t> huge = test::readBytes(dir + "jpeg_progressive_huge_frame.jpg");
  ASSERT_EQ(huge.size(), 525u);
  EXPECT_INPUT_ERROR(decodeImage8(huge, "huge.jpg"), "",
                     "the JPEG frame header (SOF) is 65405 x 64893, larger than --max-image-size "
                     "16384");
  EXPECT_INPUT_ERROR(readImage8(dir + "jpeg_progressive_huge_frame.jpg"), "", "65405 x 64893");
  const std::vector<uint8_t> small = test::readBytes(dir + "oiio_icc_overflow.jpg");
  LoadLimits l;
  l.maxAssetMemory = 8 * 8 * 3 * sizeof(float);
  {
    const ScopedLoadLimits scoped(l);
    EXPECT_EQ(decodeImage8(small, "small.jpg").width, 8);
  }
  l.maxAssetMemory -= 1;
  const ScopedLoadLimits scoped(l);
  EXPECT_INPUT_ERROR(decodeImage8(small, "small.jpg"), "",
                     "the JPEG frame header (SOF) is 8 x 8 x 3 components, over --max-asset-memory "
                     "767 bytes");
}

// The pre-pass itself, on bytes built here from the PNG spec (ISO/IEC 15948 5.3: length, type,
// data, CRC) and the JPEG marker syntax (ITU-T T.81 B.1.1): what comes out is what goes in minus
// the PNG's profile chunk, or with the JPEG's profile signature renamed.
TEST(IoImage, PrePassDropsExactlyTheIccProfile) {
  const std::vector<uint8_t> plain = encodePng(1, 1, 2, 8, {1, 2, 3});
  // iCCP right after IHDR (8-byte signature + 25-byte IHDR chunk), as encoders write it.
  std::vector<uint8_t> icc(plain.begin(), plain.begin() + 33);
  test::pngChunk(icc, "iCCP", {'p', 0, 0, 0x78, 0x01, 0x00});
  icc.insert(icc.end(), plain.begin() + 33, plain.end());
  EXPECT_EQ(hardenedImageBytes(icc), plain);
  // A chunk claiming more bytes than follow ends the copy before its length field.
  std::vector<uint8_t> lying(plain.begin(), plain.begin() + 33);
  test::putBe32(lying, 0x7FFFFFF0u);
  lying.insert(lying.end(), {'I', 'D', 'A', 'T', 1, 2, 3, 4, 5, 6, 7, 8});
  EXPECT_EQ(hardenedImageBytes(lying), std::vector<uint8_t>(plain.begin(), plain.begin() + 33));

  auto segment = [](uint8_t marker, const std::string& payload) {
    std::vector<uint8_t> s{0xFF, marker, static_cast<uint8_t>((payload.size() + 2) >> 8),
                           static_cast<uint8_t>(payload.size() + 2)};
    for (char c : payload) s.push_back(static_cast<uint8_t>(c));  // (insert: a GCC 12 false
    return s;                                                     // -Warray-bounds)
  };
  // JPEG: every "ICC_PROFILE\0" becomes "ICC_DROPPED\0" (same length), wherever it stands, and
  // no other byte changes.
  const std::string iccPayload = std::string("ICC_PROFILE\0\1\1", 14) + "profile bytes",
                    droppedPayload = std::string("ICC_DROPPED\0\1\1", 14) + "profile bytes";
  const std::vector<uint8_t> soi{0xFF, 0xD8},
      app0 = segment(0xE0, std::string("JFIF\0", 5)),
      app2Other = segment(0xE2, "MPF\0 not a profile"), app2Icc = segment(0xE2, iccPayload),
      app2Dropped = segment(0xE2, droppedPayload), dqt = segment(0xDB, "q"), fill{0xFF, 0xFF},
      garbage{0x12, 0x34},
      // SOS, entropy-coded bytes with a stuffed FF 00 and an RST0, EOI.
      sosAndData{0xFF, 0xDA, 0x00, 0x02, 0x12, 0xFF, 0x00, 0x34, 0xFF, 0xD0, 0x56, 0xFF, 0xD9};
  auto join = [](std::initializer_list<std::vector<uint8_t>> parts) {
    std::vector<uint8_t> out;
    for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
  };
  EXPECT_EQ(hardenedImageBytes(
                join({soi, app0, app2Icc, fill, app2Other, garbage, app2Icc, dqt, sosAndData})),
            join({soi, app0, app2Dropped, fill, app2Other, garbage, app2Dropped, dqt, sosAndData}));
  // The two fuzz findings the earlier marker walk missed: a profile between the scans of a
  // progressive JPEG (tests/data/fuzz/oiio_icc_after_sos.jpg), and one after a COM whose length
  // is 0, which libjpeg reads as an empty segment (oiio_icc_after_bad_length.jpg); and a profile
  // after EOI, and an APP2 cut short.
  const std::vector<uint8_t> sos2{0xFF, 0xDA, 0x00, 0x02, 0x77, 0xFF, 0x00},
      badCom{0xFF, 0xFE, 0x00, 0x00}, eoi{0xFF, 0xD9};
  EXPECT_EQ(
      hardenedImageBytes(join({soi, dqt, sos2, app2Icc, sos2, badCom, app2Icc, eoi, app2Icc})),
      join({soi, dqt, sos2, app2Dropped, sos2, badCom, app2Dropped, eoi, app2Dropped}));
  std::vector<uint8_t> cut = join({soi, app0, app2Icc}),
                       cutDropped = join({soi, app0, app2Dropped});
  cut.resize(cut.size() - 3);
  cutDropped.resize(cutDropped.size() - 3);
  EXPECT_EQ(hardenedImageBytes(cut), cutDropped);
  // Anything else passes as it is.
  const std::vector<uint8_t> other{'#', '?', 'R', 'A', 'D', 'I', 'A', 'N', 'C', 'E'};
  EXPECT_EQ(hardenedImageBytes(other), other);
}

// Only PNG, JPEG, WebP, OpenEXR and Radiance HDR reach OpenImageIO: OIIO's probing of every reader
// (PSD and TIFF decode ICC profiles too) is never asked to find one for unknown bytes.
TEST(IoImage, UnknownFormatsAreRefusedBySignature) {
  TempDir dir;
  // A valid 1x1 binary PPM (Netpbm: "P6 w h maxval" then RGB), which OIIO could read.
  test::writeBytes(dir.file("a.png"),
                   {'P', '6', ' ', '1', ' ', '1', ' ', '2', '5', '5', '\n', 1, 2, 3});
  EXPECT_INPUT_ERROR(readImageLinear(dir.file("a.png")), "",
                     "not a PNG, JPEG, WebP, OpenEXR or Radiance");
  EXPECT_INPUT_ERROR(readImage8(dir.file("a.png")), "", "a.png");
}

TEST(IoImage, DecodeGreyExpandsToRrr1) {
  const Image img = decodeImage8(encodePng(2, 1, 0, 8, {7, 200}), "grey.png");
  EXPECT_EQ(img.width, 2);
  EXPECT_EQ(img.height, 1);
  EXPECT_EQ(img.name, "grey.png");
  EXPECT_EQ(bytesOf(img), (std::vector<uint8_t>{7, 7, 7, 255, 200, 200, 200, 255}));
}

TEST(IoImage, DecodeGreyAlphaKeepsStraightAlpha) {
  const Image img = decodeImage8(encodePng(1, 1, 4, 8, {100, 50}), "ga.png");
  EXPECT_EQ(bytesOf(img), (std::vector<uint8_t>{100, 100, 100, 50}));
}

TEST(IoImage, DecodeRgbAndRgba) {
  const Image rgb = decodeImage8(encodePng(1, 2, 2, 8, {1, 2, 3, 4, 5, 6}), "rgb.png");
  EXPECT_EQ(rgb.width, 1);
  EXPECT_EQ(rgb.height, 2);
  EXPECT_EQ(bytesOf(rgb), (std::vector<uint8_t>{1, 2, 3, 255, 4, 5, 6, 255}));
  // Colour must not be premultiplied by alpha (OIIO's PNG default) nor lost at alpha 0.
  const Image rgba =
      decodeImage8(encodePng(2, 1, 6, 8, {200, 100, 50, 128, 90, 80, 70, 0}), "rgba.png");
  EXPECT_EQ(bytesOf(rgba), (std::vector<uint8_t>{200, 100, 50, 128, 90, 80, 70, 0}));
}

TEST(IoImage, Decode16BitRoundsToNearest) {
  // v16 -> round(v16 * 255 / 65535): 257*k is exactly k; 128 -> 0.498 -> 0; 129 -> 0.502 -> 1;
  // 65535 -> 255; 32896 (0x8080) -> 128.
  const Image img =
      decodeImage8(encodePng(2, 1, 2, 16, {257 * 3, 128, 129, 65535, 32896, 0}), "sixteen.png");
  EXPECT_EQ(bytesOf(img), (std::vector<uint8_t>{3, 0, 1, 255, 255, 128, 0, 255}));
}

TEST(IoImage, DecodeGarbageNamesTheImage) {
  EXPECT_INPUT_ERROR(decodeImage8({'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'g'}, "bad.png"),
                     "", "bad.png");
  EXPECT_INPUT_ERROR(decodeImage8({}, "empty.png"), "", "empty.png");
  // A PNG signature with a truncated body.
  std::vector<uint8_t> cut = encodePng(4, 4, 2, 8, std::vector<uint16_t>(48, 9));
  cut.resize(cut.size() / 2);
  EXPECT_THROW(decodeImage8(cut, "cut.png"), InputError);
}

TEST(IoImage, ReadImage8FromFile) {
  TempDir dir;
  test::writeBytes(dir.file("a.png"), encodePng(1, 1, 6, 8, {10, 20, 30, 40}));
  const Image img = readImage8(dir.file("a.png"));
  EXPECT_EQ(bytesOf(img), (std::vector<uint8_t>{10, 20, 30, 40}));
  EXPECT_INPUT_ERROR(readImage8(dir.file("missing.png")), "", "file not found");
}

TEST(IoImage, ReadLinearDecodesSrgbPng) {
  TempDir dir;
  test::writeBytes(dir.file("s.png"), encodePng(2, 1, 4, 8, {188, 51, 0, 255}));
  const ImageF img = readImageLinear(dir.file("s.png"));
  ASSERT_EQ(img.width, 2);
  // 188/255 through the sRGB EOTF: ((0.73725 + 0.055) / 1.055)^2.4 = 0.50289.
  EXPECT_NEAR(img.at(0, 0).r, 0.50289f, 1e-4f);
  EXPECT_NEAR(img.at(0, 0).b, 0.50289f, 1e-4f);
  EXPECT_NEAR(img.at(0, 0).a, 51.0f / 255.0f, 1e-6f);  // alpha is not sRGB-encoded
  EXPECT_EQ(img.at(1, 0), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
}

TEST(IoImage, ReadLinearHdrAsset) {
  MOIRE_REQUIRE_ASSET(hdr, "env/polyhaven/studio_small_03_1k.hdr");
  const ImageF img = readImageLinear(hdr);
  EXPECT_EQ(img.width, 1024);
  EXPECT_EQ(img.height, 512);
  float maxV = 0.0f;
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    if (i % 4 == 3) {
      ASSERT_EQ(img.pixels[i], 1.0f);  // RGB file: alpha filled with 1
    } else {
      maxV = std::max(maxV, img.pixels[i]);
    }
  }
  EXPECT_GT(maxV, 1.0f);  // high dynamic range survives: no 8-bit clamp, no sRGB decode
}

TEST(IoImage, PngWriteIsSrgbEncodedAndRounded) {
  TempDir dir;
  ImageF img(3, 1);
  img.set(0, 0, {0.5f, 0.0f, 1.0f, 1.0f});
  img.set(1, 0, {2.0f, -1.0f, 0.0031308f * 0.5f, 0.5f});
  img.set(2, 0, {0.2140f, 0.0f, 0.0f, 0.0f});
  const std::string out = dir.file("out.png");
  writeImage(img, out);
  int w = 0, h = 0, n = 0;
  const std::vector<uint8_t> file = test::readBytes(out);
  uint8_t* px = stbi_load_from_memory(file.data(), static_cast<int>(file.size()), &w, &h, &n, 4);
  ASSERT_NE(px, nullptr);
  const std::vector<uint8_t> got(px, px + 12);
  stbi_image_free(px);
  EXPECT_EQ(w, 3);
  EXPECT_EQ(h, 1);
  EXPECT_EQ(n, 4);
  // linear 0.5 -> sRGB 0.7354 -> 187.5 -> 188. Out-of-range values clamp. 0.0015654 is in the
  // linear segment: 12.92 * 0.0015654 * 255 = 5.157 -> 5. Alpha 0.5 -> 127.5 -> 128 (not encoded).
  // linear 0.2140 -> sRGB 0.49994 -> 127.49 -> 127. Colour at alpha 0 is kept (straight alpha).
  EXPECT_EQ(got, (std::vector<uint8_t>{188, 0, 255, 255, 255, 0, 5, 128, 127, 0, 0, 0}));
  EXPECT_EQ(test::listFolder(dir.path()), std::vector<std::string>{"out.png"});  // no temp left
}

TEST(IoImage, ExrRoundTripIsExact) {
  TempDir dir;
  ImageF img(2, 2);
  img.set(0, 0, {0.5f, 1e-7f, 123456.789f, 1.0f});
  img.set(1, 0, {-2.25f, 0.1f, 0.2f, 0.3f});
  img.set(0, 1, {0.0f, 1.0f / 3.0f, 65504.5f, 0.0f});
  img.set(1, 1, {3.0e-38f, 7.0f, 0.999999f, 2.0f});
  const std::string out = dir.file("round.exr");
  writeImage(img, out);
  const ImageF back = readImageLinear(out);
  ASSERT_EQ(back.width, 2);
  ASSERT_EQ(back.height, 2);
  ASSERT_EQ(back.pixels.size(), img.pixels.size());
  EXPECT_EQ(std::memcmp(back.pixels.data(), img.pixels.data(), img.pixels.size() * 4), 0);
  // Overwriting keeps the folder clean too.
  writeImage(img, out);
  EXPECT_EQ(test::listFolder(dir.path()), std::vector<std::string>{"round.exr"});
}

TEST(IoImage, WriteRefusalsLeaveNoFile) {
  TempDir dir;
  const ImageF img(2, 2, glm::vec4(0.5f));
  EXPECT_INPUT_ERROR(writeImage(img, dir.file("out.bmp")), "", "use .png or .exr");
  EXPECT_INPUT_ERROR(writeImage(img, dir.file("out")), "", "unsupported output format");
  const std::string missing = dir.file("no/such/folder/out.png");
  EXPECT_INPUT_ERROR(writeImage(img, missing), "", (dir.path() / "no/such/folder").string());
  EXPECT_TRUE(test::listFolder(dir.path()).empty());
  // The target is a folder: the rename fails and the temporary is removed.
  std::filesystem::create_directories(dir.file("taken.png"));
  EXPECT_THROW(writeImage(img, dir.file("taken.png")), InputError);
  EXPECT_EQ(test::listFolder(dir.path()), std::vector<std::string>{"taken.png"});
}

TEST(IoImage, LooksLikeImage) {
  EXPECT_TRUE(looksLikeImage("a/b.png"));
  EXPECT_TRUE(looksLikeImage("x.EXR"));
  EXPECT_TRUE(looksLikeImage("x.jpg"));
  EXPECT_FALSE(looksLikeImage("scene.json"));
  EXPECT_FALSE(looksLikeImage("noext"));
}

}  // namespace
}  // namespace moire

namespace moire {
namespace {

// A 2x1 WebP (VP8L), pure red, written once with `oiiotool --pattern constant:color=1,0,0 2x1 3
// -d uint8 --compression lossless -o t.webp` (EXT_texture_webp textures, glTF-Validator corpus).
// OIIO's writer goes through its own colour conversion: the pixels come back within 1 step of
// pure red, not exactly.
const std::vector<uint8_t> kWebp2x1 = {0x52, 0x49, 0x46, 0x46, 0x16, 0x00, 0x00, 0x00, 0x57, 0x45,
                                       0x42, 0x50, 0x56, 0x50, 0x38, 0x4c, 0x0a, 0x00, 0x00, 0x00,
                                       0x2f, 0x01, 0x00, 0x00, 0x00, 0xc8, 0xfe, 0x47, 0xff, 0x03};

TEST(IoImage, WebpDecodes) {
  const Image img = decodeImage8(kWebp2x1, "t.webp");
  ASSERT_EQ(img.width, 2);
  ASSERT_EQ(img.height, 1);
  ASSERT_EQ(img.data.size(), 8u);
  const uint8_t red[4] = {255, 0, 0, 255};
  for (size_t i = 0; i < 8; ++i) EXPECT_NEAR(img.data[i], red[i % 4], 1) << "byte " << i;
}

// The VP8L header's size (14-bit width-1 = 1, height-1 = 0 after the 0x2F at byte 20) is
// checked against --max-image-size before libwebp decodes anything.
TEST(IoImage, WebpHeaderSizeIsCheckedFirst) {
  LoadLimits l;
  l.maxImageSize = 1;
  const ScopedLoadLimits scoped(l);
  EXPECT_INPUT_ERROR(decodeImage8(kWebp2x1, "t.webp"), "",
                     "the WebP header says 2 x 1, larger than --max-image-size 1");
}

}  // namespace
}  // namespace moire

// PNG and JPEG are decoded by libpng and libjpeg directly (src/io/png_codec, jpeg_codec), no
// longer by OpenImageIO's readers. Those readers stay reachable through the OpenImageIO module as
// the reference: every PNG and JPEG of the shipped assets, the scenes and the test data, and
// inputs made here for the layouts the corpus may lack (palette, tRNS, 1/2/4-bit grey, Adam7,
// 16-bit, grey and CMYK JPEG, cut files), must give the same RGBA8 bytes and the same linear
// floats as before, or fail in both.
#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
// After <cstdio>: jpeglib.h uses FILE and size_t without including their headers.
#include <jpeglib.h>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/vec4.hpp>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/io_test_util.hpp"
#include "io/oiio_loader.hpp"
#include "support/test_env.hpp"

namespace moire {
namespace {

namespace fs = std::filesystem;

// Whether both decoders agree on `bytes`: the same pixels, or both refusing it.
void expectSameAsOiio(const std::vector<uint8_t>& bytes, const std::string& name) {
  bool ownOk = true, oiioOk = true;
  Image own, ref;
  std::string ownWhy, oiioWhy;
  try {
    own = decodeImage8(bytes, name);
  } catch (const InputError& e) {
    ownOk = false;
    ownWhy = e.what();
  }
  try {
    ref = decodeImage8WithOpenImageIO(bytes, name);
  } catch (const InputError& e) {
    oiioOk = false;
    oiioWhy = e.what();
  }
  ASSERT_EQ(ownOk, oiioOk) << name << ": libpng/libjpeg: " << (ownOk ? "decoded" : ownWhy)
                           << "; OpenImageIO: " << (oiioOk ? "decoded" : oiioWhy);
  if (!ownOk) return;
  EXPECT_EQ(own.width, ref.width) << name;
  EXPECT_EQ(own.height, ref.height) << name;
  EXPECT_TRUE(own.data == ref.data) << name << ": RGBA8 bytes differ";
}

void expectSameLinear(const std::string& path) {
  ImageF own, ref;
  try {
    ref = readImageLinearWithOpenImageIO(path);
  } catch (const InputError&) {
    EXPECT_THROW(readImageLinear(path), InputError) << path;
    return;
  }
  own = readImageLinear(path);
  ASSERT_EQ(own.pixels.size(), ref.pixels.size()) << path;
  EXPECT_EQ(std::memcmp(own.pixels.data(), ref.pixels.data(), own.pixels.size() * sizeof(float)), 0)
      << path << ": linear floats differ";
}

std::vector<std::string> imagesUnder(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return c | 0x20; });
    if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg"))
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ImageCodec, ShippedImagesDecodeAsOpenImageIODecodedThem) {
  const std::string assets = test::assetsDir();
  if (assets.empty()) {
    if (test::inCi()) FAIL() << "../shared/assets missing under CI";
    GTEST_SKIP() << "../shared/assets not found";
  }
  std::vector<std::string> files = imagesUnder(assets);
  ASSERT_GT(files.size(), 50u) << "the shared assets hold 70 PNG and 13 JPEG files";
  for (const char* rel : {"/scenes", "/tests/data"}) {
    const auto more = imagesUnder(std::string(MOIRE_SOURCE_DIR) + rel);
    files.insert(files.end(), more.begin(), more.end());
  }
  for (const std::string& f : files) {
    const std::vector<uint8_t> bytes = test::readBytes(f);
    expectSameAsOiio(bytes, f);
    // The linear floats come from the same conversion for every image after the decode: the
    // images up to 512 x 512 check it (the 2048 x 2048 textures would double the test's time).
    try {
      const Image img = decodeImage8(bytes, f);
      if (img.width * img.height <= 512 * 512) expectSameLinear(f);
    } catch (const InputError&) {
      expectSameLinear(f);  // both must refuse it by path too
    }
  }
}

// libpng as an encoder of layouts the tiny test encoder lacks (palette, tRNS, low bit depths,
// interlacing); which decoder reads them is what is compared.
std::vector<uint8_t> pngWith(int width, int height, int colourType, int depth, bool adam7,
                             const std::vector<uint8_t>& packedRows, const png_color* palette,
                             int paletteSize, const std::vector<uint8_t>& trns,
                             const png_color_16* trnsColour) {
  std::vector<uint8_t> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return {};
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep d, png_size_t n) {
        auto* o = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(p));
        o->insert(o->end(), d, d + n);
      },
      nullptr);
  png_set_IHDR(png, info, width, height, depth, colourType,
               adam7 ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (palette) png_set_PLTE(png, info, palette, paletteSize);
  if (!trns.empty() || trnsColour)
    png_set_tRNS(png, info, trns.empty() ? nullptr : trns.data(), static_cast<int>(trns.size()),
                 trnsColour);
  png_write_info(png, info);
  const size_t stride = packedRows.size() / static_cast<size_t>(height);
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (size_t y = 0; y < rows.size(); ++y)
    rows[y] = const_cast<png_bytep>(packedRows.data() + y * stride);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

std::vector<uint8_t> ramp(size_t n, unsigned mul) {
  std::vector<uint8_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<uint8_t>(i * mul + 7);
  return v;
}

TEST(ImageCodec, PngLayoutsDecodeAsOpenImageIODecodedThem) {
  const png_color pal[4] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {9, 99, 199}};
  // 5 x 3 palette, 8-bit indices 0..3, alpha for the first three entries.
  std::vector<uint8_t> idx(15);
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<uint8_t>(i % 4);
  expectSameAsOiio(
      pngWith(5, 3, PNG_COLOR_TYPE_PALETTE, 8, false, idx, pal, 4, {0, 128, 255}, nullptr),
      "palette_trns.png");
  // 4-bit palette: two indices a byte, a 4 x 2 image is 2 bytes a row.
  expectSameAsOiio(pngWith(4, 2, PNG_COLOR_TYPE_PALETTE, 4, false, {0x01, 0x23, 0x32, 0x10}, pal, 4,
                           {}, nullptr),
                   "palette4.png");
  // 1- and 2-bit grey; 2-bit grey with a tRNS grey level.
  expectSameAsOiio(
      pngWith(8, 2, PNG_COLOR_TYPE_GRAY, 1, false, {0xA5, 0x3C}, nullptr, 0, {}, nullptr),
      "grey1.png");
  const png_color_16 grey2{0, 0, 0, 0, 2};
  expectSameAsOiio(
      pngWith(4, 2, PNG_COLOR_TYPE_GRAY, 2, false, {0x1B, 0xE4}, nullptr, 0, {}, &grey2),
      "grey2_trns.png");
  // 16-bit RGB with a tRNS colour (big-endian samples); 8-bit RGBA interlaced (Adam7).
  std::vector<uint8_t> rgb16 = ramp(3 * 2 * 6, 37);
  const png_color_16 key{0, static_cast<png_uint_16>(rgb16[0] << 8 | rgb16[1]),
                         static_cast<png_uint_16>(rgb16[2] << 8 | rgb16[3]),
                         static_cast<png_uint_16>(rgb16[4] << 8 | rgb16[5]), 0};
  expectSameAsOiio(pngWith(3, 2, PNG_COLOR_TYPE_RGB, 16, false, rgb16, nullptr, 0, {}, &key),
                   "rgb16_trns.png");
  expectSameAsOiio(pngWith(9, 7, PNG_COLOR_TYPE_RGB_ALPHA, 8, true, ramp(9 * 7 * 4, 13), nullptr, 0,
                           {}, nullptr),
                   "adam7.png");
  // Cut in the middle of the image data, and a flipped bit in IDAT (a CRC error).
  std::vector<uint8_t> cut = pngWith(9, 7, PNG_COLOR_TYPE_RGB_ALPHA, 8, false, ramp(9 * 7 * 4, 13),
                                     nullptr, 0, {}, nullptr);
  std::vector<uint8_t> crc = cut;
  cut.resize(cut.size() - 40);
  expectSameAsOiio(cut, "cut.png");
  crc[crc.size() - 30] ^= 0x10;
  expectSameAsOiio(crc, "crc.png");
}

// libjpeg as an encoder: grey and Adobe CMYK (libjpeg writes the Adobe marker for CMYK).
std::vector<uint8_t> jpegWith(int width, int height, int components, J_COLOR_SPACE space) {
  jpeg_compress_struct c;
  jpeg_error_mgr err;
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* mem = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &mem, &size);
  c.image_width = static_cast<JDIMENSION>(width);
  c.image_height = static_cast<JDIMENSION>(height);
  c.input_components = components;
  c.in_color_space = space;
  jpeg_set_defaults(&c);
  jpeg_start_compress(&c, TRUE);
  const std::vector<uint8_t> px = ramp(static_cast<size_t>(width * height * components), 11);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(px.data() + c.next_scanline * width * components);
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  std::vector<uint8_t> out(mem, mem + size);
  std::free(mem);
  return out;
}

TEST(ImageCodec, JpegLayoutsDecodeAsOpenImageIODecodedThem) {
  expectSameAsOiio(jpegWith(13, 9, 1, JCS_GRAYSCALE), "grey.jpg");
  expectSameAsOiio(jpegWith(13, 9, 3, JCS_RGB), "rgb.jpg");
  expectSameAsOiio(jpegWith(13, 9, 4, JCS_CMYK), "cmyk.jpg");
  std::vector<uint8_t> cut = jpegWith(64, 64, 3, JCS_RGB);
  cut.resize(cut.size() * 2 / 3);
  expectSameAsOiio(cut, "cut.jpg");
}

// Render output: an RGBA8 PNG with an sRGB chunk, the same bytes for the same image.
TEST(ImageCodec, WrittenPngIsSrgbRgba8AndReproducible) {
  test::TempDir dir;
  ImageF img(3, 2, glm::vec4(0.25f, 0.5f, 1.0f, 0.5f));
  writeImage(img, dir.file("a.png"));
  writeImage(img, dir.file("b.png"));
  const std::vector<uint8_t> a = test::readBytes(dir.file("a.png"));
  EXPECT_EQ(a, test::readBytes(dir.file("b.png")));
  ASSERT_GT(a.size(), 33u);
  EXPECT_EQ(a[24], 8) << "bit depth";    // IHDR data starts at byte 16: w, h, depth, colour type
  EXPECT_EQ(a[25], 6) << "colour type";  // RGBA
  const std::string text(a.begin(), a.end());
  EXPECT_NE(text.find("sRGB"), std::string::npos);
  expectSameAsOiio(a, "a.png");
}

// The module cannot be loaded: a clear error naming the path and what was wrong; PNG and JPEG
// do not need it.
TEST(ImageCodec, ModuleLoadFailuresSayWhy) {
  std::string why;
  EXPECT_EQ(tryLoadOiioModule("/nonexistent/libmoire_oiio.so", &why), nullptr);
  EXPECT_NE(why.find("/nonexistent/libmoire_oiio.so"), std::string::npos) << why;
  // A shared library that is not the module.
  why.clear();
  EXPECT_EQ(tryLoadOiioModule("libpng16.so.16", &why), nullptr);
  EXPECT_NE(why.find("no moire_oiio_api"), std::string::npos) << why;
  why.clear();
  EXPECT_NE(tryLoadOiioModule(MOIRE_OIIO_MODULE_PATH, &why), nullptr) << why;
}

}  // namespace
}  // namespace moire

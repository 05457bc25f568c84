// libpng's classic API: its errors longjmp to the setjmp of the function that called it
// (libpng manual, "Setting up error handling"), so the functions that call libpng hold no C++
// object with a destructor and the png_struct is owned by a guard outside them.
#include "io/png_codec.hpp"

#include <png.h>

#include <csetjmp>
#include <cstring>

#include "core/error.hpp"

namespace moire {
namespace {

// Messages out of libpng's callbacks; the error handler longjmps after storing its text.
struct Messages {
  std::string error, warnings;
};

void onError(png_structp png, png_const_charp msg) {
  static_cast<Messages*>(png_get_error_ptr(png))->error = msg ? msg : "unknown libpng error";
  png_longjmp(png, 1);
}

void onWarning(png_structp png, png_const_charp msg) {
  std::string& w = static_cast<Messages*>(png_get_error_ptr(png))->warnings;
  if (w.size() < 4096) w += (w.empty() ? "" : "; ") + std::string("libpng warning: ") + msg;
}

class PngReader {
 public:
  explicit PngReader(const std::vector<uint8_t>& bytes) : bytes_(bytes) {
    png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, &msg_, onError, onWarning);
    if (png_) info_ = png_create_info_struct(png_);
  }
  ~PngReader() { png_destroy_read_struct(&png_, info_ ? &info_ : nullptr, nullptr); }
  PngReader(const PngReader&) = delete;
  PngReader& operator=(const PngReader&) = delete;

  // The header and the transforms of OIIO 2.4's PNG reader (png_pvt.h read_info): palette to
  // RGB, grey 1/2/4-bit to 8, tRNS to alpha, 16-bit little-endian. Then the result's layout.
  bool readHeader() {
    if (!png_ || !info_) return fail("out of memory");
    if (setjmp(png_jmpbuf(png_))) return false;
    png_set_read_fn(png_, this, readBytes);
    png_read_info(png_, info_);
    const int colour = png_get_color_type(png_, info_);
    const int depth = png_get_bit_depth(png_, info_);
    if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png_);
    if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png_);
    if (png_get_valid(png_, info_, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png_);
    if (depth == 16) png_set_swap(png_);  // PNG stores 16-bit samples big-endian (PNG 7.1)
    png_set_interlace_handling(png_);
    png_read_update_info(png_, info_);
    width = static_cast<int>(png_get_image_width(png_, info_));
    height = static_cast<int>(png_get_image_height(png_, info_));
    channels = png_get_channels(png_, info_);
    sixteen = png_get_bit_depth(png_, info_) == 16;
    return true;
  }
  // Every row into `rows` (height pointers, each to width x channels samples).
  bool readRows(png_bytepp rows) {
    if (setjmp(png_jmpbuf(png_))) return false;
    png_read_image(png_, rows);
    png_read_end(png_, nullptr);
    return true;
  }
  const Messages& messages() const { return msg_; }

  int width = 0, height = 0, channels = 0;
  bool sixteen = false;

 private:
  bool fail(const char* why) {
    msg_.error = why;
    return false;
  }
  static void readBytes(png_structp png, png_bytep out, png_size_t n) {
    auto* self = static_cast<PngReader*>(png_get_io_ptr(png));
    if (n > self->bytes_.size() - self->pos_) png_error(png, "Read Error: the data ends early");
    std::memcpy(out, self->bytes_.data() + self->pos_, n);
    self->pos_ += n;
  }
  const std::vector<uint8_t>& bytes_;
  size_t pos_ = 0;
  Messages msg_;
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

class PngWriter {
 public:
  PngWriter() {
    png_ = png_create_write_struct(PNG_LIBPNG_VER_STRING, &msg_, onError, onWarning);
    if (png_) info_ = png_create_info_struct(png_);
  }
  ~PngWriter() { png_destroy_write_struct(&png_, info_ ? &info_ : nullptr); }
  PngWriter(const PngWriter&) = delete;
  PngWriter& operator=(const PngWriter&) = delete;

  bool write(png_bytepp rows, int width, int height) {
    if (!png_ || !info_) {
      msg_.error = "out of memory";
      return false;
    }
    if (setjmp(png_jmpbuf(png_))) return false;
    png_set_write_fn(png_, this, writeBytes, nullptr);
    png_set_IHDR(png_, info_, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png_, info_, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png_, info_);
    png_write_image(png_, rows);
    png_write_end(png_, nullptr);
    return true;
  }
  std::vector<uint8_t> out;
  const Messages& messages() const { return msg_; }

 private:
  static void writeBytes(png_structp png, png_bytep data, png_size_t n) {
    auto& o = static_cast<PngWriter*>(png_get_io_ptr(png))->out;
    o.insert(o.end(), data, data + n);
  }
  Messages msg_;
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

}  // namespace

DecodedPixels decodePng(const std::vector<uint8_t>& bytes, const std::string& name,
                        std::string* warnings) {
  PngReader r(bytes);
  if (!r.readHeader())
    throw InputError(name, "", "cannot decode image: PNG: " + r.messages().error);
  checkDecodeSize(r.width, r.height, r.channels, name);
  DecodedPixels p;
  p.width = r.width;
  p.height = r.height;
  p.channels = r.channels;
  const size_t rowSamples = static_cast<size_t>(r.width) * static_cast<size_t>(r.channels);
  const size_t n = rowSamples * static_cast<size_t>(r.height);
  std::vector<png_bytep> rows(static_cast<size_t>(r.height));
  if (r.sixteen) {
    p.base = DecodedPixels::Base::U16;
    p.u16.resize(n);
    for (size_t y = 0; y < rows.size(); ++y)
      rows[y] = reinterpret_cast<png_bytep>(p.u16.data() + y * rowSamples);
  } else {
    p.u8.resize(n);
    for (size_t y = 0; y < rows.size(); ++y) rows[y] = p.u8.data() + y * rowSamples;
  }
  if (!r.readRows(rows.data()))
    throw InputError(name, "", "cannot decode image: PNG: " + r.messages().error);
  if (warnings) *warnings = r.messages().warnings;
  return p;
}

std::vector<uint8_t> encodePng8(const std::vector<uint8_t>& rgba, int width, int height,
                                const std::string& name) {
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (size_t y = 0; y < rows.size(); ++y)
    rows[y] = const_cast<png_bytep>(rgba.data() + y * static_cast<size_t>(width) * 4);
  PngWriter w;
  if (!w.write(rows.data(), width, height))
    throw InputError(name, "", "cannot write image: PNG: " + w.messages().error);
  return std::move(w.out);
}

}  // namespace moire

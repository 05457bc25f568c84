// libjpeg's errors longjmp back to the setjmp of the function that called it (libjpeg's
// example.txt, "error handling"): those functions hold no C++ object with a destructor, and the
// decompressor is owned by a guard outside them.
#include "io/jpeg_codec.hpp"

#include <csetjmp>
#include <cstdio>
// After <cstdio>: jpeglib.h uses FILE and size_t without including their headers.
#include <jpeglib.h>

#include "core/error.hpp"

namespace moire {
namespace {

struct ErrorManager {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void onError(j_common_ptr c) {
  auto* e = reinterpret_cast<ErrorManager*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

// emit_message: warnings (level -1: corrupt data libjpeg recovers from, a cut file filled with
// grey) and trace messages are not reported, as OIIO 2.4's reader did not report them.
void onMessage(j_common_ptr, int) {}

class JpegReader {
 public:
  explicit JpegReader(const std::vector<uint8_t>& bytes) : bytes_(bytes) {
    cinfo_.err = jpeg_std_error(&err_.mgr);
    err_.mgr.error_exit = onError;
    err_.mgr.emit_message = onMessage;
    err_.message[0] = '\0';
    jpeg_create_decompress(&cinfo_);
  }
  ~JpegReader() { jpeg_destroy_decompress(&cinfo_); }
  JpegReader(const JpegReader&) = delete;
  JpegReader& operator=(const JpegReader&) = delete;

  bool start() {
    if (setjmp(err_.jump)) return false;
    jpeg_mem_src(&cinfo_, bytes_.data(), static_cast<unsigned long>(bytes_.size()));
    jpeg_read_header(&cinfo_, TRUE);
    cmyk = cinfo_.jpeg_color_space == JCS_CMYK || cinfo_.jpeg_color_space == JCS_YCCK;
    cinfo_.out_color_space = cmyk ? JCS_CMYK : cinfo_.num_components == 1 ? JCS_GRAYSCALE : JCS_RGB;
    jpeg_calc_output_dimensions(&cinfo_);
    width = static_cast<int>(cinfo_.output_width);
    height = static_cast<int>(cinfo_.output_height);
    components = cinfo_.out_color_components;
    return true;
  }
  // Rows into `out` (height x width x components bytes); jpeg_start_decompress first, which for a
  // progressive JPEG allocates its coefficients, so only after the caller checked the size.
  bool decode(uint8_t* out) {
    if (setjmp(err_.jump)) return false;
    jpeg_start_decompress(&cinfo_);
    const size_t stride =
        static_cast<size_t>(cinfo_.output_width) * static_cast<size_t>(cinfo_.output_components);
    while (cinfo_.output_scanline < cinfo_.output_height) {
      JSAMPROW row = out + static_cast<size_t>(cinfo_.output_scanline) * stride;
      jpeg_read_scanlines(&cinfo_, &row, 1);
    }
    jpeg_finish_decompress(&cinfo_);
    return true;
  }
  const char* message() const { return err_.message[0] ? err_.message : "unknown libjpeg error"; }

  int width = 0, height = 0, components = 0;
  bool cmyk = false;

 private:
  const std::vector<uint8_t>& bytes_;
  jpeg_decompress_struct cinfo_{};
  ErrorManager err_{};
};

// OIIO 2.4's cmyk_to_rgb: JPEG's (Adobe) CMYK is stored inverted, so R = C x K in [0, 1]; each
// product back to 8 bits rounded to nearest.
std::vector<uint8_t> cmykToRgb(const std::vector<uint8_t>& cmyk, size_t pixels) {
  std::vector<uint8_t> rgb(pixels * 3);
  const auto f = [](uint8_t v) { return static_cast<float>(v) * (1.0f / 255.0f); };
  for (size_t i = 0; i < pixels; ++i) {
    const float k = f(cmyk[i * 4 + 3]);
    for (size_t c = 0; c < 3; ++c) {
      const float v = f(cmyk[i * 4 + c]) * k;
      rgb[i * 3 + c] = static_cast<uint8_t>(v * 255.0f + 0.5f);
    }
  }
  return rgb;
}

}  // namespace

DecodedPixels decodeJpeg(const std::vector<uint8_t>& bytes, const std::string& name) {
  JpegReader r(bytes);
  if (!r.start())
    throw InputError(name, "", std::string("cannot decode image: JPEG error: ") + r.message());
  checkDecodeSize(r.width, r.height, r.cmyk ? 3 : r.components, name);
  DecodedPixels p;
  p.width = r.width;
  p.height = r.height;
  const size_t pixels = static_cast<size_t>(r.width) * static_cast<size_t>(r.height);
  p.u8.resize(pixels * static_cast<size_t>(r.components));
  if (!r.decode(p.u8.data()))
    throw InputError(name, "", std::string("cannot decode image: JPEG error: ") + r.message());
  p.channels = r.cmyk ? 3 : r.components;
  if (r.cmyk) p.u8 = cmykToRgb(p.u8, pixels);
  return p;
}

}  // namespace moire

// Image files through OpenImageIO. Textures are decoded from memory (the glTF loader hands over
// the encoded bytes), render output is written atomically (temporary name, then rename).
#include "io/image_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "core/error.hpp"
#include "core/limits.hpp"

namespace moire {
namespace {

namespace fs = std::filesystem;

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// OIIO picks the reader by the file name's extension first. Encoded bytes from a glTF come with a
// URI that may have none (data URIs, buffer views), so name them by their signature instead.
std::string nameForSignature(const std::vector<uint8_t>& b) {
  auto starts = [&](std::initializer_list<uint8_t> sig) {
    return b.size() >= sig.size() && std::equal(sig.begin(), sig.end(), b.begin());
  };
  if (starts({0x89, 'P', 'N', 'G'})) return "image.png";
  if (starts({0xFF, 0xD8, 0xFF})) return "image.jpg";
  if (starts({'R', 'I', 'F', 'F'})) return "image.webp";
  if (starts({0x76, 0x2F, 0x31, 0x01})) return "image.exr";
  if (starts({'#', '?'})) return "image.hdr";
  return "image.png";  // unknown: let OIIO's fallback probe every reader
}

// Config shared by every reader: keep alpha unassociated. OIIO premultiplies PNG colour by alpha
// on read unless told otherwise, but glTF textures are straight alpha (glTF 2.0 spec, 3.9.2: the
// alpha channel is coverage, colour is not premultiplied).
OIIO::ImageSpec readerConfig() {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  return config;
}

std::string oiioError(const OIIO::ImageInput* in) {
  std::string e = in ? in->geterror() : std::string();
  if (e.empty()) e = OIIO::geterror();
  return e.empty() ? "unknown error" : e;
}

// Reads the whole first subimage as `count` floats or 16/8-bit ints per pixel, in RGBA order.
struct Pixels {
  int width = 0, height = 0, channels = 0;
  OIIO::TypeDesc::BASETYPE base = OIIO::TypeDesc::UINT8;
  std::vector<uint8_t> u8;
  std::vector<uint16_t> u16;
  std::vector<float> f32;
};

Pixels readPixels(OIIO::ImageInput* in, const std::string& name, bool wantFloat) {
  const OIIO::ImageSpec& spec = in->spec();
  Pixels p;
  p.width = spec.width;
  p.height = spec.height;
  p.channels = spec.nchannels;
  if (p.width <= 0 || p.height <= 0 || p.channels <= 0)
    throw InputError(name, "",
                     "image has no pixels (" + std::to_string(p.width) + " x " +
                         std::to_string(p.height) + ", " + std::to_string(p.channels) +
                         " channels)");
  // The header's size is checked before a byte is allocated: a 40-byte PNG may claim
  // 65536 x 65536 (16 GiB as RGBA8).
  const uint32_t maxSize = loadLimits().maxImageSize;
  if (static_cast<uint32_t>(p.width) > maxSize || static_cast<uint32_t>(p.height) > maxSize)
    throw InputError(name, "",
                     "image is " + std::to_string(p.width) + " x " + std::to_string(p.height) +
                         ", larger than --max-image-size " + std::to_string(maxSize));
  const size_t n = static_cast<size_t>(p.width) * static_cast<size_t>(p.height) *
                   static_cast<size_t>(p.channels);
  if (n > loadLimits().maxAssetMemory / sizeof(float))
    throw InputError(name, "",
                     std::to_string(p.width) + " x " + std::to_string(p.height) + " x " +
                         std::to_string(p.channels) + " channels is over --max-asset-memory " +
                         std::to_string(loadLimits().maxAssetMemory) + " bytes");
  const auto src = static_cast<OIIO::TypeDesc::BASETYPE>(spec.format.basetype);
  bool ok = false;
  if (!wantFloat && (src == OIIO::TypeDesc::UINT8 || src == OIIO::TypeDesc::INT8)) {
    p.base = OIIO::TypeDesc::UINT8;
    p.u8.resize(n);
    ok = in->read_image(0, 0, 0, p.channels, OIIO::TypeDesc::UINT8, p.u8.data());
  } else if (!wantFloat && (src == OIIO::TypeDesc::UINT16 || src == OIIO::TypeDesc::INT16)) {
    // Read 16 bits and round to 8 ourselves, so the conversion is known exactly.
    p.base = OIIO::TypeDesc::UINT16;
    p.u16.resize(n);
    ok = in->read_image(0, 0, 0, p.channels, OIIO::TypeDesc::UINT16, p.u16.data());
  } else {
    p.base = OIIO::TypeDesc::FLOAT;
    p.f32.resize(n);
    ok = in->read_image(0, 0, 0, p.channels, OIIO::TypeDesc::FLOAT, p.f32.data());
  }
  if (!ok) throw InputError(name, "", "cannot decode image: " + oiioError(in));
  return p;
}

uint8_t toByte(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (v >= 1.0f) return 255;
  return static_cast<uint8_t>(std::floor(v * 255.0f + 0.5f));
}

// Expands grey, grey+alpha and RGB to RGBA (glTF 2.0 spec, 3.8.4.4 gives channel meaning:
// greyscale images replicate the one channel; absent alpha is 1).
template <class T, class Out, class Conv>
void expandRgba(const std::vector<T>& in, int channels, size_t pixels, Out one,
                std::vector<Out>& out, Conv conv) {
  out.resize(pixels * 4);
  const size_t c = static_cast<size_t>(channels);
  for (size_t i = 0; i < pixels; ++i) {
    const T* s = &in[i * c];
    Out* d = &out[i * 4];
    if (c == 1 || c == 2) {
      d[0] = d[1] = d[2] = conv(s[0]);
      d[3] = c == 2 ? conv(s[1]) : one;
    } else {
      d[0] = conv(s[0]);
      d[1] = conv(s[1]);
      d[2] = conv(s[2]);
      d[3] = c >= 4 ? conv(s[3]) : one;
    }
  }
}

Image toImage8(const Pixels& p, const std::string& name) {
  Image img;
  img.name = name;
  img.width = p.width;
  img.height = p.height;
  img.format = PixelFormat::RGBA8_UNORM;  // the loader decides sRGB vs UNORM per texture
  const size_t count = static_cast<size_t>(p.width) * static_cast<size_t>(p.height);
  if (p.base == OIIO::TypeDesc::UINT8)
    expandRgba(p.u8, p.channels, count, uint8_t{255}, img.data, [](uint8_t v) { return v; });
  else if (p.base == OIIO::TypeDesc::UINT16)
    expandRgba(p.u16, p.channels, count, uint8_t{255}, img.data, [](uint16_t v) {
      return static_cast<uint8_t>((static_cast<uint32_t>(v) * 255u + 32767u) / 65535u);
    });
  else
    expandRgba(p.f32, p.channels, count, uint8_t{255}, img.data, toByte);
  return img;
}

// libpng (inside OIIO's PNG reader) prints "libpng error: ..." straight to stderr before OIIO
// turns the failure into an error string, which would give the user two messages for one bad
// image. While a decoder runs, stderr goes to a temporary file; on success anything it printed
// (libpng warnings) is passed on, on failure it is dropped because the InputError carries OIIO's
// text of the same failure. Image decoding runs on one thread (the loader), so swapping fd 2 is
// safe here.
#if defined(__SANITIZE_ADDRESS__)
#define MOIRE_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MOIRE_SANITIZED 1
#endif
#endif

class StderrCapture {
 public:
  StderrCapture() {
#ifdef MOIRE_SANITIZED
    // A sanitizer report from inside a decoder would land in the temporary file and be lost
    // (the long fuzz run's first finding had no report for that reason): no capture there.
    return;
#endif
    std::fflush(stderr);
    tmp_ = std::tmpfile();
    saved_ = tmp_ ? dup(STDERR_FILENO) : -1;
    if (saved_ >= 0) dup2(fileno(tmp_), STDERR_FILENO);
  }
  ~StderrCapture() {
    restore(false);
  }
  void passOn() {
    restore(true);
  }

 private:
  void restore(bool forward) {
    if (saved_ < 0) return;
    std::fflush(stderr);
    dup2(saved_, STDERR_FILENO);
    close(saved_);
    saved_ = -1;
    if (forward) {
      std::rewind(tmp_);
      char buf[4096];
      size_t n;
      while ((n = std::fread(buf, 1, sizeof buf, tmp_)) > 0) std::fwrite(buf, 1, n, stderr);
    }
    std::fclose(tmp_);
    tmp_ = nullptr;
  }
  std::FILE* tmp_ = nullptr;
  int saved_ = -1;
};

Image decodeOpened(std::unique_ptr<OIIO::ImageInput> in, const std::string& name) {
  if (!in) throw InputError(name, "", "cannot decode image: " + oiioError(nullptr));
  Image img = toImage8(readPixels(in.get(), name, false), name);
  in->close();
  return img;
}

void requireFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "file not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "not a regular file");
}

}  // namespace

namespace {

// A PNG without its iCCP chunks. OpenImageIO 2.4's decode_icc_profile reads past the end of a
// malformed profile (heap-buffer-overflow found by tests/fuzz/fuzz_image.cpp, docs/TESTING.md);
// moire never uses embedded profiles (glTF 2.0 3.9.2: base colour textures are sRGB), so the
// chunk is dropped before OIIO sees the bytes. A chunk whose length runs past the end of the data
// (a cut file, or a lying length) ends the copy there: libpng would otherwise allocate the claimed
// length first (1.7 GB for a 60 KB input, found by the same fuzzer as an out-of-memory) and the
// image is unreadable either way, so libpng still reports it as truncated.
std::vector<uint8_t> withoutIccProfile(const std::vector<uint8_t>& b) {
  static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() < 8 || !std::equal(sig, sig + 8, b.begin())) return b;
  std::vector<uint8_t> out(b.begin(), b.begin() + 8);
  size_t at = 8;
  while (at + 12 <= b.size()) {
    const uint64_t len = uint64_t(b[at]) << 24 | uint64_t(b[at + 1]) << 16 |
                         uint64_t(b[at + 2]) << 8 | uint64_t(b[at + 3]);
    if (len > b.size() - at - 12) return out;  // cut or lying length: stop before the chunk
    const size_t end = at + 12 + static_cast<size_t>(len);
    if (std::memcmp(&b[at + 4], "iCCP", 4) != 0)
      out.insert(out.end(), b.begin() + at, b.begin() + end);
    at = end;
  }
  out.insert(out.end(), b.begin() + at, b.end());
  return out;
}

}  // namespace

Image decodeImage8(const std::vector<uint8_t>& input, const std::string& name) {
  if (input.empty()) throw InputError(name, "", "cannot decode image: no data");
  const std::vector<uint8_t> bytes = withoutIccProfile(input);
  // IOMemReader reads the caller's buffer in place: no copy, no temporary file.
  // OIIO's readers find the proxy in the "oiio:ioproxy" config attribute (OIIO docs, "Custom I/O
  // proxies"); the file name only selects the reader.
  OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
  OIIO::Filesystem::IOProxy* proxy = &reader;
  OIIO::ImageSpec config = readerConfig();
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  StderrCapture quiet;
  Image img = decodeOpened(OIIO::ImageInput::open(nameForSignature(bytes), &config), name);
  quiet.passOn();
  return img;
}

Image readImage8(const std::string& path) {
  requireFile(path);
  const OIIO::ImageSpec config = readerConfig();
  StderrCapture quiet;
  Image img = decodeOpened(OIIO::ImageInput::open(path, &config), path);
  quiet.passOn();
  return img;
}

ImageF readImageLinear(const std::string& path) {
  requireFile(path);
  const OIIO::ImageSpec config = readerConfig();
  StderrCapture quiet;
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw InputError(path, "", "cannot read image: " + oiioError(nullptr));
  // Integer files (8- and 16-bit PNG, JPEG) hold sRGB-encoded colour by convention; float files
  // (EXR, HDR) hold linear values.
  const OIIO::TypeDesc fmt = in->spec().format;
  const bool encoded = fmt.basetype != OIIO::TypeDesc::FLOAT &&
                       fmt.basetype != OIIO::TypeDesc::HALF &&
                       fmt.basetype != OIIO::TypeDesc::DOUBLE;
  const Pixels p = readPixels(in.get(), path, true);
  in->close();
  quiet.passOn();
  ImageF out;
  out.width = p.width;
  out.height = p.height;
  const size_t count = static_cast<size_t>(p.width) * static_cast<size_t>(p.height);
  expandRgba(p.f32, p.channels, count, 1.0f, out.pixels, [](float v) { return v; });
  if (encoded)
    for (size_t i = 0; i < out.pixels.size(); ++i)
      if (i % 4 != 3) out.pixels[i] = srgbToLinear(out.pixels[i]);  // alpha is never encoded
  return out;
}

void writeImage(const ImageF& image, const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".png" && ext != ".exr")
    throw InputError(path, "", "unsupported output format \"" + ext + "\" (use .png or .exr)");
  if (image.empty() || image.pixels.size() !=
                           static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * 4)
    throw InputError(path, "", "nothing to write: the image is empty or malformed");
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(path, "", "output folder \"" + folder.string() + "\" does not exist");

  // The temporary keeps the extension so OIIO picks the same writer.
  const fs::path tmp =
      folder / (target.stem().string() + ".tmp-" + std::to_string(::getpid()) + ext);
  const bool png = ext == ".png";
  OIIO::ImageSpec spec(image.width, image.height, 4,
                       png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  // Our alpha is straight (not premultiplied); without this OIIO's PNG writer would divide colour
  // by alpha before writing.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  spec.attribute("oiio:ColorSpace", png ? "sRGB" : "Linear");
  // OIIO's EXR writer stamps the current time into capDate unless DateTime is given; an empty
  // one keeps the same image the same file (issue 10: byte-identical output across runs).
  if (!png) spec.attribute("DateTime", "");

  std::vector<uint8_t> bytes;
  if (png) {
    bytes.resize(image.pixels.size());
    for (size_t i = 0; i < bytes.size(); ++i) {
      const float v = image.pixels[i];
      bytes[i] = toByte(i % 4 == 3 ? v : linearToSrgb(v));  // linearToSrgb clamps to [0, 1]
    }
  }
  const void* data =
      png ? static_cast<const void*>(bytes.data()) : static_cast<const void*>(image.pixels.data());

  auto fail = [&](const std::string& why) {
    std::error_code rmErr;
    fs::remove(tmp, rmErr);  // never leave a partial file behind
    throw InputError(path, "", "cannot write image: " + why);
  };
  {
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) fail(OIIO::geterror());
    if (!out->open(tmp.string(), spec)) fail(out->geterror());
    if (!out->write_image(spec.format, data)) {
      const std::string e = out->geterror();
      out->close();
      fail(e);
    }
    if (!out->close()) fail(out->geterror());
  }
  fs::rename(tmp, target, ec);
  if (ec) fail("cannot rename " + tmp.string() + ": " + ec.message());
}

bool looksLikeImage(const std::string& path) {
  std::string ext = lowerExtension(path);
  if (ext.empty()) return false;
  ext = ext.substr(1);
  for (const auto& [format, exts] : OIIO::get_extension_map())
    if (std::find(exts.begin(), exts.end(), ext) != exts.end()) return true;
  return false;
}

}  // namespace moire

// Image files: PNG and JPEG through libpng and libjpeg (png_codec, jpeg_codec), OpenEXR, Radiance
// HDR and WebP through OpenImageIO in moire's OpenImageIO module, opened on first use
// (oiio_loader). Textures are decoded from memory (the glTF loader hands over the encoded bytes),
// render output is written atomically (temporary name, then rename).
#include "io/image_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iterator>
// After <cstdio>: jpeglib.h uses FILE and size_t without including their headers.
#include <jpeglib.h>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "io/decoded_pixels.hpp"
#include "io/jpeg_codec.hpp"
#include "io/oiio_loader.hpp"
#include "io/png_codec.hpp"

namespace moire {
namespace {

namespace fs = std::filesystem;

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Reads an image opened by the OpenImageIO module: 8- and 16-bit sources as such, everything else
// (and everything when `wantFloat`) as float, after the size check.
DecodedPixels readWithModule(oiio::Reader& in, const std::string& name, bool wantFloat) {
  const oiio::Header h = in.header();
  checkDecodeSize(h.width, h.height, h.channels, name);
  DecodedPixels p;
  p.width = h.width;
  p.height = h.height;
  p.channels = h.channels;
  p.encoded = h.source != oiio::Source::Float;
  const size_t n = static_cast<size_t>(p.width) * static_cast<size_t>(p.height) *
                   static_cast<size_t>(p.channels);
  bool ok = false;
  if (!wantFloat && h.source == oiio::Source::Int8) {
    p.base = DecodedPixels::Base::U8;
    p.u8.resize(n);
    ok = in.read(oiio::Base::U8, p.u8.data());
  } else if (!wantFloat && h.source == oiio::Source::Int16) {
    // Read 16 bits and round to 8 ourselves, so the conversion is known exactly.
    p.base = DecodedPixels::Base::U16;
    p.u16.resize(n);
    ok = in.read(oiio::Base::U16, p.u16.data());
  } else {
    p.base = DecodedPixels::Base::F32;
    p.f32.resize(n);
    ok = in.read(oiio::Base::F32, p.f32.data());
  }
  if (!ok) throw InputError(name, "", "cannot decode image: " + in.error());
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

Image toImage8(const DecodedPixels& p, const std::string& name) {
  Image img;
  img.name = name;
  img.width = p.width;
  img.height = p.height;
  img.format = PixelFormat::RGBA8_UNORM;  // the loader decides sRGB vs UNORM per texture
  const size_t count = static_cast<size_t>(p.width) * static_cast<size_t>(p.height);
  if (p.base == DecodedPixels::Base::U8)
    expandRgba(p.u8, p.channels, count, uint8_t{255}, img.data, [](uint8_t v) { return v; });
  else if (p.base == DecodedPixels::Base::U16)
    expandRgba(p.u16, p.channels, count, uint8_t{255}, img.data, [](uint16_t v) {
      return static_cast<uint8_t>((static_cast<uint32_t>(v) * 255u + 32767u) / 65535u);
    });
  else
    expandRgba(p.f32, p.channels, count, uint8_t{255}, img.data, toByte);
  return img;
}

// The libraries under OpenImageIO's readers (OpenEXR, libwebp) may print to stderr before OIIO
// turns a failure into an error string, which would give the user two messages for one bad
// image. While the module decodes, stderr goes to a temporary file; on success anything printed
// is passed on, on failure it is dropped because the InputError carries OIIO's text of the same
// failure. (libpng and libjpeg, called directly, report through their own handlers.) Image
// decoding runs on one thread (the loader), so swapping fd 2 is safe here.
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
  // After a successful decode: what the decoder printed (libpng's and libjpeg's warnings) goes
  // on as one moire warning line naming the image, or into `*into` for the caller to report.
  void passOn(const std::string& name, std::string* into = nullptr) {
    restore(true);
    std::string text;
    for (char c : captured_) {
      if (c == '\n' || c == '\r') {
        if (!text.empty() && text.back() != ' ') text += "; ";
      } else {
        text += c;
      }
    }
    while (!text.empty() && (text.back() == ' ' || text.back() == ';')) text.pop_back();
    if (into)
      *into = text;
    else if (!text.empty())
      std::fprintf(stderr, "moire: warning: %s: decoder: %s\n", name.c_str(), text.c_str());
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
      // At most 4 KiB of it: a corrupt file can make a decoder warn once per row.
      while ((n = std::fread(buf, 1, sizeof buf, tmp_)) > 0 && captured_.size() < 4096)
        captured_.append(buf, n);
    }
    std::fclose(tmp_);
    tmp_ = nullptr;
  }
  std::FILE* tmp_ = nullptr;
  int saved_ = -1;
  std::string captured_;
};

void requireFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "file not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "not a regular file");
}

}  // namespace

namespace {

// The formats moire hands to OpenImageIO, told apart by their signature. Every other reader is
// refused: several of OIIO 2.4's readers (PNG, JPEG, PSD, TIFF) pass an embedded ICC profile to
// decode_icc_profile, which reads past the end of a malformed one (docs/TESTING.md), and OIIO's
// fallback that probes every reader for a file its first choice cannot open would reach them all.
// glTF 2.0 3.9.2 allows PNG and JPEG textures; outputs and environment maps are PNG, EXR or HDR.
// WebP (EXT_texture_webp) too: OIIO 2.4's WebP reader keeps an ICC profile as an attribute
// without decoding it, and its size is checked before it opens (checkWebpSize).
enum class Format { Png, Jpeg, Exr, Hdr, Webp, Unknown };

Format formatOf(const uint8_t* b, size_t n) {
  auto starts = [&](std::initializer_list<uint8_t> sig) {
    return n >= sig.size() && std::equal(sig.begin(), sig.end(), b);
  };
  if (starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'})) return Format::Png;
  if (starts({0xFF, 0xD8, 0xFF})) return Format::Jpeg;
  if (starts({0x76, 0x2F, 0x31, 0x01})) return Format::Exr;  // OpenEXR file layout: magic 20000630
  if (starts({'#', '?'})) return Format::Hdr;                // Radiance: "#?RADIANCE" / "#?RGBE"
  // RIFF container: "RIFF", 4-byte size, "WEBP" (Google's WebP Container Specification).
  if (starts({'R', 'I', 'F', 'F'}) && n >= 12 && std::equal(b + 8, b + 12, "WEBP"))
    return Format::Webp;
  return Format::Unknown;
}

// The OIIO plugin of each format (ImageInput::create picks it by this "extension").
const char* pluginOf(Format f) {
  switch (f) {
    case Format::Png:
      return "png";
    case Format::Jpeg:
      return "jpeg";
    case Format::Exr:
      return "openexr";
    case Format::Hdr:
      return "hdr";
    case Format::Webp:
      return "webp";
    case Format::Unknown:
      break;
  }
  return "";
}

// A PNG without its iCCP chunks. OpenImageIO 2.4's decode_icc_profile reads past the end of a
// malformed profile (heap-buffer-overflow found by tests/fuzz/fuzz_image.cpp, docs/TESTING.md);
// moire never uses embedded profiles (glTF 2.0 3.9.2: base colour textures are sRGB), so the
// chunk is dropped before OIIO sees the bytes. A chunk whose length runs past the end of the data
// (a cut file, or a lying length) ends the copy there: libpng would otherwise allocate the claimed
// length first (1.7 GB for a 60 KB input, found by the same fuzzer as an out-of-memory) and the
// image is unreadable either way, so libpng still reports it as truncated.
std::vector<uint8_t> pngWithoutIccProfile(const std::vector<uint8_t>& b) {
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

// A JPEG whose ICC profile OIIO does not see. OIIO's JPEG reader takes the profile from the
// APP2 markers libjpeg saved whose data starts "ICC_PROFILE\0" (ICC.1 Annex B.4) and hands it to
// the same decode_icc_profile. Every occurrence of that 12-byte signature in the file is renamed
// "ICC_DROPPED\0", same length: whatever libjpeg takes for a marker, a saved marker's data is
// bytes of the file, so none can start with the signature, and nothing else moves. Walking the
// markers to drop the segments instead failed twice under the fuzzer: it stopped at the first SOS
// while libjpeg reads the markers between a progressive JPEG's scans, and it stopped at a
// segment length below 2 while libjpeg takes that as an empty segment and reads on (a COM of
// length 0 before the profile). Outside a marker the signature is a coincidence of 12 bytes
// (entropy-coded data would change a few pixels, a comment its text).
std::vector<uint8_t> jpegWithoutIccProfile(const std::vector<uint8_t>& b) {
  static const char kIcc[12] = {'I', 'C', 'C', '_', 'P', 'R', 'O', 'F', 'I', 'L', 'E', '\0'};
  static const char kDropped[12] = {'I', 'C', 'C', '_', 'D', 'R', 'O', 'P', 'P', 'E', 'D', '\0'};
  std::vector<uint8_t> out = b;
  for (auto it = std::search(out.begin(), out.end(), std::begin(kIcc), std::end(kIcc));
       it != out.end(); it = std::search(it, out.end(), std::begin(kIcc), std::end(kIcc)))
    it = std::copy(std::begin(kDropped), std::end(kDropped), it);
  return out;
}

// The frame size libjpeg will use, from its own jpeg_read_header (the parser OIIO's reader runs),
// checked against the load limits before OIIO opens the file: OIIO's open calls
// jpeg_start_decompress, which for a progressive or multi-scan JPEG allocates the whole image's
// DCT coefficients (2 bytes a sample) before a pixel is read. A 525-byte progressive JPEG whose
// SOF2 claims 65535 x 65535 made libjpeg allocate 25 GB (an image fuzz finding). Bytes libjpeg
// cannot parse are left for OIIO's reader to report.
struct JpegFrame {
  bool ok = false;
  JDIMENSION width = 0, height = 0;
  int components = 0;
};

struct JpegErrors {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
};

// No C++ object lives between setjmp and the longjmp of error_exit (libjpeg's documented way to
// recover, example.txt "error handling").
void readJpegFrame(const std::vector<uint8_t>& b, JpegFrame* out) {
  jpeg_decompress_struct cinfo;
  JpegErrors err;
  cinfo.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = [](j_common_ptr c) {
    std::longjmp(reinterpret_cast<JpegErrors*>(c->err)->jump, 1);
  };
  err.mgr.output_message = [](j_common_ptr) {};  // warnings: OIIO's reader reports its own
  jpeg_create_decompress(&cinfo);
  if (setjmp(err.jump) == 0) {
    jpeg_mem_src(&cinfo, b.data(), static_cast<unsigned long>(b.size()));
    if (jpeg_read_header(&cinfo, TRUE) == JPEG_HEADER_OK) {
      out->ok = true;
      out->width = cinfo.image_width;
      out->height = cinfo.image_height;
      out->components = cinfo.num_components;
    }
  }
  jpeg_destroy_decompress(&cinfo);
}

// The same limits checkDecodeSize applies after opening: each side within --max-image-size, and
// width x height x channels floats within --max-asset-memory (more than libjpeg's 2 bytes a
// sample of coefficients).
void checkJpegFrame(const std::vector<uint8_t>& b, const std::string& name) {
  JpegFrame f;
  readJpegFrame(b, &f);
  if (!f.ok) return;
  const LoadLimits& lim = loadLimits();
  if (f.width > lim.maxImageSize || f.height > lim.maxImageSize)
    throw InputError(name, "",
                     "cannot decode image: the JPEG frame header (SOF) is " +
                         std::to_string(f.width) + " x " + std::to_string(f.height) +
                         ", larger than --max-image-size " + std::to_string(lim.maxImageSize));
  const uint64_t floats = uint64_t{f.width} * f.height * static_cast<uint64_t>(f.components);
  if (floats > lim.maxAssetMemory / sizeof(float))
    throw InputError(name, "",
                     "cannot decode image: the JPEG frame header (SOF) is " +
                         std::to_string(f.width) + " x " + std::to_string(f.height) + " x " +
                         std::to_string(f.components) + " components, over --max-asset-memory " +
                         std::to_string(lim.maxAssetMemory) + " bytes");
}

// libwebp decodes the whole picture when OIIO opens the file, before checkDecodeSize sees its size:
// the first chunk's size fields are checked against --max-image-size first (WebP Container
// Specification: VP8X canvas width-1 / height-1 as 24-bit fields at byte 24 / 27; VP8L 14-bit
// width-1 / height-1 after the 0x2F signature at byte 20; VP8 14-bit width / height at byte 26
// after the key frame's start code). Anything unreadable is left to libwebp to refuse.
void checkWebpSize(const std::vector<uint8_t>& b, const std::string& name) {
  if (b.size() < 30) return;
  auto le = [&](size_t at, int bytes) {
    uint32_t v = 0;
    for (int k = bytes - 1; k >= 0; --k) v = v << 8 | b[at + static_cast<size_t>(k)];
    return v;
  };
  uint32_t w = 0, h = 0;
  if (std::equal(b.begin() + 12, b.begin() + 16, "VP8X")) {
    w = le(24, 3) + 1;
    h = le(27, 3) + 1;
  } else if (std::equal(b.begin() + 12, b.begin() + 16, "VP8L") && b[20] == 0x2F) {
    const uint32_t bits = le(21, 4);
    w = (bits & 0x3FFF) + 1;
    h = ((bits >> 14) & 0x3FFF) + 1;
  } else if (std::equal(b.begin() + 12, b.begin() + 16, "VP8 ")) {
    w = le(26, 2) & 0x3FFF;
    h = le(28, 2) & 0x3FFF;
  }
  const uint32_t lim = loadLimits().maxImageSize;
  if (w > lim || h > lim)
    throw InputError(name, "",
                     "cannot decode image: the WebP header says " + std::to_string(w) + " x " +
                         std::to_string(h) + ", larger than --max-image-size " +
                         std::to_string(lim));
}

// A little-endian 32-bit integer (OpenEXR stores every number little-endian).
int32_t exrI32(const uint8_t* b) {
  return static_cast<int32_t>(uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 |
                              uint32_t(b[3]) << 24);
}

// What checkExrHeader keeps of one part's header (openexr.com "OpenEXR File Layout", predefined
// attribute types box2i, tiledesc, chlist, compression).
struct ExrPart {
  // dataWindow: max - min + 1. A header without one keeps OpenEXR's default, 64 x 64 (the Imf
  // Header constructor; a later fuzz finding had its name mutated and 3145792-pixel tiles).
  int64_t width = 64, height = 64;
  bool tiled = false;
  uint32_t tileX = 0, tileY = 0;
  uint64_t channels = 0;  // chlist entries
  int compression = -1;
};

// Scan lines in one chunk for each compression (OpenEXR "Compression methods": NONE, RLE, ZIPS
// 1; ZIP, PXR24 16; PIZ, B44, B44A, DWAA 32; DWAB 256). An unknown value is counted at the most;
// OpenEXR refuses it itself.
uint64_t exrLinesPerChunk(int compression) {
  switch (compression) {
    case 0:
    case 1:
    case 2:
      return 1;
    case 3:
    case 5:
      return 16;
    case 4:
    case 6:
    case 7:
    case 8:
      return 32;
    default:
      return 256;
  }
}

// OpenEXR reads an attribute of a predefined type by its type, not by its size field: a box2i is
// 16 bytes whatever the size says, a channel list runs to its empty name, a preview to its
// width x height pixels (Imf Header::readFrom, TypedAttribute<T>::readValueFrom). An attribute
// whose size disagrees with its type puts OpenEXR's reading somewhere else than this walk's: a
// fuzz finding was a 73-byte chlist without its end, after which OpenEXR read attributes this
// walk never saw and allocated a 1.7 GB string. So each such value must be exactly as long as
// its type reads it, and the lengths inside a stringvector must fit it; the file is refused
// otherwise, naming the attribute. Types OpenEXR reads by the size field (string, unknown
// types) are walked by it.
template <class ReadAt>
void checkExrValueLength(const ReadAt& at, uint64_t pos, uint32_t n, const std::string& attr,
                         const std::string& type, const std::string& name) {
  static const std::pair<const char*, uint32_t> kFixed[] = {{"box2i", 16},
                                                            {"box2f", 16},
                                                            {"chromaticities", 32},
                                                            {"compression", 1},
                                                            {"deepImageState", 1},
                                                            {"double", 8},
                                                            {"envmap", 1},
                                                            {"float", 4},
                                                            {"int", 4},
                                                            {"keycode", 28},
                                                            {"lineOrder", 1},
                                                            {"m33f", 36},
                                                            {"m33d", 72},
                                                            {"m44f", 64},
                                                            {"m44d", 128},
                                                            {"rational", 8},
                                                            {"tiledesc", 9},
                                                            {"timecode", 8},
                                                            {"v2i", 8},
                                                            {"v2f", 8},
                                                            {"v2d", 16},
                                                            {"v3i", 12},
                                                            {"v3f", 12},
                                                            {"v3d", 24}};
  auto refuse = [&](const std::string& why) {
    throw InputError(name, "",
                     "cannot decode image: OpenEXR header attribute \"" + attr + "\" (" + type +
                         ") is " + std::to_string(n) + " bytes; " + why);
  };
  for (const auto& [t, size] : kFixed)
    if (type == t) {
      if (n != size) refuse("a " + type + " is " + std::to_string(size));
      return;
    }
  if (type == "chlist") {
    // A list of 18 bytes or more per channel; 1 MiB is some 58000 channels, and a longer list is
    // refused rather than read (an EXR file opened by path may be larger than the asset limit).
    if (n > (1u << 20)) refuse("moire reads channel lists of 1 MiB at most");
    std::vector<uint8_t> b(n);
    if (n > 0 && !at(pos, n, b.data())) return;  // cut: OpenEXR reports it
    // Each channel: name (null-terminated), int pixel type, uchar pLinear, 3 reserved, int
    // xSampling, int ySampling; an empty name ends the list.
    size_t q = 0;
    while (q < b.size() && b[q] != 0) {
      while (q < b.size() && b[q] != 0) ++q;
      q += 1 + 16;  // the name's null, the rest of the entry
    }
    if (q + 1 != b.size()) refuse("its list of channels does not end on its last byte");
  } else if (type == "preview") {
    uint8_t b[8];
    if (n < 8) refuse("a preview is 8 bytes and its pixels");
    if (!at(pos, 8, b)) return;
    const uint64_t pixels =
        uint64_t(static_cast<uint32_t>(exrI32(b))) * uint64_t(static_cast<uint32_t>(exrI32(b + 4)));
    if (8 + 4 * pixels != n)
      refuse("a preview of " + std::to_string(static_cast<uint32_t>(exrI32(b))) + " x " +
             std::to_string(static_cast<uint32_t>(exrI32(b + 4))) + " is " +
             std::to_string(8 + 4 * pixels));
  } else if (type == "floatvector") {
    if (n % 4 != 0) refuse("a floatvector is a whole number of 4-byte floats");
  } else if (type == "stringvector") {
    // Each string: a 4-byte length and that many bytes (OpenEXR resizes a std::string to the
    // length before reading it).
    uint64_t q = 0;
    while (q < n) {
      uint8_t b[4];
      if (n - q < 4) refuse("a string's length is cut at byte " + std::to_string(q));
      if (!at(pos + q, 4, b)) return;
      const int32_t len = exrI32(b);
      if (len < 0 || static_cast<uint64_t>(len) > n - q - 4)
        refuse("a string at byte " + std::to_string(q) + " claims " + std::to_string(len) +
               " bytes");
      q += 4 + static_cast<uint64_t>(len);
    }
  } else if (type == "idmanifest") {
    if (n < 4) refuse("an idmanifest starts with a 4-byte size");
  }
}

// Reads the fields ExrPart keeps from one attribute value of n bytes at pos; false where the value
// is cut short (OpenEXR reports that itself).
template <class ReadAt>
bool readExrField(const ReadAt& at, uint64_t pos, uint32_t n, const std::string& attr,
                  const std::string& type, ExrPart& p) {
  if (attr == "dataWindow" && type == "box2i" && n == 16) {
    uint8_t b[16];
    if (!at(pos, 16, b)) return false;
    // xMin, yMin, xMax, yMax
    p.width = int64_t{exrI32(b + 8)} - exrI32(b) + 1;
    p.height = int64_t{exrI32(b + 12)} - exrI32(b + 4) + 1;
  } else if (attr == "tiles" && type == "tiledesc" && n == 9) {
    uint8_t b[9];
    if (!at(pos, 9, b)) return false;
    p.tiled = true;
    p.tileX = static_cast<uint32_t>(exrI32(b));
    p.tileY = static_cast<uint32_t>(exrI32(b + 4));
  } else if (attr == "compression" && type == "compression" && n == 1) {
    uint8_t c;
    if (!at(pos, 1, &c)) return false;
    p.compression = c;
  } else if (attr == "channels" && type == "chlist") {
    std::vector<uint8_t> b(n);  // at most 1 MiB, and a whole list (checkExrValueLength)
    if (n > 0 && !at(pos, n, b.data())) return false;
    for (size_t q = 0; q < b.size() && b[q] != 0; q += 1 + 16) {
      while (b[q] != 0) ++q;  // the name
      p.channels += 1;
    }
  }
  return true;
}

// The part's header against the load limits, before OpenEXR allocates from it.
void checkExrPart(const ExrPart& p, uint64_t fileSize, const std::string& name) {
  if (p.width <= 0 || p.height <= 0) return;  // OpenEXR refuses it itself
  const LoadLimits& lim = loadLimits();
  const std::string head = "cannot decode image: OpenEXR header attribute ";
  if (p.width > lim.maxImageSize || p.height > lim.maxImageSize)
    throw InputError(name, "",
                     head + "\"dataWindow\" is " + std::to_string(p.width) + " x " +
                         std::to_string(p.height) + ", larger than --max-image-size " +
                         std::to_string(lim.maxImageSize));
  if (p.tiled && (p.tileX == 0 || p.tileY == 0)) return;  // OpenEXR refuses it itself
  if (p.tiled && (p.tileX > lim.maxImageSize || p.tileY > lim.maxImageSize))
    throw InputError(name, "",
                     head + "\"tiles\" is " + std::to_string(p.tileX) + " x " +
                         std::to_string(p.tileY) + " pixels a tile, larger than --max-image-size " +
                         std::to_string(lim.maxImageSize));
  // One chunk's pixels, and the offset table below, in long double: with a raised
  // --max-image-size the products may not fit 64 bits.
  auto count = [](long double v) {
    return std::to_string(static_cast<unsigned long long>(std::min(v, 1.8e19L)));
  };
  // What is allocated at once: OpenEXR's buffer of one chunk (2 or 4 bytes a channel), and for a
  // tiled file OpenImageIO's read_image reads a whole row of tiles into one buffer of floats
  // (a 3 GB allocation in read_tiles for a 497-byte file was a fuzz finding). So 4 bytes a
  // channel, over one chunk of scan lines or one row of tiles.
  const uint64_t rows = p.tiled ? p.tileY : exrLinesPerChunk(p.compression);
  const long double cols = p.tiled
                               ? std::ceil(static_cast<long double>(p.width) / p.tileX) * p.tileX
                               : static_cast<long double>(p.width);
  const long double chunkBytes = cols * rows * 4.0L * static_cast<long double>(p.channels);
  if (chunkBytes > static_cast<long double>(lim.maxAssetMemory))
    throw InputError(name, "",
                     head + "\"channels\": " + std::to_string(p.channels) + " channels of " +
                         count(cols) + " x " + std::to_string(rows) + " pixels (one " +
                         (p.tiled ? "row of tiles" : "chunk") + ") are " + count(chunkBytes) +
                         " bytes as floats, more than --max-asset-memory " +
                         std::to_string(lim.maxAssetMemory));
  // The offset table: 8 bytes per chunk of the first level, which a complete file holds.
  const long double chunks =
      p.tiled ? std::ceil(static_cast<long double>(p.width) / p.tileX) *
                    std::ceil(static_cast<long double>(p.height) / p.tileY)
              : std::ceil(static_cast<long double>(p.height) / static_cast<long double>(rows));
  if (chunks * 8 > static_cast<long double>(fileSize))
    throw InputError(name, "",
                     head + "\"" + std::string(p.tiled ? "tiles" : "dataWindow") + "\" makes " +
                         count(chunks) + " chunks, whose offset table alone (" + count(chunks * 8) +
                         " bytes) is larger than the file (" + std::to_string(fileSize) +
                         " bytes)");
}

// The OpenEXR header walked before OpenEXR reads it: every attribute is its name and type name
// (null-terminated), a 4-byte little-endian size and that many bytes of value; a header ends with
// an empty name, and a multi-part file has one header per part and an empty header last
// (openexr.com "OpenEXR File Layout", "Header"). OpenEXR allocates an attribute's value at its
// claimed size before reading it (a 2 GB std::string for an 1.7 KB input, found by the CI fuzz run
// of tests/fuzz/fuzz_image.cpp as an out-of-memory), so a size beyond the end of the file is
// refused here with the attribute's name. `at(pos, n, dst)` reads n bytes at pos, false past the
// end of the `size` bytes.
//
// A later CI fuzz run found OpenEXR allocating more than 2 GB for a small file with a
// legal attribute layout: a scan-line reader allocates, before a pixel is read, one buffer of
// (dataWindow width x the bytes of all channels) x the lines one chunk holds, and so does each
// compressor it makes (Imf ScanLineInputFile / newCompressor). So each part's header is also
// checked against the limits checkDecodeSize applies after opening (--max-image-size,
// --max-asset-memory), with the attribute named: the data window's size, the tile size, one
// chunk's buffer, and the chunk offset table, which a complete file holds in full.
template <class ReadAt>
void checkExrHeader(const ReadAt& at, uint64_t size, const std::string& name) {
  uint8_t version[4];
  if (!at(4, 4, version)) return;                   // OpenEXR reports a file this short itself
  const bool multiPart = (version[1] & 0x10) != 0;  // version flags bit 12 (0x1000)
  uint64_t pos = 8;
  auto readString = [&](std::string& out) {
    out.clear();
    for (int i = 0; i < 256; ++i) {  // names are at most 255 bytes (long-names flag)
      uint8_t c;
      if (!at(pos, 1, &c)) return false;
      ++pos;
      if (c == 0) return true;
      out.push_back(static_cast<char>(c));
    }
    return false;  // too long: OpenEXR refuses it
  };
  for (int part = 0; part < 1 << 16; ++part) {
    std::string attr, type;
    bool any = false;
    ExrPart p;
    for (;;) {
      if (!readString(attr)) return;  // cut or malformed: OpenEXR says so
      if (attr.empty()) break;        // end of this header
      any = true;
      if (!readString(type)) return;
      uint8_t sz[4];
      if (!at(pos, 4, sz)) return;
      pos += 4;
      const int32_t n = exrI32(sz);
      if (n < 0 || static_cast<uint64_t>(n) > size - std::min(size, pos))
        throw InputError(name, "",
                         "cannot decode image: OpenEXR header attribute \"" + attr + "\" (" + type +
                             ") claims " + std::to_string(n) + " bytes; the file has " +
                             std::to_string(size - std::min(size, pos)) + " left");
      checkExrValueLength(at, pos, static_cast<uint32_t>(n), attr, type, name);
      if (!readExrField(at, pos, static_cast<uint32_t>(n), attr, type, p)) return;
      pos += static_cast<uint64_t>(n);
    }
    if (any) checkExrPart(p, size, name);  // not the empty header that ends a multi-part file
    if (!multiPart || !any) return;        // single part: one header; multi-part: an empty one ends
  }
}

void checkExrBytes(const std::vector<uint8_t>& b, const std::string& name) {
  checkExrHeader(
      [&](uint64_t pos, size_t n, uint8_t* dst) {
        if (pos > b.size() || n > b.size() - pos) return false;
        std::memcpy(dst, b.data() + pos, n);
        return true;
      },
      b.size(), name);
}

void checkExrFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return;  // the reader reports it
  std::error_code ec;
  const uintmax_t size = fs::file_size(path, ec);
  try {
    checkExrHeader(
        [&](uint64_t pos, size_t n, uint8_t* dst) {
          if (ec || pos > size || n > size - pos) return false;
          return std::fseek(f, static_cast<long>(pos), SEEK_SET) == 0 &&
                 std::fread(dst, 1, n, f) == n;
        },
        ec ? 0 : size, path);
  } catch (...) {
    std::fclose(f);
    throw;
  }
  std::fclose(f);
}

// The whole file, bounded by --max-asset-memory before anything is allocated.
std::vector<uint8_t> readFileBytes(const std::string& path) {
  requireFile(path);
  std::error_code ec;
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "", "cannot read: " + ec.message());
  if (size > loadLimits().maxAssetMemory)
    throw InputError(path, "",
                     "file is " + std::to_string(size) + " bytes, more than --max-asset-memory " +
                         std::to_string(loadLimits().maxAssetMemory));
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "", "cannot open: " + std::string(std::strerror(errno)));
  const size_t got = bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  if (got != bytes.size()) throw InputError(path, "", "cannot read the whole file");
  return bytes;
}

const char* formatName(Format f) {
  switch (f) {
    case Format::Exr:
      return "OpenEXR";
    case Format::Hdr:
      return "Radiance HDR";
    case Format::Webp:
      return "WebP";
    default:
      return "this image";
  }
}

InputError unknownFormat(const std::string& name) {
  return InputError(name, "",
                    "cannot decode image: not a PNG, JPEG, WebP, OpenEXR or Radiance HDR file (no "
                    "known signature in its first bytes)");
}

// The format of a file from its first bytes.
Format formatOfFile(const std::string& path) {
  requireFile(path);
  uint8_t head[12] = {};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "", "cannot open: " + std::string(std::strerror(errno)));
  const size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  // formatOf needs 12 bytes for WebP's RIFF header; shorter files are told by their first 8.
  return formatOf(head, n);
}

// A decoder's messages of an image that decoded: into `*into` for the caller, or on as one moire
// warning line naming the image.
void passOnWarnings(const std::string& name, const std::string& text, std::string* into) {
  if (into)
    *into = text;
  else if (!text.empty())
    std::fprintf(stderr, "moire: warning: %s: decoder: %s\n", name.c_str(), text.c_str());
}

// One image opened by the OpenImageIO module the only way moire opens images: its format taken
// from its signature, OIIO's reader for that format alone (no probing of others), the bytes of a
// PNG or JPEG hardened as above and read from memory. OpenEXR and Radiance files given by path
// are opened by path (their readers decode no ICC profile and stream large files).
class ModuleInput {
 public:
  ModuleInput(const std::vector<uint8_t>& bytes, Format fmt, const std::string& name) {
    if (fmt == Format::Unknown) throw unknownFormat(name);
    if (fmt == Format::Exr) checkExrBytes(bytes, name);
    if (fmt == Format::Jpeg) checkJpegFrame(bytes, name);
    if (fmt == Format::Webp) checkWebpSize(bytes, name);
    const oiio::Api& api = oiioModule(name, std::string("reading ") + formatName(fmt));
    bytes_ = hardenedImageBytes(bytes);
    std::string error;
    in_ = api.openMemory(bytes_.data(), bytes_.size(), pluginOf(fmt), name, &error);
    if (!in_) throw InputError(name, "", "cannot decode image: " + error);
  }
  ModuleInput(const std::string& path, Format fmt) {
    if (fmt == Format::Unknown) throw unknownFormat(path);
    if (fmt == Format::Exr) checkExrFile(path);
    const oiio::Api& api = oiioModule(path, std::string("reading ") + formatName(fmt));
    std::string error;
    in_ = api.openFile(path, pluginOf(fmt), &error);
    if (!in_) throw InputError(path, "", "cannot decode image: " + error);
  }
  oiio::Reader& get() { return *in_; }

 private:
  std::vector<uint8_t> bytes_;
  std::unique_ptr<oiio::Reader> in_;  // last: closed before bytes_ goes
};

// OpenImageIO's decode of bytes in memory, through the module; its stderr (OpenEXR's messages)
// is captured as StderrCapture says.
DecodedPixels moduleDecode(const std::vector<uint8_t>& bytes, Format fmt, const std::string& name,
                           bool wantFloat, std::string* warnings) {
  StderrCapture quiet;
  DecodedPixels p;
  {
    ModuleInput in(bytes, fmt, name);
    p = readWithModule(in.get(), name, wantFloat);
  }
  quiet.passOn(name, warnings);
  return p;
}

// Encoded bytes by their signature: PNG and JPEG here (libpng, libjpeg), OpenEXR, Radiance HDR
// and WebP through the module. PNG and JPEG come back in their own 8 or 16 bits either way.
DecodedPixels decodeBytes(const std::vector<uint8_t>& input, const std::string& name,
                          bool wantFloat, std::string* warnings) {
  if (input.empty()) throw InputError(name, "", "cannot decode image: no data");
  const Format fmt = formatOf(input.data(), input.size());
  if (fmt == Format::Png) {
    std::string said;
    DecodedPixels p = decodePng(pngWithoutIccProfile(input), name, &said);
    passOnWarnings(name, said, warnings);
    return p;
  }
  if (fmt == Format::Jpeg) {
    checkJpegFrame(input, name);
    return decodeJpeg(input, name);
  }
  return moduleDecode(input, fmt, name, wantFloat, warnings);
}

DecodedPixels decodeFile(const std::string& path, bool wantFloat) {
  const Format fmt = formatOfFile(path);
  if (fmt == Format::Png || fmt == Format::Jpeg || fmt == Format::Webp)
    return decodeBytes(readFileBytes(path), path, wantFloat, nullptr);
  StderrCapture quiet;
  DecodedPixels p;
  {
    ModuleInput in(path, fmt);
    p = readWithModule(in.get(), path, wantFloat);
  }
  quiet.passOn(path);
  return p;
}

// Integer samples (8- and 16-bit PNG, JPEG) hold sRGB-encoded colour by convention; float files
// (EXR, HDR) hold linear values. Integers become floats as OpenImageIO converts them
// (v x (1 / max), fmath.h convert_type), so either decoder gives the same floats.
ImageF toLinear(const DecodedPixels& p) {
  ImageF out;
  out.width = p.width;
  out.height = p.height;
  const size_t count = static_cast<size_t>(p.width) * static_cast<size_t>(p.height);
  if (p.base == DecodedPixels::Base::U8)
    expandRgba(p.u8, p.channels, count, 1.0f, out.pixels,
               [](uint8_t v) { return static_cast<float>(v) * (1.0f / 255.0f); });
  else if (p.base == DecodedPixels::Base::U16)
    expandRgba(p.u16, p.channels, count, 1.0f, out.pixels,
               [](uint16_t v) { return static_cast<float>(v) * (1.0f / 65535.0f); });
  else
    expandRgba(p.f32, p.channels, count, 1.0f, out.pixels, [](float v) { return v; });
  if (p.encoded)
    for (size_t i = 0; i < out.pixels.size(); ++i)
      if (i % 4 != 3) out.pixels[i] = srgbToLinear(out.pixels[i]);  // alpha is never encoded
  return out;
}

// `bytes` into a new file at `tmp`; false when any write fails.
bool writeBytes(const fs::path& tmp, const std::vector<uint8_t>& bytes) {
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace

std::vector<uint8_t> hardenedImageBytes(const std::vector<uint8_t>& bytes) {
  switch (formatOf(bytes.data(), bytes.size())) {
    case Format::Png:
      return pngWithoutIccProfile(bytes);
    case Format::Jpeg:
      return jpegWithoutIccProfile(bytes);
    default:
      return bytes;
  }
}

Image decodeImage8(const std::vector<uint8_t>& input, const std::string& name,
                   std::string* decoderMessages) {
  return toImage8(decodeBytes(input, name, false, decoderMessages), name);
}

Image readImage8(const std::string& path) {
  return toImage8(decodeFile(path, false), path);
}

ImageF readImageLinear(const std::string& path) {
  return toLinear(decodeFile(path, true));
}

Image decodeImage8WithOpenImageIO(const std::vector<uint8_t>& bytes, const std::string& name) {
  if (bytes.empty()) throw InputError(name, "", "cannot decode image: no data");
  return toImage8(moduleDecode(bytes, formatOf(bytes.data(), bytes.size()), name, false, nullptr),
                  name);
}

ImageF readImageLinearWithOpenImageIO(const std::string& path) {
  const std::vector<uint8_t> bytes = readFileBytes(path);
  if (bytes.empty()) throw InputError(path, "", "cannot decode image: no data");
  return toLinear(moduleDecode(bytes, formatOf(bytes.data(), bytes.size()), path, true, nullptr));
}

std::string readImageAttribute(const std::string& path, const std::string& attribute) {
  StderrCapture quiet;
  try {
    const Format fmt = formatOfFile(path);
    const bool byPath = fmt == Format::Exr || fmt == Format::Hdr;
    const std::unique_ptr<ModuleInput> in =
        byPath ? std::make_unique<ModuleInput>(path, fmt)
               : std::make_unique<ModuleInput>(readFileBytes(path), fmt, path);
    std::string value = in->get().attribute(attribute);
    quiet.passOn(path);
    return value;
  } catch (const InputError&) {
    return "";  // the read that follows reports what is wrong with the file
  }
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
  auto fail = [&](const std::string& why) {
    std::error_code rmErr;
    fs::remove(tmp, rmErr);  // never leave a partial file behind
    throw InputError(path, "", "cannot write image: " + why);
  };
  if (ext == ".png") {
    std::vector<uint8_t> bytes(image.pixels.size());
    for (size_t i = 0; i < bytes.size(); ++i) {
      const float v = image.pixels[i];
      bytes[i] = toByte(i % 4 == 3 ? v : linearToSrgb(v));  // linearToSrgb clamps to [0, 1]
    }
    if (!writeBytes(tmp, encodePng8(bytes, image.width, image.height, path)))
      fail(tmp.string() + ": " + std::strerror(errno));
  } else {
    oiio::WriteSpec spec;
    spec.width = image.width;
    spec.height = image.height;
    spec.channels = 4;
    // Our alpha is straight (not premultiplied).
    spec.intAttributes = {{"oiio:UnassociatedAlpha", 1}};
    // OIIO's EXR writer stamps the current time into capDate unless DateTime is given; an empty
    // one keeps the same image the same file (byte-identical output across runs).
    spec.stringAttributes = {{"oiio:ColorSpace", "Linear"}, {"DateTime", ""}};
    const oiio::Api& api = oiioModule(path, "writing OpenEXR");
    std::string error;
    if (!api.writeFloat(tmp.string(), spec, image.pixels.data(), &error)) fail(error);
  }
  fs::rename(tmp, target, ec);
  if (ec) fail("cannot rename " + tmp.string() + ": " + ec.message());
}

bool looksLikeImage(const std::string& path) {
  std::string ext = lowerExtension(path);
  if (ext.empty()) return false;
  return oiioModule(path, "telling image extensions").knowsExtension(ext.substr(1));
}

}  // namespace moire

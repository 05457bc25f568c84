#pragma once
// The interface of libmoire_oiio.so, moire's OpenImageIO module. OpenImageIO 2.4 brings ~260
// shared libraries whose loading and relocation took ~200 ms (more on a loaded machine) before
// `main()` of every `moire` process (docs/PERFORMANCE.md, "Start-up"); PNG and JPEG, the formats
// of glTF textures and render output, are decoded and written without it (png_codec, jpeg_codec),
// and this module is opened with dlopen the first time an OpenEXR, Radiance HDR or WebP image,
// an image comparison or OIIO's extension list is needed (oiio_loader.hpp). It talks in plain
// types only, so neither side sees the other's headers; errors come back as text, never as
// exceptions across the boundary.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace moire::oiio {

// Bumped whenever Api or Reader changes: a module of another build is refused, not called.
inline constexpr uint32_t kAbiVersion = 1;

// The sample type of a file as OIIO reports it, as far as moire tells them apart.
enum class Source { Int8, Int16, Float, OtherInt };
// What Reader::read delivers.
enum class Base { U8, U16, F32 };

struct Header {
  int width = 0, height = 0, channels = 0;
  Source source = Source::Int8;
};

// One opened image (its first subimage). Not thread-safe.
class Reader {
 public:
  virtual ~Reader() = default;
  virtual Header header() const = 0;
  // All channels of every pixel, in OIIO's conversion to `base`, into `dst` (width x height x
  // channels values). False with error() on failure.
  virtual bool read(Base base, void* dst) = 0;
  virtual std::string error() const = 0;
  // A string attribute of the header ("" when absent).
  virtual std::string attribute(const std::string& name) const = 0;
};

// Integer attributes and string attributes of an image to write.
struct WriteSpec {
  int width = 0, height = 0, channels = 0;
  std::vector<std::pair<std::string, int>> intAttributes;
  std::vector<std::pair<std::string, std::string>> stringAttributes;
};

// ImageBufAlgo::compare's results (OIIO 2.4 CompareResults).
struct CompareResult {
  double maxError = 0, meanError = 0, rmsError = 0, psnr = 0;
  long long failCount = 0;
  int maxX = 0, maxY = 0, maxC = 0;
};

struct Api {
  uint32_t abiVersion;
  // `plugin`: OIIO's reader ("png", "jpeg", "openexr", "hdr", "webp"), the only one tried.
  // From memory: `bytes` must outlive the reader; the reader never reads outside them. Unassociated
  // alpha (glTF 2.0 3.9.2: colour is not premultiplied). nullptr with `*error` on failure.
  std::unique_ptr<Reader> (*openMemory)(const uint8_t* bytes, size_t size, const char* plugin,
                                        const std::string& name, std::string* error);
  std::unique_ptr<Reader> (*openFile)(const std::string& path, const char* plugin,
                                      std::string* error);
  // Float pixels through the writer OIIO picks by the extension of `path`.
  bool (*writeFloat)(const std::string& path, const WriteSpec& spec, const float* pixels,
                     std::string* error);
  // Two RGBA float images of the same size, warn and fail thresholds both `threshold`.
  bool (*compare)(const float* a, const float* b, int width, int height, float threshold,
                  CompareResult* out, std::string* error);
  // Whether OIIO reads files with this extension (lower case, no dot).
  bool (*knowsExtension)(const std::string& ext);
};

}  // namespace moire::oiio

// The module's one exported symbol.
extern "C" const moire::oiio::Api* moire_oiio_api();

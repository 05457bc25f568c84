// libFuzzer target: image decoding (libpng / libjpeg for PNG and JPEG, OpenImageIO in moire's
// module for EXR, HDR and WebP; chosen by signature), as glTF textures are decoded. Any input
// must decode or throw InputError.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "io/image_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  moire::LoadLimits& l = moire::loadLimits();
  // 512 x 512 at most: the header checks are what is fuzzed, and a large decode under ASan is
  // 100 ms that the mutator would rather spend on new inputs.
  l.maxImageSize = 512;
  l.maxAssetMemory = 16u << 20;
  // One thread: OpenEXR's reader otherwise starts its thread pool for every file, which made
  // 50-byte EXR headers take seconds of wall time on a loaded machine (false time-outs).
  OIIO::attribute("threads", 1);
  OIIO::attribute("exr_threads", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    (void)moire::decodeImage8(std::vector<uint8_t>(data, data + size), "fuzz");
  } catch (const moire::InputError&) {
  }
  return 0;
}

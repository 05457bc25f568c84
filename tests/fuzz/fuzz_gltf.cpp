// libFuzzer target: glTF / GLB bytes -> moire::Scene (tinygltf container parsing, our prechecks,
// accessor decoding, conversion; embedded images are decoded too). The asset "lives" in an empty
// temporary folder, so external URIs find nothing; data URIs and GLB BIN chunks are exercised.
// Any input must load or throw InputError.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "io/gltf_loader.hpp"

namespace {

const std::string& folder() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/moire-fuzz-gltf-XXXXXX";
    const char* d = mkdtemp(tmpl);
    return std::string(d ? d : "/tmp");
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Small limits keep each input cheap and far from libFuzzer's 2 GB RSS limit.
  moire::LoadLimits& l = moire::loadLimits();
  l.maxImageSize = 1024;
  l.maxBufferBytes = 16u << 20;
  l.maxAssetMemory = 64u << 20;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  const bool glb =
      size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F';
  try {
    (void)moire::parseGltf(bytes, folder() + (glb ? "/fuzz.glb" : "/fuzz.gltf"));
  } catch (const moire::InputError&) {
  }
  return 0;
}

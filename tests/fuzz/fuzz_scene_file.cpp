// libFuzzer target: the scene-file parser (docs/TESTING.md). Any input must either parse or throw
// InputError; anything else (a crash, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "io/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)moire::parseSceneFile(text, "/nonexistent/fuzz.json");
  } catch (const moire::InputError&) {
  }
  // --set overrides go through the same table: the first line is also tried as one.
  const std::string line = text.substr(0, text.find('\n'));
  try {
    (void)moire::parseSceneFile(R"({"gltf": "x.gltf"})", "/nonexistent/fuzz.json", {line});
  } catch (const moire::InputError&) {
  }
  return 0;
}

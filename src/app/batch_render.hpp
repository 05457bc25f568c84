#pragma once
// `moire render A.json B.gltf ... -o OUTDIR/`: many scenes in one process, on one renderer (one
// instance and device; pipelines, SPIR-V and textures cached across scenes). Each scene's error
// is one line naming its file and field; it does not stop the others. Exit 0 when every scene
// was written, 2 when any failed.
#include <optional>
#include <string>
#include <vector>

namespace moire {

struct BatchRenderArgs {
  std::vector<std::string> inputs;
  std::string outDir;
  std::string format = "png";          // "png" or "exr": OUTDIR/<scene name>.<format>
  std::string backend = "gpu";         // "gpu" or "cpu"
  std::vector<std::string> overrides;  // --set and --size, applied to every scene
  std::optional<int> device;
  int threads = 0;
};

// Whether `moire render INPUTS -o OUTPUT` renders a batch: more than one input, or OUTPUT names
// a folder (ends in '/' or is one).
bool isBatchRender(size_t inputCount, const std::string& output);

int runBatchRender(const BatchRenderArgs& args);

}  // namespace moire

#include "app/batch_render.hpp"

#include <filesystem>
#include <iostream>
#include <map>

#include "app/render_scene.hpp"
#include "core/error.hpp"
#include "io/image_io.hpp"

namespace fs = std::filesystem;

namespace moire {

namespace {

// One line per failed scene. The scene's own file is named when the error does not name one
// (a device failure, an error about the output).
void reportSceneError(const std::string& input, const std::string& fileNamed,
                      const std::string& what, bool internal = false) {
  std::cerr << (internal ? "moire: internal error: " : "moire: error: ")
            << (fileNamed.empty() ? input + ": " : "") << what << "\n";
}

// Renders and writes one scene; throws what went wrong.
void renderOne(RendererPool& pool, const BatchRenderArgs& args, const std::string& input,
               const fs::path& output) {
  const LoadedScene loaded = loadSceneForRender(input, args.overrides);
  const ImageF image = renderLoadedScene(pool.get(args.backend), loaded);
  // The folder is made only when there is something to put in it.
  std::error_code ec;
  fs::create_directories(args.outDir, ec);
  if (ec) throw InputError(args.outDir, "-o", "cannot create the folder: " + ec.message());
  writeImage(image, output.string());  // temporary name, then rename: never a partial file
  std::cout << output.string() << "\n" << std::flush;
}

}  // namespace

bool isBatchRender(size_t inputCount, const std::string& output) {
  std::error_code ec;
  return inputCount > 1 || (!output.empty() && output.back() == '/') ||
         fs::is_directory(output, ec);
}

int runBatchRender(const BatchRenderArgs& args) {
  // A folder is named as one: `-o out.png` with two scenes is a mistake, not a folder to make.
  std::error_code ec;
  const bool folder = fs::is_directory(args.outDir, ec);
  if (fs::exists(args.outDir, ec) && !folder)
    throw InputError(args.outDir, "-o", "is a file; with several scenes -o names a folder");
  if (!folder && (args.outDir.empty() || args.outDir.back() != '/'))
    throw InputError(args.outDir, "-o",
                     "with several scenes -o names a folder: end it with '/' (" + args.outDir +
                         "/) or make it first");
  RendererPool pool(args.device, args.threads);
  std::map<fs::path, std::string> taken;  // output -> the scene that writes it
  size_t failed = 0;
  for (const std::string& input : args.inputs) {
    const fs::path output =
        fs::path(args.outDir) / (fs::path(input).stem().string() + "." + args.format);
    try {
      if (const auto it = taken.find(output); it != taken.end())
        throw InputError(input, "",
                         "its output " + output.string() + " is also " + it->second +
                             "'s (scenes of a batch need different file names)");
      taken.emplace(output, input);
      renderOne(pool, args, input, output);
      continue;
    } catch (const InputError& e) {
      reportSceneError(input, e.file(), e.what());
    } catch (const DeviceError& e) {
      reportSceneError(input, "", e.what());
    } catch (const std::exception& e) {
      reportSceneError(input, "", e.what(), true);
    }
    ++failed;
  }
  if (failed == 0) return 0;
  std::cerr << "moire: " << failed << " of " << args.inputs.size() << " scenes failed\n";
  return 2;
}

}  // namespace moire

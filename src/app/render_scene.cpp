#include "app/render_scene.hpp"

#include <filesystem>

#include "core/camera_path.hpp"
#include "core/error.hpp"
#include "core/limits.hpp"
#include "gpu/gpu_renderer.hpp"
#include "io/gltf_loader.hpp"
#include "ref/cpu_renderer.hpp"

namespace fs = std::filesystem;

namespace moire {

std::vector<std::string> sizeOverrides(const std::string& size, const std::string& flag) {
  const auto x = size.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= size.size() ||
      size.find_first_not_of("0123456789x") != std::string::npos)
    throw InputError("", flag, "'" + size + "' is not WIDTHxHEIGHT (for example 1280x720)");
  return {"image.width=" + size.substr(0, x), "image.height=" + size.substr(x + 1)};
}

LoadedScene loadSceneForRender(const std::string& input,
                               const std::vector<std::string>& overrides) {
  LoadedScene out{loadSceneOrGltf(input, overrides), {}};
  const SceneFile& sf = out.file;
  // Errors about what the scene file names are reported against the scene file.
  const uint32_t maxSize = loadLimits().maxImageSize;
  const auto w = static_cast<uint32_t>(sf.settings.width);
  const auto h = static_cast<uint32_t>(sf.settings.height);
  if (w > maxSize || h > maxSize)
    throw InputError(out.from(), w > maxSize ? "image.width" : "image.height",
                     std::to_string(w) + "x" + std::to_string(h) + " is over --max-image-size " +
                         std::to_string(maxSize));
  if (std::error_code ec; !sf.path.empty() && !fs::exists(sf.gltfPath, ec))
    throw InputError(sf.path, "gltf", "\"" + sf.gltfPath + "\": file not found");
  out.scene = loadSceneGltf(sf);
  return out;
}

ImageF renderLoadedScene(Renderer& renderer, const LoadedScene& loaded) {
  return renderLoadedFrame(renderer, loaded, 0);
}

ImageF renderLoadedFrame(Renderer& renderer, const LoadedScene& loaded, int frame) {
  try {
    return renderer.render(loaded.scene, settingsAtFrame(loaded.file.settings, frame));
  } catch (const InputError& e) {
    // Settings the device cannot do are reported against the scene file (or the glTF given).
    if (e.file().empty())
      throw InputError(loaded.from(), e.field(),
                       std::string(e.what()).substr(e.field().empty() ? 0 : e.field().size() + 2));
    throw;
  }
}

std::unique_ptr<Renderer> makeRenderer(const std::string& backend, std::optional<int> device,
                                       int threads) {
  if (backend == "cpu") return makeCpuRenderer(CpuOptions{threads});
  GpuOptions o;
  o.deviceIndex = device;
  return std::make_unique<GpuRenderer>(o);
}

Renderer& RendererPool::get(const std::string& backend) {
  Slot& s = backend == "cpu" ? cpu_ : gpu_;
  if (s.error) std::rethrow_exception(s.error);
  if (!s.renderer) {
    try {
      s.renderer = makeRenderer(backend, device_, threads_);
    } catch (...) {
      s.error = std::current_exception();
      throw;
    }
  }
  return *s.renderer;
}

}  // namespace moire

#pragma once
// What `moire render` does to one scene, shared by the single-scene render, the batch render and
// `moire check`: the scene file (or glTF) loaded and checked against the limits, then rendered
// by a renderer that the caller may keep across scenes (instance, device, pipelines, the SPIR-V
// and texture caches are the renderer's, so a batch pays for them once).
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/renderer.hpp"
#include "core/scene.hpp"
#include "io/scene_file.hpp"

namespace moire {

// "1920x1080" -> {"image.width=1920", "image.height=1080"} (validated like the scene file).
// `flag` names the option (or manifest field) in the message.
std::vector<std::string> sizeOverrides(const std::string& size, const std::string& flag = "--size");

// A scene file or glTF with its overrides, checked (image size against --max-image-size, the
// glTF exists) and loaded. Throws InputError naming the scene file and field.
struct LoadedScene {
  SceneFile file;
  Scene scene;
  // The file messages name: the scene file, or the glTF given directly.
  const std::string& from() const { return file.path.empty() ? file.gltfPath : file.path; }
};
LoadedScene loadSceneForRender(const std::string& input, const std::vector<std::string>& overrides);

// Renders a loaded scene; an InputError about settings the device cannot do (which names no
// file) is reported against the scene file.
ImageF renderLoadedScene(Renderer& renderer, const LoadedScene& loaded);
// Frame `frame` of a sequence (render.camera_path's camera of that frame, frameIndex = frame;
// render.post.method = taa keeps its history in `renderer` between frames).
ImageF renderLoadedFrame(Renderer& renderer, const LoadedScene& loaded, int frame);

// "gpu" (Vulkan, device `device`) or "cpu" (the reference, `threads` threads, 0: all cores).
std::unique_ptr<Renderer> makeRenderer(const std::string& backend, std::optional<int> device,
                                       int threads);

// One renderer per backend, made on first use and kept: every scene of a batch or a check
// manifest renders on the same instance and device. A backend whose renderer could not be made
// (no Vulkan device) throws the same error for every scene that asks for it.
class RendererPool {
 public:
  RendererPool(std::optional<int> device, int threads) : device_(device), threads_(threads) {}
  Renderer& get(const std::string& backend);

 private:
  struct Slot {
    std::unique_ptr<Renderer> renderer;
    std::exception_ptr error;  // why it could not be made (null when not tried or made)
  };
  Slot gpu_, cpu_;
  std::optional<int> device_;
  int threads_ = 0;
};

}  // namespace moire

#pragma once
// The one interface the CLI, the tests and the viewer use. Two implementations: the Vulkan path
// (src/gpu) and the CPU reference (src/ref). Neither type of this header names a Vulkan object.
#include <memory>
#include <string>

#include "core/caps.hpp"
#include "core/image.hpp"
#include "core/scene.hpp"
#include "core/settings.hpp"

namespace moire {

class Renderer {
 public:
  virtual ~Renderer() = default;
  virtual std::string name() const = 0;  // "gpu" or "cpu"
  virtual const DeviceCaps& caps() const = 0;
  // Renders the scene with the settings into linear float RGBA, row 0 at the top.
  // Throws InputError for settings the device cannot do, DeviceError for device failures.
  virtual ImageF render(const Scene& scene, const RenderSettings& settings) = 0;
};

}  // namespace moire

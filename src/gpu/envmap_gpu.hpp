#pragma once
// Environment-map conversion on the GPU: shaders/envmap_convert.comp on its own Vulkan device,
// compute pipeline and descriptor layout. The source is uploaded natively as RGBA32F (a cube map
// through a VK_IMAGE_VIEW_TYPE_CUBE view with seamless filtering, the other types as a 2D array of
// their images), the destination is written with imageStore and read back into an EnvMap.
// Vulkan types stay inside src/gpu; this header exposes only moire's own types.
#include <memory>
#include <string>
#include <vector>

#include "core/caps.hpp"
#include "core/envmap.hpp"
#include "gpu/gpu_renderer.hpp"

namespace moire {

class GpuEnvmapConverter {
 public:
  // The device, validation, shader and cache folders as for GpuRenderer.
  explicit GpuEnvmapConverter(const GpuOptions& options = {});
  ~GpuEnvmapConverter();
  GpuEnvmapConverter(const GpuEnvmapConverter&) = delete;
  GpuEnvmapConverter& operator=(const GpuEnvmapConverter&) = delete;

  // The GPU counterpart of ref::convertEnv: every destination texel centre's direction looked up
  // in `in` with one bilinear LOD-0 tap. `size` is the face size (lat-long: height); a sphere
  // destination uses `frame`. lod > 0: the source gets a mip chain (vkCmdBlitImage, LINEAR, level
  // from level) and is read trilinearly at that explicit LOD (ref::convertEnvLod's counterpart).
  // manualCube: a cube source is read through envCubeCoord (envmap.glsl: the spec's face
  // selection written out) from a 2D-array view of its six faces, each clamped at its own edges
  // (not seamless: it shows the math; the native VK_IMAGE_VIEW_TYPE_CUBE lookup is the default).
  // Throws InputError for a malformed map, DeviceError for the device.
  EnvMap convert(const EnvMap& in, EnvMapType to, int size, const SphereFrame& frame = {},
                 float lod = 0.0f, bool manualCube = false);

  // GPU pass timing (as GpuRenderer::setProfiling): the conversion dispatch is "envmap
  // conversion".
  void setProfiling(bool on);
  std::vector<GpuPassTime> takePassTimes();

  const DeviceCaps& caps() const;
  // Validation-layer errors and warnings seen so far (empty when validation is off).
  std::vector<std::string> validationMessages() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace moire

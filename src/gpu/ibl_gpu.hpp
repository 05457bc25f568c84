#pragma once
// Image-based lighting on the GPU (docs/techniques/image-based-lighting.md): the bake of
// core/ibl.hpp's maps by compute shaders (shaders/envmap_convert.comp for the source cube, its
// blit chain, shaders/ibl_irradiance.comp, ibl_sh.comp, ibl_specular.comp, ibl_lut.comp), kept on
// the device for the renderer (gpu::IblBake) and read back for the tests and `moire bench`
// (GpuIblBaker, on its own device).
#include <memory>
#include <string>
#include <vector>

#include "core/caps.hpp"
#include "core/ibl.hpp"
#include "gpu/gpu_renderer.hpp"

namespace moire {

class GpuIblBaker {
 public:
  explicit GpuIblBaker(const GpuOptions& options = {});
  ~GpuIblBaker();
  GpuIblBaker(const GpuIblBaker&) = delete;
  GpuIblBaker& operator=(const GpuIblBaker&) = delete;

  // The GPU counterpart of ref::bakeIbl, read back (every level of the source and specular
  // chains). Throws InputError for a malformed map or settings, DeviceError for the device.
  IblMaps bake(const EnvMap& env, const IblSettings& settings);

  // GPU pass timing: "ibl source", "ibl irradiance", "ibl sh", "ibl specular", "ibl lut".
  void setProfiling(bool on);
  std::vector<GpuPassTime> takePassTimes();
  const DeviceCaps& caps() const;
  std::vector<std::string> validationMessages() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace moire

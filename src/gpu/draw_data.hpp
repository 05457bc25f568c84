#pragma once
// The shader-visible data of a frame, filled on the host: one DrawData per draw of the order
// (shared.h, the draw SSBO) and the FrameData (the frame UBO).
#include <vector>

#include "core/camera.hpp"
#include "core/envmap.hpp"
#include "core/scene.hpp"
#include "core/settings.hpp"
#include "gpu/frame_geometry.hpp"
#include "gpu/gpu_layout.hpp"
#include "gpu/material_sets.hpp"

namespace moire::gpu {

// `envMap`: the map the reflective draws look up (null when none is in use); `probeOfDraw[k]`:
// draw k's capture in s.probe.captures, or -1.
std::vector<DrawData> buildDrawData(const Scene& scene, const std::vector<DrawItem>& items,
                                    const std::vector<int>& order, const MaterialPlan& plan,
                                    const FrameGeometry& geometry, const RenderSettings& s,
                                    const EnvMap* envMap, const std::vector<int>& probeOfDraw);

// One emulated-locations pass moves the scene by -passOffset pixels and may interpolate back
// at the pixel centre (MSAA semantics); zero / false for every other frame.
struct PassShift {
  glm::vec2 offset{0.0f};
  bool atCentre = false;
};
// `envMap` and `envLevels`: the environment in use (null: none).
FrameData buildFrameData(const ViewSetup& view, const RenderSettings& s, PassShift pass,
                         const EnvMap* envMap, uint32_t envLevels);
// render.environment.lighting's frame data (FrameData::iblParams, iblRotation, iblSh): the
// specular chain's level count and the 9 SH coefficients of the bake (rgb of each vec4).
void setIblFrameData(FrameData& frame, const IblSettings& s, uint32_t specularLevels,
                     const glm::vec4* sh);

}  // namespace moire::gpu

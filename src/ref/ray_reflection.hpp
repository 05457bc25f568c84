#pragma once
// Where a reflective material's reflection comes from on the CPU path, per render
// (docs/techniques/reflection-probes.md):
//   - render.environment.source = probe: the cube captured for the draw's object (core/probe.hpp)
//     instead of the file environment;
//   - render.environment.reflection = raytrace: r = reflect(v, n) traced into the scene (the
//     correct way, ref/ray_scene.hpp), the environment lookup only where the ray leaves the scene.
// The CPU fragment stage asks this object, so its hook stays a few lines.
#include <map>
#include <memory>
#include <optional>

#include <glm/vec3.hpp>

#include "core/scene.hpp"
#include "core/settings.hpp"
#include "ref/ray_scene.hpp"
#include "ref/reflection.hpp"

namespace moire::ref {

class ReflectionSources {
 public:
  // Builds the probe lookups (mip chains of the captured cubes, render.environment.intensity and
  // cube_lookup as for the file map) and, for raytrace, the RayScene over every draw.
  ReflectionSources(const Scene& scene, const RenderSettings& settings);

  // The probe lookup for draw `draw` (index into flatten(scene)), or nullptr: use the file
  // environment.
  const EnvironmentLookup* probeFor(int draw) const;
  bool raytrace() const { return rays_.has_value(); }

  // The reflected colour along r from surface point p with geometric/shading normal n (unit, on
  // the side the viewer is): the ray starts at p + eps n (eps relative to the scene's size: no
  // self-intersection, nothing else excluded) and returns the scene colour it hits (shadeHit,
  // BLEND layers composited) or `miss`'s lookup in direction r at LOD `lod` on a miss.
  // Only with raytrace().
  glm::vec3 trace(glm::vec3 p, glm::vec3 n, glm::vec3 r, const EnvironmentLookup& miss,
                  float lod) const;

 private:
  std::map<int, EnvironmentLookup> probes_;  // per draw
  std::optional<RayScene> rays_;
  float eps_ = 1e-4f;
};

}  // namespace moire::ref

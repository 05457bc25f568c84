#include "ref/ray_reflection.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

namespace moire::ref {

ReflectionSources::ReflectionSources(const Scene& scene, const RenderSettings& settings) {
  // The captured cube is scene radiance already (the file environment's intensity is in what
  // the capture drew), so it is looked up with intensity 1; cube_lookup applies as to any cube.
  for (const ProbeSettings::Capture& c : settings.probe.captures) {
    if (!c.cube) continue;
    const EnvironmentLookup lookup =
        makeEnvironmentLookup(*c.cube, 1.0f, settings.environment.cubeLookup);
    for (int d : c.draws) probes_.emplace(d, lookup);
  }
  if (settings.probe.reflection == ReflectionMethod::Raytrace) {
    rays_.emplace(scene, settings);
    // Self-intersection offset: 1e-5 of the scene's diagonal (float positions carry ~1e-7
    // relative error, the interpolated hit point a few times that), at least 1e-6.
    const Aabb b = rays_->bvh().bounds();
    const float diag = b.valid() ? glm::length(b.max - b.min) : 1.0f;
    eps_ = std::max(1e-6f, 1e-5f * diag);
  }
}

const EnvironmentLookup* ReflectionSources::probeFor(int draw) const {
  const auto it = probes_.find(draw);
  return it == probes_.end() ? nullptr : &it->second;
}

glm::vec3 ReflectionSources::trace(glm::vec3 p, glm::vec3 n, glm::vec3 r,
                                   const EnvironmentLookup& miss, float lod) const {
  if (!rays_) return shadeReflection(miss, r, lod);
  // Offset along the normal, on the side r leaves towards (a ray grazing the surface from the
  // other side of an interpolated normal starts just above the surface all the same).
  const float side = glm::dot(r, n) >= 0.0f ? 1.0f : -1.0f;
  const Ray ray{p + side * eps_ * n, r};
  const glm::vec4 c = rays_->trace(
      ray, [&](glm::vec3 dir) { return glm::vec4(shadeReflection(miss, dir, lod), 1.0f); });
  return glm::vec3(c);
}

}  // namespace moire::ref

#pragma once
// The scene as rays see it on the CPU: the flattened draw items, a BVH over their world-space
// triangles (ref/bvh.hpp) and the shading of a hit point the way the CPU rasterizer shades a
// fragment (docs/RENDERING.md "Shading"), so a reflected ray sees the scene as the rasterizer draws
// it. Used by the ray-traced reflection reference (render.environment.reflection = raytrace) and
// by anything that needs occlusion or scene colour along a ray.
//
// Differences from the rasterizer, all because a ray has no 2x2 quad: the texture is looked up at
// LOD 0 with bilinear filtering (the texture's address modes, magFilter/minFilter/mip ignored);
// render.texture overrides and debug views are not applied. Surfaces that are themselves
// reflective are shaded without their reflection (one bounce).
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/scene.hpp"
#include "core/settings.hpp"
#include "ref/bvh.hpp"
#include "ref/mip.hpp"

namespace moire::ref {

// The interpolated attributes at a hit (barycentric interpolation on the triangle: a ray has no
// perspective division to correct for).
struct SurfacePoint {
  glm::vec3 position{0.0f};            // world space
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  // world space, unit; negated on a back face (as the
                                       // rasterizer does for a double-sided material)
  glm::vec2 uv0{0.0f}, uv1{0.0f};
  glm::vec4 color{1.0f};                        // vertex colour
  glm::vec3 geometricNormal{0.0f, 0.0f, 1.0f};  // unit, on the side the ray came from
};

class RayScene {
 public:
  // `include(draw)` false leaves a draw item out of the BVH (it is neither hit nor shades).
  RayScene(const Scene& scene, const RenderSettings& settings,
           const std::function<bool(int draw)>& include = {});

  const Bvh& bvh() const { return bvh_; }
  const std::vector<DrawItem>& items() const { return items_; }

  // The closest surface the rasterizer would draw along the ray: back faces of single-sided
  // materials are skipped (culled), MASK materials below alphaCutoff are passed through.
  bool closestHit(const Ray& ray, Hit& hit) const;
  SurfacePoint surface(const Hit& hit) const;
  // The colour the CPU rasterizer's fragment stage would output for this surface point
  // (base colour factor x texture (LOD 0 bilinear) x vertex colour, Lambert + ambient unless
  // unlit or the light is off, plus the emission; OPAQUE and MASK alpha 1, BLEND the base alpha).
  glm::vec4 shadeHit(const Hit& hit) const;
  // Colour along the ray: the closest hit shaded; a BLEND surface is composited (src over) on
  // what the ray sees behind it (up to 8 layers); a miss returns miss(direction).
  glm::vec4 trace(const Ray& ray, const std::function<glm::vec4(glm::vec3)>& miss) const;

 private:
  const Material& materialOfDraw(int draw) const;
  glm::vec4 baseColor(const Hit& hit, const SurfacePoint& sp) const;
  // A texture slot's level-0 bilinear lookup at the surface point; white without one.
  glm::vec4 lookup(const TextureRef& ref, const SurfacePoint& sp) const;

  const Scene& scene_;
  std::vector<DrawItem> items_;
  Bvh bvh_;
  RayQuery query_;
  bool lightOn_ = true;
  glm::vec3 toLight_{0.0f};
  glm::vec3 lightColor_{1.0f};
  float ambient_ = 0.0f;
  std::map<std::pair<int, bool>, MipLevel> levels_;  // level 0 per (image, srgb)
};

}  // namespace moire::ref

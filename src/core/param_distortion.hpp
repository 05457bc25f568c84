#pragma once
// Distortion of a texture parameterization (docs/techniques/parameterizations.md): how far the map
// from a triangle in texture space to the same triangle on the surface is from an isometry. Pure
// CPU, double precision; in core because both renderers paint it (render.debug,
// core/distortion_field.hpp).
//
// Per triangle the map is affine, so its Jacobian J (3x2, surface per texture unit) has two
// singular values Gamma >= gamma (Sander, Snyder, Gortler, Hoppe, "Texture Mapping Progressive
// Meshes", SIGGRAPH 2001, section 3). Everything below derives from them:
//   angle distortion   Gamma / gamma            1 = conformal (angles kept), the conformal error
//   area distortion    (A_uv/sum A_uv) / (A_3d/sum A_3d)   1 = the triangle gets its share of
//   texture L2 stretch         sqrt((Gamma^2 + gamma^2)/2)         Sander's eq. for L2(T) Linf
//   stretch       Gamma                                Sander's Linf(T)
// Stretch is normalised as Sander does for comparisons: texture coordinates are scaled so the total
// texture area equals the total surface area, so an isometry up to one global scale gives 1 and
// every other map gives more (L2 >= 1 over the mesh).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace moire::param {

struct TriangleDistortion {
  double area3d = 0.0;       // surface area
  double areaUv = 0.0;       // signed texture-space area (counter-clockwise positive)
  bool degenerate = false;   // zero surface area or zero texture area: no Jacobian
  bool flipped = false;      // texture orientation opposite to the mesh's dominant one
  double angle = 1.0;        // Gamma / gamma (>= 1)
  double area = 1.0;         // normalised area ratio (1 = fair share)
  double stretchL2 = 1.0;    // normalised
  double stretchLinf = 1.0;  // normalised
};

struct MeshDistortion {
  std::vector<TriangleDistortion> triangles;
  std::size_t degenerate = 0, flipped = 0;
  // Over non-degenerate triangles; means weighted by surface area.
  double angleMean = 1.0, angleMax = 1.0;
  double areaMin = 1.0, areaMax = 1.0;
  double areaLogRms = 0.0;   // sqrt(mean(log2(area)^2)): 0 = equal share everywhere
  double stretchL2 = 1.0;    // Sander's L2 norm over the mesh: sqrt(sum L2(T)^2 A / sum A)
  double stretchLinf = 1.0;  // max over triangles
};

// Triangle t is (idx[3t], idx[3t+1], idx[3t+2]); positions and uvs are indexed by the same index.
MeshDistortion measure(const std::vector<glm::dvec3>& positions, const std::vector<glm::dvec2>& uvs,
                       const std::vector<uint32_t>& indices);

}  // namespace moire::param

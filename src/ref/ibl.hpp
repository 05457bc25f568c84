#pragma once
// Image-based lighting on the CPU reference (docs/techniques/image-based-lighting.md): the bake of
// core/ibl.hpp's maps and the lookups that shade with them, written from the papers cited there,
// independently of shaders/ibl_*.comp and shaders/include/ibl.glsl.
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/ibl.hpp"

namespace moire::ref {

// The solid angle of texel (x, y) of a cube face of `size` (any face: they are congruent).
// With face coordinates u, v in [-1, 1] the area element is du dv / (1 + u^2 + v^2)^(3/2), whose
// integral from the centre to (u, v) is atan(u v / sqrt(1 + u^2 + v^2)) (Girard's theorem on the
// spherical rectangle); a texel is the difference of its four corners.
double cubeTexelSolidAngle(int x, int y, int size);

// Every texel of a cube map as a quadrature node: its centre's direction, its solid angle and its
// radiance (the irradiance cube, the SH projection and the study's brute-force truth sum these).
struct CubeTexel {
  glm::vec3 dir;
  double omega;
  glm::dvec3 radiance;
};
std::vector<CubeTexel> cubeTexels(const EnvMap& cube);

// Point i of the n-point Hammersley set: (i / n, the base-2 radical inverse of i), the inverse by
// reversing i's 32 bits (exact in float: a 24-bit mantissa times 2^-32).
glm::vec2 hammersley(uint32_t i, uint32_t n);

// The half vector of a GGX importance sample (Walter et al. 2007, eq. 35-36, with alpha =
// roughness^2): cos theta = sqrt((1 - x) / (1 + (alpha^2 - 1) x)), phi = 2 pi y, around +z.
glm::vec3 ggxSampleHalf(glm::vec2 xi, float alpha);

// A right-handed frame around n: the tangent from cross(up, n) with up = +z, or +x when n is
// within 0.999 of +-z. Returns t, b (n = cross(t, b)).
void iblFrame(glm::vec3 n, glm::vec3& t, glm::vec3& b);

// The bake's steps (core/ibl.hpp gives each one's rule); bakeIbl runs them all. `threads` as
// runOnThreads.
std::vector<EnvMap> bakeIblSource(const EnvMap& env, const IblSettings& s);
EnvMap bakeIrradianceCube(const std::vector<EnvMap>& source, int size, int threads);
std::array<glm::vec3, 9> projectSh9(const EnvMap& cube);
std::vector<EnvMap> bakeSpecular(const std::vector<EnvMap>& source, const IblSettings& s,
                                 int threads);
ImageF bakeBrdfLut(int size, int samples, int threads);
IblMaps bakeIbl(const EnvMap& env, const IblSettings& s, int threads);

// The 9 real SH basis functions at unit direction d, in IblMaps::sh's order.
std::array<float, 9> sh9Basis(glm::vec3 d);
// Irradiance from the coefficients (Ramamoorthi & Hanrahan 2001, eq. 7-8): E(n) = sum of
// A_l L_lm Y_lm(n), A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4.
glm::vec3 shIrradiance(const std::array<glm::vec3, 9>& sh, glm::vec3 n);

// The environment's lighting of a metallic-roughness surface (docs/techniques/
// image-based-lighting.md "Shading"), replacing pbr.cpp's constant ambient term: intensity x
// (c_diff E(n') / pi + S(r', lod) (F0 A + B)), with n' and r' = reflect(-v, n) turned into the
// environment's frame (rotation about +y), E from the SH or the irradiance cube, S the specular
// chain read trilinearly at lod = roughness (levels - 1), (A, B) the table read bilinearly at
// (n.v, roughness); the diffuse part also times the table's diffuse Fresnel weight (its b
// channel). The caller multiplies by the occlusion.
glm::vec3 iblAmbient(const IblMaps& m, const IblSettings& s, glm::vec3 baseColor, float metallic,
                     float roughness, glm::vec3 n, glm::vec3 toEye);

// The bake of (map, settings), kept for the next call with the same content key (core/ibl_key.hpp;
// one entry: a render, a batch of renders of one environment, the viewer's frames).
std::shared_ptr<const IblMaps> cachedIbl(const std::shared_ptr<const EnvMap>& map,
                                         const IblSettings& s, int threads);

}  // namespace moire::ref

#pragma once
// render.shading = pbr on the CPU reference (docs/techniques/pbr-materials.md): the glTF 2.0
// metallic-roughness BRDF of spec Appendix B for one directional light and moire's constant
// ambient term. Written from the spec, separately from shaders/include/pbr.glsl.
#include <optional>

#include <glm/vec3.hpp>

namespace moire::ref {

struct PbrInputs {
  glm::vec3 baseColor{1.0f};  // linear
  float metallic = 1.0f, roughness = 1.0f;
  glm::vec3 n{0.0f, 0.0f, 1.0f};  // unit shading normal
  glm::vec3 toLight{0.0f, 0.0f, 1.0f};
  glm::vec3 toEye{0.0f, 0.0f, 1.0f};
  glm::vec3 light{1.0f};  // light.intensity x light.color
  float ambient = 0.0f;
  // The ambient term's radiance when the environment lights the surface (ref::iblAmbient times
  // the occlusion); absent: ambient x (diffuse colour + F0).
  std::optional<glm::vec3> ambientRgb;
};

// Outgoing radiance (scaled by pi, see pbr.cpp) plus the ambient term.
glm::vec3 pbrShade(const PbrInputs& in);

// The BRDF's parts, for the tests: GGX D (alpha = roughness^2) and the separable Smith V.
float ggxD(float alpha, float nh);
float smithV(float alpha, float nl, float nv, float hl, float hv);

}  // namespace moire::ref

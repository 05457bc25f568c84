#include "ref/pbr.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace moire::ref {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

// glTF 2.0 Appendix B.3.2: D(h) = alpha^2 chi+(N.H) / (pi ((N.H)^2 (alpha^2 - 1) + 1)^2).
float ggxD(float alpha, float nh) {
  if (!(nh > 0.0f)) return 0.0f;
  const double a2 = static_cast<double>(alpha) * alpha;
  const double denom = static_cast<double>(nh) * nh * (a2 - 1.0) + 1.0;
  return static_cast<float>(a2 / (kPi * denom * denom));
}

// Appendix B.3.2, the separable Smith G over 4 |N.L| |N.V|:
//   G1(X) = 2 |N.X| chi+(H.X) / (|N.X| + sqrt(alpha^2 + (1 - alpha^2) (N.X)^2)),
//   V = G1(L) G1(V) / (4 |N.L| |N.V|) = chi+ chi+ / (gL gV) with gX the denominators.
float smithV(float alpha, float nl, float nv, float hl, float hv) {
  if (!(hl > 0.0f) || !(hv > 0.0f)) return 0.0f;
  const double a2 = static_cast<double>(alpha) * alpha;
  const double l = std::abs(static_cast<double>(nl)), v = std::abs(static_cast<double>(nv));
  const double gl = l + std::sqrt(a2 + (1.0 - a2) * l * l);
  const double gv = v + std::sqrt(a2 + (1.0 - a2) * v * v);
  return static_cast<float>(1.0 / (gl * gv));
}

// Appendix B.3.5: material = mix(dielectric_brdf, metal_brdf, metallic), with
//   dielectric_brdf = mix(baseColor / pi, V D, 0.04 + 0.96 (1 - |V.H|)^5)   (fresnel_mix, IOR 1.5)
//   metal_brdf      = V D (baseColor + (1 - baseColor) (1 - |V.H|)^5)       (conductor_fresnel)
// evaluated term by term here (the shader folds the two specular weights into one F0).
// Radiance = brdf x E x N.L with E = pi x intensity x colour: moire's intensity is the
// irradiance over pi, so a white rough dielectric's diffuse part is the Lambert model's term.
// The constant ambient term: ambient x (diffuse colour + F0), a uniform white surrounding
// without the split sum (image-based lighting is a later step).
glm::vec3 pbrShade(const PbrInputs& in) {
  const float alpha = std::max(in.roughness * in.roughness, 1e-3f);  // as pbr.glsl: no 0 / 0
  const glm::vec3 c = in.baseColor;
  const float m = in.metallic;
  const glm::vec3 f0 = glm::vec3(0.04f) * (1.0f - m) + c * m;
  glm::vec3 out = in.ambientRgb ? *in.ambientRgb : in.ambient * (c * (1.0f - m) + f0);
  const float nl = glm::dot(in.n, in.toLight), nv = glm::dot(in.n, in.toEye);
  if (!(nl > 0.0f) || !(nv > 0.0f)) return out;
  const glm::vec3 h = glm::normalize(in.toLight + in.toEye);
  const float vh = glm::dot(in.toEye, h);
  const float s = std::pow(1.0f - std::abs(vh), 5.0f);
  const float vd =
      smithV(alpha, nl, nv, glm::dot(h, in.toLight), vh) * ggxD(alpha, glm::dot(in.n, h));
  const float fDielectric = 0.04f + 0.96f * s;
  const glm::vec3 dielectric =
      (1.0f - fDielectric) * c / static_cast<float>(kPi) + glm::vec3(fDielectric * vd);
  const glm::vec3 metal = vd * (c + (glm::vec3(1.0f) - c) * s);
  const glm::vec3 brdf = dielectric * (1.0f - m) + metal * m;
  return out + static_cast<float>(kPi) * brdf * in.light * nl;
}

}  // namespace moire::ref

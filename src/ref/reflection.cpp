// Environment mapping in the CPU reference's shading. See reflection.hpp; each formula cites
// where it comes from.
#include "ref/reflection.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "ref/envmap.hpp"

namespace moire::ref {

namespace {

// Bilinear filtering of one image at LOD 0 with CLAMP_TO_EDGE (Vulkan spec "Texel Filtering":
// i0 = floor(u * w - 0.5), the weights the fractions; "Wrapping Operation": clamp to [0, w - 1]).
glm::vec4 bilinearClamp(const ImageF& img, glm::vec2 uv) {
  const float fu = uv.x * float(img.width) - 0.5f, fv = uv.y * float(img.height) - 0.5f;
  const float i0f = std::floor(fu), j0f = std::floor(fv);
  const float a = fu - i0f, b = fv - j0f;
  auto at = [&](int i, int j) {
    return img.at(std::clamp(i, 0, img.width - 1), std::clamp(j, 0, img.height - 1));
  };
  const int i0 = int(i0f), j0 = int(j0f);
  return (1 - a) * (1 - b) * at(i0, j0) + a * (1 - b) * at(i0 + 1, j0) +
         (1 - a) * b * at(i0, j0 + 1) + a * b * at(i0 + 1, j0 + 1);
}

// The manual cube lookup at an explicit LOD: face and (s, t) from the spec's table (cubeCoord),
// then the trilinear blend of that face's two levels (spec "Texel Filtering", mipmapMode
// LINEAR: d_l = floor(lambda), d_h = min(d_l + 1, q), delta = frac(lambda)).
glm::vec4 sampleFacesLod(const std::vector<EnvMap>& chain, glm::vec3 dir, float lod) {
  const CubeCoord c = cubeCoord(dir);
  const int q = static_cast<int>(chain.size()) - 1;
  const float lambda = std::clamp(lod, 0.0f, float(q));
  const int dl = static_cast<int>(std::floor(lambda));
  const int dh = std::min(dl + 1, q);
  const float delta = lambda - float(dl);
  const auto face = static_cast<size_t>(c.face);
  const glm::vec4 lo = bilinearClamp(chain[static_cast<size_t>(dl)].faces[face], c.st);
  if (delta == 0.0f) return lo;
  return (1.0f - delta) * lo +
         delta * bilinearClamp(chain[static_cast<size_t>(dh)].faces[face], c.st);
}

}  // namespace

EnvironmentLookup makeEnvironmentLookup(const EnvMap& map, float intensity, CubeLookup cubeLookup) {
  EnvironmentLookup e;
  e.chain = envMipChain(map);
  e.cubeLookup = cubeLookup;
  e.intensity = intensity;
  return e;
}

EnvironmentLookup makeEnvironmentLookup(const EnvironmentSettings& s, glm::vec4 background) {
  if (s.map) return makeEnvironmentLookup(*s.map, s.intensity, s.cubeLookup);
  EnvMap constant;
  constant.type = EnvMapType::LatLong;
  constant.faces.emplace_back(1, 1, glm::vec4(glm::vec3(background), 1.0f));
  return makeEnvironmentLookup(constant, s.intensity, CubeLookup::Native);
}

glm::vec3 shadeReflection(const EnvironmentLookup& env, glm::vec3 dir, float lod) {
  if (!env.valid()) return glm::vec3(0.0f);
  const bool faces =
      env.chain.front().type == EnvMapType::Cube && env.cubeLookup == CubeLookup::Faces;
  const glm::vec4 c =
      faces ? sampleFacesLod(env.chain, dir, lod) : sampleEnvLod(env.chain, dir, lod);
  return env.intensity * glm::vec3(c);
}

glm::vec3 reflectView(glm::vec3 v, glm::vec3 n) {
  return v - 2.0f * glm::dot(n, v) * n;
}

glm::vec3 backgroundDir(const glm::mat4& invViewProj, glm::vec2 pixel, int width, int height) {
  // Framebuffer -> NDC (spec "Coordinate Transformations", viewport (0, 0, w, h)): the projection
  // already points y down (docs/RENDERING.md "Transform"), so no flip here.
  const glm::vec2 ndc(2.0f * pixel.x / float(width) - 1.0f, 2.0f * pixel.y / float(height) - 1.0f);
  const glm::vec4 p0 = invViewProj * glm::vec4(ndc, 0.0f, 1.0f);
  const glm::vec4 p1 = invViewProj * glm::vec4(ndc, 0.5f, 1.0f);
  return glm::normalize(glm::vec3(p1) / p1.w - glm::vec3(p0) / p0.w);
}

glm::vec3 applyReflection(glm::vec3 rgb, const EnvironmentLookup& env, const ReflectionMaterial& m,
                          float lod, glm::vec3 v, glm::vec3 n) {
  const glm::vec3 r = reflectView(v, n);
  const glm::vec3 e = shadeReflection(env, r, lod);
  return rgb + m.factor * (e - rgb);  // GLSL mix(rgb, e, factor)
}

}  // namespace moire::ref

#include "ref/special_maps.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "ref/sampler.hpp"

namespace moire::ref {

SpecialState makeSpecialState(const SpecialMaps& p) {
  SpecialState s;
  s.p = p;
  const float len = glm::length(p.axis);
  s.axis = len > 0.0f ? p.axis / len : glm::vec3(0.0f, 1.0f, 0.0f);
  if (usesTexture1D(p.mode)) {
    const std::vector<Texture1DLevel> levels = bakeTexture1D(p);
    s.tex1d.encoding = TexelEncoding::Unorm8;
    for (const Texture1DLevel& l : levels)
      s.tex1d.levels.push_back(makeLevel(l.width, 1, l.bytes.data(), TexelEncoding::Unorm8));
    s.sampler1d = texture1DSampler(p, static_cast<int>(levels.size()));
  }
  if (usesTexture3D(p.mode)) {
    const std::vector<uint8_t> bytes = bakeWoodVolume(p);
    s.volumeSize = p.size;
    s.volume.resize(bytes.size() / 4);
    // UNORM decode (spec "Conversion from Normalized Fixed-Point to Floating-Point"): c / 255.
    for (size_t i = 0; i < s.volume.size(); ++i)
      s.volume[i] =
          glm::vec4(bytes[4 * i], bytes[4 * i + 1], bytes[4 * i + 2], bytes[4 * i + 3]) / 255.0f;
  }
  return s;
}

float angleBetween(glm::vec3 n, glm::vec3 l) {
  // Abramowitz and Stegun, Handbook of Mathematical Functions, 4.4.46: for 0 <= x <= 1,
  // acos(x) = sqrt(1 - x) (a0 + a1 x + ... + a7 x^7) + e, |e| <= 2e-8. Horner form, the same
  // order of operations as special_maps.glsl.
  const float c = glm::dot(n, l);
  const glm::vec3 d = c >= 0.0f ? n - l : n + l;
  const float oneMinus = std::min(0.5f * glm::dot(d, d), 1.0f);  // 1 - |c| for unit vectors
  const float ax = std::min(std::fabs(c), 1.0f);
  float p = -0.0012624911f;
  p = p * ax + 0.0066700901f;
  p = p * ax - 0.0170881256f;
  p = p * ax + 0.0308918810f;
  p = p * ax - 0.0501743046f;
  p = p * ax + 0.0889789874f;
  p = p * ax - 0.2145988016f;
  p = p * ax + 1.5707963050f;
  const float r = std::sqrt(oneMinus) * p;
  return c < 0.0f ? 3.14159265f - r : r;
}

float fragmentCoord(const SpecialState& s, glm::vec3 n, glm::vec3 l) {
  if (s.p.mode == SpecialMode::Isophote) return angleBetween(n, l) * (1.0f / 3.14159265f);
  return std::max(glm::dot(n, l), 0.0f);  // toon: the Lambert term
}

float vertexCoord(const SpecialState& s, glm::vec3 objPos, glm::vec3 worldPos, glm::vec2 uv1) {
  if (s.p.mode == SpecialMode::Contour) {
    const glm::vec3 pos = s.p.space == HeightSpace::World ? worldPos : objPos;
    return (glm::dot(pos, s.axis) - s.p.offset) / s.p.spacing;
  }
  float v = 0.0f;
  switch (s.p.scalar) {
    case ScalarSource::Height:
      v = glm::dot(objPos, s.axis);
      break;
    case ScalarSource::Radius:
      v = glm::length(objPos);
      break;
    case ScalarSource::Uv1U:
      v = uv1.x;
      break;
  }
  return (v - s.p.range.x) / (s.p.range.y - s.p.range.x);
}

glm::vec3 woodCoord(const SpecialState& s, glm::vec3 objPos) {
  return (objPos - s.p.boxMin) / (s.p.boxMax - s.p.boxMin);
}

glm::vec4 sample1D(const SpecialState& s, float t, float ddx, float ddy) {
  // Spec "Scale Factor Operation, LOD Operation and Image Level(s) Selection" for a 1D image:
  // rho_x = |du/dx| = |dt/dx| * width, rho_y likewise, rho = max(rho_x, rho_y), lambda_base =
  // log2(rho). The floor on rho keeps log2 finite where the coordinate is constant.
  const float w = static_cast<float>(s.tex1d.levels.front().width);
  const float rho = std::max(std::max(std::fabs(ddx), std::fabs(ddy)) * w, 1e-20f);
  return sampleExplicitLod(s.tex1d, s.sampler1d, glm::vec2(t, 0.5f), std::log2(rho));
}

glm::vec4 sample1DLevel0(const SpecialState& s, float t) {
  return sampleExplicitLod(s.tex1d, s.sampler1d, glm::vec2(t, 0.5f), -100.0f);
}

glm::vec4 sampleVolume(const SpecialState& s, glm::vec3 uvw) {
  const int n = s.volumeSize;
  auto at = [&](int i, int j, int k) {
    // CLAMP_TO_EDGE (spec "Wrapping Operation"): clamp(i, 0, size - 1).
    i = std::clamp(i, 0, n - 1);
    j = std::clamp(j, 0, n - 1);
    k = std::clamp(k, 0, n - 1);
    return s.volume[(static_cast<size_t>(k) * static_cast<size_t>(n) + static_cast<size_t>(j)) *
                        static_cast<size_t>(n) +
                    static_cast<size_t>(i)];
  };
  // LINEAR (spec "Texel Selection"): u = s * width - 1/2, i0 = floor(u), alpha = frac(u); the
  // texel is the trilinear blend of the 2 x 2 x 2 neighbours.
  const glm::vec3 u = uvw * static_cast<float>(n) - 0.5f;
  const glm::vec3 f(std::floor(u.x), std::floor(u.y), std::floor(u.z));
  const glm::vec3 a = u - f;
  const int i = static_cast<int>(f.x), j = static_cast<int>(f.y), k = static_cast<int>(f.z);
  glm::vec4 out(0.0f);
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const float wgt =
            (dx ? a.x : 1.0f - a.x) * (dy ? a.y : 1.0f - a.y) * (dz ? a.z : 1.0f - a.z);
        out += wgt * at(i + dx, j + dy, k + dz);
      }
  return out;
}

SpecialShade specialShade(const SpecialState& s, float coord, float ddx, float ddy, glm::vec3 uvw) {
  SpecialShade r;
  switch (s.p.mode) {
    case SpecialMode::Isophote:
      r.factor = glm::vec3(sample1D(s, coord, ddx, ddy));
      r.unlit = true;
      break;
    case SpecialMode::Toon:
      r.replaceLambert = true;
      r.lambert = glm::vec3(sample1D(s, coord, ddx, ddy));
      break;
    case SpecialMode::Contour:
    case SpecialMode::PostClassification:
      r.factor = glm::vec3(sample1D(s, coord, ddx, ddy));
      break;
    case SpecialMode::Wood:
      r.factor = glm::vec3(sampleVolume(s, uvw));
      break;
    // Pre-classification: the transfer function was applied to the vertex colours.
    case SpecialMode::PreClassification:
    case SpecialMode::None:
      break;
  }
  return r;
}

}  // namespace moire::ref

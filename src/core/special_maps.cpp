#include "core/special_maps.hpp"

#include <algorithm>
#include <cmath>

namespace moire {

bool usesTexture1D(SpecialMode m) {
  return m == SpecialMode::Isophote || m == SpecialMode::Toon || m == SpecialMode::Contour ||
         m == SpecialMode::PreClassification || m == SpecialMode::PostClassification;
}

bool usesTexture3D(SpecialMode m) {
  return m == SpecialMode::Wood;
}

namespace {

uint8_t unorm8(float v) {
  // Spec "Conversion from Floating-Point to Normalized Fixed-Point": round to nearest.
  return static_cast<uint8_t>(std::floor(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f));
}

void put(std::vector<uint8_t>& out, glm::vec3 c) {
  out.push_back(unorm8(c.r));
  out.push_back(unorm8(c.g));
  out.push_back(unorm8(c.b));
  out.push_back(255);
}

glm::vec3 mix(glm::vec3 a, glm::vec3 b, float t) {
  return a + (b - a) * t;
}

// The colour of the 1D texture at coordinate x in [0, 1) (a texel centre).
glm::vec3 texel1D(const SpecialMaps& s, float x) {
  switch (s.mode) {
    case SpecialMode::Isophote: {
      // `stripes` periods over [0, 1] (angles 0 .. pi); the first lineWidth of each is the line.
      const float phase = x * static_cast<float>(s.stripes);
      return phase - std::floor(phase) < s.lineWidth ? s.lineColor : s.colorB;
    }
    case SpecialMode::Toon: {
      // `steps` flat levels: level i of [i / steps, (i + 1) / steps) has value i / (steps - 1),
      // so the shadow side is colorA and the lit side colorB.
      const int i = std::min(static_cast<int>(x * static_cast<float>(s.steps)), s.steps - 1);
      const float v = s.steps > 1 ? static_cast<float>(i) / static_cast<float>(s.steps - 1) : 1.0f;
      return mix(s.colorA, s.colorB, v);
    }
    case SpecialMode::Contour: {
      // One period per texture (REPEAT): the line is centred on the integer coordinates, i.e.
      // on heights offset + k * spacing.
      const float d = std::min(x, 1.0f - x);
      return d < 0.5f * s.lineWidth ? s.lineColor : s.colorB;
    }
    case SpecialMode::PreClassification:
    case SpecialMode::PostClassification: {
      // The transfer function: a ramp from colorA to colorB with `stripes` thin isolines at the
      // values (k + 0.5) / stripes of the normalised scalar.
      const float phase = x * static_cast<float>(s.stripes);
      const float d = std::fabs(phase - std::floor(phase) - 0.5f);
      if (d < 0.5f * s.lineWidth) return s.lineColor;
      return mix(s.colorA, s.colorB, x);
    }
    default:
      return glm::vec3(1.0f);
  }
}

}  // namespace

std::vector<Texture1DLevel> bakeTexture1D(const SpecialMaps& s) {
  std::vector<Texture1DLevel> levels;
  Texture1DLevel l0;
  l0.width = s.size;
  for (int i = 0; i < s.size; ++i)
    put(l0.bytes, texel1D(s, (static_cast<float>(i) + 0.5f) / static_cast<float>(s.size)));
  levels.push_back(std::move(l0));
  while (s.mipmaps && levels.back().width > 1) {
    const Texture1DLevel& src = levels.back();
    Texture1DLevel d;
    d.width = src.width / 2;
    d.bytes.resize(static_cast<size_t>(d.width) * 4);
    for (size_t i = 0; i < d.bytes.size(); ++i) {
      const size_t texel = i / 4, c = i % 4;
      const int a = src.bytes[texel * 8 + c], b = src.bytes[texel * 8 + 4 + c];
      d.bytes[i] = static_cast<uint8_t>((a + b + 1) / 2);
    }
    levels.push_back(std::move(d));
  }
  return levels;
}

SamplerDesc texture1DSampler(const SpecialMaps& s, int levels) {
  SamplerDesc d;
  d.magFilter = Filter::Linear;
  d.minFilter = Filter::Linear;
  d.mipmapMode = MipmapMode::Linear;
  d.addressModeU = s.mode == SpecialMode::Contour ? AddressMode::Repeat : AddressMode::ClampToEdge;
  d.addressModeV = AddressMode::ClampToEdge;
  d.addressModeW = AddressMode::ClampToEdge;
  d.minLod = 0.0f;
  d.maxLod = static_cast<float>(levels - 1);
  return d;
}

namespace {

// PCG hash (Jarzynski and Olano 2020, "Hash Functions for GPU Rendering", JCGT 9(3)).
uint32_t pcg(uint32_t v) {
  const uint32_t state = v * 747796405u + 2891336453u;
  const uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

float lattice(int x, int y, int z, uint32_t seed) {
  const uint32_t h = pcg(static_cast<uint32_t>(x) +
                         pcg(static_cast<uint32_t>(y) + pcg(static_cast<uint32_t>(z) + pcg(seed))));
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);  // 24 bits -> [0, 1)
}

float fade(float t) {
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

float valueNoise3(glm::vec3 p, uint32_t seed) {
  const glm::vec3 f(std::floor(p.x), std::floor(p.y), std::floor(p.z));
  const int x = static_cast<int>(f.x), y = static_cast<int>(f.y), z = static_cast<int>(f.z);
  const float u = fade(p.x - f.x), v = fade(p.y - f.y), w = fade(p.z - f.z);
  auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  float c[2][2];
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k)
      c[j][k] = lerp(lattice(x, y + j, z + k, seed), lattice(x + 1, y + j, z + k, seed), u);
  return lerp(lerp(c[0][0], c[1][0], v), lerp(c[0][1], c[1][1], v), w);
}

std::vector<uint8_t> bakeWoodVolume(const SpecialMaps& s) {
  const int n = s.size;
  std::vector<uint8_t> out;
  out.reserve(static_cast<size_t>(n) * static_cast<size_t>(n) * static_cast<size_t>(n) * 4);
  const int a = static_cast<int>(s.woodAxis);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::vec3 q = (glm::vec3(i, j, k) + 0.5f) / static_cast<float>(n) * 2.0f - 1.0f;
        // Radius from the axis through the centre; the noise displaces it (two octaves).
        const float u = q[(a + 1) % 3], v = q[(a + 2) % 3];
        const float r = std::sqrt(u * u + v * v);
        const glm::vec3 np = q * s.noiseScale;
        const float nz = valueNoise3(np, s.seed) + 0.5f * valueNoise3(np * 2.0f, s.seed + 1u);
        const float ring = r * s.rings + s.noise * (nz / 1.5f * 2.0f - 1.0f);
        const float phase = ring - std::floor(ring);
        // Late wood (dark) is a thin band at each ring boundary, early wood (light) the rest: a
        // raised cosine to the 6th power, continuous across the boundary, so the volume has no
        // step for the trilinear lookup to stair-case.
        const float c = 0.5f + 0.5f * std::cos(6.28318531f * phase);
        const float c2 = c * c;
        const float late = c2 * c2 * c2;
        put(out, mix(s.colorB, s.colorA, late));
      }
  return out;
}

}  // namespace moire

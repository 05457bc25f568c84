#include "ref/procedural_texture.hpp"

#include <algorithm>
#include <cmath>

#include "core/special_maps.hpp"

namespace moire::ref {

namespace {

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// The integral of the pulse train from 0 to t (t in a small range around [0, 1)).
float pulseIntegral(float t, float duty) {
  const float f = std::floor(t);
  return f * duty + std::min(t - f, duty);
}

}  // namespace

float pulseTrainAverage(float x, float w, float duty) {
  // Shifted to [0, 1) first (x - floor(x) is exact in float): the integrals below are then of
  // size ~w, not ~x, and their difference keeps its precision far from the origin.
  const float x0 = x - std::floor(x);
  const float h = 0.5f * w;
  // A footprint narrower than the shortest run crosses at most one edge: the covered fraction
  // from the distance to that edge directly. Exact like the integrals, but without their
  // cancellation at tiny widths (a difference of two rounded integrals over a width of 1e-5
  // would be off by ~1 %).
  const float shortest = std::min(duty, 1.0f - duty);
  if (w < shortest) {
    if (std::abs(x0 - duty) < h) return 0.5f + (duty - x0) / w;  // falling edge at duty
    if (x0 < h) return 0.5f + x0 / w;                            // rising edge at 0
    if (1.0f - x0 < h) return 0.5f + (x0 - 1.0f) / w;            // rising edge at 1
    return x0 < duty ? 1.0f : 0.0f;
  }
  return (pulseIntegral(x0 + h, duty) - pulseIntegral(x0 - h, duty)) / w;
}

glm::vec3 proceduralColor(const ProceduralTexture& p, glm::vec3 coord, glm::vec3 ddx,
                          glm::vec3 ddy) {
  const glm::vec3 q = coord * p.scale + p.offset;
  // The pixel square's image under the derivatives is the parallelogram q + s ddx + t ddy,
  // s, t in [-1/2, 1/2]; its axis-aligned bounding box is |ddx| + |ddy| wide per axis (the
  // "filterwidth" of Advanced RenderMan ch. 11: abs(Du(x) du) + abs(Dv(x) dv)).
  const bool filtered = p.filter == ProceduralFilter::Analytic;
  glm::vec3 w(0.0f);
  if (filtered)
    for (int i = 0; i < 3; ++i) w[i] = (std::abs(ddx[i]) + std::abs(ddy[i])) * p.scale;
  float t = 0.0f;  // the weight of colorB
  if (p.pattern == ProceduralPattern::Stripes) {
    t = 1.0f - pulseTrainAverage(q.x, w.x, p.duty);
  } else if (p.pattern == ProceduralPattern::Checker) {
    // In the +-1 form s(x) = 2 pulse(x / 2) - 1 (period 2, +1 on even cells) the checker is the
    // product s(x) s(y) s(z), so its box filter over the axis-aligned box is the product of the
    // three 1D averages (separable; Inigo Quilez, "Filtering the checkerboard pattern", 2013,
    // takes the same step with the triangle-wave integral of s).
    float prod = 1.0f;
    for (int i = 0; i < 3; ++i)
      prod *= 2.0f * pulseTrainAverage(0.5f * q[i], 0.5f * w[i], 0.5f) - 1.0f;
    t = 0.5f - 0.5f * prod;
  } else if (p.pattern == ProceduralPattern::Noise) {
    // fBm of value noise (Ebert et al., "Texturing and Modeling", ch. 2 / Musgrave ch. 16).
    // Frequency clamping (Advanced RenderMan ch. 11, noises.h filteredsnoise / fBm): octave k's
    // footprint in its own lattice cells is fw lacunarity^k; it fades to its mean 0.5 by
    // 1 - smoothstep(0.2, 0.6, width), gone before one cell per pixel footprint (the Nyquist
    // limit is two samples per cell). fw: the bounding box's widest side, so no axis aliases.
    const float fw = std::max(w.x, std::max(w.y, w.z));
    float amp = 1.0f, norm = 0.0f, sum = 0.0f, freq = 1.0f;
    for (int k = 0; k < p.octaves; ++k) {
      const float fade = filtered ? 1.0f - smoothstep(0.2f, 0.6f, fw * freq) : 1.0f;
      const float n = valueNoise3(q * freq, p.seed + static_cast<uint32_t>(k));
      sum += amp * fade * (n - 0.5f);
      norm += amp;
      amp *= p.gain;
      freq *= p.lacunarity;
    }
    t = std::clamp(0.5f + sum / norm, 0.0f, 1.0f);
  }
  return p.colorA + (p.colorB - p.colorA) * t;
}

glm::vec3 proceduralInQuad(const ProceduralTexture& p, const glm::vec3 coord[4], int k) {
  const int row = k >> 1, col = k & 1;
  return proceduralColor(p, coord[k], coord[2 * row + 1] - coord[2 * row],
                         coord[2 + col] - coord[col]);
}

}  // namespace moire::ref

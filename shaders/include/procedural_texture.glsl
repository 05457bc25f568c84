// Procedural textures (docs/techniques/procedural-textures.md): checker, stripes and value-noise
// fBm from the texture coordinate or the object-space position, point-sampled or analytically
// prefiltered over the pixel footprint. The CPU reference writes the same rules on its own in
// src/ref/procedural_texture.cpp; the noise lattice is core's valueNoise3
// (src/core/special_maps.cpp), copied here operation for operation.
#ifndef MOIRE_PROCEDURAL_TEXTURE_GLSL
#define MOIRE_PROCEDURAL_TEXTURE_GLSL

#include "shared.h"

// PCG hash (Jarzynski and Olano 2020, "Hash Functions for GPU Rendering", JCGT 9(3)).
uint ptPcg(uint v) {
  const uint state = v * 747796405u + 2891336453u;
  const uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

float ptLattice(int x, int y, int z, uint seed) {
  const uint h = ptPcg(uint(x) + ptPcg(uint(y) + ptPcg(uint(z) + ptPcg(seed))));
  return float(h >> 8u) * (1.0 / 16777216.0);  // 24 bits -> [0, 1)
}

float ptFade(float t) {
  return t * t * (3.0 - 2.0 * t);
}

float ptLerp(float a, float b, float t) {
  return a + (b - a) * t;
}

// Lattice value noise in [0, 1] (Ebert et al., "Texturing and Modeling", ch. 2), trilinear with
// the smoothstep fade.
float ptValueNoise(vec3 p, uint seed) {
  const vec3 f = floor(p);
  const int x = int(f.x), y = int(f.y), z = int(f.z);
  const float u = ptFade(p.x - f.x), v = ptFade(p.y - f.y), w = ptFade(p.z - f.z);
  const float c00 = ptLerp(ptLattice(x, y, z, seed), ptLattice(x + 1, y, z, seed), u);
  const float c01 = ptLerp(ptLattice(x, y, z + 1, seed), ptLattice(x + 1, y, z + 1, seed), u);
  const float c10 = ptLerp(ptLattice(x, y + 1, z, seed), ptLattice(x + 1, y + 1, z, seed), u);
  const float c11 =
      ptLerp(ptLattice(x, y + 1, z + 1, seed), ptLattice(x + 1, y + 1, z + 1, seed), u);
  return ptLerp(ptLerp(c00, c10, v), ptLerp(c01, c11, v), w);
}

// The integral from 0 to t of the pulse train of period 1 that is 1 on [0, duty).
float ptPulseIntegral(float t, float duty) {
  const float f = floor(t);
  return f * duty + min(t - f, duty);
}

// The pulse train's average over [x - w/2, x + w/2] (Apodaca and Gritz, "Advanced RenderMan",
// ch. 11, filteredpulsetrain: a difference of two integrals over the width). x is first shifted
// to [0, 1) so the integrals stay small; a footprint narrower than the shortest run crosses at
// most one edge and takes the covered fraction from the distance to it (no cancellation).
float ptPulseAverage(float x, float w, float duty) {
  const float x0 = x - floor(x);
  const float h = 0.5 * w;
  if (w < min(duty, 1.0 - duty)) {
    if (abs(x0 - duty) < h) return 0.5 + (duty - x0) / w;
    if (x0 < h) return 0.5 + x0 / w;
    if (1.0 - x0 < h) return 0.5 + (x0 - 1.0) / w;
    return x0 < duty ? 1.0 : 0.0;
  }
  return (ptPulseIntegral(x0 + h, duty) - ptPulseIntegral(x0 - h, duty)) / w;
}

// The weight of colour B at q (cells) with footprint widths w (cells per axis; 0: point).
float ptWeight(uvec4 mode, vec4 params, uint seed, vec3 q, vec3 w) {
  if (mode.x == MOIRE_PROC_STRIPES) return 1.0 - ptPulseAverage(q.x, w.x, params.y);
  if (mode.x == MOIRE_PROC_CHECKER) {
    // +-1 form 2 pulse(x / 2) - 1 per axis: the checker is the product, its box filter the
    // product of the 1D averages (separable over the axis-aligned box).
    float prod = 1.0;
    for (int i = 0; i < 3; ++i) prod *= 2.0 * ptPulseAverage(0.5 * q[i], 0.5 * w[i], 0.5) - 1.0;
    return 0.5 - 0.5 * prod;
  }
  // fBm of value noise; frequency clamping (Advanced RenderMan ch. 11, noises.h
  // filteredsnoise): octave k fades to its mean by 1 - smoothstep(0.2, 0.6, fw lacunarity^k).
  const bool filtered = mode.y != 0u;
  const float fw = max(w.x, max(w.y, w.z));
  float amp = 1.0, norm = 0.0, sum = 0.0, freq = 1.0;
  for (uint k = 0u; k < mode.w; ++k) {
    const float fade = filtered ? 1.0 - smoothstep(0.2, 0.6, fw * freq) : 1.0;
    sum += amp * fade * (ptValueNoise(q * freq, seed + k) - 0.5);
    norm += amp;
    amp *= params.w;
    freq *= params.z;
  }
  return clamp(0.5 + sum / norm, 0.0, 1.0);
}

// The pattern's colour from the draw's parameters (DrawData::procedural...), the coordinate and
// its fine derivatives (taken by the caller from inputs, in uniform control flow).
vec3 ptColor(uvec4 mode, vec4 params, vec4 offset, vec3 colorA, vec3 colorB, vec3 coord,
             vec3 ddx, vec3 ddy) {
  const vec3 q = coord * params.x + offset.xyz;
  // The bounding box of the pixel's parallelogram q + s ddx + t ddy, s, t in [-1/2, 1/2]:
  // |ddx| + |ddy| wide per axis (Advanced RenderMan's filterwidth).
  const vec3 w = mode.y != 0u ? (abs(ddx) + abs(ddy)) * params.x : vec3(0.0);
  const float t = ptWeight(mode, params, uint(offset.w), q, w);
  return colorA + (colorB - colorA) * t;
}

#endif

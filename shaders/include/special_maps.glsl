// Special texture maps (docs/techniques/special-maps.md): the 1D coordinates,
// the 1D lookup with its LOD, the 3D wood lookup. The CPU reference writes the same rules on its
// own in src/ref/special_maps.cpp; the texels both sample are baked once on the CPU
// (src/core/special_maps.cpp) and uploaded as they are.
#ifndef MOIRE_SPECIAL_MAPS_GLSL
#define MOIRE_SPECIAL_MAPS_GLSL

#include "shared.h"

// The angle between unit vectors n and l, acos(n . l), by Abramowitz and Stegun 4.4.46:
// acos(x) = sqrt(1 - x) (a0 + ... + a7 x^7), |error| <= 2e-8 rad on [0, 1], acos(-x) = pi -
// acos(x). Not the built-in: GLSL leaves acos's precision to the implementation, and Mesa lowers
// it to a coarser polynomial; at 256 texels a 1e-4 error moves a one-texel stripe edge by several
// 8-bit steps. And 1 - |n . l| is taken as |n -+ l|^2 / 2 (equal for unit vectors), which has no
// cancellation: near the highlight, where n . l -> 1, a rounding of 1e-7 in n . l would move
// sqrt(1 - x) by ~sqrt(2e-7) = 4.5e-4 rad. Horner form in the order ref::angleBetween uses.
float smAngle(vec3 n, vec3 l) {
  const float c = dot(n, l);
  const vec3 d = c >= 0.0 ? n - l : n + l;
  const float oneMinus = min(0.5 * dot(d, d), 1.0);
  const float ax = min(abs(c), 1.0);
  float p = -0.0012624911;
  p = p * ax + 0.0066700901;
  p = p * ax - 0.0170881256;
  p = p * ax + 0.0308918810;
  p = p * ax - 0.0501743046;
  p = p * ax + 0.0889789874;
  p = p * ax - 0.2145988016;
  p = p * ax + 1.5707963050;
  const float r = sqrt(oneMinus) * p;
  return c < 0.0 ? 3.14159265 - r : r;
}

// The 1D coordinate of the per-fragment modes from the world normal n (normalised, facing-
// corrected) and the direction to the light l: isophote angle(n, l) / pi, toon max(n . l, 0).
float smFragmentCoord(uint mode, vec3 n, vec3 l) {
  if (mode == MOIRE_SPECIAL_ISOPHOTE) return smAngle(n, l) * (1.0 / 3.14159265);
  return max(dot(n, l), 0.0);
}

// The per-vertex coordinate (mesh.vert): contour (height - offset) / spacing along the axis in
// object or world space; classification (scalar - range.x) / (range.y - range.x) with the scalar
// height (object space, along the axis), radius |object position| or TEXCOORD_1.x.
float smVertexCoord(DrawData d, vec3 objPos, vec3 worldPos, vec2 uv1) {
  const uint mode = d.special.x;
  const vec3 axis = d.specialAxis.xyz;
  if (mode == MOIRE_SPECIAL_CONTOUR) {
    const vec3 pos = d.special.y == 1u ? worldPos : objPos;
    return (dot(pos, axis) - d.specialRange.x) / d.specialAxis.w;
  }
  float v = d.special.z == 1u ? length(objPos) : d.special.z == 2u ? uv1.x : dot(objPos, axis);
  return (v - d.specialRange.y) / (d.specialRange.z - d.specialRange.y);
}

// The fragment stage's part (derivatives exist only there); mesh.vert defines
// MOIRE_SPECIAL_VERTEX_ONLY before including this file.
#ifndef MOIRE_SPECIAL_VERTEX_ONLY
// The 1D lookup. The LOD is the spec's ("LOD Operation": rho = max(|dt/dx|, |dt/dy|) * width,
// lambda = log2(rho)) from the *fine* derivatives (dFdxFine: the difference along the pixel's own
// row of its 2x2 quad, dFdyFine along its own column), passed to textureLod. Fine, not coarse:
// measured on lavapipe 22.3.6, dFdxCoarse / dFdyCoarse did not match the "TR - TL / BL - TL for
// the whole quad" model (lambda up to 1.7 levels above it near the isophotes' highlight, with the
// coordinate itself agreeing to 1e-5), while fine derivatives match the reference's row / column
// model (docs/techniques/special-maps.md). The implicit LOD of
// texture() on lavapipe uses an approximate log2 reading up to 0.043 levels low
// (docs/CONVENTIONS.md), which between a stripe level and its blurred neighbour is more than the
// parity gate; with an explicit, exactly computed lambda both paths blend the same two levels
// with the same weight (up to lavapipe's 8-bit mip weight). Call in uniform control flow.
// The reference: src/ref/cpu_renderer.cpp shadeQuadAt (sc[]), ref::sample1D.
vec4 smSample1D(sampler1D tex, float t) {
  const float w = float(textureSize(tex, 0));
  const float rho = max(max(abs(dFdxFine(t)), abs(dFdyFine(t))) * w, 1e-20);
  return textureLod(tex, t, log2(rho));
}

// What a special map does to the shading (mesh.frag): factor multiplies the base colour;
// toon replaces the Lambert term by `lambert`; isophotes are the lighting, so no light is applied.
struct SpecialResult {
  vec3 factor;
  bool replaceLambert;
  vec3 lambert;
  bool unlit;
};

// mode: vSpecialMode (x mode, y 1 for a double-sided material), flat so that helper invocations
// see it too (storage-buffer loads read 0 there on lavapipe, and the 1D coordinate feeds
// derivatives). special: vSpecial (x the per-vertex 1D coordinate, yzw the wood coordinate).
// n: the interpolated world normal; l: the direction to the light.
SpecialResult smShade(sampler1D tex1d, sampler3D tex3d, uvec4 mode, vec4 special, vec3 n,
                      bool frontFacing, vec3 l) {
  SpecialResult r = SpecialResult(vec3(1.0), false, vec3(0.0), false);
  const uint m = mode.x;
  if (m == MOIRE_SPECIAL_ISOPHOTE || m == MOIRE_SPECIAL_TOON) {
    vec3 nn = normalize(n);
    if (mode.y != 0u && !frontFacing) nn = -nn;
    const vec4 c = smSample1D(tex1d, smFragmentCoord(m, nn, l));
    if (m == MOIRE_SPECIAL_ISOPHOTE) {
      r.factor = c.rgb;
      r.unlit = true;
    } else {
      r.replaceLambert = true;
      r.lambert = c.rgb;
    }
  } else if (m == MOIRE_SPECIAL_CONTOUR || m == MOIRE_SPECIAL_POST_CLASS) {
    r.factor = smSample1D(tex1d, special.x).rgb;
  } else if (m == MOIRE_SPECIAL_WOOD) {
    // One level, LINEAR in three dimensions (the sampler's maxLod is 0).
    r.factor = textureLod(tex3d, special.yzw, 0.0).rgb;
  }
  // Pre-classification: the transfer function was applied per vertex (mesh.vert, vColor).
  return r;
}
#endif  // MOIRE_SPECIAL_VERTEX_ONLY

#endif

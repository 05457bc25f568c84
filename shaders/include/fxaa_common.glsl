// FXAA's bindings (the encoded image and its luma), its luma fetches and its early-exit test,
// shared by fxaa_detect.frag and fxaa.frag so that both decide "edge pixel or not" with the same
// expressions.
#ifndef MOIRE_FXAA_COMMON_GLSL
#define MOIRE_FXAA_COMMON_GLSL

#define MOIRE_POST_FRAGMENT 1
#include "post_common.glsl"

// post_prepare.frag's outputs: sRGB-encoded rgb, and FXAA's luma.
layout(set = 0, binding = MOIRE_FXAA_BINDING_TEX) uniform sampler2D encTex;
layout(set = 0, binding = MOIRE_FXAA_BINDING_LUMA) uniform sampler2D lumaTex;

// A neighbour at a pixel centre: the same value a bilinear fetch at that centre returns, with
// CLAMP_TO_EDGE (FxaaTexOff in FXAA 3.11).
float lumaAt(ivec2 p) {
  return texelFetch(lumaTex, clamp(p, ivec2(0), pc.size.xy - 1), 0).r;
}
// Bilinear luma at normalised coordinates (FxaaTexTop): filtering is per channel, so this is the
// luma channel of the same fetch on the encoded colour.
float lumaLinear(vec2 pos) {
  return textureLod(lumaTex, pos, 0.0).r;
}

// FXAA 3.11's early exit: the contrast of the cross (M and its four neighbours) is below
// max(edgeThresholdMin, edgeThreshold * lumaMax). `range` is that contrast.
bool fxaaEarlyExit(float lumaM, float lumaN, float lumaW, float lumaE, float lumaS,
                   out float range) {
  const float rangeMax = max(max(max(lumaN, lumaW), max(lumaE, lumaS)), lumaM);
  const float rangeMin = min(min(min(lumaN, lumaW), min(lumaE, lumaS)), lumaM);
  range = rangeMax - rangeMin;
  return range < max(pc.params.y, rangeMax * pc.params.x);
}

#endif

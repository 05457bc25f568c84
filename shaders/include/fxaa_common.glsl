// FXAA's bindings, its luma fetches and its early-exit test, shared by fxaa_detect.comp and
// fxaa.comp so that both decide "edge pixel or not" with the same expressions.
#ifndef MOIRE_FXAA_COMMON_GLSL
#define MOIRE_FXAA_COMMON_GLSL

#include "post_common.glsl"

layout(set = 0, binding = MOIRE_POST_BINDING_SRC, rgba32f) uniform readonly image2D srcImg;
layout(set = 0, binding = MOIRE_POST_BINDING_ENC_TEX) uniform sampler2D encTex;
layout(set = 0, binding = MOIRE_POST_BINDING_DST, rgba32f) uniform writeonly image2D dstImg;
// The pixels past the early exit, listed by fxaa_detect.comp: the first three words are the
// VkDispatchIndirectCommand of fxaa.comp (one workgroup per MOIRE_POST_GROUP^2 pixels).
layout(set = 0, binding = MOIRE_POST_BINDING_EDGES, std430) buffer Edges {
  uint edgeGroupsX;
  uint edgeGroupsY;
  uint edgeGroupsZ;
  uint edgeCount;
  uint edgePixels[];  // x | y << 16
};

bool lumaGreen() {
  return (pc.size.z & MOIRE_POST_FLAG_LUMA_GREEN) != 0;
}
float lumaOf(vec4 c) {
  return lumaGreen() ? c.g : c.a;
}
// A neighbour at a pixel centre: the same value a bilinear fetch at that centre returns, with
// CLAMP_TO_EDGE (FxaaTexOff in FXAA 3.11).
float lumaAt(ivec2 p) {
  return lumaOf(texelFetch(encTex, clamp(p, ivec2(0), pc.size.xy - 1), 0));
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

#version 460
// Temporal AA pass 1: where this pixel's centre was in the previous frame (the depth unprojected
// with the current unjittered view-projection, projected with the previous one) and whether its
// history is kept: on screen, and the expected depth within the range of the 3x3 previous depths
// around the texel the previous position falls in, widened by the tolerance (a disocclusion
// fails it; the 3x3, because the jittered depth buffers disagree at silhouettes). The CPU
// reference's rule is ref/taa.cpp motionAt.
#extension GL_GOOGLE_include_directive : require

#include "taa_common.glsl"

// The depths are one float a texel (R32_SFLOAT): the depth attachment's copy format, so the
// renderer copies a frame's depth in on the device (gpu/taa_pass.hpp).
layout(set = 0, binding = MOIRE_TAA_BINDING_DEPTH, r32f) uniform readonly image2D depthImg;
layout(set = 0, binding = MOIRE_TAA_BINDING_PREV_DEPTH, r32f) uniform readonly image2D prevDepthImg;
layout(set = 0, binding = MOIRE_TAA_BINDING_MOTION, rgba32f) uniform writeonly image2D motionImg;

vec2 ndcOf(vec2 px) {
  return px / vec2(u.size.xy) * 2.0 - 1.0;
}

// Linear view depth through the previous inverse projection; 1 (nothing drawn) is the far value.
float linearDepth(vec2 ndc, float d) {
  if (d >= 1.0) return u.params.w;
  const vec4 v = u.prevInvProj * vec4(ndc, d, 1.0);
  return abs(v.z / v.w);
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, u.size.xy))) return;
  const float d = imageLoad(depthImg, p).r;
  const vec4 clip = u.reproject * vec4(ndcOf(vec2(p) + 0.5), d, 1.0);
  const vec2 prev = (clip.xy / clip.w + 1.0) * 0.5 * vec2(u.size.xy);
  bool rejected = u.size.z == 0 || clip.w <= 0.0 || any(lessThan(prev, vec2(0.0))) ||
                  any(greaterThan(prev, vec2(u.size.xy)));
  // An unmoved camera disoccludes nothing (no object motion): the depth test only when it moved.
  if (!rejected && u.mode.z != 0) {
    float expected = u.params.w;
    if (d < 1.0) {
      const vec4 v = u.prevInvProj * clip;
      expected = abs(v.z / v.w);
    }
    const ivec2 base = ivec2(floor(prev)) - 1;
    float lo = u.params.w, hi = 0.0;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const ivec2 t = clamp(base + ivec2(i, j), ivec2(0), u.size.xy - 1);
        const float z = linearDepth(ndcOf(vec2(t) + 0.5), imageLoad(prevDepthImg, t).r);
        lo = min(lo, z);
        hi = max(hi, z);
      }
    const float tol = u.params.z;
    rejected = expected < lo * (1.0 - tol) || expected > hi * (1.0 + tol);
  }
  imageStore(motionImg, p, vec4(prev, rejected ? 1.0 : 0.0, 1.0));
}

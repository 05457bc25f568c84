#version 460
// SMAA 1x pass 3: neighbourhood blending (SMAANeighborhoodBlendingPS) of the linear input; or,
// with MOIRE_POST_FLAG_DEBUG_EDGES, the edge view (left edges red, top green, rest dimmed).
#extension GL_GOOGLE_include_directive : require

#include "post_common.glsl"

layout(set = 0, binding = MOIRE_POST_BINDING_SRC, rgba32f) uniform readonly image2D srcImg;
layout(set = 0, binding = MOIRE_POST_BINDING_SMAA_EDGES, rgba32f) uniform readonly image2D edgesImg;
layout(set = 0, binding = MOIRE_POST_BINDING_SMAA_WEIGHTS,
       rgba32f) uniform readonly image2D weightsImg;
layout(set = 0, binding = MOIRE_POST_BINDING_DST, rgba32f) uniform writeonly image2D dstImg;

vec4 weightAt(ivec2 q) {
  return any(greaterThanEqual(q, pc.size.xy)) ? vec4(0.0) : imageLoad(weightsImg, q);
}
vec4 colorAt(ivec2 q) {
  return imageLoad(srcImg, clamp(q, ivec2(0), pc.size.xy - 1));
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, pc.size.xy))) return;
  const vec4 c = imageLoad(srcImg, p);
  if ((pc.size.z & MOIRE_POST_FLAG_DEBUG_EDGES) != 0) {
    const vec4 e = imageLoad(edgesImg, p);
    imageStore(dstImg, p, e.r + e.g > 0.0 ? vec4(e.r, e.g, 0.0, c.a) : vec4(c.rgb * 0.25, c.a));
    return;
  }
  // Right: the right neighbour's far weight of its left line; down: the lower neighbour's far
  // weight of its top line; up and left: this pixel's near weights.
  const float aR = weightAt(p + ivec2(1, 0)).a, aB = weightAt(p + ivec2(0, 1)).g;
  const vec4 own = imageLoad(weightsImg, p);
  const float aT = own.r, aL = own.b;
  if (aR + aB + aT + aL < 1e-5) {
    imageStore(dstImg, p, c);
    return;
  }
  const bool horizontal = max(aR, aL) > max(aB, aT);
  const float w1 = horizontal ? aR : aB, w2 = horizontal ? aL : aT;
  const vec4 n1 = horizontal ? colorAt(p + ivec2(1, 0)) : colorAt(p + ivec2(0, 1));
  const vec4 n2 = horizontal ? colorAt(p + ivec2(-1, 0)) : colorAt(p + ivec2(0, -1));
  const float sum = w1 + w2;
  // SMAA's two bilinear fetches at offsets w1 and w2, written out as lerps.
  const vec3 s1 = c.rgb + (n1.rgb - c.rgb) * w1;
  const vec3 s2 = c.rgb + (n2.rgb - c.rgb) * w2;
  imageStore(dstImg, p, vec4((w1 / sum) * s1 + (w2 / sum) * s2, c.a));
}

#version 460
// Post pass 1: the renderer's linear output -> the FXAA input, sRGB-encoded, with FXAA 3.11's
// "luma in alpha" (Rec. 601 weights on the non-linear colour) unless luma comes from green.
#extension GL_GOOGLE_include_directive : require

#include "post_common.glsl"

layout(set = 0, binding = MOIRE_POST_BINDING_SRC, rgba32f) uniform readonly image2D srcImg;
layout(set = 0, binding = MOIRE_POST_BINDING_ENC, rgba32f) uniform writeonly image2D encImg;

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, pc.size.xy))) return;
  const vec4 c = imageLoad(srcImg, p);
  const vec3 e = vec3(srgbEncode(c.r), srgbEncode(c.g), srgbEncode(c.b));
  const float a =
      (pc.size.z & MOIRE_POST_FLAG_LUMA_GREEN) != 0 ? c.a : 0.299 * e.r + 0.587 * e.g + 0.114 * e.b;
  imageStore(encImg, p, vec4(e, a));
}

#version 460
// FXAA pass 1: the renderer's linear output -> the FXAA input, sRGB-encoded, and FXAA 3.11's
// luma (its "luma in alpha": Rec. 601 weights on the non-linear colour, unless luma comes from
// green) written apart, to a one-channel image that detect and FXAA's searches fetch.
// A fragment pass over a full-screen triangle: llvmpipe runs compute invocations as coroutines,
// with a fixed cost per invocation that a fragment shader does not pay (docs/PERFORMANCE.md).
#extension GL_GOOGLE_include_directive : require

#define MOIRE_POST_FRAGMENT 1
#include "post_common.glsl"

layout(set = 0, binding = MOIRE_FXAA_BINDING_TEX) uniform sampler2D srcTex;
layout(location = 0) out vec4 encOut;
layout(location = 1) out float lumaOut;

void main() {
  const vec4 c = texelFetch(srcTex, ivec2(gl_FragCoord.xy), 0);
  const vec3 e = vec3(srgbEncode(c.r), srgbEncode(c.g), srgbEncode(c.b));
  lumaOut =
      (pc.size.z & MOIRE_POST_FLAG_LUMA_GREEN) != 0 ? e.g : 0.299 * e.r + 0.587 * e.g + 0.114 * e.b;
  encOut = vec4(e, c.a);
}

#version 460
// FXAA pass 2: the early-exit test for every pixel. The pixels past it (the edge pixels) keep
// the triangle's depth 0 in the depth attachment, cleared to 1; the others are discarded.
// fxaa.frag then runs with an early EQUAL depth test, and llvmpipe skips the shader for every
// group of lanes whose mask the test left empty: only edge pixels pay the edge search (llvmpipe
// executes both sides of a divergent branch with the lanes masked, so one pass with an early
// exit paid the whole search for every pixel; docs/PERFORMANCE.md). No colour output: the
// pixels FXAA leaves alone are the input itself, already in the output attachment.
//
// The cross (M and its four neighbours) costs three luma fetches per pixel, not five: each
// invocation fetches itself and its horizontal and vertical neighbours outside its 2x2 quad, and
// takes the two inside it from its quad partners (Vulkan "Quad Group Operations": a swap hands
// over the value bit for bit, and helper invocations are launched where a quad needs them; in a
// fragment shader, quad lanes 0-3 are the top-left, top-right, bottom-left and bottom-right
// fragments of a quad at even coordinates). Each value is still lumaAt of the right pixel,
// clamped at the image's edges: a helper beyond an odd-sized edge fetches the clamped pixel. On
// lavapipe each full-screen fetch costs about 3 ms at 1080p (docs/PERFORMANCE.md).
// Devices without quad operations in fragment shaders (DeviceCaps::fragmentQuadOps) get the
// variant without MOIRE_FXAA_QUAD, which fetches all five.
#extension GL_GOOGLE_include_directive : require
#ifdef MOIRE_FXAA_QUAD
#extension GL_KHR_shader_subgroup_quad : require
#endif

#include "fxaa_common.glsl"

void main() {
  const ivec2 p = ivec2(gl_FragCoord.xy);
  const float m = lumaAt(p);
  float lumaN, lumaW, lumaE, lumaS;
#ifdef MOIRE_FXAA_QUAD
  const bool oddX = (p.x & 1) != 0, oddY = (p.y & 1) != 0;
  // Outside the quad: right of an odd column, left of an even one; below an odd row, above an
  // even one. Inside: the partner's own value.
  const float h = lumaAt(p + ivec2(oddX ? 1 : -1, 0)), v = lumaAt(p + ivec2(0, oddY ? 1 : -1));
  const float mh = subgroupQuadSwapHorizontal(m), mv = subgroupQuadSwapVertical(m);
  lumaN = oddY ? mv : v;
  lumaS = oddY ? v : mv;
  lumaW = oddX ? mh : h;
  lumaE = oddX ? h : mh;
#else
  lumaN = lumaAt(p + ivec2(0, -1));
  lumaS = lumaAt(p + ivec2(0, 1));
  lumaW = lumaAt(p + ivec2(-1, 0));
  lumaE = lumaAt(p + ivec2(1, 0));
#endif
  float range;
  if (fxaaEarlyExit(m, lumaN, lumaW, lumaE, lumaS, range)) discard;
}

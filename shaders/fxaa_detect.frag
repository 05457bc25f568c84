#version 460
// FXAA pass 2: the early-exit test for every pixel. The pixels past it (the edge pixels) keep
// the triangle's depth 0 in the depth attachment, cleared to 1; the others are discarded.
// fxaa.frag then runs with an early EQUAL depth test, and llvmpipe skips the shader for every
// group of lanes whose mask the test left empty: only edge pixels pay the edge search (llvmpipe
// executes both sides of a divergent branch with the lanes masked, so one pass with an early
// exit paid the whole search for every pixel; docs/PERFORMANCE.md). No colour output: the
// pixels FXAA leaves alone are the input itself, already in the output attachment.
#extension GL_GOOGLE_include_directive : require

#include "fxaa_common.glsl"

void main() {
  const ivec2 p = ivec2(gl_FragCoord.xy);
  float range;
  if (fxaaEarlyExit(lumaAt(p), lumaAt(p + ivec2(0, -1)), lumaAt(p + ivec2(-1, 0)),
                    lumaAt(p + ivec2(1, 0)), lumaAt(p + ivec2(0, 1)), range))
    discard;
}

#version 460
// Post pass 2 of 3 with FXAA: the early-exit test for every pixel. Pixels below the contrast
// threshold get their output here (the input, or the debug view's grey); the others are listed
// for fxaa.comp, which then runs only on them. llvmpipe executes both sides of a divergent
// branch with the lanes masked, so one pass with an early exit paid the whole edge search for
// every pixel (docs/PERFORMANCE.md).
#extension GL_GOOGLE_include_directive : require

#include "fxaa_common.glsl"

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, pc.size.xy))) return;
  const float lumaM = lumaAt(p);
  const float lumaS = lumaAt(p + ivec2(0, 1));
  const float lumaE = lumaAt(p + ivec2(1, 0));
  const float lumaN = lumaAt(p + ivec2(0, -1));
  const float lumaW = lumaAt(p + ivec2(-1, 0));
  float range;
  if (fxaaEarlyExit(lumaM, lumaN, lumaW, lumaE, lumaS, range)) {
    const vec4 src = imageLoad(srcImg, p);
    const bool debug = (pc.size.z & MOIRE_POST_FLAG_DEBUG_EDGES) != 0;
    imageStore(dstImg, p, debug ? vec4(srgbDecode(vec3(0.5 * lumaM)), src.a) : src);
    return;
  }
  const uint i = atomicAdd(edgeCount, 1u);
  // Each new block of MOIRE_POST_GROUP^2 entries adds one workgroup to the indirect dispatch.
  if (i % uint(MOIRE_POST_GROUP * MOIRE_POST_GROUP) == 0u) atomicAdd(edgeGroupsX, 1u);
  edgePixels[i] = uint(p.x) | (uint(p.y) << 16);
}

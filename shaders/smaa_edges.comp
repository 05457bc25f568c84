#version 460
// SMAA 1x pass 1: edge detection (Jimenez et al. 2012, section 3.1; SMAA.hlsl's luma, colour
// and depth edge detection) on the input quantised to 8-bit sRGB levels (against the same
// midpoint table as the CPU), with integer differences, so the CPU reference
// (src/ref/smaa.cpp) decides every edge the same way.
#extension GL_GOOGLE_include_directive : require

#include "post_common.glsl"

layout(set = 0, binding = MOIRE_POST_BINDING_SRC, rgba32f) uniform readonly image2D srcImg;
layout(set = 0, binding = MOIRE_POST_BINDING_DEPTH, rgba32f) uniform readonly image2D depthImg;
layout(set = 0, binding = MOIRE_POST_BINDING_SMAA_EDGES,
       rgba32f) uniform writeonly image2D edgesImg;
layout(set = 0, binding = MOIRE_POST_BINDING_SMAA_LEVELS, rgba32f)
    uniform readonly image2D levelsImg;  // core/smaa.hpp smaaLevelThresholds in .r, x = 0..254

ivec2 clampPx(ivec2 p) {
  return clamp(p, ivec2(0), pc.size.xy - 1);
}
float threshold(int k) {
  return imageLoad(levelsImg, ivec2(k, 0)).r;
}
// 8-bit sRGB level (what an RGBA8_SRGB target holds): the rounded encode as a first guess, then
// one correction step to the count of level midpoints at or below the value, which is what the
// CPU reference computes. One step suffices: the float encode is off by far less than a level,
// so the guess is at most one level away. (A while loop here, 18 copies once inlined, took
// lavapipe's LLVM some 12 s of CPU to compile.)
int level(float c) {
  int l = clamp(int(floor(srgbEncode(c) * 255.0 + 0.5)), 0, 255);
  if (l > 0 && c < threshold(l - 1))
    --l;
  else if (l < 255 && c >= threshold(l))
    ++l;
  return l;
}
ivec3 levels(ivec2 p) {
  const vec3 c = imageLoad(srcImg, clampPx(p)).rgb;
  return ivec3(level(c.r), level(c.g), level(c.b));
}
// Difference in threshold units: Rec. 709 luma (2126, 7152, 722) or the largest channel step
// times 10000 (MOIRE_POST_FLAG_SMAA_COLOR).
int delta(ivec3 a, ivec3 b) {
  if ((pc.size.z & MOIRE_POST_FLAG_SMAA_COLOR) != 0) {
    const ivec3 d = abs(a - b);
    return max(max(d.r, d.g), d.b) * 10000;
  }
  return abs((2126 * a.r + 7152 * a.g + 722 * a.b) - (2126 * b.r + 7152 * b.g + 722 * b.b));
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, pc.size.xy))) return;
  if ((pc.size.z & MOIRE_POST_FLAG_SMAA_DEPTH) != 0) {
    // |D - D_neighbour| >= SMAA_DEPTH_THRESHOLD, no local contrast adaptation.
    const float d = imageLoad(depthImg, p).r;
    const float dl = imageLoad(depthImg, clampPx(p + ivec2(-1, 0))).r;
    const float dt = imageLoad(depthImg, clampPx(p + ivec2(0, -1))).r;
    imageStore(edgesImg, p,
               vec4(abs(d - dl) >= pc.params.y ? 1.0 : 0.0, abs(d - dt) >= pc.params.y ? 1.0 : 0.0,
                    0.0, 0.0));
    return;
  }
  const int thr = int(pc.params.x);
  const ivec3 c = levels(p), cl = levels(p + ivec2(-1, 0)), ct = levels(p + ivec2(0, -1));
  const int dl = delta(c, cl), dt = delta(c, ct);
  bool el = dl >= thr, et = dt >= thr;
  if (!el && !et) {
    imageStore(edgesImg, p, vec4(0.0));
    return;
  }
  // Local contrast adaptation: an edge survives only if no neighbouring edge is more than
  // twice as strong (SMAA_LOCAL_CONTRAST_ADAPTATION_FACTOR 2).
  const int dr = delta(c, levels(p + ivec2(1, 0))), db = delta(c, levels(p + ivec2(0, 1)));
  const int dll = delta(cl, levels(p + ivec2(-2, 0))), dtt = delta(ct, levels(p + ivec2(0, -2)));
  const int maxDelta = max(max(max(dl, dt), max(dr, db)), max(dll, dtt));
  el = el && maxDelta <= 2 * dl;
  et = et && maxDelta <= 2 * dt;
  imageStore(edgesImg, p, vec4(el ? 1.0 : 0.0, et ? 1.0 : 0.0, 0.0, 0.0));
}

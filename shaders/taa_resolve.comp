#version 460
// Temporal AA pass 2: the history at the pixel's previous position through a 4x4 Catmull-Rom
// filter, constrained to this frame's 3x3 neighbourhood (per-channel clamp, or the clip towards
// the centre of mean +- gamma sigma: Salvi 2016, Karis 2014) in RGB or YCoCg, and blended with
// weight alpha of this frame (first frame or rejected: this frame alone). The CPU reference's
// rules are ref/taa.cpp fetchHistory / constrain.
#extension GL_GOOGLE_include_directive : require

#include "taa_common.glsl"

layout(set = 0, binding = MOIRE_TAA_BINDING_COLOR, rgba32f) uniform readonly image2D colorImg;
layout(set = 0, binding = MOIRE_TAA_BINDING_HISTORY, rgba32f) uniform readonly image2D historyImg;
layout(set = 0, binding = MOIRE_TAA_BINDING_MOTION, rgba32f) uniform readonly image2D motionImg;
layout(set = 0, binding = MOIRE_TAA_BINDING_OUT, rgba32f) uniform writeonly image2D outImg;
layout(set = 0, binding = MOIRE_TAA_BINDING_VIEW, rgba32f) uniform writeonly image2D viewImg;

// Catmull-Rom: the cardinal spline of tension 1/2 (Mitchell-Netravali B = 0, C = 1/2), taps at
// -1, 0, 1, 2.
vec4 catmullRomWeights(float t) {
  const float t2 = t * t, t3 = t2 * t;
  return vec4(-0.5 * t3 + t2 - 0.5 * t, 1.5 * t3 - 2.5 * t2 + 1.0, -1.5 * t3 + 2.0 * t2 + 0.5 * t,
              0.5 * t3 - 0.5 * t2);
}

vec4 historyAt(vec2 pos) {
  const vec2 q = pos - 0.5;
  const vec2 base = floor(q);
  const vec4 wx = catmullRomWeights(q.x - base.x), wy = catmullRomWeights(q.y - base.y);
  vec4 sum = vec4(0.0);
  for (int j = 0; j < 4; ++j) {
    const int ty = clamp(int(base.y) + j - 1, 0, u.size.y - 1);
    vec4 row = vec4(0.0);
    for (int i = 0; i < 4; ++i) {
      const int tx = clamp(int(base.x) + i - 1, 0, u.size.x - 1);
      row += wx[i] * imageLoad(historyImg, ivec2(tx, ty));
    }
    sum += wy[j] * row;
  }
  return sum;
}

// YCoCg (Malvar and Sullivan 2003) and back.
vec3 toSpace(vec3 c) {
  if (u.mode.y != MOIRE_TAA_SPACE_YCOCG) return c;
  return vec3(0.25 * c.r + 0.5 * c.g + 0.25 * c.b, 0.5 * c.r - 0.5 * c.b,
              -0.25 * c.r + 0.5 * c.g - 0.25 * c.b);
}
vec3 fromSpace(vec3 c) {
  if (u.mode.y != MOIRE_TAA_SPACE_YCOCG) return c;
  return vec3(c.x + c.y - c.z, c.x + c.z, c.x - c.y - c.z);
}

vec3 constrainHistory(vec3 hist, ivec2 p) {
  vec3 lo = vec3(3.0e38), hi = vec3(-3.0e38), m1 = vec3(0.0), m2 = vec3(0.0);
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      const vec3 c = toSpace(imageLoad(colorImg, clamp(p + ivec2(i, j), ivec2(0),
                                                       u.size.xy - 1)).rgb);
      lo = min(lo, c);
      hi = max(hi, c);
      m1 += c;
      m2 += c * c;
    }
  const vec3 h = toSpace(hist);
  if (u.mode.x == MOIRE_TAA_CLIP_CLAMP) return fromSpace(clamp(h, lo, hi));
  const vec3 mean = m1 / 9.0;
  const vec3 sigma = sqrt(max(m2 / 9.0 - mean * mean, vec3(0.0)));
  const vec3 extent = u.params.y * sigma + 1e-6;
  const vec3 v = h - mean;
  const vec3 units = abs(v / extent);
  const float k = max(units.x, max(units.y, units.z));
  return fromSpace(k > 1.0 ? mean + v / k : h);
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, u.size.xy))) return;
  const vec4 cur = imageLoad(colorImg, p);
  const vec4 m = imageLoad(motionImg, p);
  const bool valid = u.size.z != 0;
  const bool keep = valid && m.b == 0.0;
  vec4 res = cur, hist = vec4(0.0);
  if (keep) {
    hist = historyAt(m.xy);
    const vec3 h = constrainHistory(hist.rgb, p);
    res = vec4(max(mix(h, cur.rgb, u.params.x), vec3(0.0)), cur.a);
  }
  imageStore(outImg, p, res);
  vec4 view = res;
  if (u.size.w == MOIRE_TAA_DEBUG_HISTORY) view = vec4(hist.rgb, 1.0);
  if (u.size.w == MOIRE_TAA_DEBUG_MOTION)
    view = vec4(valid ? m.xy - (vec2(p) + 0.5) : vec2(0.0), 0.0, 1.0);
  if (u.size.w == MOIRE_TAA_DEBUG_REJECTED)
    view = vec4(valid && m.b != 0.0 ? 1.0 : 0.0, 0.0, 0.0, 1.0);
  imageStore(viewImg, p, view);
}

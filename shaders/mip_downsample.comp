#version 450
// One mip level from the previous one (docs/techniques/mip-generation.md; CPU reference:
// src/ref/mip.cpp downsampleBox / downsampleLanczos). Texels are RGBA8 in one storage buffer, one
// uint per texel (R in the low byte, the VkFormat's memory order); sRGB levels are decoded to
// linear before filtering and re-encoded after (spec "Texel Input Operations" > "sRGB to Linear
// Conversion", KHR data format spec 13.3 for the transfer functions).
#extension GL_GOOGLE_include_directive : require
#include "mip.h"

layout(local_size_x = MOIRE_MIP_GROUP, local_size_y = MOIRE_MIP_GROUP) in;
layout(std430, set = 0, binding = MOIRE_MIP_BINDING_TEXELS) buffer Texels {
  uint texels[];
};
layout(push_constant) uniform Push {
  MipPush p;
};

const int kMaxTaps = 24;
const float kPi = 3.14159265358979;

float srgbToLinear(float c) {
  return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}
float linearToSrgb(float l) {
  return l <= 0.0031308 ? 12.92 * l : 1.055 * pow(l, 1.0 / 2.4) - 0.055;
}

vec4 decode(uint v) {
  vec4 c = vec4(v & 0xffu, (v >> 8) & 0xffu, (v >> 16) & 0xffu, v >> 24) / 255.0;
  if (p.params.w != 0) c.rgb = vec3(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b));
  return c;
}
uint encode(vec4 c) {
  // Clamp to the format's range, then round to nearest (spec "Conversion from Floating-Point to
  // Normalized Fixed-Point"); Lanczos' negative lobes can leave [0, 1].
  c = clamp(c, 0.0, 1.0);
  if (p.params.w != 0) c.rgb = vec3(linearToSrgb(c.r), linearToSrgb(c.g), linearToSrgb(c.b));
  uvec4 b = uvec4(floor(clamp(c, 0.0, 1.0) * 255.0 + 0.5));
  return b.r | (b.g << 8) | (b.b << 16) | (b.a << 24);
}

// Box: source texel j weighs |[j, j+1] ∩ [x s, (x+1) s]| / s with s = srcN / dstN; in units of
// 1/dstN the ends are integers, so the weights are exact fractions k / srcN (3 taps at most).
int boxTaps(int x, int srcN, int dstN, out int idx[kMaxTaps], out float w[kMaxTaps]) {
  int n = 0;
  int lo = x * srcN, hi = (x + 1) * srcN;
  for (int j = lo / dstN; j * dstN < hi && n < kMaxTaps; ++j) {
    int overlap = min((j + 1) * dstN, hi) - max(j * dstN, lo);
    if (overlap <= 0) continue;
    idx[n] = j;
    w[n] = float(overlap) / float(srcN);
    ++n;
  }
  return n;
}

// Lanczos-3 (Duchon 1979; Turkowski 1990): L(t) = sinc(t) sinc(t / 3), |t| < 3, stretched by s;
// indices clamped to the edge; weights normalised to sum 1.
float lanczos3(float t) {
  if (abs(t) < 1e-6) return 1.0;
  if (abs(t) >= 3.0) return 0.0;
  float a = kPi * t;
  return 3.0 * sin(a) * sin(a / 3.0) / (a * a);
}
int lanczosTaps(int x, int srcN, int dstN, out int idx[kMaxTaps], out float w[kMaxTaps]) {
  float s = float(srcN) / float(dstN);
  float c = (float(x) + 0.5) * s;
  int n = 0;
  float sum = 0.0;
  for (int j = int(floor(c - 3.0 * s)); j <= int(ceil(c + 3.0 * s)) && n < kMaxTaps; ++j) {
    float wj = lanczos3((float(j) + 0.5 - c) / s);
    if (wj == 0.0) continue;
    idx[n] = clamp(j, 0, srcN - 1);
    w[n] = wj;
    sum += wj;
    ++n;
  }
  for (int k = 0; k < n; ++k) w[k] /= sum;
  return n;
}

int taps(int x, int srcN, int dstN, out int idx[kMaxTaps], out float w[kMaxTaps]) {
  return p.params.z == MOIRE_MIP_FILTER_LANCZOS ? lanczosTaps(x, srcN, dstN, idx, w)
                                                : boxTaps(x, srcN, dstN, idx, w);
}

void main() {
  ivec2 d = ivec2(gl_GlobalInvocationID.xy);
  if (d.x >= p.size.z || d.y >= p.size.w) return;
  int ix[kMaxTaps], iy[kMaxTaps];
  float wx[kMaxTaps], wy[kMaxTaps];
  int nx = taps(d.x, p.size.x, p.size.z, ix, wx);
  int ny = taps(d.y, p.size.y, p.size.w, iy, wy);
  vec4 acc = vec4(0.0);
  for (int b = 0; b < ny; ++b) {
    vec4 row = vec4(0.0);
    for (int a = 0; a < nx; ++a)
      row += wx[a] * decode(texels[p.params.x + iy[b] * p.size.x + ix[a]]);
    acc += wy[b] * row;
  }
  texels[p.params.y + d.y * p.size.z + d.x] = encode(acc);
}

// Declarations shared by the post-processing shaders: the compute passes (SMAA, the HUD) and
// FXAA's fragment passes, which define MOIRE_POST_FRAGMENT first (no local size there).
#ifndef MOIRE_POST_COMMON_GLSL
#define MOIRE_POST_COMMON_GLSL

#include "post.h"

#ifndef MOIRE_POST_FRAGMENT
layout(local_size_x = MOIRE_POST_GROUP, local_size_y = MOIRE_POST_GROUP) in;
#endif

layout(push_constant) uniform Push {
  PostPush pc;
};

// The sRGB transfer functions, IEC 61966-2-1 (Khronos Data Format spec 13.3). The post input is
// clamp(linear, 0, 1) encoded: tone mapping is a clamp here.
float srgbEncode(float l) {
  l = clamp(l, 0.0, 1.0);
  return l <= 0.0031308 ? l * 12.92 : 1.055 * pow(l, 1.0 / 2.4) - 0.055;
}
float srgbDecode(float s) {
  return s <= 0.04045 ? s / 12.92 : pow((s + 0.055) / 1.055, 2.4);
}
vec3 srgbDecode(vec3 s) {
  return vec3(srgbDecode(s.r), srgbDecode(s.g), srgbDecode(s.b));
}

#endif

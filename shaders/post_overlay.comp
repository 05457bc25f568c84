#version 460
// Post pass 3: the HUD, written over the AA result (never filtered by it). Opaque: background
// black, text white, glyph cells from the 5x7 font in the glyph buffer (core/post.hpp).
#extension GL_GOOGLE_include_directive : require

#include "post_common.glsl"

layout(set = 0, binding = MOIRE_POST_BINDING_DST, rgba32f) uniform writeonly image2D dstImg;
layout(std430, set = 0, binding = MOIRE_POST_BINDING_GLYPHS) readonly buffer Glyphs {
  uint glyphRows[];  // 7 per character, bit 4 = leftmost column
};

void main() {
  // One invocation per HUD pixel.
  const ivec2 local = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(local, pc.hud.zw))) return;
  const ivec2 p = pc.hud.xy + local;
  if (any(lessThan(p, ivec2(0))) || any(greaterThanEqual(p, pc.size.xy))) return;
  const int scale = pc.hudText.z;
  const int cell = 6 * scale;
  const ivec2 t = p - pc.hudText.xy;
  bool lit = false;
  if (t.x >= 0 && t.y >= 0 && t.y < 7 * scale && t.x / cell < pc.hudText.w) {
    const int col = (t.x % cell) / scale;
    const int row = t.y / scale;
    if (col < 5) lit = ((glyphRows[(t.x / cell) * 7 + row] >> uint(4 - col)) & 1u) != 0u;
  }
  imageStore(dstImg, p, lit ? vec4(1.0) : vec4(0.0, 0.0, 0.0, 1.0));
}

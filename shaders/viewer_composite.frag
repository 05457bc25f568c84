#version 450
// The viewer's composite pass: shows the rendered image A (linear float, exactly as the renderer
// returned it) 1:1 or scaled to the window, a split-screen wipe against B (a second settings set
// or the CPU reference), a difference heat map |A - B|, and the pixel lens (nearest, x4..x16).
// The swapchain is UNORM, so the sRGB encode happens here with the same curve as io/image_io's
// PNG writer (IEC 61966-2-1), and ImGui's sRGB-authored colours draw unchanged on top.
layout(set = 0, binding = 0) uniform sampler2D imageA;
layout(set = 0, binding = 1) uniform sampler2D imageB;

layout(push_constant) uniform Composite {
  vec4 rect;        // the image's rectangle in window pixels: x, y, width, height
  vec4 lens;        // cursor x, y, radius in pixels, zoom (0: lens off)
  vec4 background;  // linear RGB outside the image
  ivec4 mode;       // x: 0 A, 1 wipe A|B, 2 heat map |A-B|, 3 B alone; y: 1 sRGB swapchain
  vec4 params;      // x: wipe position (0..1 of the image width), y: difference shown white
}
pc;

layout(location = 0) out vec4 outColor;

// False in the pipeline of the common case, image A alone with the lens off (the presenter picks
// it per frame): the lens, the second image's fetch and the other modes are then compiled out.
// llvmpipe executes both sides of a branch with the lanes masked off, so a uniform mode test
// still made every pixel pay the lens, both fetches and the heat ramp (docs/PERFORMANCE.md).
layout(constant_id = 0) const bool kGeneral = true;

float encodeSrgb(float l) {
  // An _SRGB swapchain (only when the surface offers no UNORM format) encodes on store.
  if (pc.mode.y == 1) return clamp(l, 0.0, 1.0);
  if (!(l > 0.0)) return 0.0;
  if (l >= 1.0) return 1.0;
  return l <= 0.0031308 ? l * 12.92 : 1.055 * pow(l, 1.0 / 2.4) - 0.055;
}

// Black -> red -> yellow -> white for t in [0, 1] (the "hot" ramp of io/compare's heat map).
vec3 heat(float t) {
  t = clamp(t, 0.0, 1.0);
  return vec3(clamp(3.0 * t, 0.0, 1.0), clamp(3.0 * t - 1.0, 0.0, 1.0),
              clamp(3.0 * t - 2.0, 0.0, 1.0));
}

void main() {
  vec2 p = gl_FragCoord.xy;  // pixel centres at +0.5 (spec "Built-In Variables", FragCoord)
  bool lensRing = false;
  if (kGeneral && pc.lens.w > 0.0) {
    const float d = distance(p, pc.lens.xy);
    if (d < pc.lens.z) {
      // Nearest magnification: the window pixel at cursor + k shows the pixel at cursor + k/zoom.
      p = pc.lens.xy + (p - pc.lens.xy) / pc.lens.w;
      lensRing = d > pc.lens.z - 2.0;
    }
  }
  if (lensRing) {
    outColor = vec4(1.0, 1.0, 0.0, 1.0);
    return;
  }
  const vec2 rel = (p - pc.rect.xy) / pc.rect.zw;
  if (any(lessThan(rel, vec2(0.0))) || any(greaterThanEqual(rel, vec2(1.0)))) {
    outColor = vec4(encodeSrgb(pc.background.r), encodeSrgb(pc.background.g),
                    encodeSrgb(pc.background.b), 1.0);
    return;
  }
  const ivec2 sizeA = textureSize(imageA, 0);
  const ivec2 t = ivec2(floor(rel * vec2(sizeA)));
  const vec4 a = texelFetch(imageA, t, 0);
  if (!kGeneral) {
    outColor = vec4(encodeSrgb(a.r), encodeSrgb(a.g), encodeSrgb(a.b), 1.0);
    return;
  }
  const vec4 b = texelFetch(imageB, min(t, textureSize(imageB, 0) - 1), 0);
  vec3 c = a.rgb;
  if (pc.mode.x == 1) {
    const float wipeX = pc.rect.x + pc.params.x * pc.rect.z;
    if (abs(gl_FragCoord.x - wipeX) < 1.0) {
      outColor = vec4(1.0);
      return;
    }
    c = p.x < wipeX ? a.rgb : b.rgb;
  } else if (pc.mode.x == 2) {
    const vec3 d = abs(a.rgb - b.rgb);
    // The heat map is a display colour already: skip the encode below.
    outColor = vec4(heat(max(d.r, max(d.g, d.b)) / max(pc.params.y, 1e-6)), 1.0);
    return;
  } else if (pc.mode.x == 3) {
    c = b.rgb;
  }
  outColor = vec4(encodeSrgb(c.r), encodeSrgb(c.g), encodeSrgb(c.b), 1.0);
}

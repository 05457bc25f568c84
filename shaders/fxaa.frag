#version 460
// FXAA pass 3: FXAA 3.11, quality algorithm (T. Lottes, "FXAA 3.11", NVIDIA 2011), on the
// sRGB-encoded image post_prepare.frag wrote, sampling at pixel centres. Drawn into the input
// image itself with the colour write mask RGB: a pixel FXAA leaves unchanged is discarded, and
// the alpha of every pixel stays the input's. With the early EQUAL depth test against
// fxaa_detect.frag's marks it runs on the edge pixels only; the debug view draws it without the
// test, so its early exit writes the grey of the pixels below the threshold.
// The CPU reference (src/ref/post.cpp) is an independent implementation of the same description.
#extension GL_GOOGLE_include_directive : require

#include "fxaa_common.glsl"

layout(early_fragment_tests) in;
// The debug view, as a specialization constant (spec 10.9): lavapipe executes both sides of
// every branch, so a run-time flag would make every FXAA pixel pay the debug colours' decodes.
layout(constant_id = 0) const bool kDebugView = false;
layout(location = 0) out vec4 outColor;  // rgb written; alpha masked off

float stepLength(int k) {
  return pc.steps[k / 4][k % 4];
}

void main() {
  const ivec2 p = ivec2(gl_FragCoord.xy);
  const vec2 rcpFrame = 1.0 / vec2(pc.size.xy);
  vec2 posM = (vec2(p) + 0.5) * rcpFrame;  // the pixel centre

  const float lumaM = lumaAt(p);
  float lumaS = lumaAt(p + ivec2(0, 1));
  const float lumaE = lumaAt(p + ivec2(1, 0));
  float lumaN = lumaAt(p + ivec2(0, -1));
  const float lumaW = lumaAt(p + ivec2(-1, 0));

  // Early exit: the depth test already removed such pixels, except in the debug view.
  float range;
  if (fxaaEarlyExit(lumaM, lumaN, lumaW, lumaE, lumaS, range)) {
    if (!kDebugView) discard;
    outColor = vec4(srgbDecode(vec3(0.5 * lumaM)), 1.0);
    return;
  }

  const float lumaNW = lumaAt(p + ivec2(-1, -1));
  const float lumaSE = lumaAt(p + ivec2(1, 1));
  const float lumaNE = lumaAt(p + ivec2(1, -1));
  const float lumaSW = lumaAt(p + ivec2(-1, 1));

  // Edge orientation from the 1-2-1 weighted second differences across rows and columns.
  const float edgeHorz = abs(lumaNW - 2.0 * lumaW + lumaSW) +
                         2.0 * abs(lumaN - 2.0 * lumaM + lumaS) +
                         abs(lumaNE - 2.0 * lumaE + lumaSE);
  const float edgeVert = abs(lumaNW - 2.0 * lumaN + lumaNE) +
                         2.0 * abs(lumaW - 2.0 * lumaM + lumaE) +
                         abs(lumaSW - 2.0 * lumaS + lumaSE);
  const bool horzSpan = edgeHorz >= edgeVert;

  // Sub-pixel aliasing: how far M is from the 3x3 low-pass, relative to the local range.
  const float lowpass =
      (2.0 * (lumaN + lumaS + lumaW + lumaE) + (lumaNW + lumaNE + lumaSW + lumaSE)) / 12.0;
  const float subpixC = clamp(abs(lowpass - lumaM) / range, 0.0, 1.0);

  if (!horzSpan) {
    lumaN = lumaW;
    lumaS = lumaE;
  }
  float lengthSign = horzSpan ? rcpFrame.y : rcpFrame.x;
  const float gradientN = lumaN - lumaM;
  const float gradientS = lumaS - lumaM;
  const bool pairN = abs(gradientN) >= abs(gradientS);
  const float gradient = max(abs(gradientN), abs(gradientS));
  if (pairN) lengthSign = -lengthSign;

  if (kDebugView) {
    // Horizontal edges gold (steeper neighbour north) / orange (south); vertical edges blue
    // (west) / cyan (east). The colours are sRGB-encoded.
    const vec3 c = horzSpan ? (pairN ? vec3(1.0, 0.75, 0.0) : vec3(1.0, 0.4, 0.0))
                            : (pairN ? vec3(0.0, 0.5, 1.0) : vec3(0.0, 1.0, 1.0));
    outColor = vec4(srgbDecode(c), 1.0);
    return;
  }

  // Half a pixel towards the steeper side: the search walks on the edge between the two rows.
  vec2 posB = posM;
  if (horzSpan)
    posB.y += 0.5 * lengthSign;
  else
    posB.x += 0.5 * lengthSign;
  const vec2 offNP = horzSpan ? vec2(rcpFrame.x, 0.0) : vec2(0.0, rcpFrame.y);

  const float lumaNN = (pairN ? lumaN : lumaS) + lumaM;
  const float gradientScaled = gradient * 0.25;
  const bool lumaMLTZero = lumaM - 0.5 * lumaNN < 0.0;

  vec2 posN = posB - offNP * stepLength(0);
  vec2 posP = posB + offNP * stepLength(0);
  float lumaEndN = lumaLinear(posN) - 0.5 * lumaNN;
  float lumaEndP = lumaLinear(posP) - 0.5 * lumaNN;
  bool doneN = abs(lumaEndN) >= gradientScaled;
  bool doneP = abs(lumaEndP) >= gradientScaled;
  const int count = pc.size.w;
  // Step k moves only when step k-1 found no end; the last (long) step is never fetched.
  for (int k = 1; k < count && !(doneN && doneP); ++k) {
    if (!doneN) posN -= offNP * stepLength(k);
    if (!doneP) posP += offNP * stepLength(k);
    if (k + 1 == count) break;
    if (!doneN) {
      lumaEndN = lumaLinear(posN) - 0.5 * lumaNN;
      doneN = abs(lumaEndN) >= gradientScaled;
    }
    if (!doneP) {
      lumaEndP = lumaLinear(posP) - 0.5 * lumaNN;
      doneP = abs(lumaEndP) >= gradientScaled;
    }
  }

  // End offset towards the nearer end, when the luma there crosses to the other side of M.
  const float dstN = horzSpan ? posM.x - posN.x : posM.y - posN.y;
  const float dstP = horzSpan ? posP.x - posM.x : posP.y - posM.y;
  const bool directionN = dstN < dstP;
  const float dst = min(dstN, dstP);
  const bool goodSpan =
      directionN ? ((lumaEndN < 0.0) != lumaMLTZero) : ((lumaEndP < 0.0) != lumaMLTZero);
  const float pixelOffset = 0.5 - dst / (dstN + dstP);

  const float subpixF = (3.0 - 2.0 * subpixC) * subpixC * subpixC;
  const float subpixH = subpixF * subpixF * pc.params.z;
  const float offset = max(goodSpan ? pixelOffset : 0.0, subpixH);
  if (!(offset > 0.0)) discard;  // a fetch at the centre: the input pixel itself, left as it is
  if (horzSpan)
    posM.y += offset * lengthSign;
  else
    posM.x += offset * lengthSign;
  const vec4 c = textureLod(encTex, posM, 0.0);  // the one bilinear fetch
  outColor = vec4(srgbDecode(c.rgb), 1.0);
}

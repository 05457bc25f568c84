#include "ref/post.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/post.hpp"
#include "ref/smaa.hpp"

namespace moire::ref {

namespace {

// The post input: tone mapping is a clamp to [0, 1], then the sRGB OETF (IEC 61966-2-1), so FXAA
// sees perceptual values as it was designed for ("FXAA 3.11", input must be non-linear).
struct Encoded {
  int w = 0, h = 0;
  std::vector<glm::vec4> px;  // rgb: sRGB-encoded; a: luma (alpha mode) or the input alpha

  glm::vec4 texel(int x, int y) const {  // CLAMP_TO_EDGE addressing
    x = std::clamp(x, 0, w - 1);
    y = std::clamp(y, 0, h - 1);
    return px[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)];
  }
  // Bilinear filtering at normalised coordinates, Vulkan spec 16.7 "Texel Filtering": u' = u*W -
  // 0.5, i0 = floor(u'), weight = frac(u'), clamp-to-edge wrapping. Ideal (unquantised) weights.
  glm::vec4 bilinear(float u, float v) const {
    const float fx = u * static_cast<float>(w) - 0.5f;
    const float fy = v * static_cast<float>(h) - 0.5f;
    const float x0f = std::floor(fx), y0f = std::floor(fy);
    const float a = fx - x0f, b = fy - y0f;
    const int x0 = static_cast<int>(x0f), y0 = static_cast<int>(y0f);
    const glm::vec4 t00 = texel(x0, y0), t10 = texel(x0 + 1, y0);
    const glm::vec4 t01 = texel(x0, y0 + 1), t11 = texel(x0 + 1, y0 + 1);
    return (1.0f - a) * (1.0f - b) * t00 + a * (1.0f - b) * t10 + (1.0f - a) * b * t01 +
           a * b * t11;
  }
};

float encode(float linear) {
  return linearToSrgb(std::clamp(linear, 0.0f, 1.0f));
}

Encoded encodeInput(const ImageF& in, FxaaLuma luma) {
  Encoded e;
  e.w = in.width;
  e.h = in.height;
  e.px.resize(static_cast<size_t>(in.width) * static_cast<size_t>(in.height));
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      const glm::vec4 c = in.at(x, y);
      glm::vec4 o(encode(c.r), encode(c.g), encode(c.b), c.a);
      // FXAA 3.11 "luma in alpha": computed on the non-linear colour by the pass before FXAA.
      if (luma == FxaaLuma::Alpha)
        o.a = kLumaWeights[0] * o.r + kLumaWeights[1] * o.g + kLumaWeights[2] * o.b;
      e.px[static_cast<size_t>(y) * static_cast<size_t>(in.width) + static_cast<size_t>(x)] = o;
    }
  return e;
}

glm::vec4 decode(glm::vec3 enc, float alpha) {
  return {srgbToLinear(enc.r), srgbToLinear(enc.g), srgbToLinear(enc.b), alpha};
}

// Debug colours (sRGB-encoded): horizontal edges gold/orange, vertical blue/cyan; the first of
// each pair when the steeper neighbour is north (west), the second when south (east).
const glm::vec3 kDebugHorzN{1.0f, 0.75f, 0.0f}, kDebugHorzS{1.0f, 0.4f, 0.0f};
const glm::vec3 kDebugVertW{0.0f, 0.5f, 1.0f}, kDebugVertE{0.0f, 1.0f, 1.0f};

}  // namespace

ImageF fxaa(const ImageF& linear, const FxaaSettings& s) {
  const Encoded e = encodeInput(linear, s.luma);
  const std::vector<float>& steps = fxaaPresetSteps(s.preset);
  const bool green = s.luma == FxaaLuma::Green;
  auto lumaOf = [green](const glm::vec4& c) { return green ? c.g : c.a; };
  const float rcpW = 1.0f / static_cast<float>(e.w), rcpH = 1.0f / static_cast<float>(e.h);
  ImageF out = linear;

  for (int y = 0; y < e.h; ++y)
    for (int x = 0; x < e.w; ++x) {
      // Pixel centre in normalised coordinates: a half-pixel slip would shift the whole image.
      float posMx = (static_cast<float>(x) + 0.5f) * rcpW;
      float posMy = (static_cast<float>(y) + 0.5f) * rcpH;
      const float lumaM = lumaOf(e.texel(x, y));
      float lumaS = lumaOf(e.texel(x, y + 1));
      const float lumaE = lumaOf(e.texel(x + 1, y));
      float lumaN = lumaOf(e.texel(x, y - 1));
      const float lumaW = lumaOf(e.texel(x - 1, y));

      // Local contrast of the cross; early exit below max(edgeThresholdMin, edgeThreshold *
      // lumaMax) (FXAA 3.11 quality, "rangeMaxClamped").
      const float rangeMax = std::max({lumaN, lumaW, lumaM, lumaE, lumaS});
      const float rangeMin = std::min({lumaN, lumaW, lumaM, lumaE, lumaS});
      const float range = rangeMax - rangeMin;
      if (range < std::max(s.edgeThresholdMin, rangeMax * s.edgeThreshold)) {
        if (s.debugEdges) {
          const glm::vec3 grey(0.5f * lumaM);
          out.set(x, y, decode(grey, linear.at(x, y).a));
        }
        continue;
      }

      const float lumaNW = lumaOf(e.texel(x - 1, y - 1));
      const float lumaSE = lumaOf(e.texel(x + 1, y + 1));
      const float lumaNE = lumaOf(e.texel(x + 1, y - 1));
      const float lumaSW = lumaOf(e.texel(x - 1, y + 1));

      // Horizontal vs vertical edge: 1-2-1 weighted absolute second differences across rows
      // (edgeHorz) and across columns (edgeVert) of the 3x3 neighbourhood.
      const float edgeHorz = std::abs(lumaNW - 2.0f * lumaW + lumaSW) +
                             2.0f * std::abs(lumaN - 2.0f * lumaM + lumaS) +
                             std::abs(lumaNE - 2.0f * lumaE + lumaSE);
      const float edgeVert = std::abs(lumaNW - 2.0f * lumaN + lumaNE) +
                             2.0f * std::abs(lumaW - 2.0f * lumaM + lumaE) +
                             std::abs(lumaSW - 2.0f * lumaS + lumaSE);
      const bool horzSpan = edgeHorz >= edgeVert;

      // Sub-pixel term: |low-pass(3x3, weights 2 for the cross, 1 for the corners) - M| / range.
      const float lowpass =
          (2.0f * (lumaN + lumaS + lumaW + lumaE) + (lumaNW + lumaNE + lumaSW + lumaSE)) / 12.0f;
      const float subpixC = std::clamp(std::abs(lowpass - lumaM) / range, 0.0f, 1.0f);

      // The two neighbours across the edge: N/S for a horizontal edge, W/E for a vertical one.
      if (!horzSpan) {
        lumaN = lumaW;
        lumaS = lumaE;
      }
      float lengthSign = horzSpan ? rcpH : rcpW;
      const float gradientN = lumaN - lumaM, gradientS = lumaS - lumaM;
      const bool pairN = std::abs(gradientN) >= std::abs(gradientS);
      const float gradient = std::max(std::abs(gradientN), std::abs(gradientS));
      if (pairN) lengthSign = -lengthSign;

      if (s.debugEdges) {
        const glm::vec3 c =
            horzSpan ? (pairN ? kDebugHorzN : kDebugHorzS) : (pairN ? kDebugVertW : kDebugVertE);
        out.set(x, y, decode(c, linear.at(x, y).a));
        continue;
      }

      // Half a pixel towards the steeper side: the search runs along the edge itself, where
      // the bilinear fetch averages the two pixels on either side of it.
      float posBx = posMx, posBy = posMy;
      if (horzSpan)
        posBy += 0.5f * lengthSign;
      else
        posBx += 0.5f * lengthSign;
      const float offX = horzSpan ? rcpW : 0.0f, offY = horzSpan ? 0.0f : rcpH;

      const float lumaNN = (pairN ? lumaN : lumaS) + lumaM;  // twice the edge's average luma
      const float gradientScaled = gradient * 0.25f;
      const bool lumaMLTZero = lumaM - 0.5f * lumaNN < 0.0f;

      // Search both ways along the edge with the preset's step lengths until the average luma
      // along the edge differs from the local average by a quarter of the gradient.
      float posNx = posBx - offX * steps[0], posNy = posBy - offY * steps[0];
      float posPx = posBx + offX * steps[0], posPy = posBy + offY * steps[0];
      float lumaEndN = lumaOf(e.bilinear(posNx, posNy)) - 0.5f * lumaNN;
      float lumaEndP = lumaOf(e.bilinear(posPx, posPy)) - 0.5f * lumaNN;
      bool doneN = std::abs(lumaEndN) >= gradientScaled;
      bool doneP = std::abs(lumaEndP) >= gradientScaled;
      // FXAA 3.11 moves by step k only after step k-1's fetch found no end; the last step (the
      // preset's 8 or 12) is a guess of the remaining length and is never fetched.
      for (size_t k = 1; k < steps.size() && !(doneN && doneP); ++k) {
        if (!doneN) {
          posNx -= offX * steps[k];
          posNy -= offY * steps[k];
        }
        if (!doneP) {
          posPx += offX * steps[k];
          posPy += offY * steps[k];
        }
        if (k + 1 == steps.size()) break;
        if (!doneN) {
          lumaEndN = lumaOf(e.bilinear(posNx, posNy)) - 0.5f * lumaNN;
          doneN = std::abs(lumaEndN) >= gradientScaled;
        }
        if (!doneP) {
          lumaEndP = lumaOf(e.bilinear(posPx, posPy)) - 0.5f * lumaNN;
          doneP = std::abs(lumaEndP) >= gradientScaled;
        }
      }

      // End offset: 0.5 - distance / span towards the nearer end, used only when the luma at that
      // end moves away from M's side of the edge (otherwise M is not on the step of an L shape).
      const float dstN = horzSpan ? posMx - posNx : posMy - posNy;
      const float dstP = horzSpan ? posPx - posMx : posPy - posMy;
      const bool directionN = dstN < dstP;
      const float dst = std::min(dstN, dstP);
      const bool goodSpan =
          directionN ? (lumaEndN < 0.0f) != lumaMLTZero : (lumaEndP < 0.0f) != lumaMLTZero;
      const float pixelOffset = 0.5f - dst / (dstN + dstP);

      // Sub-pixel amount: smoothstep-shaped (3 - 2c) c^2, squared, times subpix.
      const float subpixF = (3.0f - 2.0f * subpixC) * subpixC * subpixC;
      const float subpixH = subpixF * subpixF * s.subpix;
      const float offset = std::max(goodSpan ? pixelOffset : 0.0f, subpixH);
      if (!(offset > 0.0f)) continue;  // fetch at the centre: the input pixel, exactly

      if (horzSpan)
        posMy += offset * lengthSign;
      else
        posMx += offset * lengthSign;
      const glm::vec4 c = e.bilinear(posMx, posMy);  // one bilinear fetch
      out.set(x, y, decode(glm::vec3(c), linear.at(x, y).a));
    }
  return out;
}

void compositeOverlay(ImageF& image, const std::string& text) {
  const HudLayout l = hudLayout(text);
  const int cell = kGlyphAdvance * l.scale;
  for (int y = std::max(0, l.y); y < std::min(image.height, l.y + l.h); ++y)
    for (int x = std::max(0, l.x); x < std::min(image.width, l.x + l.w); ++x) {
      glm::vec4 c = kHudBackground;
      const int lx = x - l.textX, ly = y - l.textY;
      if (lx >= 0 && ly >= 0 && ly < kGlyphH * l.scale &&
          lx / cell < static_cast<int>(text.size())) {
        const int col = (lx % cell) / l.scale, row = ly / l.scale;
        if (col < kGlyphW &&
            ((glyphRows(text[static_cast<size_t>(lx / cell)])[static_cast<size_t>(row)] >>
              (kGlyphW - 1 - col)) &
             1u))
          c = kHudText;
      }
      image.set(x, y, c);
    }
}

ImageF postProcess(const ImageF& linear, const PostSettings& s, const ImageF* depth) {
  if (!postActive(s)) return linear;
  ImageF out = s.method == PostMethod::Fxaa   ? fxaa(linear, s.fxaa)
               : s.method == PostMethod::Smaa ? smaa(linear, s.smaa, depth)
                                              : linear;
  if (s.overlay) compositeOverlay(out, postLabel(s));
  return out;
}

}  // namespace moire::ref

#include "ref/taa.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/common.hpp>

namespace moire::ref {
namespace {

// Where a pixel's centre was in the previous frame (pixels) and whether its history is kept.
struct Motion {
  glm::vec2 prev{0.0f};
  bool rejected = true;
};

// The linear view depth of a depth-buffer value at NDC (x, y), through the previous frame's
// inverse projection; "nothing drawn" (1) is kTaaFarDepth.
float linearDepth(const glm::mat4& invProj, glm::vec2 ndc, float d) {
  if (d >= 1.0f) return kTaaFarDepth;
  const glm::vec4 v = invProj * glm::vec4(ndc, d, 1.0f);
  return std::abs(v.z / v.w);
}

Motion motionAt(int x, int y, float d, const ImageF& prevDepth, const TaaParams& p) {
  const glm::vec2 size(static_cast<float>(p.width), static_cast<float>(p.height));
  const glm::vec2 ndc =
      (glm::vec2(static_cast<float>(x), static_cast<float>(y)) + 0.5f) / size * 2.0f - 1.0f;
  const glm::vec4 clip = p.reproject * glm::vec4(ndc, d, 1.0f);
  Motion m;
  const glm::vec2 prevNdc = glm::vec2(clip) / clip.w;
  m.prev = (prevNdc + 1.0f) * 0.5f * size;
  if (!p.historyValid || clip.w <= 0.0f) return m;
  if (m.prev.x < 0.0f || m.prev.y < 0.0f || m.prev.x > size.x || m.prev.y > size.y) return m;
  if (!p.cameraMoved) {  // nothing can be disoccluded (TaaParams::cameraMoved)
    m.rejected = false;
    return m;
  }
  // The expected depth against the 3x3 previous depths around the texel the previous position
  // falls in: kept when it lies within their range widened by depthTolerance. A 3x3 range, not
  // the point's own depth: the depth buffers are jittered, so at a silhouette this frame's sample
  // may hit the surface where the previous one hit what is behind it; the neighbourhood holds
  // both. A surface uncovered by more than a pixel of motion has only the occluder's depths
  // there.
  float expected = kTaaFarDepth;
  if (d < 1.0f) {
    const glm::vec4 v = p.prevInvProj * clip;
    expected = std::abs(v.z / v.w);
  }
  const int x0 = static_cast<int>(std::floor(m.prev.x)) - 1;
  const int y0 = static_cast<int>(std::floor(m.prev.y)) - 1;
  float lo = kTaaFarDepth, hi = 0.0f;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const int tx = std::clamp(x0 + i, 0, p.width - 1), ty = std::clamp(y0 + j, 0, p.height - 1);
      const glm::vec2 tn =
          (glm::vec2(static_cast<float>(tx), static_cast<float>(ty)) + 0.5f) / size * 2.0f - 1.0f;
      const float z = linearDepth(p.prevInvProj, tn, prevDepth.at(tx, ty).r);
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  const float tol = p.settings.depthTolerance;
  m.rejected = expected < lo * (1.0f - tol) || expected > hi * (1.0f + tol);
  return m;
}

// Catmull-Rom weights of the four taps at -1, 0, 1, 2 for a fraction t (the cardinal spline with
// tension 1/2; Mitchell and Netravali 1988, B = 0, C = 1/2).
std::array<float, 4> catmullRom(float t) {
  const float t2 = t * t, t3 = t2 * t;
  return {-0.5f * t3 + t2 - 0.5f * t, 1.5f * t3 - 2.5f * t2 + 1.0f,
          -1.5f * t3 + 2.0f * t2 + 0.5f * t, 0.5f * t3 - 0.5f * t2};
}

// The history at `pos` (pixels): 4x4 texels, clamped to the edge, weighted separably.
glm::vec4 fetchHistory(const ImageF& h, glm::vec2 pos) {
  const glm::vec2 q = pos - 0.5f;
  const glm::vec2 base = glm::floor(q);
  const std::array<float, 4> wx = catmullRom(q.x - base.x), wy = catmullRom(q.y - base.y);
  glm::vec4 sum(0.0f);
  for (int j = 0; j < 4; ++j) {
    const int ty = std::clamp(static_cast<int>(base.y) + j - 1, 0, h.height - 1);
    glm::vec4 row(0.0f);
    for (int i = 0; i < 4; ++i) {
      const int tx = std::clamp(static_cast<int>(base.x) + i - 1, 0, h.width - 1);
      row += wx[static_cast<size_t>(i)] * h.at(tx, ty);
    }
    sum += wy[static_cast<size_t>(j)] * row;
  }
  return sum;
}

// YCoCg (Malvar and Sullivan 2003): Y = R/4 + G/2 + B/4, Co = R/2 - B/2, Cg = -R/4 + G/2 - B/4.
glm::vec3 toSpace(glm::vec3 c, TaaSpace s) {
  if (s == TaaSpace::Rgb) return c;
  return {0.25f * c.r + 0.5f * c.g + 0.25f * c.b, 0.5f * c.r - 0.5f * c.b,
          -0.25f * c.r + 0.5f * c.g - 0.25f * c.b};
}
glm::vec3 fromSpace(glm::vec3 c, TaaSpace s) {
  if (s == TaaSpace::Rgb) return c;
  return {c.x + c.y - c.z, c.x + c.z, c.x - c.y - c.z};
}

// The history constrained to the current 3x3 neighbourhood, in the chosen space: clamped to its
// per-channel min / max, or clipped towards the centre of the box mean +- gamma sigma along the
// line to the box's centre (Salvi 2016, "An excursion in temporal supersampling"; the clip of
// Karis 2014, "High quality temporal supersampling").
glm::vec3 constrain(glm::vec3 hist, const ImageF& cur, int x, int y, const TaaSettings& s) {
  glm::vec3 lo(3.0e38f), hi(-3.0e38f), m1(0.0f), m2(0.0f);
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      const int tx = std::clamp(x + i, 0, cur.width - 1), ty = std::clamp(y + j, 0, cur.height - 1);
      const glm::vec3 c = toSpace(glm::vec3(cur.at(tx, ty)), s.space);
      lo = glm::min(lo, c);
      hi = glm::max(hi, c);
      m1 += c;
      m2 += c * c;
    }
  const glm::vec3 h = toSpace(hist, s.space);
  if (s.clip == TaaClip::Clamp) return fromSpace(glm::clamp(h, lo, hi), s.space);
  const glm::vec3 mean = m1 / 9.0f;
  const glm::vec3 sigma = glm::sqrt(glm::max(m2 / 9.0f - mean * mean, glm::vec3(0.0f)));
  const glm::vec3 extent = s.gamma * sigma + 1e-6f;
  const glm::vec3 v = h - mean;
  const glm::vec3 units = glm::abs(v / extent);
  const float k = std::max(units.x, std::max(units.y, units.z));
  return fromSpace(k > 1.0f ? mean + v / k : h, s.space);
}

// The debug views (render.post.taa.debug): the fetched history, the motion in pixels, the
// rejected pixels in red; `valid`: the frame had a history.
glm::vec4 debugView(TaaDebug d, bool valid, const Motion& m, glm::vec4 hist, int x, int y) {
  const glm::vec2 motion =
      m.prev - (glm::vec2(static_cast<float>(x), static_cast<float>(y)) + 0.5f);
  switch (d) {
    case TaaDebug::History:
      return glm::vec4(glm::vec3(hist), 1.0f);
    case TaaDebug::Motion:
      return glm::vec4(valid ? motion : glm::vec2(0.0f), 0.0f, 1.0f);
    case TaaDebug::Rejected:
      return glm::vec4(valid && m.rejected ? 1.0f : 0.0f, 0.0f, 0.0f, 1.0f);
    case TaaDebug::None:
      break;
  }
  return glm::vec4(0.0f);
}

}  // namespace

ImageF TaaHistory::resolve(const ImageF& color, const ImageF& depth, const TaaParams& p) {
  const bool valid = p.historyValid && history_.width == p.width && history_.height == p.height;
  ImageF out(p.width, p.height), view(p.width, p.height);
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      const glm::vec4 cur = color.at(x, y);
      Motion m;
      if (valid) m = motionAt(x, y, depth.at(x, y).r, prevDepth_, p);
      glm::vec4 res = cur, hist(0.0f);
      if (valid && !m.rejected) {
        hist = fetchHistory(history_, m.prev);
        const glm::vec3 h = constrain(glm::vec3(hist), color, x, y, p.settings);
        // Exponential blend (Yang et al. 2009, Karis 2014): alpha of the current frame.
        res = glm::vec4(glm::max(glm::mix(h, glm::vec3(cur), p.settings.alpha), glm::vec3(0.0f)),
                        cur.a);
      }
      out.set(x, y, res);
      view.set(x, y, debugView(p.settings.debug, valid, m, hist, x, y));
    }
  history_ = out;
  prevDepth_ = depth;
  return p.settings.debug == TaaDebug::None ? out : view;
}

}  // namespace moire::ref

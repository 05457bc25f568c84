#include "ref/smaa.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "core/smaa.hpp"

namespace moire::ref {

namespace {

// The input as SMAA's edge detection sees it: 8-bit sRGB levels, clamp-to-edge addressing.
struct Levels {
  int w = 0, h = 0;
  std::vector<glm::ivec3> px;
  glm::ivec3 at(int x, int y) const {
    x = std::clamp(x, 0, w - 1);
    y = std::clamp(y, 0, h - 1);
    return px[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)];
  }
};

int level(float linear) {
  // Tone mapping is a clamp; the sRGB OETF (IEC 61966-2-1) rounded to 8 bits gives a first
  // guess, corrected to the count of level midpoints at or below the value (core/smaa.hpp).
  const std::vector<float>& t = smaaLevelThresholds();
  const float e = linearToSrgb(std::clamp(linear, 0.0f, 1.0f));
  int l = std::clamp(static_cast<int>(std::floor(e * 255.0f + 0.5f)), 0, 255);
  while (l > 0 && linear < t[static_cast<size_t>(l - 1)]) --l;
  while (l < 255 && linear >= t[static_cast<size_t>(l)]) ++l;
  return l;
}

Levels quantise(const ImageF& in) {
  Levels l;
  l.w = in.width;
  l.h = in.height;
  l.px.resize(static_cast<size_t>(in.width) * static_cast<size_t>(in.height));
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      const glm::vec4 c = in.at(x, y);
      l.px[static_cast<size_t>(y) * static_cast<size_t>(in.width) + static_cast<size_t>(x)] =
          glm::ivec3(level(c.r), level(c.g), level(c.b));
    }
  return l;
}

// The difference of two pixels in threshold units: luma (Rec. 709 weights on the levels) or the
// largest channel difference (SMAAColorEdgeDetectionPS).
int delta(const glm::ivec3& a, const glm::ivec3& b, bool color) {
  if (color) {
    return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)}) *
           kSmaaUnitsPerLevel;
  }
  const auto luma = [](const glm::ivec3& c) {
    return kSmaaLumaWeights[0] * c.r + kSmaaLumaWeights[1] * c.g + kSmaaLumaWeights[2] * c.b;
  };
  return std::abs(luma(a) - luma(b));
}

// Edge bits with zero outside the image: no line continues past the border.
struct Edges {
  const ImageF& e;
  bool left(int x, int y) const {
    return x >= 0 && y >= 0 && x < e.width && y < e.height && e.at(x, y).r > 0.5f;
  }
  bool top(int x, int y) const {
    return x >= 0 && y >= 0 && x < e.width && y < e.height && e.at(x, y).g > 0.5f;
  }
};

const glm::vec4& searchEntry(int along, int cross) {
  const SmaaTable& t = smaaSearchTable();
  return *reinterpret_cast<const glm::vec4*>(
      &t.data[(static_cast<size_t>(cross) * 16 + static_cast<size_t>(along)) * 4]);
}

// One line's weights. `line(i)` is the line's own edge bit of pixel i along it (i: x for a
// horizontal line, y for a vertical one) on the near row, `lineFar(i)` the same on the far row,
// `crossNear(i)` / `crossFar(i)` the crossing edge at the start of pixel i on either side.
template <class Line, class LineFar, class CrossNear, class CrossFar>
glm::vec2 lineWeights(int i, int steps, Line line, LineFar lineFar, CrossNear crossNear,
                      CrossFar crossFar) {
  const auto code = [&](int a) {
    const int along = smaaSearchCode(lineFar(a), lineFar(a + 1), line(a), line(a + 1));
    const int cross = smaaSearchCode(crossFar(a), crossFar(a + 1), crossNear(a), crossNear(a + 1));
    return searchEntry(along, cross);
  };
  // Towards the start: blocks (b - 1, b) with b = i, i - 2, ...; SMAASearchXLeft's loop of at
  // most `steps` two-pixel steps.
  int b = i;
  glm::vec4 t = code(b - 1);
  for (int k = 1; k < steps && t.z > 0.5f; ++k) {
    b -= 2;
    t = code(b - 1);
  }
  const int start = b + 1 - static_cast<int>(t.x);
  // Towards the end: blocks (a, a + 1) with a = i + 1, i + 3, ...
  int a = i + 1;
  t = code(a);
  for (int k = 1; k < steps && t.w > 0.5f; ++k) {
    a += 2;
    t = code(a);
  }
  const int end = a - 1 + static_cast<int>(t.y);
  const int d1 = i - start, d2 = end - i;
  const int e1 = (crossFar(start) ? kCrossFar : 0) | (crossNear(start) ? kCrossNear : 0);
  const int e2 = (crossFar(end + 1) ? kCrossFar : 0) | (crossNear(end + 1) ? kCrossNear : 0);
  const SmaaTable& area = smaaAreaTable();
  const SmaaTexel p = smaaAreaTexel(e1, e2, d1, d2);
  return {area.at(p.x, p.y, 0), area.at(p.x, p.y, 1)};
}

// Diagonal lines through pixel (x, y) (core/smaa.hpp smaaDiagArea): `mirror` false for a line
// rising to the right (cells with a top and a left edge, stepping (1, -1)), true for one falling
// to the right (a top and a right edge, stepping (-1, -1) towards its upper end): the same
// staircase seen in a mirror. Returns whether the pixel is on such a line of at least
// kSmaaMinDiagCells cells; `w` gets its two areas.
bool diagWeights(const Edges& e, int x, int y, int steps, bool mirror, glm::vec2& w) {
  const int hx = mirror ? -1 : 1;         // "right" along the tread
  const glm::ivec2 up(hx, -1);            // one cell towards the line's upper end
  const auto riser = [&](glm::ivec2 q) {  // the cell's riser: left edge, or right when mirrored
    return mirror ? e.left(q.x + 1, q.y) : e.left(q.x, q.y);
  };
  // A staircase cell is an outer corner: a top edge and a riser, and no edge on its other two
  // sides, so a checkerboard or a one-pixel-wide line is not taken for a staircase (moire's
  // choice; such pixels keep their orthogonal processing).
  const auto cell = [&](glm::ivec2 q) {
    const bool otherSide = mirror ? e.left(q.x, q.y) : e.left(q.x + 1, q.y);
    return e.top(q.x, q.y) && riser(q) && !otherSide && !e.top(q.x, q.y + 1);
  };
  const glm::ivec2 p(x, y);
  if (!cell(p)) return false;
  int d1 = 0, d2 = 0;
  while (d1 < steps && cell(p - (d1 + 1) * up)) ++d1;
  while (d2 < steps && cell(p + (d2 + 1) * up)) ++d2;
  if (d1 + d2 + 1 < kSmaaMinDiagCells) return false;
  const glm::ivec2 cs = p - d1 * up, ce = p + d2 * up;
  const glm::ivec2 h(hx, 0), down(0, 1);
  // What lies beyond each end: a second tread (flat) or a second riser (steep); unknown where
  // the search stopped at its limit, as SMAA drops the crossing edges of an end it did not find.
  int e1 = kDiagOpen, e2 = kDiagOpen;
  if (d1 < steps) {
    const glm::ivec2 t = cs - h + down;
    e1 = (e.top(t.x, t.y) ? kDiagFlat : 0) | (riser(cs + down) ? kDiagSteep : 0);
  }
  if (d2 < steps) {
    const glm::ivec2 t = ce + h;
    e2 = (e.top(t.x, t.y) ? kDiagFlat : 0) | (riser(ce + up) ? kDiagSteep : 0);
  }
  if (e1 == kDiagBoth) e1 = kDiagOpen;
  if (e2 == kDiagBoth) e2 = kDiagOpen;
  const SmaaTable& area = smaaAreaTable();
  const SmaaTexel t = smaaDiagAreaTexel(e1, e2, d1, d2);
  w = {area.at(t.x, t.y, 0), area.at(t.x, t.y, 1)};
  return true;
}

}  // namespace

ImageF smaaEdges(const ImageF& linear, const SmaaSettings& s, const ImageF* depth) {
  const SmaaPresetValues v = smaaEffective(s);
  ImageF out(linear.width, linear.height, glm::vec4(0.0f));
  if (s.edgeMode == SmaaEdgeMode::Depth) {
    if (!depth || depth->width != linear.width || depth->height != linear.height)
      throw std::invalid_argument("SMAA depth edge detection needs a depth image of the same size");
    // SMAADepthEdgeDetectionPS: |D - D_neighbour| >= SMAA_DEPTH_THRESHOLD, no local contrast
    // adaptation. Neighbours clamp to the edge, so the border has no outer edges.
    const float thr = smaaDepthThreshold(v.threshold);
    const auto d = [&](int x, int y) {
      return depth->at(std::clamp(x, 0, linear.width - 1), std::clamp(y, 0, linear.height - 1)).r;
    };
    for (int y = 0; y < linear.height; ++y)
      for (int x = 0; x < linear.width; ++x) {
        const float c = d(x, y);
        out.set(x, y,
                glm::vec4(std::abs(c - d(x - 1, y)) >= thr ? 1.0f : 0.0f,
                          std::abs(c - d(x, y - 1)) >= thr ? 1.0f : 0.0f, 0.0f, 0.0f));
      }
    return out;
  }
  const bool color = s.edgeMode == SmaaEdgeMode::Color;
  const Levels l = quantise(linear);
  const int thr = smaaThresholdUnits(v.threshold);
  for (int y = 0; y < linear.height; ++y)
    for (int x = 0; x < linear.width; ++x) {
      const glm::ivec3 c = l.at(x, y), cl = l.at(x - 1, y), ct = l.at(x, y - 1);
      const int dl = delta(c, cl, color), dt = delta(c, ct, color);
      bool el = dl >= thr, et = dt >= thr;
      if (!el && !et) continue;
      // Local contrast adaptation (SMAA section 3.1): drop an edge when a neighbouring edge —
      // right, bottom, or the next one out on the left / top — is more than twice as strong.
      const int dr = delta(c, l.at(x + 1, y), color), db = delta(c, l.at(x, y + 1), color);
      const int dll = delta(cl, l.at(x - 2, y), color), dtt = delta(ct, l.at(x, y - 2), color);
      const int maxDelta = std::max({dl, dt, dr, db, dll, dtt});
      el = el && maxDelta <= kSmaaLcaFactor * dl;
      et = et && maxDelta <= kSmaaLcaFactor * dt;
      out.set(x, y, glm::vec4(el ? 1.0f : 0.0f, et ? 1.0f : 0.0f, 0.0f, 0.0f));
    }
  return out;
}

ImageF smaaWeights(const ImageF& edges, const SmaaSettings& s) {
  const SmaaPresetValues v = smaaEffective(s);
  const Edges e{edges};
  ImageF out(edges.width, edges.height, glm::vec4(0.0f));
  for (int y = 0; y < edges.height; ++y)
    for (int x = 0; x < edges.width; ++x) {
      glm::vec4 w(0.0f);
      // Diagonals first (SMAABlendingWeightCalculationPS): a pixel on one gets its areas in
      // r / g (blended with the pixel above) and no orthogonal processing at all.
      bool diagonal = false;
      if (v.diagSteps > 0 && e.top(x, y))
        for (bool mirror : {false, true}) {
          glm::vec2 d;
          if (diagWeights(e, x, y, v.diagSteps, mirror, d)) {
            w.r += d.x;
            w.g += d.y;
            diagonal = true;
          }
        }
      if (diagonal) {
        out.set(x, y, w);
        continue;
      }
      if (e.top(x, y)) {
        // Horizontal line between rows y - 1 (far) and y (near); crossings are left edges.
        const glm::vec2 a = lineWeights(
            x, v.searchSteps, [&](int i) { return int(e.top(i, y)); },
            [&](int i) { return int(e.top(i, y - 1)); }, [&](int i) { return int(e.left(i, y)); },
            [&](int i) { return int(e.left(i, y - 1)); });
        w.r = a.x;
        w.g = a.y;
      }
      if (e.left(x, y)) {
        // Vertical line between columns x - 1 (far) and x (near); crossings are top edges.
        const glm::vec2 a = lineWeights(
            y, v.searchSteps, [&](int i) { return int(e.left(x, i)); },
            [&](int i) { return int(e.left(x - 1, i)); }, [&](int i) { return int(e.top(x, i)); },
            [&](int i) { return int(e.top(x - 1, i)); });
        w.b = a.x;
        w.a = a.y;
      }
      out.set(x, y, w);
    }
  return out;
}

ImageF smaaBlend(const ImageF& linear, const ImageF& weights) {
  ImageF out = linear;
  const int W = linear.width, H = linear.height;
  const auto wt = [&](int x, int y) {
    return (x < W && y < H) ? weights.at(x, y) : glm::vec4(0.0f);
  };
  const auto col = [&](int x, int y) {
    return linear.at(std::clamp(x, 0, W - 1), std::clamp(y, 0, H - 1));
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      // SMAANeighborhoodBlendingPS: the four weights that concern this pixel — towards the right
      // (the right neighbour's far weight of its left line), down (the lower neighbour's far
      // weight of its top line), up and left (its own near weights).
      const float aR = wt(x + 1, y).a, aB = wt(x, y + 1).g;
      const glm::vec4 own = wt(x, y);
      const float aT = own.r, aL = own.b;
      if (aR + aB + aT + aL < 1e-5f) continue;
      // One direction only: the stronger of horizontal (left / right) and vertical blending.
      const bool horizontal = std::max(aR, aL) > std::max(aB, aT);
      const float w1 = horizontal ? aR : aB, w2 = horizontal ? aL : aT;
      const glm::vec4 c = col(x, y);
      const glm::vec4 n1 = horizontal ? col(x + 1, y) : col(x, y + 1);
      const glm::vec4 n2 = horizontal ? col(x - 1, y) : col(x, y - 1);
      const float sum = w1 + w2;
      // SMAA's bilinear fetches at offsets w1 and w2, written out as lerps.
      const glm::vec3 s1 = glm::vec3(c) + (glm::vec3(n1) - glm::vec3(c)) * w1;
      const glm::vec3 s2 = glm::vec3(c) + (glm::vec3(n2) - glm::vec3(c)) * w2;
      const glm::vec3 r = (w1 / sum) * s1 + (w2 / sum) * s2;
      out.set(x, y, glm::vec4(r, c.a));
    }
  return out;
}

ImageF smaa(const ImageF& linear, const SmaaSettings& s, const ImageF* depth) {
  const ImageF edges = smaaEdges(linear, s, depth);
  if (s.debugEdges) {
    // Edge view: left edges red, top edges green (both: yellow); the rest the image dimmed.
    ImageF out(linear.width, linear.height);
    for (int y = 0; y < linear.height; ++y)
      for (int x = 0; x < linear.width; ++x) {
        const glm::vec4 e = edges.at(x, y), c = linear.at(x, y);
        out.set(x, y,
                e.r + e.g > 0.0f ? glm::vec4(e.r, e.g, 0.0f, c.a)
                                 : glm::vec4(glm::vec3(c) * 0.25f, c.a));
      }
    return out;
  }
  return smaaBlend(linear, smaaWeights(edges, s));
}

}  // namespace moire::ref

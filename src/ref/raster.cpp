#include "ref/raster.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/sample_patterns.hpp"

namespace moire::ref {

const std::vector<glm::vec2>& standardSampleLocations(int samples) {
  // The positions are a contract shared with the GPU path (the Vulkan spec's table "Standard
  // sample locations"), so they live once in core; rasterizing at them is this file's own work.
  return standardPattern(samples);
}

const std::vector<glm::ivec2>& standardSampleLocationsFixed(int samples) {
  auto make = [](int n) {
    std::vector<glm::ivec2> out;
    for (glm::vec2 p : standardSampleLocations(n))
      out.emplace_back(static_cast<int>(p.x * static_cast<float>(kSubPixelOne)),
                       static_cast<int>(p.y * static_cast<float>(kSubPixelOne)));
    return out;
  };
  static const std::vector<glm::ivec2> k1 = make(1), k2 = make(2), k4 = make(4), k8 = make(8),
                                       k16 = make(16);
  switch (samples) {
    case 1:
      return k1;
    case 2:
      return k2;
    case 4:
      return k4;
    case 8:
      return k8;
    case 16:
      return k16;
  }
  throw std::invalid_argument("no standard sample locations for " + std::to_string(samples) +
                              " samples");
}

namespace {

// Signed distance of a clip-space position to one clip plane; >= 0 is inside.
using PlaneFn = float (*)(const glm::vec4&);
constexpr PlaneFn kPlanes[6] = {
    // Spec "Primitive Clipping": 0 <= z_c <= w_c (depthClipEnable, Vulkan depth range).
    [](const glm::vec4& p) { return p.z; },
    [](const glm::vec4& p) { return p.w - p.z; },
    // The guard band (not a Vulkan clip plane; see kGuardBand).
    [](const glm::vec4& p) { return kGuardBand * p.w - p.x; },
    [](const glm::vec4& p) { return kGuardBand * p.w + p.x; },
    [](const glm::vec4& p) { return kGuardBand * p.w - p.y; },
    [](const glm::vec4& p) { return kGuardBand * p.w + p.y; },
};

ClipVertex lerp(const ClipVertex& from, const ClipVertex& to, float t) {
  // Spec "Primitive Clipping": the new vertex's attributes are P = t P1 + (1 - t) P2 in clip
  // space, interpolated like the position.
  ClipVertex r;
  r.clip = from.clip + t * (to.clip - from.clip);
  for (int i = 0; i < kNumVaryings; ++i) r.v[i] = from.v[i] + t * (to.v[i] - from.v[i]);
  return r;
}

}  // namespace

ClipPolygon clipTriangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
  ClipPolygon poly;
  for (const ClipVertex* v : {&a, &b, &c}) {
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(v->clip[i])) return poly;  // a broken vertex: drop the primitive
  }
  poly.verts[0] = a;
  poly.verts[1] = b;
  poly.verts[2] = c;
  poly.count = 3;

  // Fast path: entirely inside every plane.
  bool allInside = true;
  for (PlaneFn plane : kPlanes)
    for (int i = 0; i < 3; ++i) allInside = allInside && plane(poly.verts[i].clip) >= 0.0f;
  if (allInside) return poly;

  ClipPolygon next;
  for (PlaneFn plane : kPlanes) {
    next.count = 0;
    for (int i = 0; i < poly.count; ++i) {
      const ClipVertex& p = poly.verts[i];
      const ClipVertex& q = poly.verts[(i + 1) % poly.count];
      const float dp = plane(p.clip), dq = plane(q.clip);
      const bool inP = dp >= 0.0f, inQ = dq >= 0.0f;
      if (inP) next.verts[next.count++] = p;
      if (inP != inQ) {
        // Always interpolate from the inside vertex towards the outside one, so that the two
        // triangles sharing this edge compute the very same new vertex (no crack after
        // clipping).
        next.verts[next.count++] = inP ? lerp(p, q, dp / (dp - dq)) : lerp(q, p, dq / (dq - dp));
      }
    }
    std::swap(poly, next);
    if (poly.count < 3) {
      poly.count = 0;
      return poly;
    }
  }
  return poly;
}

int64_t snapToSubPixel(float pixels) {
  // Spec 28.7.1 / "Coordinate Transformations": x_f and y_f are converted to fixed point with
  // subPixelPrecisionBits fraction bits; lavapipe rounds to nearest even (llrint in the default
  // rounding mode). The multiplication by 256 is exact.
  return static_cast<int64_t>(
      std::llrint(static_cast<double>(pixels) * static_cast<double>(kSubPixelOne)));
}

ScreenVertex toScreen(const glm::vec4& clip, int width, int height) {
  // Spec "Coordinate Transformations": x_d = x_c / w_c. Spec "Controlling the Viewport":
  // x_f = (p_x / 2) x_d + o_x with p_x = width, o_x = x + width / 2; likewise y; z_f =
  // p_z z_d + o_z with p_z = maxDepth - minDepth = 1, o_z = minDepth = 0.
  const float xd = clip.x / clip.w, yd = clip.y / clip.w, zd = clip.z / clip.w;
  const float hw = 0.5f * static_cast<float>(width), hh = 0.5f * static_cast<float>(height);
  ScreenVertex s;
  s.x = snapToSubPixel(hw * xd + hw);
  s.y = snapToSubPixel(hh * yd + hh);
  s.z = zd;
  s.invW = 1.0f / clip.w;
  return s;
}

int64_t twiceSignedArea(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
  // Spec 28.7.1: a = -1/2 sum_i (x_i y_{i+1} - x_{i+1} y_i), exact in integers.
  const int64_t s = (a.x * b.y - b.x * a.y) + (b.x * c.y - c.x * b.y) + (c.x * a.y - a.x * c.y);
  return -s;
}

bool setupTriangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2,
                   int width, int height, RasterTriangle& t) {
  const int64_t area2 = twiceSignedArea(v0, v1, v2);
  if (area2 == 0) return false;  // zero area: no fragments (spec 28.7.1)
  // Orient every triangle the same way (sum(x_i y_{i+1} - x_{i+1} y_i) > 0), so that the edge
  // functions below are positive inside and the top-left classification is one formula.
  t.swapped = area2 > 0;
  t.v = {v0, t.swapped ? v2 : v1, t.swapped ? v1 : v2};
  t.area2 = t.swapped ? area2 : -area2;

  for (int i = 0; i < 3; ++i) {
    const ScreenVertex& p = t.v[(i + 1) % 3];
    const ScreenVertex& q = t.v[(i + 2) % 3];
    const int64_t dx = q.x - p.x, dy = q.y - p.y;
    // E(s) = dx (s_y - p_y) - dy (s_x - p_x): the interior lies on the side of the normal
    // (-dy, dx). Spec 28.7.1 "Basic Polygon Rasterization": a sample on an edge is inside only
    // for a top edge (horizontal, interior below it in y-down framebuffer coordinates: dy == 0,
    // normal pointing +y, dx > 0) or a left edge (interior to its right: normal with +x, dy < 0).
    // Any two triangles sharing an edge see it with opposite (dx, dy), so exactly one of them
    // owns a sample lying on it.
    t.a[i] = -dy;
    t.b[i] = dx;
    t.c[i] = dy * p.x - dx * p.y;
    const bool topLeft = dy < 0 || (dy == 0 && dx > 0);
    t.bias[i] = topLeft ? 0 : -1;
  }

  // Pixel bounding box: a sample of pixel x lies in [256 x, 256 x + 255] (1/256 px), so pixel x
  // can be covered only if floor(xmin / 256) <= x <= floor(xmax / 256) (arithmetic shift floors).
  const int64_t xmin = std::min({v0.x, v1.x, v2.x}), xmax = std::max({v0.x, v1.x, v2.x});
  const int64_t ymin = std::min({v0.y, v1.y, v2.y}), ymax = std::max({v0.y, v1.y, v2.y});
  t.minX = static_cast<int>(std::max<int64_t>(xmin >> kSubPixelBits, 0));
  t.minY = static_cast<int>(std::max<int64_t>(ymin >> kSubPixelBits, 0));
  t.maxX = static_cast<int>(std::min<int64_t>(xmax >> kSubPixelBits, width - 1));
  t.maxY = static_cast<int>(std::min<int64_t>(ymax >> kSubPixelBits, height - 1));
  return !t.empty();
}

uint32_t coverageMask(const RasterTriangle& t, int x, int y, int samples) {
  const std::vector<glm::ivec2>& loc = standardSampleLocationsFixed(samples);
  const int64_t bx = int64_t{x} * kSubPixelOne, by = int64_t{y} * kSubPixelOne;
  uint32_t mask = 0;
  for (int s = 0; s < samples; ++s) {
    const int64_t px = bx + loc[s].x, py = by + loc[s].y;
    bool in = true;
    for (int i = 0; i < 3; ++i) in = in && t.a[i] * px + t.b[i] * py + t.c[i] + t.bias[i] >= 0;
    if (in) mask |= 1u << s;
  }
  return mask;
}

}  // namespace moire::ref

#pragma once
// Rasterization for the CPU reference: homogeneous clipping, the viewport transform, sub-pixel
// snapping, triangle setup and sample coverage with the top-left rule, all from the Vulkan 1.3
// spec (chapters "Fixed-Function Vertex Post-Processing" and "Rasterization"). The renderer and
// the tests use the same entry points, so the tests check the code that renders.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace moire::ref {

// Sub-pixel precision: vertices snap to 1/256 px (subPixelPrecisionBits = 8, as lavapipe reports).
inline constexpr int kSubPixelBits = 8;
inline constexpr int64_t kSubPixelOne = int64_t{1} << kSubPixelBits;

// The largest sample count implemented (the spec's standard locations go up to 16).
inline constexpr int kMaxSamples = 16;

// Sample positions of the spec's table "Standard sample locations" (Rasterization >
// Multisampling), in pixels from the pixel's top-left corner, for counts 1, 2, 4, 8, 16. Throws
// std::invalid_argument for another count.
const std::vector<glm::vec2>& standardSampleLocations(int samples);
// The same positions in 1/256 px (every entry is a multiple of 1/16, so this is exact).
const std::vector<glm::ivec2>& standardSampleLocationsFixed(int samples);

// Per-vertex data carried through clipping: the clip-space position and the attributes that the
// fragment stage interpolates (world normal xyz, uv xy, colour rgba, world position xyz,
// object-space position xyz and normal xyz, raw TEXCOORD_1 xy, raw TEXCOORD_0 xy for light maps,
// special maps' coordinates xyzw; layout in cpu_renderer.cpp).
inline constexpr int kNumVaryings = 30;
struct ClipVertex {
  glm::vec4 clip{0.0f};
  std::array<float, kNumVaryings> v{};
};

// A clipped polygon: at most 3 + one vertex per clip plane (near, far, four guard-band planes).
inline constexpr int kMaxClipVertices = 3 + 6;
struct ClipPolygon {
  std::array<ClipVertex, kMaxClipVertices> verts;
  int count = 0;
};

// Guard band, in normalized device coordinates: |x|, |y| <= kGuardBand * w. Vulkan leaves x and y
// to the implementation's guard band (spec "Primitive Clipping"); the only purpose here is to
// keep the fixed-point framebuffer coordinates small enough that 64-bit edge functions cannot
// overflow: (64/2 + 1/2) * 16384 px * 256 < 2^28, so edge products stay below 2^58.
inline constexpr float kGuardBand = 64.0f;

// Sutherland-Hodgman clipping of a triangle against 0 <= z <= w (spec "Primitive Clipping": the
// clip volume with depthClipEnable and Vulkan's [0, 1] depth range) and the guard band. All
// attributes and the clip position are interpolated linearly in clip space. Returns the polygon
// (count 0 when nothing is left).
ClipPolygon clipTriangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c);

// A vertex after the perspective divide and the viewport transform (spec "Coordinate
// Transformations" and "Controlling the Viewport"), its x and y snapped to 1/256 px.
struct ScreenVertex {
  int64_t x = 0, y = 0;  // framebuffer coordinates in 1/256 px
  float z = 0.0f;        // z_f = z_ndc (minDepth 0, maxDepth 1)
  float invW = 1.0f;     // 1 / w_clip, for perspective-correct interpolation
};

// Viewport transform of the plain (0, 0, width, height) viewport, then the snap.
ScreenVertex toScreen(const glm::vec4& clip, int width, int height);
// Snaps a framebuffer position (in pixels) to 1/256 px, round to nearest even (lavapipe's rule).
int64_t snapToSubPixel(float pixels);

// Twice the signed area of spec 28.7.1 "Basic Polygon Rasterization", in (1/256 px)^2:
// 2a = -sum(x_i y_{i+1} - x_{i+1} y_i). Positive is counter-clockwise in Vulkan's sense.
int64_t twiceSignedArea(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c);

// A triangle ready for coverage: edge functions in integers, a pixel bounding box, and the data
// for depth and perspective-correct barycentrics. The vertices are reordered so that every edge
// function is positive inside, whatever the original winding; `swapped` says so.
struct RasterTriangle {
  std::array<ScreenVertex, 3> v;
  // Edge i is opposite vertex i: E_i(p) = a[i] * px + b[i] * py + c[i] in (1/256 px)^2, with
  // E_i(v_i) = area2. E_i > 0 inside.
  std::array<int64_t, 3> a{}, b{}, c{};
  // The top-left rule as an integer bias: a sample is covered iff E_i + bias_i >= 0 for all i,
  // bias 0 for a top or left edge, -1 otherwise (a sample exactly on any other edge is out).
  std::array<int64_t, 3> bias{};
  int64_t area2 = 0;                             // > 0
  int minX = 0, minY = 0, maxX = -1, maxY = -1;  // covered pixels lie inside, inclusive
  bool swapped = false;
  bool empty() const { return maxX < minX || maxY < minY; }
};

// Sets up the triangle for a width x height framebuffer. Returns false for a zero-area triangle
// (it produces no fragments, spec 28.7.1) or one whose bounding box misses the framebuffer.
bool setupTriangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2,
                   int width, int height, RasterTriangle& out);

// Edge function values at a point given in 1/256 px (no bias).
inline void edgeValues(const RasterTriangle& t, int64_t px, int64_t py, int64_t e[3]) {
  for (int i = 0; i < 3; ++i) e[i] = t.a[i] * px + t.b[i] * py + t.c[i];
}

// Bit s set when sample s (standard locations for `samples`) of pixel (x, y) is covered.
uint32_t coverageMask(const RasterTriangle& t, int x, int y, int samples);

// Test-facing helper: snaps a triangle given in framebuffer pixels and calls fn(x, y, mask) for
// every pixel with at least one covered sample. Both windings are rasterized (no culling).
// Returns false when the triangle produces nothing.
template <class Fn>
bool rasterizeCoverage(glm::vec2 p0, glm::vec2 p1, glm::vec2 p2, int width, int height, int samples,
                       Fn&& fn) {
  RasterTriangle t;
  const ScreenVertex s0{snapToSubPixel(p0.x), snapToSubPixel(p0.y)};
  const ScreenVertex s1{snapToSubPixel(p1.x), snapToSubPixel(p1.y)};
  const ScreenVertex s2{snapToSubPixel(p2.x), snapToSubPixel(p2.y)};
  if (!setupTriangle(s0, s1, s2, width, height, t)) return false;
  for (int y = t.minY; y <= t.maxY; ++y)
    for (int x = t.minX; x <= t.maxX; ++x)
      if (const uint32_t m = coverageMask(t, x, y, samples)) fn(x, y, m);
  return true;
}

}  // namespace moire::ref

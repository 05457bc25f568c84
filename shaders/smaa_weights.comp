#version 460
// SMAA 1x pass 2: blending weights (Jimenez et al. 2012, section 3). For each edge, search both
// ways along its line two pixels per step, the search table (core/smaa.hpp smaaSearchTable)
// saying how far the line runs into the last block; read the crossing edges at both ends and
// look the pixel's areas up in the area table (smaaAreaTable). Edges read by texel, not by
// SMAA's bilinear four-in-one fetch: the same decisions, independent of the filtering precision.
#extension GL_GOOGLE_include_directive : require

#include "post_common.glsl"

layout(set = 0, binding = MOIRE_POST_BINDING_SMAA_EDGES, rgba32f) uniform readonly image2D edgesImg;
layout(set = 0, binding = MOIRE_POST_BINDING_SMAA_AREA, rgba32f) uniform readonly image2D areaImg;
layout(set = 0, binding = MOIRE_POST_BINDING_SMAA_SEARCH,
       rgba32f) uniform readonly image2D searchImg;
layout(set = 0, binding = MOIRE_POST_BINDING_SMAA_WEIGHTS,
       rgba32f) uniform writeonly image2D weightsImg;

// Edge bits, zero outside the image (no line runs past the border).
int leftEdge(ivec2 p) {
  if (any(lessThan(p, ivec2(0))) || any(greaterThanEqual(p, pc.size.xy))) return 0;
  return imageLoad(edgesImg, p).r > 0.5 ? 1 : 0;
}
int topEdge(ivec2 p) {
  if (any(lessThan(p, ivec2(0))) || any(greaterThanEqual(p, pc.size.xy))) return 0;
  return imageLoad(edgesImg, p).g > 0.5 ? 1 : 0;
}

// A line through pixel p: `along` is the direction along it (1, 0) or (0, 1), `across` points
// from the near row to the far row (0, -1) or (-1, 0). The line's own edges are top edges for
// a horizontal line, left edges for a vertical one; the crossings the other kind.
int lineBit(ivec2 q, bool horz) {
  return horz ? topEdge(q) : leftEdge(q);
}
int crossBit(ivec2 q, bool horz) {
  return horz ? leftEdge(q) : topEdge(q);
}
// The search table entry for the block (a, a + along) (core/smaa.hpp smaaSearchCode).
vec4 block(ivec2 a, ivec2 along, ivec2 across, bool horz) {
  const ivec2 b = a + along;
  const int lineCode = lineBit(a + across, horz) | (lineBit(b + across, horz) << 1) |
                       (lineBit(a, horz) << 2) | (lineBit(b, horz) << 3);
  const int crossCode = crossBit(a + across, horz) | (crossBit(b + across, horz) << 1) |
                        (crossBit(a, horz) << 2) | (crossBit(b, horz) << 3);
  return imageLoad(searchImg, ivec2(lineCode, crossCode));
}
int crossing(ivec2 q, ivec2 across, bool horz) {
  return crossBit(q + across, horz) | (crossBit(q, horz) << 1);  // kCrossFar 1 | kCrossNear 2
}

vec2 lineWeights(ivec2 p, bool horz) {
  const ivec2 along = horz ? ivec2(1, 0) : ivec2(0, 1);
  const ivec2 across = horz ? ivec2(0, -1) : ivec2(-1, 0);
  const int steps = pc.size.w;
  // Towards the start: blocks (b - 1, b), b = p, p - 2, ...
  ivec2 b = p;
  vec4 t = block(b - along, along, across, horz);
  for (int k = 1; k < steps && t.z > 0.5; ++k) {
    b -= 2 * along;
    t = block(b - along, along, across, horz);
  }
  const ivec2 start = b + along * (1 - int(t.x));
  // Towards the end: blocks (a, a + 1), a = p + 1, p + 3, ...
  ivec2 a = p + along;
  t = block(a, along, across, horz);
  for (int k = 1; k < steps && t.w > 0.5; ++k) {
    a += 2 * along;
    t = block(a, along, across, horz);
  }
  const ivec2 end = a + along * (int(t.y) - 1);
  const int d1 = horz ? p.x - start.x : p.y - start.y;
  const int d2 = horz ? end.x - p.x : end.y - p.y;
  const int e1 = crossing(start, across, horz), e2 = crossing(end + along, across, horz);
  // core/smaa.hpp smaaAreaTexel.
  return imageLoad(areaImg, ivec2(e2 * MOIRE_SMAA_AREA_SIDE + d2, e1 * MOIRE_SMAA_AREA_SIDE + d1))
      .rg;
}

// Diagonal lines (core/smaa.hpp smaaDiagArea): `mirror` false for a line rising to the right
// (cells with a top and a left edge), true for one falling (a top and a right edge). A cell is
// an outer corner: no edge on its other two sides.
int riser(ivec2 q, bool mirror) {
  return mirror ? leftEdge(q + ivec2(1, 0)) : leftEdge(q);
}
bool cell(ivec2 q, bool mirror) {
  const int other = mirror ? leftEdge(q) : leftEdge(q + ivec2(1, 0));
  return topEdge(q) != 0 && riser(q, mirror) != 0 && other == 0 && topEdge(q + ivec2(0, 1)) == 0;
}
bool diagWeights(ivec2 p, bool mirror, out vec2 w) {
  w = vec2(0.0);
  const int steps = int(pc.params.z);
  const int hx = mirror ? -1 : 1;
  const ivec2 up = ivec2(hx, -1), h = ivec2(hx, 0), down = ivec2(0, 1);
  if (!cell(p, mirror)) return false;
  int d1 = 0, d2 = 0;
  while (d1 < steps && cell(p - (d1 + 1) * up, mirror)) ++d1;
  while (d2 < steps && cell(p + (d2 + 1) * up, mirror)) ++d2;
  if (d1 + d2 + 1 < 4) return false;  // kSmaaMinDiagCells
  const ivec2 cs = p - d1 * up, ce = p + d2 * up;
  // kDiagOpen 0, kDiagFlat 1, kDiagSteep 2; both or a search stopped at its limit: open.
  int e1 = 0, e2 = 0;
  if (d1 < steps) e1 = topEdge(cs - h + down) | (riser(cs + down, mirror) << 1);
  if (d2 < steps) e2 = topEdge(ce + h) | (riser(ce + up, mirror) << 1);
  if (e1 == 3) e1 = 0;
  if (e2 == 3) e2 = 0;
  // core/smaa.hpp smaaDiagAreaTexel.
  w = imageLoad(areaImg, ivec2(4 * MOIRE_SMAA_AREA_SIDE + e2 * MOIRE_SMAA_DIAG_SIDE + d2,
                               e1 * MOIRE_SMAA_DIAG_SIDE + d1))
          .rg;
  return true;
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, pc.size.xy))) return;
  vec4 w = vec4(0.0);
  // Diagonals first; a pixel on one skips the orthogonal processing (SMAA's priority).
  bool diagonal = false;
  if (pc.params.z > 0.5 && topEdge(p) != 0) {
    vec2 d;
    if (diagWeights(p, false, d)) {
      w.rg += d;
      diagonal = true;
    }
    if (diagWeights(p, true, d)) {
      w.rg += d;
      diagonal = true;
    }
  }
  if (!diagonal) {
    if (topEdge(p) != 0) w.rg = lineWeights(p, true);
    if (leftEdge(p) != 0) w.ba = lineWeights(p, false);
  }
  imageStore(weightsImg, p, w);
}

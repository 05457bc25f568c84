#pragma once
// More triangles, the same picture: for `moire bench`'s "ten times the triangles" rows
// (docs/PERFORMANCE.md), so the cost of geometry can be told apart from the cost per pixel.
#include "core/scene.hpp"

namespace moire {

// Every triangle of every primitive split into `factor` triangles by dividing its longest edge
// into `factor` equal segments and fanning them to the opposite vertex. The new vertices lie on
// the original edges with linearly interpolated attributes, so the surface, its texture mapping
// and (up to rasterization rounding at the new internal edges) the image are unchanged; the
// winding of each piece is the original triangle's. factor 1 returns the scene as is.
// factor must be >= 1.
Scene multiplyTriangles(const Scene& scene, int factor);

// Triangles of every primitive (each mesh counted once, however many nodes draw it).
size_t triangleCount(const Scene& scene);

}  // namespace moire

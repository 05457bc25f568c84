#pragma once
// An error metric restricted to geometric edges (docs/techniques/smaa.md, "Measured quality and
// cost"): which pixels of an image lie on or next to a silhouette or a boundary between two
// primitives — alpha-tested cut-outs included — found from an ID render, not from the colours,
// so texture detail inside a surface does not count as an edge. Pure CPU.
#include <cstdint>
#include <vector>

#include "core/image.hpp"
#include "core/scene.hpp"

namespace moire {

// A copy of `scene` for an ID render: every primitive gets its own unlit material of a flat,
// distinct colour. Alpha-tested (MASK) materials keep their cutoff and their texture's alpha
// (its colour forced to white), so cut-out edges stay edges; BLEND materials become opaque.
Scene idScene(const Scene& scene);

// The pixels of the (idHi.width / k) x (idHi.height / k) image near a geometric edge: those whose
// k x k block of `idHi` (an ID render at k times the size, one sample per pixel) holds more than
// one colour, then dilated by `radius` pixels (8-neighbourhood). 1 = edge. Throws
// std::invalid_argument when idHi's size is not a multiple of k.
std::vector<uint8_t> geometricEdgeMask(const ImageF& idHi, int k, int radius = 1);

// Mean |a - b| over RGB in 8-bit steps of the sRGB-encoded values on the pixels where mask is 1
// (0 when the mask is empty).
double maskedErrorSteps(const ImageF& a, const ImageF& b, const std::vector<uint8_t>& mask);

}  // namespace moire

#pragma once
// Tangent frames for tangent-space techniques (relief mapping; normal mapping reuses them): glTF
// TANGENT when the asset gives it, else generated here (docs/techniques/relief-mapping.md
// "Tangent frames"). Pure CPU; both renderers read the result from Vertex::tangent.
#include <cstdint>
#include <vector>

#include "core/scene.hpp"

namespace moire {

// Generates per-vertex tangents in the manner of MikkTSpace (Mikkelsen 2008, "Simulation of
// Wrinkled Surfaces Revisited", ch. 4; the reference implementation mikktspace.c):
//  - per triangle, the tangent and bitangent from the UV derivatives (dP = T du + B dv);
//  - per corner, T projected into the plane of the vertex normal (Gram-Schmidt), normalized and
//    weighted by the corner's angle; the corner's handedness w makes w cross(N, T) point along
//    -dP/dv: glTF's v runs down the image and MikkTSpace's bitangent (a normal map's green)
//    up it, which is what glTF assets' TANGENT holds (measured on two Khronos samples, every
//    corner: docs/techniques/relief-mapping.md "Tangent frames");
//  - per vertex, the corners of equal handedness summed: a vertex whose triangles disagree (a UV
//    mirror seam) is split into one vertex per handedness, as mikktspace splits it;
//  - bitangent = w * cross(N, T) (glTF 2.0 3.7.2.1 TANGENT).
// uv selects TEXCOORD_0 or TEXCOORD_1. Triangles with degenerate UVs or positions add nothing; a
// vertex none of whose triangles gives a direction gets a unit vector perpendicular to its
// normal, w = 1 (never NaN). Differences from mikktspace: vertices are identified by index (glTF
// primitives share an index where mikktspace would weld equal position / normal / uv), and its
// per-group splitting of a vertex's fan into sectors of similar tangents is not done.
void generateTangents(Primitive& p, int uvSet = 0);

}  // namespace moire

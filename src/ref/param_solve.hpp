#pragma once
// Low-distortion parameterization of a disk-like triangle mesh
// (docs/techniques/parameterizations.md), with Eigen's sparse solvers. Pure CPU.
//   tutte     Tutte 1963 / Floater 1997 spring model with uniform weights, boundary fixed on a
//             circle by arc length: bijective for any disk (convex boundary, positive weights).
//   harmonic  the same with cotangent weights (Pinkall & Polthier 1993, Eck et al. 1995): discrete
//             harmonic map; closer to conformal, not guaranteed bijective (weights may be < 0).
//   lscm      least squares conformal maps (Levy, Petitjean, Ray, Maillot, SIGGRAPH 2002) with two
//             pinned boundary vertices and a free boundary.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace moire::param {

enum class Method { Tutte, Harmonic, Lscm };
// "tutte" | "harmonic" | "lscm"; false on anything else.
bool parseMethod(const std::string& s, Method& out);
const char* toString(Method m);

// A triangle mesh with shared vertices (what the solvers need).
struct IndexedMesh {
  std::vector<glm::dvec3> positions;
  std::vector<uint32_t> indices;  // 3 per triangle
};

// Welds vertices whose positions are equal to within `tolerance` times the bounding box diagonal
// (glTF splits vertices at UV seams and normal creases; the surface's topology needs them joined)
// and drops vertices no triangle uses. `remap[i]` is the welded index of input vertex i (or
// UINT32_MAX when unused). Triangles that collapse (two corners welded together) are dropped.
struct WeldResult {
  IndexedMesh mesh;
  std::vector<uint32_t> remap;
  std::size_t merged = 0;            // input vertices that were joined to another
  std::size_t droppedTriangles = 0;  // collapsed triangles
};
WeldResult weld(const std::vector<glm::dvec3>& positions, const std::vector<uint32_t>& indices,
                double tolerance = 1e-7);

// Topology of a mesh as the disk check sees it.
struct Topology {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::size_t components = 0, boundaryLoops = 0;
  std::size_t nonManifoldEdges = 0;     // edges with more than two triangles
  std::size_t nonManifoldVertices = 0;  // boundary vertices where two boundary loops touch
  std::size_t pinchedVertices = 0;      // vertices whose triangles form more than one fan
  std::size_t inconsistentEdges = 0;    // interior edges used twice in the same direction
  long euler = 0;                       // V - E + F
  // The boundary loop (in the triangles' winding order) when there is exactly one.
  std::vector<uint32_t> boundary;
};
Topology topology(const IndexedMesh& mesh);

// Empty when the mesh is a topological disk (one component, manifold, consistently oriented, one
// boundary loop, V - E + F = 1); otherwise the reason, for the user.
std::string diskProblem(const Topology& t);

// New texture coordinates in [0,1]^2 (uniformly scaled, aspect kept), one per vertex of `mesh`.
// Throws std::invalid_argument with diskProblem() when the mesh is not a disk and
// std::runtime_error when the sparse solver fails.
std::vector<glm::dvec2> solve(const IndexedMesh& mesh, Method method);

}  // namespace moire::param

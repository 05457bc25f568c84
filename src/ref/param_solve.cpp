#include "ref/param_solve.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <utility>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace moire::param {

bool parseMethod(const std::string& s, Method& out) {
  if (s == "tutte")
    out = Method::Tutte;
  else if (s == "harmonic")
    out = Method::Harmonic;
  else if (s == "lscm")
    out = Method::Lscm;
  else
    return false;
  return true;
}

const char* toString(Method m) {
  switch (m) {
    case Method::Tutte:
      return "tutte";
    case Method::Harmonic:
      return "harmonic";
    case Method::Lscm:
      return "lscm";
  }
  return "?";
}

WeldResult weld(const std::vector<glm::dvec3>& positions, const std::vector<uint32_t>& indices,
                double tolerance) {
  WeldResult r;
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
  for (uint32_t i : indices) {
    lo = glm::min(lo, positions[i]);
    hi = glm::max(hi, positions[i]);
  }
  const double diag = indices.empty() ? 0.0 : glm::length(hi - lo);
  const double eps = diag > 0.0 ? tolerance * diag : 1.0;
  // Quantise to a grid of cell eps: equal positions (the glTF seam case) always share a cell.
  std::map<std::array<long long, 3>, uint32_t> cells;
  r.remap.assign(positions.size(), std::numeric_limits<uint32_t>::max());
  std::vector<bool> used(positions.size(), false);
  for (uint32_t i : indices) used[i] = true;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!used[i]) continue;
    const glm::dvec3 p = positions[i];
    const std::array<long long, 3> key{std::llround(p.x / eps), std::llround(p.y / eps),
                                       std::llround(p.z / eps)};
    auto [it, inserted] = cells.emplace(key, static_cast<uint32_t>(r.mesh.positions.size()));
    if (inserted)
      r.mesh.positions.push_back(p);
    else
      ++r.merged;
    r.remap[i] = it->second;
  }
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const uint32_t a = r.remap[indices[t]], b = r.remap[indices[t + 1]],
                   c = r.remap[indices[t + 2]];
    if (a == b || b == c || a == c) {
      ++r.droppedTriangles;
      continue;
    }
    r.mesh.indices.insert(r.mesh.indices.end(), {a, b, c});
  }
  return r;
}

namespace {

uint32_t findRoot(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

Topology topology(const IndexedMesh& mesh) {
  Topology t;
  const std::size_t nv = mesh.positions.size();
  t.faces = mesh.indices.size() / 3;
  // Undirected edge -> (triangles using a->b with a<b, triangles using b->a).
  std::map<std::pair<uint32_t, uint32_t>, std::pair<int, int>> edges;
  std::vector<uint32_t> parent(nv);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<bool> referenced(nv, false);
  for (std::size_t f = 0; f < t.faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = mesh.indices[3 * f + k], b = mesh.indices[3 * f + (k + 1) % 3];
      referenced[a] = true;
      auto& e = edges[{std::min(a, b), std::max(a, b)}];
      (a < b ? e.first : e.second) += 1;
      parent[findRoot(parent, a)] = findRoot(parent, b);
    }
  }
  t.vertices = static_cast<std::size_t>(std::count(referenced.begin(), referenced.end(), true));
  t.edges = edges.size();
  for (uint32_t v = 0; v < nv; ++v)
    if (referenced[v] && findRoot(parent, v) == v) ++t.components;
  // Boundary half-edges keep their triangle's direction, so a boundary loop runs in winding order.
  std::map<uint32_t, uint32_t> next;
  for (const auto& [key, use] : edges) {
    const int total = use.first + use.second;
    if (total > 2)
      ++t.nonManifoldEdges;
    else if (total == 2 && (use.first == 2 || use.second == 2))
      ++t.inconsistentEdges;
    else if (total == 1) {
      const uint32_t from = use.first == 1 ? key.first : key.second;
      const uint32_t to = use.first == 1 ? key.second : key.first;
      if (!next.emplace(from, to).second) ++t.nonManifoldVertices;
    }
  }
  // Vertex manifoldness: the triangles around a vertex must form one fan (triangles joined through
  // edges at that vertex). Two fans meeting at one vertex pinch the surface there; the Euler
  // characteristic alone can mislabel that (a disk and a sphere sharing a vertex have
  // V - E + F = 2 and one boundary loop).
  {
    std::vector<std::vector<uint32_t>> star(nv);
    for (std::size_t f = 0; f < t.faces; ++f)
      for (int k = 0; k < 3; ++k) star[mesh.indices[3 * f + k]].push_back(static_cast<uint32_t>(f));
    std::vector<uint32_t> fanParent;
    for (uint32_t v = 0; v < nv; ++v) {
      const auto& faces = star[v];
      if (faces.size() < 2) continue;
      fanParent.resize(faces.size());
      std::iota(fanParent.begin(), fanParent.end(), 0u);
      // Faces around v that share another vertex u share the edge (v, u).
      std::map<uint32_t, uint32_t> firstWith;  // other vertex -> first local face holding it
      for (uint32_t local = 0; local < faces.size(); ++local)
        for (int k = 0; k < 3; ++k) {
          const uint32_t u = mesh.indices[3 * faces[local] + k];
          if (u == v) continue;
          auto [it, inserted] = firstWith.emplace(u, local);
          if (!inserted) fanParent[findRoot(fanParent, local)] = findRoot(fanParent, it->second);
        }
      std::size_t fans = 0;
      for (uint32_t local = 0; local < faces.size(); ++local)
        if (findRoot(fanParent, local) == local) ++fans;
      if (fans > 1) ++t.pinchedVertices;
    }
  }
  std::map<uint32_t, bool> seen;
  for (const auto& [start, unused] : next) {
    (void)unused;
    if (seen[start]) continue;
    std::vector<uint32_t> loop;
    uint32_t v = start;
    while (!seen[v]) {
      seen[v] = true;
      loop.push_back(v);
      auto it = next.find(v);
      if (it == next.end()) break;  // an open chain: only at non-manifold vertices
      v = it->second;
    }
    ++t.boundaryLoops;
    if (t.boundaryLoops == 1) t.boundary = loop;
  }
  if (t.boundaryLoops != 1) t.boundary.clear();
  t.euler = static_cast<long>(t.vertices) - static_cast<long>(t.edges) + static_cast<long>(t.faces);
  return t;
}

std::string diskProblem(const Topology& t) {
  const std::string chi = "V - E + F = " + std::to_string(t.vertices) + " - " +
                          std::to_string(t.edges) + " + " + std::to_string(t.faces) + " = " +
                          std::to_string(t.euler);
  if (t.faces == 0) return "no triangles";
  if (t.nonManifoldEdges)
    return std::to_string(t.nonManifoldEdges) +
           " non-manifold edge(s) (more than two triangles share an edge); not a disk";
  if (t.inconsistentEdges)
    return "inconsistent winding on " + std::to_string(t.inconsistentEdges) +
           " edge(s) (non-orientable, or flipped triangles); not a disk";
  if (t.pinchedVertices)
    return std::to_string(t.pinchedVertices) +
           " non-manifold vertex(es) (two fans of triangles meet at one vertex); not a disk";
  if (t.nonManifoldVertices)
    return std::to_string(t.nonManifoldVertices) +
           " non-manifold boundary vertex(es) (boundary loops touch); not a disk";
  if (t.components > 1)
    return std::to_string(t.components) + " connected components; a disk has one";
  if (t.boundaryLoops == 0) {
    // Closed orientable surface: chi = 2 - 2g.
    return "no boundary: a closed surface of genus " + std::to_string((2 - t.euler) / 2) + " (" +
           chi + ") is not a disk; cut it open first";
  }
  if (t.boundaryLoops > 1)
    return std::to_string(t.boundaryLoops) + " boundary loops (" + chi + "); a disk has one";
  if (t.euler != 1)
    // One boundary loop: chi = 2 - 2g - 1.
    return "one boundary loop but genus " + std::to_string((1 - t.euler) / 2) + " (" + chi +
           "); a disk has V - E + F = 1";
  return {};
}

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

Eigen::VectorXd solveSpd(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a);
  if (ldlt.info() == Eigen::Success) {
    Eigen::VectorXd x = ldlt.solve(b);
    if (ldlt.info() == Eigen::Success && x.allFinite()) return x;
  }
  // Cotangent weights can make the matrix indefinite on meshes with many obtuse angles; LU still
  // solves the (non-singular) system.
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(a);
  if (lu.info() != Eigen::Success) throw std::runtime_error("sparse factorisation failed");
  Eigen::VectorXd x = lu.solve(b);
  if (lu.info() != Eigen::Success || !x.allFinite())
    throw std::runtime_error("sparse solve failed");
  return x;
}

// cot of the angle at corner k between edges k->i and k->j.
double cotAt(const glm::dvec3& k, const glm::dvec3& i, const glm::dvec3& j) {
  const glm::dvec3 a = i - k, b = j - k;
  const double s = glm::length(glm::cross(a, b));
  return s > 0.0 ? glm::dot(a, b) / s : 0.0;
}

std::vector<glm::dvec2> solveFixedBoundary(const IndexedMesh& m, const Topology& topo,
                                           bool cotangent) {
  const std::size_t nv = m.positions.size();
  std::vector<glm::dvec2> uv(nv, glm::dvec2(0.0));
  // Boundary on the unit circle, spaced by arc length (Floater 1997, section 5).
  const auto& loop = topo.boundary;
  std::vector<double> arc(loop.size() + 1, 0.0);
  for (std::size_t i = 0; i < loop.size(); ++i)
    arc[i + 1] =
        arc[i] + glm::length(m.positions[loop[(i + 1) % loop.size()]] - m.positions[loop[i]]);
  std::vector<int> slot(nv, -1);  // interior vertex -> unknown index
  std::vector<bool> onBoundary(nv, false);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double theta = 2.0 * M_PI * arc[i] / arc.back();
    uv[loop[i]] = glm::dvec2(std::cos(theta), std::sin(theta));
    onBoundary[loop[i]] = true;
  }
  int unknowns = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (!onBoundary[v]) slot[v] = unknowns++;
  if (unknowns == 0) return uv;
  // Edge weights: 1 (Tutte) or (cot alpha + cot beta) / 2 (the cotangent Laplacian, Pinkall and
  // Polthier 1993 eq. 5), accumulated per triangle corner opposite the edge.
  std::map<std::pair<uint32_t, uint32_t>, double> w;
  for (std::size_t f = 0; f + 2 < m.indices.size(); f += 3) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = m.indices[f + (k + 1) % 3], j = m.indices[f + (k + 2) % 3];
      const uint32_t c = m.indices[f + k];
      const double wij =
          cotangent ? 0.5 * cotAt(m.positions[c], m.positions[i], m.positions[j]) : 1.0;
      auto key = std::make_pair(std::min(i, j), std::max(i, j));
      if (cotangent)
        w[key] += wij;
      else
        w[key] = 1.0;  // uniform: one spring per edge, whatever the number of triangles
    }
  }
  // Row i: sum_j w_ij (u_i - u_j) = 0 for interior i; boundary u_j moves to the right-hand side.
  Triplets trip;
  Eigen::VectorXd bu = Eigen::VectorXd::Zero(unknowns), bv = Eigen::VectorXd::Zero(unknowns);
  std::vector<double> diag(unknowns, 0.0);
  for (const auto& [e, wij] : w) {
    const uint32_t ends[2] = {e.first, e.second};
    for (int s = 0; s < 2; ++s) {
      const uint32_t i = ends[s], j = ends[1 - s];
      if (slot[i] < 0) continue;
      diag[slot[i]] += wij;
      if (slot[j] >= 0)
        trip.emplace_back(slot[i], slot[j], -wij);
      else {
        bu[slot[i]] += wij * uv[j].x;
        bv[slot[i]] += wij * uv[j].y;
      }
    }
  }
  for (int i = 0; i < unknowns; ++i) trip.emplace_back(i, i, diag[i]);
  Eigen::SparseMatrix<double> a(unknowns, unknowns);
  a.setFromTriplets(trip.begin(), trip.end());
  const Eigen::VectorXd xu = solveSpd(a, bu), xv = solveSpd(a, bv);
  for (std::size_t v = 0; v < nv; ++v)
    if (slot[v] >= 0) uv[v] = glm::dvec2(xu[slot[v]], xv[slot[v]]);
  return uv;
}

std::vector<glm::dvec2> solveLscm(const IndexedMesh& m, const Topology& topo) {
  const std::size_t nv = m.positions.size();
  // Pins: two boundary vertices far apart (Levy 2002, section 3.3: "two vertices ... far away").
  const auto& loop = topo.boundary;
  auto farthestFrom = [&](uint32_t from) {
    uint32_t best = loop[0];
    double bestD = -1.0;
    for (uint32_t v : loop) {
      const double d = glm::length(m.positions[v] - m.positions[from]);
      if (d > bestD) bestD = d, best = v;
    }
    return best;
  };
  const uint32_t pinA = farthestFrom(loop[0]);
  const uint32_t pinB = farthestFrom(pinA);
  std::vector<glm::dvec2> uv(nv, glm::dvec2(0.0));
  uv[pinA] = glm::dvec2(0.0, 0.0);
  uv[pinB] = glm::dvec2(glm::length(m.positions[pinB] - m.positions[pinA]), 0.0);
  std::vector<int> slot(nv, -1);
  int nf = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (v != pinA && v != pinB) slot[v] = nf++;
  // Unknowns x = (u_0..u_{nf-1}, v_0..v_{nf-1}). Per triangle, in a local orthonormal frame with
  // corners z_j, Levy 2002 eq. 6: conformality is sum_j W_j U_j = 0 with W_j = z_k - z_l ((j,k,l)
  // cyclic), U_j = u_j + i v_j, weighted by 1/sqrt(2 area) so the energy integrates over the area.
  // Real part: sum a_j u_j - b_j v_j; imaginary part: sum b_j u_j + a_j v_j (W_j = a_j + i b_j).
  Triplets trip;
  std::vector<double> rhs;
  int row = 0;
  for (std::size_t f = 0; f + 2 < m.indices.size(); f += 3) {
    const uint32_t id[3] = {m.indices[f], m.indices[f + 1], m.indices[f + 2]};
    const glm::dvec3 q1 = m.positions[id[0]], q2 = m.positions[id[1]], q3 = m.positions[id[2]];
    const glm::dvec3 n = glm::cross(q2 - q1, q3 - q1);
    const double twoArea = glm::length(n);
    if (twoArea <= 0.0) continue;
    const glm::dvec3 e1 = glm::normalize(q2 - q1), e2 = glm::cross(n / twoArea, e1);
    const glm::dvec2 z[3] = {glm::dvec2(0.0), glm::dvec2(glm::length(q2 - q1), 0.0),
                             glm::dvec2(glm::dot(q3 - q1, e1), glm::dot(q3 - q1, e2))};
    const double s = 1.0 / std::sqrt(twoArea);
    double re = 0.0, im = 0.0;  // pinned contributions, moved to the right-hand side
    for (int j = 0; j < 3; ++j) {
      const glm::dvec2 wj = (z[(j + 2) % 3] - z[(j + 1) % 3]) * s;
      const uint32_t v = id[j];
      if (slot[v] >= 0) {
        trip.emplace_back(row, slot[v], wj.x);
        trip.emplace_back(row, nf + slot[v], -wj.y);
        trip.emplace_back(row + 1, slot[v], wj.y);
        trip.emplace_back(row + 1, nf + slot[v], wj.x);
      } else {
        re += wj.x * uv[v].x - wj.y * uv[v].y;
        im += wj.y * uv[v].x + wj.x * uv[v].y;
      }
    }
    rhs.push_back(-re);
    rhs.push_back(-im);
    row += 2;
  }
  if (nf == 0) return uv;
  Eigen::SparseMatrix<double> a(row, 2 * nf);
  a.setFromTriplets(trip.begin(), trip.end());
  const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(rhs.data(), row);
  // Normal equations: A^T A is symmetric positive definite once two vertices are pinned
  // (Levy 2002, section 3.3, theorem: the minimiser is unique).
  const Eigen::SparseMatrix<double> ata = a.transpose() * a;
  const Eigen::VectorXd x = solveSpd(ata, a.transpose() * b);
  for (std::size_t v = 0; v < nv; ++v)
    if (slot[v] >= 0) uv[v] = glm::dvec2(x[slot[v]], x[nf + slot[v]]);
  return uv;
}

}  // namespace

std::vector<glm::dvec2> solve(const IndexedMesh& mesh, Method method) {
  const Topology topo = topology(mesh);
  if (const std::string why = diskProblem(topo); !why.empty()) throw std::invalid_argument(why);
  std::vector<glm::dvec2> uv = method == Method::Lscm
                                   ? solveLscm(mesh, topo)
                                   : solveFixedBoundary(mesh, topo, method == Method::Harmonic);
  // Into [0,1]^2 with one uniform scale (distortion is measured up to scale).
  glm::dvec2 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
  for (const auto& p : uv) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  const double scale = extent > 0.0 ? 1.0 / extent : 1.0;
  for (auto& p : uv) p = (p - lo) * scale;
  return uv;
}

}  // namespace moire::param

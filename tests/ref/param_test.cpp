// Parameterization distortion metrics and solvers (docs/techniques/parameterizations.md). Expected
// values are computed by hand in the comments (singular values of small affine maps), never by the
// code under test.
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/param_distortion.hpp"
#include "io/gltf_loader.hpp"
#include "io/gltf_writer.hpp"
#include "ref/param_solve.hpp"
#include "support/test_env.hpp"

namespace {

using glm::dvec2;
using glm::dvec3;
using moire::param::IndexedMesh;
using moire::param::measure;
using moire::param::Method;

// Double arithmetic on numbers of order 1: results agree to ~1e-15; 1e-12 leaves room for the
// square roots and divisions without hiding a wrong formula (errors would be >= 1e-3).
constexpr double kEps = 1e-12;

TEST(ParamDistortion, IdentityAndRigidMotionsAreIdeal) {
  const std::vector<dvec2> uv{{0, 0}, {1, 0}, {0, 1}};
  const std::vector<uint32_t> idx{0, 1, 2};
  // The right triangle itself, then rotated 90 degrees about z and lifted into the plane y = 3
  // (a rigid motion keeps lengths, so every measure is 1).
  for (const std::vector<dvec3>& q : {std::vector<dvec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                                      std::vector<dvec3>{{0, 3, 0}, {0, 3, 1}, {-1, 3, 0}}}) {
    const auto d = measure(q, uv, idx);
    ASSERT_EQ(d.triangles.size(), 1u);
    EXPECT_NEAR(d.triangles[0].area3d, 0.5, kEps);
    EXPECT_NEAR(std::abs(d.triangles[0].areaUv), 0.5, kEps);
    EXPECT_NEAR(d.angleMean, 1.0, kEps);
    EXPECT_NEAR(d.angleMax, 1.0, kEps);
    EXPECT_NEAR(d.areaMin, 1.0, kEps);
    EXPECT_NEAR(d.areaMax, 1.0, kEps);
    EXPECT_NEAR(d.stretchL2, 1.0, kEps);
    EXPECT_NEAR(d.stretchLinf, 1.0, kEps);
    EXPECT_EQ(d.flipped, 0u);
    EXPECT_EQ(d.degenerate, 0u);
  }
}

TEST(ParamDistortion, UniformScaleIsNormalisedAway) {
  // uv = 3 * (x, y): Sander's normalisation (total texture area = total surface area) removes a
  // global scale, so stretch is 1; angles are kept, so the angle distortion is 1.
  const std::vector<dvec3> q{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const auto d = measure(q, {{0, 0}, {3, 0}, {0, 3}}, {0, 1, 2});
  EXPECT_NEAR(d.triangles[0].areaUv, 4.5, kEps);
  EXPECT_NEAR(d.angleMax, 1.0, kEps);
  EXPECT_NEAR(d.stretchL2, 1.0, kEps);
  EXPECT_NEAR(d.stretchLinf, 1.0, kEps);
}

TEST(ParamDistortion, AnisotropicScaleHasKnownStretch) {
  // uv = (2x, y). The map texture -> surface is diag(1/2, 1): singular values 1 and 1/2.
  // Normalisation: sum A_uv = 1, sum A_3d = 1/2, k = sqrt(1/2); Gamma = 1/k = sqrt(2),
  // gamma = (1/2)/k = 1/sqrt(2). Angle distortion Gamma/gamma = 2; L2 = sqrt((2 + 1/2)/2) =
  // sqrt(1.25); Linf = sqrt(2). One triangle has the whole area: area distortion 1.
  const std::vector<dvec3> q{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const auto d = measure(q, {{0, 0}, {2, 0}, {0, 1}}, {0, 1, 2});
  EXPECT_NEAR(d.triangles[0].angle, 2.0, kEps);
  EXPECT_NEAR(d.triangles[0].stretchL2, std::sqrt(1.25), kEps);
  EXPECT_NEAR(d.triangles[0].stretchLinf, std::sqrt(2.0), kEps);
  EXPECT_NEAR(d.stretchL2, std::sqrt(1.25), kEps);
  EXPECT_NEAR(d.areaMax, 1.0, kEps);
}

TEST(ParamDistortion, ShearAndAreaShareByHand) {
  // Unit square (0,0) (1,0) (1,1) (0,1) as T1 = (0,1,2), T2 = (0,2,3); uv moves (1,1) to (2,1).
  // T1: uv (0,0) (1,0) (2,1), A_uv = 1/2. T2: uv (0,0) (2,1) (0,1), A_uv = 1. Sum A_uv = 3/2.
  // Area distortion: T1 (1/2 / 3/2) / (1/2 / 1) = 2/3, T2 (1 / 3/2) / (1/2) = 4/3.
  // T1's map texture -> surface J: J(1,0) = (1,0), J(2,1) = (1,1) -> J = [1 -1; 0 1]; J^T J =
  // [1 -1; -1 2], eigenvalues (3 +- sqrt 5)/2, so Gamma/gamma = sqrt((3+sqrt5)/(3-sqrt5)) =
  // (3 + sqrt 5)/2 (since (3+sqrt5)(3-sqrt5) = 4).
  const std::vector<dvec3> q{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<dvec2> uv{{0, 0}, {1, 0}, {2, 1}, {0, 1}};
  const auto d = measure(q, uv, {0, 1, 2, 0, 2, 3});
  EXPECT_NEAR(d.triangles[0].area, 2.0 / 3.0, kEps);
  EXPECT_NEAR(d.triangles[1].area, 4.0 / 3.0, kEps);
  EXPECT_NEAR(d.areaMin, 2.0 / 3.0, kEps);
  EXPECT_NEAR(d.areaMax, 4.0 / 3.0, kEps);
  const double l1 = std::log2(2.0 / 3.0), l2 = std::log2(4.0 / 3.0);
  EXPECT_NEAR(d.areaLogRms, std::sqrt(0.5 * l1 * l1 + 0.5 * l2 * l2), kEps);
  EXPECT_NEAR(d.triangles[0].angle, (3.0 + std::sqrt(5.0)) / 2.0, kEps);
  // L2 over the mesh >= 1 for anything that is not an isometry up to scale (Cauchy-Schwarz).
  EXPECT_GT(d.stretchL2, 1.0);
}

TEST(ParamDistortion, CountsFlippedAndDegenerateTriangles) {
  // A fan of 4 triangles around the square's centre; moving the centre's uv to (1.2, 0.5), past
  // the right edge, reverses the right-hand triangle only.
  const std::vector<dvec3> q{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}};
  const std::vector<uint32_t> idx{0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
  std::vector<dvec2> uv{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1.2, 0.5}};
  auto d = measure(q, uv, idx);
  EXPECT_EQ(d.flipped, 1u);
  EXPECT_TRUE(d.triangles[1].flipped);
  // A mirrored UV set (u -> -u) is not "flipped": the dominant orientation decides.
  uv = {{0, 0}, {-1, 0}, {-1, 1}, {0, 1}, {-0.5, 0.5}};
  d = measure(q, uv, idx);
  EXPECT_EQ(d.flipped, 0u);
  EXPECT_NEAR(d.angleMax, 1.0, kEps);
  // All uvs equal (a primitive without TEXCOORD_0 reads (0,0)): every triangle is degenerate.
  d = measure(q, std::vector<dvec2>(5, dvec2(0.0)), idx);
  EXPECT_EQ(d.degenerate, 4u);
}

// --- meshes for the solver tests, built here ---

IndexedMesh grid(int n, double bump) {
  IndexedMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = -1.0 + 2.0 * i / n, y = -1.0 + 2.0 * j / n;
      m.positions.emplace_back(x, y, bump * std::exp(-5.0 * (x * x + y * y)));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  return m;
}

// Latitude-longitude rows from the pole to theta_max with the seam column and the pole ring
// duplicated, as a glTF exporter writes them; welding joins them.
IndexedMesh latLong(int rings, int segments, double thetaMax) {
  IndexedMesh m;
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i <= segments; ++i) {
      const double t = thetaMax * j / rings, p = 2.0 * M_PI * i / segments;
      m.positions.emplace_back(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
    }
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const uint32_t a = j * (segments + 1) + i, b = a + 1, c = a + segments + 1, d = c + 1;
      m.indices.insert(m.indices.end(), {a, c, d, a, d, b});
    }
  return m;
}

moire::param::MeshDistortion solveAndMeasure(const IndexedMesh& m, Method method) {
  const auto uv = moire::param::solve(m, method);
  return measure(m.positions, uv, m.indices);
}

TEST(ParamSolve, WeldJoinsSeamDuplicates) {
  // Two triangles of a quad written with 6 vertices: 2 duplicates.
  const std::vector<dvec3> p{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const auto w = moire::param::weld(p, {0, 1, 2, 3, 4, 5});
  EXPECT_EQ(w.mesh.positions.size(), 4u);
  EXPECT_EQ(w.merged, 2u);
  EXPECT_EQ(w.remap[3], w.remap[0]);
  EXPECT_EQ(w.remap[4], w.remap[2]);
  // The seamed hemisphere: 13 rows x 33 columns -> the pole (1) + 12 rings of 32 = 385 vertices;
  // the 32 pole triangles collapse.
  const IndexedMesh h = latLong(12, 32, M_PI / 2);
  const auto wh = moire::param::weld(h.positions, h.indices);
  EXPECT_EQ(wh.mesh.positions.size(), 1u + 12u * 32u);
  EXPECT_EQ(wh.droppedTriangles, 32u);
  const auto t = moire::param::topology(wh.mesh);
  EXPECT_EQ(moire::param::diskProblem(t), "");
  EXPECT_EQ(t.boundary.size(), 32u);
}

TEST(ParamSolve, RejectsMeshesThatAreNotDisks) {
  using moire::param::diskProblem;
  using moire::param::topology;
  // Closed sphere (after welding): V - E + F = 2, genus 0, no boundary.
  const IndexedMesh s = latLong(8, 16, M_PI);
  const auto ws = moire::param::weld(s.positions, s.indices).mesh;
  const std::string closed = diskProblem(topology(ws));
  EXPECT_NE(closed.find("no boundary"), std::string::npos) << closed;
  EXPECT_NE(closed.find("genus 0"), std::string::npos) << closed;
  EXPECT_THROW(moire::param::solve(ws, Method::Lscm), std::invalid_argument);
  // Torus: a grid with both directions wrapped: V - E + F = 0, genus 1.
  IndexedMesh torus;
  const int n = 8;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / n;
      torus.positions.emplace_back((2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u),
                                   std::sin(v));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = j * n + i, b = j * n + (i + 1) % n, c = ((j + 1) % n) * n + i,
                     d = ((j + 1) % n) * n + (i + 1) % n;
      torus.indices.insert(torus.indices.end(), {a, b, d, a, d, c});
    }
  const std::string genus = diskProblem(topology(torus));
  EXPECT_NE(genus.find("genus 1"), std::string::npos) << genus;
  // Annulus: the grid with its centre cell removed has two boundary loops.
  IndexedMesh ring = grid(3, 0.0);
  ring.indices.erase(ring.indices.begin() + 24, ring.indices.begin() + 30);  // cell (1,1)
  const std::string loops = diskProblem(topology(ring));
  EXPECT_NE(loops.find("2 boundary loops"), std::string::npos) << loops;
  // Three triangles on one edge.
  const IndexedMesh fin{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                        {0, 1, 2, 1, 0, 3, 0, 1, 4}};
  const std::string nm = diskProblem(topology(fin));
  EXPECT_NE(nm.find("non-manifold edge"), std::string::npos) << nm;
  // Two squares apart: two components.
  IndexedMesh two = grid(1, 0.0);
  for (int k = 0; k < 4; ++k) two.positions.push_back(two.positions[k] + dvec3(5, 0, 0));
  two.indices.insert(two.indices.end(), {4, 5, 7, 4, 7, 6});
  const std::string comp = diskProblem(topology(two));
  EXPECT_NE(comp.find("2 connected components"), std::string::npos) << comp;
  // A disk (one triangle fan) and a closed tetrahedron sharing one vertex: one boundary loop and
  // V - E + F = 7 - 12 + 7 = 2 overall (which would read as a negative genus); the shared vertex
  // has two fans.
  const IndexedMesh pinch{
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, -1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}},
      {0, 1, 2, 0, 2, 3, 0, 3, 1,             // fan around 0 on z = 0 (a disk)
       0, 5, 4, 0, 6, 5, 0, 4, 6, 4, 5, 6}};  // tetrahedron on 0, 4, 5, 6
  const std::string pinched = diskProblem(topology(pinch));
  EXPECT_NE(pinched.find("1 non-manifold vertex"), std::string::npos) << pinched;
  // A single triangle is a disk.
  EXPECT_EQ(diskProblem(topology({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2}})), "");
}

TEST(ParamSolve, LscmReproducesAFlatMeshConformally) {
  // A flat mesh has an exact conformal map (the identity, up to similarity), which LSCM's energy
  // reaches at 0 (Levy 2002, section 3.2); the solve's residual leaves ~1e-12.
  const auto d = solveAndMeasure(grid(6, 0.0), Method::Lscm);
  EXPECT_NEAR(d.angleMax, 1.0, 1e-9);
  EXPECT_NEAR(d.stretchLinf, 1.0, 1e-9);
  EXPECT_EQ(d.flipped, 0u);
}

TEST(ParamSolve, KeepsTheWindingOrientation) {
  // Counter-clockwise triangles get counter-clockwise texture triangles (positive signed area in
  // (u, v)) from every method: a mirrored map would have the same distortion numbers but turn
  // the texture over (and its tangent frames).
  for (const Method method : {Method::Tutte, Method::Harmonic, Method::Lscm}) {
    const auto d = solveAndMeasure(grid(6, 0.3), method);
    for (const auto& t : d.triangles) ASSERT_GT(t.areaUv, 0.0) << moire::param::toString(method);
  }
}

TEST(ParamSolve, FixedBoundaryMapsAreBijectiveAndLscmIsMoreConformal) {
  const IndexedMesh bump = grid(16, 0.6);
  const IndexedMesh seamed = latLong(12, 32, M_PI / 2);
  const IndexedMesh hemisphere = moire::param::weld(seamed.positions, seamed.indices).mesh;
  for (const IndexedMesh* m : {&bump, &hemisphere}) {
    const bool square = m == &bump;
    const auto tutte = solveAndMeasure(*m, Method::Tutte);
    const auto harmonic = solveAndMeasure(*m, Method::Harmonic);
    const auto lscm = solveAndMeasure(*m, Method::Lscm);
    // Tutte's theorem (Floater 1997): convex boundary + positive weights -> an embedding.
    EXPECT_EQ(tutte.flipped, 0u);
    EXPECT_EQ(tutte.degenerate, 0u);
    // Cotangent weights can be negative, so this is not guaranteed in general; these meshes have
    // no pair of obtuse angles opposite one edge, so the weights stay >= 0 and it holds.
    EXPECT_EQ(harmonic.flipped, 0u);
    EXPECT_EQ(harmonic.degenerate, 0u);
    EXPECT_EQ(lscm.flipped, 0u);
    // Uniform weights ignore the geometry; cotangent weights and LSCM approximate a conformal map.
    EXPECT_LT(harmonic.angleMean, tutte.angleMean);
    EXPECT_LT(lscm.angleMean, tutte.angleMean);
    // The square patch's boundary pressed onto a circle shears its corners, which LSCM's free
    // boundary avoids. (The hemisphere's conformal image, by stereographic projection, is a disk
    // with a circular boundary, so there the circle costs the harmonic map nothing.)
    if (square) {
      EXPECT_LT(lscm.angleMean, harmonic.angleMean);
    }
  }
}

TEST(ParamSolve, WrittenGltfLoadsBack) {
  const std::filesystem::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const IndexedMesh m = grid(4, 0.3);
  const auto uv = moire::param::solve(m, Method::Harmonic);
  moire::GltfWritePrimitive p;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    p.positions.emplace_back(m.positions[i]);
    p.normals.emplace_back(0.0f, 0.0f, 1.0f);
    p.uvs.emplace_back(uv[i]);
  }
  p.indices = m.indices;
  const std::string path = (dir / "patch.gltf").string();
  moire::writeGltf(path, {p}, "patch");
  EXPECT_TRUE(std::filesystem::exists(dir / "patch.bin"));
  EXPECT_FALSE(std::filesystem::exists(dir / "patch.gltf.tmp"));
  const moire::Scene s = moire::loadGltf(path);
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.meshes[0].primitives.size(), 1u);
  const auto& prim = s.meshes[0].primitives[0];
  ASSERT_EQ(prim.vertices.size(), m.positions.size());
  EXPECT_EQ(prim.indices, m.indices);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_EQ(prim.vertices[i].position, glm::vec3(m.positions[i]));
    EXPECT_EQ(prim.vertices[i].uv0, glm::vec2(uv[i]));
  }
  // Writing into a folder that does not exist is a clean InputError naming the file.
  try {
    moire::writeGltf((dir / "no" / "such" / "x.gltf").string(), {p}, "x");
    FAIL() << "expected InputError";
  } catch (const moire::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.bin"), std::string::npos) << e.what();
  }
}

}  // namespace

// Environment-map parameterizations (src/ref/envmap): known directions land on hand-derived
// coordinates (the Vulkan spec's cube face table, the lat-long and paraboloid formulas worked by
// hand), and direction -> uv -> direction is the identity away from each map's singular points.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "ref/envmap.hpp"

using namespace moire;
using namespace moire::ref;

namespace {

constexpr float kEps = 1e-5f;

void expectUv(glm::vec2 got, glm::vec2 want, const char* what) {
  EXPECT_NEAR(got.x, want.x, kEps) << what;
  EXPECT_NEAR(got.y, want.y, kEps) << what;
}

// Uniform random unit vectors (normalized Gaussians), fixed seed.
std::vector<glm::vec3> randomDirections(int n) {
  std::mt19937 rng(1234);
  std::normal_distribution<float> g;
  std::vector<glm::vec3> out;
  while (int(out.size()) < n) {
    glm::vec3 d(g(rng), g(rng), g(rng));
    if (glm::length(d) > 1e-3f) out.push_back(glm::normalize(d));
  }
  return out;
}

float angleBetween(glm::vec3 a, glm::vec3 b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

}  // namespace

TEST(EnvLatLong, AxesLandWhereTheConventionSays) {
  // u = 1/2 - atan2(x, z) / 2pi, v = 1/2 - asin(y) / pi.
  expectUv(latlongUv({0, 0, 1}), {0.5f, 0.5f}, "+z is the centre");
  expectUv(latlongUv({1, 0, 0}), {0.25f, 0.5f}, "+x a quarter from the left");
  expectUv(latlongUv({-1, 0, 0}), {0.75f, 0.5f}, "-x three quarters");
  expectUv(latlongUv({0, 1, 0}), {0.5f, 0.0f}, "+y the top row");
  expectUv(latlongUv({0, -1, 0}), {0.5f, 1.0f}, "-y the bottom row");
  // 45 degrees up from +x: latitude pi/4 -> v = 1/4.
  expectUv(latlongUv({1, 1, 0}), {0.25f, 0.25f}, "+x+y");
  // -z sits on the seam: u = 0 or 1.
  const float u = latlongUv({0, 0, -1}).x;
  EXPECT_TRUE(std::fabs(u) < kEps || std::fabs(u - 1.0f) < kEps) << u;
}

TEST(EnvLatLong, InverseOfKnownTexels) {
  const glm::vec3 d = latlongDir({0.25f, 0.5f});
  EXPECT_NEAR(d.x, 1.0f, kEps);
  EXPECT_NEAR(d.y, 0.0f, kEps);
  EXPECT_NEAR(d.z, 0.0f, kEps);
  // v = 1/4: latitude 45 degrees; u = 3/4: longitude -90 degrees (-x).
  const glm::vec3 e = latlongDir({0.75f, 0.25f});
  EXPECT_NEAR(e.x, -std::sqrt(0.5f), kEps);
  EXPECT_NEAR(e.y, std::sqrt(0.5f), kEps);
  EXPECT_NEAR(e.z, 0.0f, kEps);
}

TEST(EnvLatLong, RoundTripAwayFromPolesAndSeam) {
  for (glm::vec3 d : randomDirections(2000)) {
    const glm::vec2 uv = latlongUv(d);
    if (uv.y < 0.01f || uv.y > 0.99f || uv.x < 0.01f || uv.x > 0.99f) continue;
    EXPECT_LT(angleBetween(latlongDir(uv), d), 1e-5f);
    const glm::vec2 back = latlongUv(latlongDir(uv));
    EXPECT_NEAR(back.x, uv.x, 1e-5f);
    EXPECT_NEAR(back.y, uv.y, 1e-5f);
  }
}

TEST(EnvSphere, KnownDirectionsWithTheCourseFormula) {
  const SphereFrame f;  // viewer along +z, up +y
  // r = +z (straight back at the viewer): m = (0,0,1), the centre.
  expectUv(sphereUv({0, 0, 1}, f), {0.5f, 0.5f}, "centre");
  // r = +x: m = normalize(1,0,1) = (0.7071, 0, 0.7071): u = 0.5 + 0.3536.
  expectUv(sphereUv({1, 0, 0}, f), {0.5f + 0.5f * std::sqrt(0.5f), 0.5f}, "+x right");
  // r = +y: m.y = 0.7071, v = 0.5 - 0.3536 (row 0 at the top).
  expectUv(sphereUv({0, 1, 0}, f), {0.5f, 0.5f - 0.5f * std::sqrt(0.5f)}, "+y up");
  // Nearly -z lands near the rim (the blind spot).
  const glm::vec2 rim = sphereUv(glm::normalize(glm::vec3(0.001f, 0, -1)), f);
  EXPECT_NEAR(glm::length(2.0f * rim - 1.0f), 1.0f, 1e-3f);
}

TEST(EnvSphere, FrameIsAParameter) {
  // The map photographed from +x: the viewer direction +x is now the centre, and +z (the old
  // centre) lies to the left: x-axis of the frame = up x toViewer = (0,1,0) x (1,0,0) = -z.
  const SphereFrame f{{1, 0, 0}, {0, 1, 0}};
  expectUv(sphereUv({1, 0, 0}, f), {0.5f, 0.5f}, "centre");
  expectUv(sphereUv({0, 0, -1}, f), {0.5f + 0.5f * std::sqrt(0.5f), 0.5f}, "-z right");
}

TEST(EnvSphere, RoundTripAwayFromTheBlindSpot) {
  for (const SphereFrame& f : {SphereFrame{}, SphereFrame{{0.3f, 0.2f, -0.9f}, {0, 1, 0}}}) {
    for (glm::vec3 d : randomDirections(2000)) {
      // Exclude directions within about 8 degrees of the blind spot (m.z < 0.07, the rim).
      if (glm::dot(d, glm::normalize(f.toViewer)) < -0.99f) continue;
      const glm::vec2 uv = sphereUv(d, f);
      EXPECT_TRUE(sphereInDisk(uv));
      EXPECT_LT(angleBetween(sphereDir(uv, f), d), 2e-4f);
    }
  }
}

TEST(EnvCube, FaceSelectionAndCoordinatesFromTheSpecTable) {
  struct Case {
    glm::vec3 dir;
    int face;
    glm::vec2 st;
  };
  // Hand-derived from the table: sc, tc, ma per face; s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2.
  const Case cases[] = {
      {{1, 0.5f, 0.25f}, 0, {0.375f, 0.25f}},    // +X: sc=-rz=-0.25, tc=-ry=-0.5
      {{-1, 0.5f, 0.25f}, 1, {0.625f, 0.25f}},   // -X: sc=+rz, tc=-ry
      {{0.2f, 1, 0.6f}, 2, {0.6f, 0.8f}},        // +Y: sc=+rx, tc=+rz
      {{0.3f, -1, 0.5f}, 3, {0.65f, 0.25f}},     // -Y: sc=+rx, tc=-rz
      {{0.5f, 0.25f, 1}, 4, {0.75f, 0.375f}},    // +Z: sc=+rx, tc=-ry
      {{-0.5f, 0.25f, -1}, 5, {0.75f, 0.375f}},  // -Z: sc=-rx, tc=-ry
      {{0, 0, 2}, 4, {0.5f, 0.5f}},              // an axis: the face centre
      {{1, -0.5f, -0.5f}, 0, {0.75f, 0.75f}},    // +X: sc=-rz=0.5, tc=-ry=0.5
  };
  for (const Case& c : cases) {
    const CubeCoord got = cubeCoord(c.dir);
    EXPECT_EQ(got.face, c.face) << c.dir.x << "," << c.dir.y << "," << c.dir.z;
    expectUv(got.st, c.st, "st");
  }
  // Known texels of an 8x8 face: +X at (1, 0.5, 0.25) -> s = 0.375, t = 0.25 -> texel (3, 2).
  const CubeCoord k = cubeCoord({1, 0.5f, 0.25f});
  EXPECT_EQ(int(k.st.x * 8), 3);
  EXPECT_EQ(int(k.st.y * 8), 2);
  // Ties break x before y before z (documented choice; the spec leaves it to the implementation).
  EXPECT_EQ(cubeCoord({1, 1, 1}).face, 0);
  EXPECT_EQ(cubeCoord({0, -1, 1}).face, 3);
}

TEST(EnvCube, InverseOfFaceCentresAndCorners) {
  const glm::vec3 centres[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const glm::vec3 d = cubeDir(f, {0.5f, 0.5f});
    EXPECT_LT(glm::length(d - centres[f]), kEps) << f;
  }
  // +X face, s = t = 0 (top-left corner): sc = tc = -1 -> r = (1, 1, 1)/sqrt(3).
  const glm::vec3 c = cubeDir(0, {0.0f, 0.0f});
  EXPECT_LT(glm::length(c - glm::normalize(glm::vec3(1, 1, 1))), kEps);
  // +Y face, s = 1, t = 0: sc = 1, tc = -1 -> r = (1, 1, -1)/sqrt(3).
  const glm::vec3 e = cubeDir(2, {1.0f, 0.0f});
  EXPECT_LT(glm::length(e - glm::normalize(glm::vec3(1, 1, -1))), kEps);
}

TEST(EnvCube, RoundTripEverywhereExceptEdges) {
  for (glm::vec3 d : randomDirections(3000)) {
    const CubeCoord c = cubeCoord(d);
    EXPECT_GE(c.st.x, 0.0f);
    EXPECT_LE(c.st.x, 1.0f);
    EXPECT_LT(angleBetween(cubeDir(c.face, c.st), d), 1e-5f);
    // On an edge the face may flip on the way back; away from edges it must not.
    if (c.st.x > 0.001f && c.st.x < 0.999f && c.st.y > 0.001f && c.st.y < 0.999f) {
      const CubeCoord back = cubeCoord(cubeDir(c.face, c.st));
      EXPECT_EQ(back.face, c.face);
      expectUv(back.st, c.st, "st");
    }
  }
}

TEST(EnvParaboloid, KnownDirections) {
  // +z: front centre; -z: back centre.
  ParaboloidCoord c = paraboloidCoord({0, 0, 1});
  EXPECT_EQ(c.side, 0);
  expectUv(c.uv, {0.5f, 0.5f}, "front centre");
  c = paraboloidCoord({0, 0, -1});
  EXPECT_EQ(c.side, 1);
  expectUv(c.uv, {0.5f, 0.5f}, "back centre");
  // +x on the rim: p = (1, 0) -> front u = 0 (left, as seen from inside looking along +z).
  c = paraboloidCoord({1, 0, 0});
  EXPECT_EQ(c.side, 0);
  expectUv(c.uv, {0.0f, 0.5f}, "+x rim");
  // (0.6, 0, 0.8): p.x = 0.6 / 1.8 = 1/3 -> u = 1/2 - 1/6.
  c = paraboloidCoord({0.6f, 0, 0.8f});
  expectUv(c.uv, {1.0f / 3.0f, 0.5f}, "front +x");
  // Back (0.6, 0, -0.8): p.x = 1/3 -> u = 1/2 + 1/6 (+x is to the right looking along -z).
  c = paraboloidCoord({0.6f, 0, -0.8f});
  EXPECT_EQ(c.side, 1);
  expectUv(c.uv, {2.0f / 3.0f, 0.5f}, "back +x");
  // (0, 0.8, 0.6): p.y = 0.8 / 1.6 = 0.5 -> v = 1/4.
  c = paraboloidCoord({0, 0.8f, 0.6f});
  expectUv(c.uv, {0.5f, 0.25f}, "front +y");
}

TEST(EnvParaboloid, RoundTripAwayFromTheRim) {
  for (glm::vec3 d : randomDirections(2000)) {
    if (std::fabs(d.z) < 0.01f) continue;  // the rim, where the two images meet
    const ParaboloidCoord c = paraboloidCoord(d);
    EXPECT_LT(angleBetween(paraboloidDir(c.side, c.uv), d), 1e-5f);
  }
  // Outside the disk the inverse continues into the other hemisphere, still unit length.
  const glm::vec3 out = paraboloidDir(0, {0.0f, 0.0f});
  EXPECT_NEAR(glm::length(out), 1.0f, kEps);
  EXPECT_LT(out.z, 0.0f);
}

TEST(EnvSample, ConstantMapsGiveTheConstantEverywhere) {
  const glm::vec4 k(0.25f, 0.5f, 0.75f, 1.0f);
  for (EnvMapType t :
       {EnvMapType::LatLong, EnvMapType::Sphere, EnvMapType::Cube, EnvMapType::Paraboloid}) {
    EnvMap m;
    m.type = t;
    const glm::ivec2 e = envFaceExtent(t, 4);
    for (int f = 0; f < envFaceCount(t); ++f) m.faces.emplace_back(e.x, e.y, k);
    for (glm::vec3 d : randomDirections(300)) {
      const glm::vec4 v = sampleEnv(m, d);
      EXPECT_LT(glm::length(v - k), 1e-5f) << toString(t);
    }
  }
}

TEST(EnvSample, CubeSeamlessAcrossAnEdge) {
  // Face +X all 1, face +Z all 0 (others 0.5). Exactly on the +X/+Z edge (x = z) the bilinear
  // footprint straddles both faces half and half: 0.5 (Vulkan spec, "Cube Map Edge Handling").
  EnvMap m;
  m.type = EnvMapType::Cube;
  for (int f = 0; f < 6; ++f)
    m.faces.emplace_back(4, 4, glm::vec4(f == 0 ? 1.0f : f == 4 ? 0.0f : 0.5f));
  const glm::vec4 v = sampleEnv(m, {1.0f, 0.1f, 1.0f});
  EXPECT_NEAR(v.x, 0.5f, 1e-5f);
  // A corner (1,1,1): the average of the three faces +X (1), +Y (0.5), +Z (0) = 0.5, weighted by
  // the corner rule; every tap there is a mix of the three, so the result lies strictly inside.
  const glm::vec4 c = sampleEnv(m, {1.0f, 1.0f, 1.0f});
  EXPECT_GT(c.x, 0.2f);
  EXPECT_LT(c.x, 0.8f);
}

TEST(EnvConvert, LatLongToCubeFaceCentresAreTheAxisColours) {
  // A lat-long 8x4 whose texels encode their direction's dominant axis, then converted: each cube
  // face centre must read the colour of its own axis (hand-placed: +x at u = 1/4, +z at 1/2).
  EnvMap ll;
  ll.type = EnvMapType::LatLong;
  ll.faces.emplace_back(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const glm::vec3 d = latlongDir({(x + 0.5f) / 64.0f, (y + 0.5f) / 32.0f});
      ll.faces[0].set(x, y, glm::vec4(d * 0.5f + 0.5f, 1.0f));
    }
  const EnvMap cube = convertEnv(ll, EnvMapType::Cube, 16);
  const glm::vec3 centres[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const glm::vec4 v = (cube.faces[f].at(7, 7) + cube.faces[f].at(8, 8)) * 0.5f;
    const glm::vec3 want = centres[f] * 0.5f + 0.5f;
    EXPECT_LT(glm::length(glm::vec3(v) - want), 0.08f) << "face " << f;
  }
}

// Mip chains of environment maps (envMipChain) and explicit-LOD lookups (sampleEnvLod), against
// hand-computed values: an exact 2:1 blit level is the 2x2 box average, a 2:1 level of a 2x1 image
// averages its two texels, and the LOD clamps to the last level.
TEST(EnvMip, ChainLevelsAreBoxAveragesAndLodBlends) {
  EnvMap ll;
  ll.type = EnvMapType::LatLong;
  ll.faces.emplace_back(4, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) ll.faces[0].set(x, y, glm::vec4(float(x + 4 * y), 0, 0, 1));
  const std::vector<EnvMap> chain = envMipChain(ll);
  ASSERT_EQ(chain.size(), 3u);  // 4x2, 2x1, 1x1
  ASSERT_EQ(chain[1].faces[0].width, 2);
  ASSERT_EQ(chain[1].faces[0].height, 1);
  // Level 1: (0 + 1 + 4 + 5) / 4 = 2.5 and (2 + 3 + 6 + 7) / 4 = 4.5; level 2: (2.5 + 4.5) / 2.
  EXPECT_FLOAT_EQ(chain[1].faces[0].at(0, 0).x, 2.5f);
  EXPECT_FLOAT_EQ(chain[1].faces[0].at(1, 0).x, 4.5f);
  EXPECT_FLOAT_EQ(chain[2].faces[0].at(0, 0).x, 3.5f);
  const glm::vec3 d(0.3f, 0.2f, 0.9f);
  // A quarter of the way from level 0 to level 1.
  const glm::vec4 want = 0.75f * sampleEnv(chain[0], d) + 0.25f * sampleEnv(chain[1], d);
  EXPECT_NEAR(sampleEnvLod(chain, d, 0.25f).x, want.x, 1e-5f);
  // Past the last level: the 1x1 level everywhere.
  EXPECT_FLOAT_EQ(sampleEnvLod(chain, d, 10.0f).x, 3.5f);
  EXPECT_FLOAT_EQ(sampleEnvLod(chain, -d, 2.0f).x, 3.5f);
  // LOD 0 is the plain lookup.
  EXPECT_FLOAT_EQ(sampleEnvLod(chain, d, 0.0f).x, sampleEnv(ll, d).x);
}

TEST(EnvMip, CubeFacesAreFilteredEachOnItsOwn) {
  EnvMap cube;
  cube.type = EnvMapType::Cube;
  for (int f = 0; f < 6; ++f) cube.faces.emplace_back(4, 4, glm::vec4(float(f), 0, 0, 1));
  const std::vector<EnvMap> chain = envMipChain(cube);
  ASSERT_EQ(chain.size(), 3u);
  for (int f = 0; f < 6; ++f) EXPECT_FLOAT_EQ(chain[2].faces[f].at(0, 0).x, float(f));
  // At the 1x1 level a direction at a face centre reads its face alone; at a cube corner the
  // three faces that meet there are averaged (seamless filtering, lavapipe's corner rule).
  EXPECT_FLOAT_EQ(sampleEnvLod(chain, {0, 0, -1}, 2.0f).x, 5.0f);
  EXPECT_NEAR(sampleEnvLod(chain, {1, 1, 1}, 2.0f).x, (0.0f + 2.0f + 4.0f) / 3.0f, 1e-5f);
}

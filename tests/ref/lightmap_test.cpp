// Light maps on the CPU (docs/techniques/light-maps.md): the bake against analytic answers, its
// determinism and its errors, and the reference's light-map lookup. Expected values are derived in
// the comments.
#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "../parity/procedural.hpp"
#include "core/error.hpp"
#include "ref/lightmap.hpp"
#include "ref/lightmap_bake.hpp"

namespace {

using namespace moire;
using moire::test::addMaterial;
using moire::test::addPrimitive;
using moire::test::quad;

// A unit floor quad in y = 0 facing +y over x in [-0.5, 0.5], z in [0, 1]; its UVs (procedural
// quad(): origin uv (0, 0), edgeV -> v = 1) give u = x + 1/2 and v = 1 - z. Material 0 is baked.
Scene floorScene() {
  Scene s;
  s.sourcePath = "procedural:lightmap-floor";
  addMaterial(s, -1);
  s.materials[0].name = "floor";
  addPrimitive(s, quad({-0.5f, 0, 1}, {1, 0, 0}, {0, 0, -1}, {1, 1}, 0));
  return s;
}

// The floor plus a wall in z = 0 facing +z, 40 x 20 units: for rays of length <= 1 from the
// floor it is an infinite half-plane.
Scene cornerScene() {
  Scene s = floorScene();
  const int wall = addMaterial(s, -1);
  s.materials[static_cast<size_t>(wall)].name = "wall";
  addPrimitive(s, quad({-20, 0, 0}, {40, 0, 0}, {0, 20, 0}, {1, 1}, wall));
  return s;
}

ref::BakeOptions options(int size, int samples) {
  ref::BakeOptions o;
  o.size = size;
  o.samples = samples;
  o.material = 0;
  o.texcoord = 0;
  o.file = "test";
  return o;
}

TEST(LightmapBake, UnoccludedPlaneIsOneEverywhere) {
  // Nothing above the plane: every ray misses, so AO = 1 and the irradiance factor E / pi equals
  // the constant sky radiance exactly (mean of equal values; float sums of 16 equal values are
  // exact for 1.0 and within an ulp or two otherwise).
  const Scene s = floorScene();
  ref::BakeOptions o = options(16, 16);
  const ref::BakeResult ao = ref::bakeLightmap(s, o);
  EXPECT_EQ(ao.covered, 16 * 16);  // the quad's UVs are the whole unit square
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ASSERT_EQ(ao.image.at(x, y), glm::vec4(1.0f)) << x << "," << y;
  o.mode = ref::BakeMode::Irradiance;
  o.sky = glm::vec3(0.2f, 0.5f, 1.0f);
  const ref::BakeResult irr = ref::bakeLightmap(s, o);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const glm::vec4 v = irr.image.at(x, y);
      ASSERT_NEAR(v.r, 0.2f, 1e-6f);
      ASSERT_NEAR(v.g, 0.5f, 1e-6f);
      ASSERT_NEAR(v.b, 1.0f, 1e-6f);
    }
}

TEST(LightmapBake, CornerMatchesAnalyticOcclusion) {
  // A floor point at distance z from an infinite wall, occluders counted up to D = 1. Malley's
  // method: cosine-weighted directions are uniform points (a, c) of the unit disk lifted to the
  // hemisphere, c the horizontal component towards the wall. The ray reaches the wall plane at
  // t = z / c, so it is occluded iff c > z / D = h. The occluded fraction is the disk segment
  // beyond the chord at h over the disk's area: (acos(h) - h sqrt(1 - h^2)) / pi, so
  //   AO(z) = 1 - (acos(h) - h sqrt(1 - h^2)) / pi,  h = min(z / D, 1)   (AO(0) = 1/2).
  const Scene s = cornerScene();
  constexpr int kN = 32;
  ref::BakeOptions o = options(kN, 256);
  o.maxDistance = 1.0f;
  const ref::BakeResult r = ref::bakeLightmap(s, o);
  EXPECT_EQ(r.raysPerTexel, 256);
  EXPECT_FLOAT_EQ(r.maxDistance, 1.0f);
  for (int y = 0; y < kN; ++y) {
    const double z = 1.0 - (y + 0.5) / kN;  // v = 1 - z at the texel centre
    const double h = std::min(z, 1.0);
    const double expected = 1.0 - (std::acos(h) - h * std::sqrt(1.0 - h * h)) / M_PI;
    double mean = 0.0;
    for (int x = 0; x < kN; ++x) mean += r.image.at(x, y).r;
    mean /= kN;
    // Each texel is a mean of 256 Bernoulli(p) rays, standard error <= sqrt(0.25 / 256) = 1/32
    // (stratification only lowers it); a row averages 32 independent texels: <= 0.0055. The
    // tolerance is 4.5 of those.
    EXPECT_NEAR(mean, expected, 0.025) << "row " << y << " z " << z;
  }
  // The texel nearest the wall sees about half the sky, the one farthest away nearly all of it.
  EXPECT_LT(r.image.at(kN / 2, kN - 1).r, 0.6f);
  EXPECT_GT(r.image.at(kN / 2, 0).r, 0.95f);
}

TEST(LightmapBake, IrradianceFromAnEnvironmentMap) {
  // A lat-long map (64 x 32) white above the horizon (rows 0-15: +y), black below. Lookups are
  // bilinear, so values near the horizon blend, but symmetrically: f(v) + f(1 - v) = 1.
  EnvMap env;
  env.type = EnvMapType::LatLong;
  env.faces.emplace_back(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) env.faces[0].set(x, y, glm::vec4(y < 16 ? 1.0f : 0.0f));
  ref::BakeOptions o = options(16, 64);
  o.mode = ref::BakeMode::Irradiance;
  o.env = &env;
  o.envIntensity = 2.0f;
  auto mean = [](const ImageF& im) {
    double m = 0.0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) m += im.at(x, y).g;
    return m / (im.width * im.height);
  };
  // Facing up: every direction of the hemisphere sees white except those within half a texel row
  // (pi / 64) of the horizon; under the cosine density P(elevation < e) = sin^2 e < 1e-3. So
  // E / pi = intensity 2 x (1 - <1e-3), and no ray's value can exceed 2.
  const double up = mean(ref::bakeLightmap(floorScene(), o).image);
  EXPECT_GT(up, 2.0 * (1.0 - 2e-3));
  EXPECT_LE(up, 2.0);
  // A wall facing +z: the reflection y -> -y keeps cos(theta) and swaps white and black (up to
  // the symmetric blend), so E / pi = 2 x 1/2. 64 rays per texel, standard error <= 2 x 0.5 / 8
  // per texel, / 16 over 256 texels: 0.008; tolerance 0.03.
  Scene wall = floorScene();
  wall.meshes[0].primitives[0] = quad({-0.5f, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1}, 0);
  EXPECT_NEAR(mean(ref::bakeLightmap(wall, o).image), 1.0, 0.03);
}

TEST(LightmapBake, SameImageForAnyThreadCountAndSeedMatters) {
  const Scene s = cornerScene();
  ref::BakeOptions o = options(16, 9);
  o.maxDistance = 1.0f;
  o.threads = 1;
  const ref::BakeResult one = ref::bakeLightmap(s, o);
  o.threads = 3;
  const ref::BakeResult three = ref::bakeLightmap(s, o);
  ASSERT_EQ(one.image.pixels.size(), three.image.pixels.size());
  EXPECT_EQ(0, std::memcmp(one.image.pixels.data(), three.image.pixels.data(),
                           one.image.pixels.size() * sizeof(float)));
  o.seed = 2;
  const ref::BakeResult other = ref::bakeLightmap(s, o);
  EXPECT_NE(0, std::memcmp(one.image.pixels.data(), other.image.pixels.data(),
                           one.image.pixels.size() * sizeof(float)));
}

TEST(LightmapBake, DilationFillsTexelsWithinTwoTexels) {
  // The floor's UVs squeezed into [0.25, 0.75]^2 at 16 texels: centres 4.5 ... 11.5 lie inside,
  // 8 x 8 = 64 texels. Dilation 2 adds the texels whose centre is within 2 texels of the square:
  // the 12 x 12 block 2 ... 13 minus its 4 corners (distance sqrt(1.5^2 + 1.5^2) = 2.12 > 2):
  // 140 in all, 76 dilated. Everything else stays empty (alpha 0).
  Scene s = floorScene();
  for (Vertex& v : s.meshes[0].primitives[0].vertices) v.uv0 = 0.25f + 0.5f * v.uv0;
  ref::BakeOptions o = options(16, 1);
  const ref::BakeResult r = ref::bakeLightmap(s, o);
  EXPECT_EQ(r.covered, 64);
  EXPECT_EQ(r.dilated, 76);
  EXPECT_EQ(r.image.at(2, 7).a, 1.0f);
  EXPECT_EQ(r.image.at(1, 7).a, 0.0f);
  EXPECT_EQ(r.image.at(2, 2).a, 0.0f);  // a corner beyond 2 texels
  EXPECT_EQ(r.image.at(3, 3).a, 1.0f);
  o.dilate = 0;
  const ref::BakeResult none = ref::bakeLightmap(s, o);
  EXPECT_EQ(none.dilated, 0);
  EXPECT_EQ(none.image.at(3, 7).a, 0.0f);
}

std::string bakeError(const Scene& s, const ref::BakeOptions& o) {
  try {
    ref::bakeLightmap(s, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LightmapBake, OverlappingAndOutOfRangeUvsNameTheMaterial) {
  Scene s = floorScene();
  // A second quad of the same material on the same UVs (e.g. an instanced mesh).
  addPrimitive(s, quad({-0.5f, 1, 1}, {1, 0, 0}, {0, 0, -1}, {1, 1}, 0));
  std::string e = bakeError(s, options(16, 1));
  EXPECT_NE(e.find("overlapping"), std::string::npos) << e;
  EXPECT_NE(e.find("\"floor\""), std::string::npos) << e;
  EXPECT_NE(e.find("materials.floor.lightmap"), std::string::npos) << e;

  Scene wide = floorScene();
  wide.meshes[0].primitives[0].vertices[1].uv0.x = 1.5f;
  e = bakeError(wide, options(16, 1));
  EXPECT_NE(e.find("outside [0, 1]"), std::string::npos) << e;
  EXPECT_NE(e.find("\"floor\""), std::string::npos) << e;

  // Triangles that only share an edge are not an overlap (the floor's own two triangles).
  EXPECT_EQ(bakeError(floorScene(), options(16, 1)), "(no error)");

  ref::BakeOptions o = options(16, 1);
  o.material = 5;
  EXPECT_NE(bakeError(floorScene(), o).find("--material"), std::string::npos);
  Scene c = cornerScene();
  o.material = 1;
  c.meshes[1].primitives[0].material = 0;  // the wall no longer uses material 1: nothing to bake
  EXPECT_NE(bakeError(c, o).find("no triangles"), std::string::npos);
  // TEXCOORD_1 absent (all zero): no triangle has an area in the UV set.
  o = options(16, 1);
  o.texcoord = 1;
  Scene flat = floorScene();
  for (Vertex& v : flat.meshes[0].primitives[0].vertices) v.uv1 = glm::vec2(0.0f);
  EXPECT_NE(bakeError(flat, o).find("no triangle has an area in TEXCOORD_1"), std::string::npos);
  o = options(0, 1);
  EXPECT_NE(bakeError(floorScene(), o).find("--size"), std::string::npos);
}

TEST(LightmapBake, CosineHemisphereIsUnitAndCosineWeighted) {
  // Under the density cos(theta) / pi, E[cos theta] = (1/pi) int cos^2 theta dw = 2/3. On the
  // square, cos theta = sqrt(1 - r^2) has an infinite slope at the disk's rim, so the midpoint
  // rule on a G x G grid converges only like G^-1.5 (1.0e-3 at G = 64); G = 256 gives ~1.3e-4,
  // checked with a margin of 4.
  double sum = 0.0;
  constexpr int kG = 256;
  for (int j = 0; j < kG; ++j)
    for (int i = 0; i < kG; ++i) {
      const glm::vec3 d = ref::cosineHemisphere((i + 0.5f) / kG, (j + 0.5f) / kG);
      ASSERT_NEAR(glm::length(d), 1.0f, 1e-5f);
      ASSERT_GE(d.z, 0.0f);
      sum += d.z;
    }
  EXPECT_NEAR(sum / (kG * kG), 2.0 / 3.0, 5e-4);
}

TEST(LightmapLookup, BilinearClampToEdge) {
  // 2 x 1 texels 0 and 1 (red): texel centres at u = 1/4 and 3/4 return them, u = 1/2 the mean,
  // and beyond the centres CLAMP_TO_EDGE holds the edge texel.
  ImageF m(2, 1);
  m.set(0, 0, glm::vec4(0, 0, 0, 1));
  m.set(1, 0, glm::vec4(1, 2, 4, 1));
  EXPECT_FLOAT_EQ(ref::sampleLightmap(m, {0.25f, 0.5f}).r, 0.0f);
  EXPECT_FLOAT_EQ(ref::sampleLightmap(m, {0.75f, 0.5f}).g, 2.0f);
  EXPECT_FLOAT_EQ(ref::sampleLightmap(m, {0.5f, 0.5f}).b, 2.0f);
  EXPECT_FLOAT_EQ(ref::sampleLightmap(m, {0.625f, 0.9f}).r, 0.75f);
  EXPECT_FLOAT_EQ(ref::sampleLightmap(m, {-3.0f, 0.5f}).r, 0.0f);
  EXPECT_FLOAT_EQ(ref::sampleLightmap(m, {7.0f, -2.0f}).b, 4.0f);
  // The combination rules of core/lightmap.hpp.
  const glm::vec3 L(0.5f), lambert(0.25f);
  EXPECT_EQ(ref::lightmapFactor(LightmapMode::Multiply, L, false, 0.3f, lambert), L);
  EXPECT_EQ(ref::lightmapFactor(LightmapMode::Ambient, L, true, 0.5f, lambert), glm::vec3(0.5f));
  EXPECT_EQ(ref::lightmapFactor(LightmapMode::Ambient, L, false, 0.5f, lambert), glm::vec3(1.0f));
}

}  // namespace

// The BVH (src/ref/bvh) and the ray view of a scene (src/ref/ray_scene). Expected values are
// worked out by hand from the geometry (ray vs known triangles and boxes) or come from a brute
// force loop over every triangle, never from the BVH itself.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <iostream>

#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "parity/procedural.hpp"
#include "ref/bvh.hpp"
#include "ref/cpu_renderer.hpp"
#include "ref/ray_reflection.hpp"
#include "ref/ray_scene.hpp"
#include "ref/reflection_study.hpp"
#include "support/test_env.hpp"

namespace moire {
namespace {

using ref::Bvh;
using ref::BvhTriangle;
using ref::Hit;
using ref::Ray;

BvhTriangle tri(glm::vec3 a, glm::vec3 b, glm::vec3 c, int id = 0) {
  BvhTriangle t;
  t.p0 = a;
  t.p1 = b;
  t.p2 = c;
  t.triangle = id;
  t.draw = 0;
  return t;
}

// The 12 triangles of the box [lo, hi], counter-clockwise seen from outside (outward normals).
std::vector<BvhTriangle> box(glm::vec3 lo, glm::vec3 hi, int draw) {
  std::vector<BvhTriangle> out;
  auto corner = [&](int i) {
    return glm::vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  };
  // Faces as corner indices in counter-clockwise order seen from outside.
  const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    BvhTriangle a = tri(corner(f[0]), corner(f[1]), corner(f[2]), static_cast<int>(out.size()));
    BvhTriangle b = tri(corner(f[0]), corner(f[2]), corner(f[3]), static_cast<int>(out.size()) + 1);
    a.draw = b.draw = draw;
    out.push_back(a);
    out.push_back(b);
  }
  return out;
}

TEST(Bvh, RayAgainstOneTriangle) {
  // Triangle in z = 0 with normal +z; a ray down from (0.25, 0.5, 2) hits at t = 2 with
  // barycentrics b1 = x = 0.25, b2 = y = 0.5 (the point is p0 + b1 (p1 - p0) + b2 (p2 - p0)).
  const Bvh bvh({tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 7)});
  Hit h;
  ASSERT_TRUE(bvh.closestHit({{0.25f, 0.5f, 2.0f}, {0, 0, -1}}, h));
  EXPECT_FLOAT_EQ(h.t, 2.0f);
  EXPECT_FLOAT_EQ(h.b1, 0.25f);
  EXPECT_FLOAT_EQ(h.b2, 0.5f);
  EXPECT_EQ(h.triangle, 7);
  EXPECT_TRUE(h.front);  // seen from +z, the side its counter-clockwise winding faces
  // From below: the back face, at t = 3 for a direction of length 1... here |dir| = 2, so t = 1.5.
  ASSERT_TRUE(bvh.closestHit({{0.25f, 0.5f, -3.0f}, {0, 0, 2}}, h));
  EXPECT_FLOAT_EQ(h.t, 1.5f);
  EXPECT_FALSE(h.front);
  // Outside the triangle (x + y > 1), behind the origin, and beyond tMax: misses.
  EXPECT_FALSE(bvh.closestHit({{0.75f, 0.5f, 2.0f}, {0, 0, -1}}, h));
  EXPECT_FALSE(bvh.closestHit({{0.25f, 0.5f, 2.0f}, {0, 0, 1}}, h));
  EXPECT_FALSE(bvh.closestHit({{0.25f, 0.5f, 2.0f}, {0, 0, -1}, 0.0f, 1.9f}, h));
  EXPECT_FALSE(bvh.anyHit({{0.25f, 0.5f, 2.0f}, {0, 0, -1}, 2.1f}));
  EXPECT_TRUE(bvh.anyHit({{0.25f, 0.5f, 2.0f}, {0, 0, -1}}));
  // A ray in the triangle's plane never hits (det = 0).
  EXPECT_FALSE(bvh.closestHit({{-1.0f, 0.25f, 0.0f}, {1, 0, 0}}, h));
}

TEST(Bvh, BoxesNearestAndBackFaces) {
  // Two unit boxes on the x axis, [0,1]^3 (draw 0) and [3,4] x [0,1]^2 (draw 1).
  std::vector<BvhTriangle> tris = box({0, 0, 0}, {1, 1, 1}, 0);
  for (const BvhTriangle& t : box({3, 0, 0}, {4, 1, 1}, 1)) tris.push_back(t);
  const Bvh bvh(tris);
  Hit h;
  // From x = -2 along +x: the first box's face x = 0 at t = 2, a front face.
  ASSERT_TRUE(bvh.closestHit({{-2.0f, 0.5f, 0.3f}, {1, 0, 0}}, h));
  EXPECT_FLOAT_EQ(h.t, 2.0f);
  EXPECT_EQ(h.draw, 0);
  EXPECT_TRUE(h.front);
  // From x = 2 along +x: the second box at t = 1; along -x: the first box's face x = 1 at t = 1.
  ASSERT_TRUE(bvh.closestHit({{2.0f, 0.5f, 0.3f}, {1, 0, 0}}, h));
  EXPECT_FLOAT_EQ(h.t, 1.0f);
  EXPECT_EQ(h.draw, 1);
  ASSERT_TRUE(bvh.closestHit({{2.0f, 0.5f, 0.3f}, {-1, 0, 0}}, h));
  EXPECT_FLOAT_EQ(h.t, 1.0f);
  EXPECT_EQ(h.draw, 0);
  // From inside the first box along +y: its top face from behind at t = 0.75.
  ASSERT_TRUE(bvh.closestHit({{0.5f, 0.25f, 0.5f}, {0, 1, 0}}, h));
  EXPECT_FLOAT_EQ(h.t, 0.75f);
  EXPECT_FALSE(h.front);
  // Culling back faces of cullBack triangles: from inside along +x the first box's wall is a
  // back face, so the ray reaches the second box's front face x = 3 at t = 2.5.
  for (BvhTriangle& t : tris) t.cullBack = true;
  const Bvh culled(tris);
  ref::RayQuery q;
  q.cullBackFaces = true;
  ASSERT_TRUE(culled.closestHit({{0.5f, 0.5f, 0.5f}, {1, 0, 0}}, h, q));
  EXPECT_FLOAT_EQ(h.t, 2.5f);
  EXPECT_EQ(h.draw, 1);
  // The accept filter: excluding draw 1 leaves nothing ahead along +x from x = 2.
  q.accept = [](const Hit& c) { return c.draw != 1; };
  EXPECT_FALSE(culled.closestHit({{2.0f, 0.5f, 0.5f}, {1, 0, 0}}, h, q));
  EXPECT_FALSE(culled.anyHit({{2.0f, 0.5f, 0.5f}, {1, 0, 0}}, q));
  // An axis-parallel ray whose origin lies exactly on the boxes' slab plane z = 1 (0 * inf in a
  // naive slab test): from x = 2 along +x it still enters the second box, on the edge z = 1 of
  // its face x = 3 (edges are inclusive), at t = 1.
  ASSERT_TRUE(bvh.closestHit({{2.0f, 0.5f, 1.0f}, {1, 0, 0}}, h));
  EXPECT_FLOAT_EQ(h.t, 1.0f);
  EXPECT_EQ(h.draw, 1);
}

// Brute force: the closest hit over every triangle, with the same ray/triangle test.
bool bruteClosest(const std::vector<BvhTriangle>& tris, const Ray& r, Hit& best) {
  bool found = false;
  Ray q = r;
  for (const BvhTriangle& t : tris) {
    Hit h;
    if (ref::intersectTriangle(q, t, h)) {
      best = h;
      best.triangle = t.triangle;
      best.draw = t.draw;
      q.tMax = h.t;
      found = true;
    }
  }
  return found;
}

void compareWithBruteForce(const std::vector<BvhTriangle>& tris, int rays, uint32_t seed) {
  const Bvh bvh(tris);
  ASSERT_FALSE(bvh.empty());
  const Aabb b = bvh.bounds();
  const glm::vec3 c = b.center(), e = b.max - b.min;
  const float radius = glm::length(e);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int hits = 0;
  for (int i = 0; i < rays; ++i) {
    // Half the rays from outside the bounds towards a point inside, half from inside.
    const glm::vec3 target = c + 0.5f * e * glm::vec3(u(rng), u(rng), u(rng));
    glm::vec3 origin;
    if (i % 2 == 0) {
      glm::vec3 d(u(rng), u(rng), u(rng));
      if (glm::length(d) < 1e-3f) d = glm::vec3(1, 0, 0);
      origin = c + 2.0f * radius * glm::normalize(d);
    } else {
      origin = c + 0.5f * e * glm::vec3(u(rng), u(rng), u(rng));
    }
    glm::vec3 dir = target - origin;
    if (glm::length(dir) < 1e-6f) continue;
    const Ray r{origin, glm::normalize(dir)};
    Hit a, w;
    const bool ha = bvh.closestHit(r, a);
    const bool hw = bruteClosest(tris, r, w);
    ASSERT_EQ(ha, hw) << "ray " << i;
    EXPECT_EQ(bvh.anyHit(r), hw) << "ray " << i;
    if (!ha) continue;
    ++hits;
    // The same test on the same triangle gives the same t; with two triangles at the same t
    // (a shared edge) either may win, so only t is compared exactly.
    EXPECT_EQ(a.t, w.t) << "ray " << i;
    if (a.triangle == w.triangle) {
      EXPECT_EQ(a.b1, w.b1);
      EXPECT_EQ(a.b2, w.b2);
    }
  }
  // The rays must actually exercise hits (most point into the mesh's bounds).
  EXPECT_GT(hits, rays / 10);
}

TEST(Bvh, MatchesBruteForceOnRandomTriangles) {
  // A soup of 3000 small random triangles (overlapping, every orientation).
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<BvhTriangle> tris;
  for (int i = 0; i < 3000; ++i) {
    const glm::vec3 p(u(rng) * 5.0f, u(rng) * 2.0f, u(rng) * 3.0f);
    tris.push_back(tri(p, p + 0.3f * glm::vec3(u(rng), u(rng), u(rng)),
                       p + 0.3f * glm::vec3(u(rng), u(rng), u(rng)), i));
  }
  compareWithBruteForce(tris, 2000, 5);
}

TEST(Bvh, MatchesBruteForceOnRealMesh) {
  MOIRE_REQUIRE_ASSET(path, "models/WaterBottle/glTF/WaterBottle.gltf");
  const Scene scene = loadGltf(path);
  const std::vector<DrawItem> items = flatten(scene);
  const std::vector<BvhTriangle> tris = ref::sceneTriangles(scene, items);
  ASSERT_GT(tris.size(), 1000u);
  compareWithBruteForce(tris, 1000, 9);
}

TEST(Bvh, SceneTrianglesAreInWorldSpace) {
  // A unit quad in z = 0, placed by a node translated by (10, 0, 0) and mirrored in x: the
  // triangles move with the node and carry the mirrored flag (winding reversed, so the hit from
  // +z is still the front).
  Scene s;
  const int mat = test::addMaterial(s, -1);
  test::addPrimitive(
      s, test::quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1}, mat),
      glm::translate(glm::mat4(1.0f), {10, 0, 0}) * glm::scale(glm::mat4(1.0f), {-1, 1, 1}));
  const std::vector<DrawItem> items = flatten(s);
  const Bvh bvh(ref::sceneTriangles(s, items));
  Hit h;
  ASSERT_TRUE(bvh.closestHit({{9.5f, 0.5f, 1.0f}, {0, 0, -1}}, h));
  EXPECT_FLOAT_EQ(h.t, 1.0f);
  EXPECT_TRUE(h.front);
  EXPECT_FALSE(bvh.closestHit({{0.5f, 0.5f, 1.0f}, {0, 0, -1}}, h));
}

TEST(RayScene, ShadeHitMatchesTheRasterizerShadingRule) {
  // A quad at z = 0 facing +z with a 2x2 texture, base colour factor (0.5, 1, 0.25, 1), light
  // along -z (n . l = 1), ambient 0.25, intensity 1: colour = factor x texel x (0.25 + 1).
  // Texel (1, 0) (top right in the image, uv (0.75, 0.25)) is UNORM (200, 100, 50).
  Scene s;
  SamplerDesc nearestClamp;
  nearestClamp.addressModeU = nearestClamp.addressModeV = AddressMode::ClampToEdge;
  const int tex = test::addTexture(
      s,
      test::makeImage(
          2, 2,
          [](int x, int y) -> glm::u8vec4 {
            return x == 1 && y == 0 ? glm::u8vec4{200, 100, 50, 255} : glm::u8vec4{10, 10, 10, 255};
          },
          "t"),
      nearestClamp, /*srgb=*/false);
  const int mat = test::addMaterial(s, tex, {0.5f, 1.0f, 0.25f, 1.0f});
  test::addPrimitive(s, test::quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1}, mat));
  RenderSettings rs;
  rs.light.direction = {0, 0, -1};
  rs.light.ambient = 0.25f;
  rs.light.intensity = 1.0f;
  const ref::RayScene scene(s, rs);
  // Find where uv (0.75, 0.25) lies on the quad: shoot at each candidate and read the surface.
  Hit h;
  bool found = false;
  for (float y : {0.25f, 0.75f}) {
    ASSERT_TRUE(scene.closestHit({{0.75f, y, 1.0f}, {0, 0, -1}}, h));
    const ref::SurfacePoint sp = scene.surface(h);
    EXPECT_NEAR(sp.position.x, 0.75f, 1e-6f);
    EXPECT_NEAR(sp.normal.z, 1.0f, 1e-6f);
    if (std::abs(sp.uv0.y - 0.25f) < 1e-5f && std::abs(sp.uv0.x - 0.75f) < 1e-5f) {
      found = true;
      const glm::vec4 c = scene.shadeHit(h);
      EXPECT_NEAR(c.r, 0.5f * 200.0f / 255.0f * 1.25f, 1e-5f);
      EXPECT_NEAR(c.g, 1.0f * 100.0f / 255.0f * 1.25f, 1e-5f);
      EXPECT_NEAR(c.b, 0.25f * 50.0f / 255.0f * 1.25f, 1e-5f);
      EXPECT_EQ(c.a, 1.0f);
    }
  }
  EXPECT_TRUE(found) << "no hit point had uv (0.75, 0.25)";
  // A single-sided quad is culled from behind: a ray from -z sees nothing.
  EXPECT_FALSE(scene.closestHit({{0.5f, 0.5f, -1.0f}, {0, 0, 1}}, h));
}

TEST(RayScene, TraceCompositesBlendAndSkipsMask) {
  // Three quads facing +z, untextured, unlit: z = 2 MASK with alpha 0.3 < cutoff 0.5 (passed
  // through), z = 1 BLEND red alpha 0.25, z = 0 OPAQUE blue. Seen from z = 5 going -z:
  // 0.25 red + 0.75 blue. Off the quads: the miss colour.
  Scene s;
  const int mask = test::addMaterial(s, -1, {0, 1, 0, 0.3f}, AlphaMode::Mask);
  const int blend = test::addMaterial(s, -1, {1, 0, 0, 0.25f}, AlphaMode::Blend);
  const int opaque = test::addMaterial(s, -1, {0, 0, 1, 1});
  for (int m : {mask, blend, opaque}) s.materials[static_cast<size_t>(m)].unlit = true;
  test::addPrimitive(s, test::quad({0, 0, 2}, {1, 0, 0}, {0, 1, 0}, {1, 1}, mask));
  test::addPrimitive(s, test::quad({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 1}, blend));
  test::addPrimitive(s, test::quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1}, opaque));
  const ref::RayScene scene(s, RenderSettings{});
  const auto miss = [](glm::vec3) { return glm::vec4(0, 1, 1, 1); };
  const glm::vec4 c = scene.trace({{0.5f, 0.5f, 5.0f}, {0, 0, -1}}, miss);
  EXPECT_NEAR(c.r, 0.25f, 1e-6f);
  EXPECT_NEAR(c.g, 0.0f, 1e-6f);
  EXPECT_NEAR(c.b, 0.75f, 1e-6f);
  const glm::vec4 m = scene.trace({{5.5f, 0.5f, 5.0f}, {0, 0, -1}}, miss);
  EXPECT_EQ(m, glm::vec4(0, 1, 1, 1));
}

}  // namespace
}  // namespace moire

namespace moire {
namespace {

TEST(RayReflection, TracesIntoTheSceneAndFallsBackToTheEnvironment) {
  // A mirror quad at z = 0 facing +z (reflective, part of the BVH like every draw) and an unlit
  // red quad at z = 2 above it. From the mirror's centre straight up: red at t = 2; tilted
  // past the red quad's edge (x = 1 at z = 2 needs slope > 0.5): the environment, here the
  // background colour (no map), times intensity 1.
  Scene s;
  const int mirror = test::addMaterial(s, -1, {1, 1, 1, 1});
  s.materials[static_cast<size_t>(mirror)].reflection.factor = 1.0f;
  const int red = test::addMaterial(s, -1, {1, 0, 0, 1}, AlphaMode::Opaque, true);
  s.materials[static_cast<size_t>(red)].unlit = true;
  test::addPrimitive(s, test::quad({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, {1, 1}, mirror));
  test::addPrimitive(s, test::quad({-1, -1, 2}, {2, 0, 0}, {0, 2, 0}, {1, 1}, red));
  RenderSettings rs;
  rs.background = {0.1f, 0.2f, 0.3f, 1.0f};
  rs.probe.reflection = ReflectionMethod::Raytrace;
  const ref::ReflectionSources src(s, rs);
  ASSERT_TRUE(src.raytrace());
  const ref::EnvironmentLookup env = ref::makeEnvironmentLookup(rs.environment, rs.background);
  const glm::vec3 up = src.trace({0, 0, 0}, {0, 0, 1}, {0, 0, 1}, env, 0.0f);
  EXPECT_NEAR(up.r, 1.0f, 1e-6f);
  EXPECT_NEAR(up.g, 0.0f, 1e-6f);
  const glm::vec3 out =
      src.trace({0, 0, 0}, {0, 0, 1}, glm::normalize(glm::vec3(0.7f, 0, 1)), env, 0.0f);
  EXPECT_NEAR(out.r, 0.1f, 1e-6f);
  EXPECT_NEAR(out.g, 0.2f, 1e-6f);
  EXPECT_NEAR(out.b, 0.3f, 1e-6f);
  // Lookup mode: no ray tracer is built.
  rs.probe.reflection = ReflectionMethod::Lookup;
  EXPECT_FALSE(ref::ReflectionSources(s, rs).raytrace());
}

// The whole CPU render with reflection = raytrace: an orthographic pixel camera looks down -z at a
// mirror turned 45 degrees about y (n = (1, 0, 1) / sqrt 2), so every view ray v = (0, 0, -1)
// leaves the mirror along r = v - 2 (n . v) n = (1, 0, 0) and meets an unlit red wall at x = 12
// (seen edge-on by the camera: invisible directly). Lookup instead reflects the environment, here
// the background colour.
TEST(RayReflection, CpuRenderTracesTheReflectedViewRay) {
  Scene s;
  test::addPixelCamera(s, 32, 32);
  const int mirror = test::addMaterial(s, -1, {0.2f, 0.2f, 0.2f, 1});
  s.materials[static_cast<size_t>(mirror)].reflection.factor = 1.0f;
  s.materials[static_cast<size_t>(mirror)].unlit = true;
  const int red = test::addMaterial(s, -1, {1, 0, 0, 1}, AlphaMode::Opaque, true);
  s.materials[static_cast<size_t>(red)].unlit = true;
  const float c = std::sqrt(0.5f) * 20.0f;
  test::addPrimitive(
      s, test::quad({-0.5f * c, -10, 0.5f * c}, {c, 0, -c}, {0, 20, 0}, {1, 1}, mirror));
  test::addPrimitive(s, test::quad({12, -16, -30}, {0, 0, 60}, {0, 32, 0}, {1, 1}, red));
  RenderSettings rs = test::settingsFor(32, 32, /*lit=*/false);
  rs.background = {0.1f, 0.2f, 0.3f, 1.0f};
  rs.probe.reflection = ReflectionMethod::Raytrace;
  auto cpu = makeCpuRenderer();
  const ImageF traced = cpu->render(s, rs);
  const glm::vec4 t = traced.at(16, 16);
  EXPECT_NEAR(t.r, 1.0f, 1e-6f);
  EXPECT_NEAR(t.g, 0.0f, 1e-6f);
  EXPECT_NEAR(t.b, 0.0f, 1e-6f);
  rs.probe.reflection = ReflectionMethod::Lookup;
  const glm::vec4 l = cpu->render(s, rs).at(16, 16);
  EXPECT_NEAR(l.r, 0.1f, 1e-6f);
  EXPECT_NEAR(l.g, 0.2f, 1e-6f);
  EXPECT_NEAR(l.b, 0.3f, 1e-6f);
  // Off the mirror: the background on both.
  EXPECT_NEAR(traced.at(1, 1).b, 0.3f, 1e-6f);
}

// The error study (ref/reflection_study): the probe cube map against the ray-traced reflection
// of the shipped room's mirror ball. The probe is exact for a point-sized ball and wrong by the
// parallax between the probe point and the reflection point otherwise, so the error over the
// ball's pixels must grow with the radius.
TEST(ReflectionStudy, ErrorGrowsWithTheBallRadius) {
  const SceneFile sf =
      loadSceneFile(test::sourceDir() + "/scenes/env_room.json",
                    // FSAA 2: the small ball's reflection is minified; without supersampling its
                    // aliasing, not the parallax, would dominate the smallest radius.
                    {"image.width=64", "image.height=48", "render.environment.probe_size=32",
                     "render.aa.method=fsaa", "render.aa.fsaa_factor=2"});
  const Scene scene = loadGltf(sf.gltfPath);
  const std::vector<ref::ReflectionErrorRow> rows =
      ref::reflectionErrorStudy(scene, sf.settings, {0.25f, 0.5f, 1.0f});
  ASSERT_EQ(rows.size(), 3u);
  for (const ref::ReflectionErrorRow& r : rows) {
    std::cout << "radius " << r.radius << ": " << r.pixels << " px, RMSE " << r.rmse << ", PSNR "
              << r.psnr << " dB\n";
    EXPECT_GT(r.pixels, 10) << "radius " << r.radius;
  }
  // The ball's image grows with its radius (the mask is the ray-traced primary visibility).
  EXPECT_LT(rows[0].pixels, rows[1].pixels);
  EXPECT_LT(rows[1].pixels, rows[2].pixels);
  EXPECT_LT(rows[0].rmse, rows[1].rmse);
  EXPECT_LT(rows[1].rmse, rows[2].rmse);
  // And not by a little: the parallax error of a ball 4x larger is at least twice the small one's
  // (measured at this size: see the log above; docs/techniques/reflection-probes.md has the full
  // table).
  EXPECT_GT(rows[2].rmse, 2.0 * rows[0].rmse);
}

// --supersample M renders at M times the size and box-filters down: FSAA 2 at 2x the size
// puts its samples where FSAA 4 puts them ((i + 1/2) / 4 of the pixel), so both the images and
// the truth's own error (FSAA 2 at 2x against 1x; FSAA 4 against FSAA 2) must agree, up to the
// order of the float averaging.
TEST(ReflectionStudy, SupersampleEqualsTheFsaaOfTheSameGrid) {
  auto rowsFor = [](int fsaa, int m) {
    const SceneFile sf =
        loadSceneFile(test::sourceDir() + "/scenes/env_room.json",
                      {"image.width=32", "image.height=24", "render.environment.probe_size=16",
                       "render.aa.method=fsaa", "render.aa.fsaa_factor=" + std::to_string(fsaa)});
    return ref::reflectionErrorStudy(loadGltf(sf.gltfPath), sf.settings, {0.5f}, "mirror_ball", m);
  };
  const auto a = rowsFor(2, 2), b = rowsFor(4, 1);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].pixels, b[0].pixels);
  EXPECT_NEAR(a[0].rmse, b[0].rmse, 1e-5);
  EXPECT_GT(a[0].truthRmse, 0.0);
  EXPECT_NEAR(a[0].truthRmse, b[0].truthRmse, 1e-5);
  float worst = 0.0f;
  for (size_t i = 0; i < a[0].raytraced.pixels.size(); ++i)
    worst = std::max(worst, std::abs(a[0].raytraced.pixels[i] - b[0].raytraced.pixels[i]));
  EXPECT_LT(worst, 1e-5f);
}

}  // namespace
}  // namespace moire

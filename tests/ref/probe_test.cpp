// Cube maps rendered from the scene (core/probe): the six captured faces must be in the Vulkan
// face order and orientation (the convention of ref::cubeCoord), and must not show the object
// they are made for. Expected colours come from the geometry: a marker placed on each wall at a
// known direction from the probe point must be what a cube lookup in that direction returns.
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "core/probe.hpp"
#include "parity/procedural.hpp"
#include "ref/cpu_renderer.hpp"
#include "ref/envmap.hpp"

namespace moire {
namespace {

constexpr float kHalf = 2.0f;  // the room is [-2, 2]^3

// A wall-parallel square of half size `h` centred at `c`, normal along `axis` (double-sided, so
// the winding does not matter).
Primitive square(int axis, glm::vec3 c, float h, int material) {
  glm::vec3 u(0.0f), v(0.0f);
  u[(axis + 1) % 3] = 2.0f * h;
  v[(axis + 2) % 3] = 2.0f * h;
  return test::quad(c - 0.5f * u - 0.5f * v, u, v, {1, 1}, material);
}

int flatMaterial(Scene& s, glm::vec3 rgb) {
  const int m = test::addMaterial(s, -1, glm::vec4(rgb, 1.0f), AlphaMode::Opaque, true);
  s.materials[static_cast<size_t>(m)].unlit = true;
  return m;
}

struct Room {
  Scene scene;
  std::vector<glm::vec3> markerDir, markerColor, wallColor;
};

// Six walls of distinct colours; on each a marker square off the wall's centre, at +0.9 along
// the next axis and +0.5 along the one after (asymmetric, so a mirrored or flipped face moves it);
// a reflective cube (one mesh, six squares) of half size 0.3 at the centre, white.
Room makeRoom() {
  Room r;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {1, -1}) {
      const int i = axis * 2 + (sign < 0 ? 1 : 0);
      const float fi = static_cast<float>(i);
      const glm::vec3 wall(0.15f + 0.12f * fi, 0.5f, 0.9f - 0.1f * fi);
      const glm::vec3 mark(0.95f, 0.1f * fi, 0.05f);
      glm::vec3 c(0.0f);
      c[axis] = kHalf * static_cast<float>(sign);
      test::addPrimitive(r.scene, square(axis, c, kHalf, flatMaterial(r.scene, wall)));
      glm::vec3 m = c;
      m[axis] -= 0.01f * static_cast<float>(sign);  // just in front of the wall
      m[(axis + 1) % 3] = 0.9f;
      m[(axis + 2) % 3] = 0.5f;
      test::addPrimitive(r.scene, square(axis, m, 0.25f, flatMaterial(r.scene, mark)));
      r.markerDir.push_back(glm::normalize(m));
      r.markerColor.push_back(mark);
      r.wallColor.push_back(wall);
    }
  const int mirror = flatMaterial(r.scene, {1, 1, 1});
  r.scene.materials[static_cast<size_t>(mirror)].reflection.factor = 1.0f;
  Primitive cube;
  cube.material = mirror;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {1, -1}) {
      glm::vec3 c(0.0f);
      c[axis] = 0.3f * static_cast<float>(sign);
      const Primitive q = square(axis, c, 0.3f, mirror);
      const uint32_t base = static_cast<uint32_t>(cube.vertices.size());
      cube.vertices.insert(cube.vertices.end(), q.vertices.begin(), q.vertices.end());
      for (uint32_t k : q.indices) cube.indices.push_back(base + k);
    }
  test::addPrimitive(r.scene, cube);
  return r;
}

void expectColor(const glm::vec4& got, glm::vec3 want, const std::string& what) {
  // Unlit flat colours, looked up inside a region of one colour at least 2 texels wide: the
  // bilinear lookup returns the colour itself up to float rounding.
  EXPECT_NEAR(got.r, want.r, 1e-5f) << what;
  EXPECT_NEAR(got.g, want.g, 1e-5f) << what;
  EXPECT_NEAR(got.b, want.b, 1e-5f) << what;
}

TEST(Probe, CapturedFacesFollowTheVulkanCubeConventionWithoutTheObject) {
  const Room room = makeRoom();
  RenderSettings s = test::settingsFor(64, 64, /*lit=*/false);
  s.probe.source = EnvSource::Probe;
  s.probe.size = 32;
  auto cpu = makeCpuRenderer();
  const RenderSettings r = resolveProbes(*cpu, room.scene, s);
  ASSERT_TRUE(r.probe.resolved);
  ASSERT_EQ(r.probe.captures.size(), 1u);
  const ProbeSettings::Capture& cap = r.probe.captures[0];
  ASSERT_EQ(cap.cube->faces.size(), 6u);
  ASSERT_EQ(cap.cube->faces[0].width, 32);
  // The default probe point: the object's world bounding-box centre.
  EXPECT_NEAR(glm::length(cap.point), 0.0f, 1e-6f);
  const int cubeDraw = static_cast<int>(flatten(room.scene).size()) - 1;
  EXPECT_EQ(r.probe.cubeFor(cubeDraw), cap.cube.get());
  EXPECT_EQ(r.probe.cubeFor(0), nullptr);
  const EnvMap& env = *cap.cube;
  for (size_t i = 0; i < room.markerDir.size(); ++i) {
    const int axis = static_cast<int>(i) / 2;
    // Seen from inside the white cube the capture would be white: the object is hidden.
    expectColor(ref::sampleEnv(env, room.markerDir[i]), room.markerColor[i],
                "marker " + std::to_string(i));
    // The face's s axis (Vulkan table: z for +-X, x for +-Y and +-Z) and t axis (y, z, y)
    // negated: plain wall. A face captured mirrored (s) or upside down (t) would show the
    // marker there instead.
    const int sAxis = axis == 0 ? 2 : 0, tAxis = axis == 1 ? 2 : 1;
    for (int flip : {sAxis, tAxis}) {
      glm::vec3 d = room.markerDir[i];
      d[flip] = -d[flip];
      expectColor(ref::sampleEnv(env, d), room.wallColor[i],
                  "marker " + std::to_string(i) + " flipped along axis " + std::to_string(flip));
    }
  }
}

TEST(Probe, GivenPointAndSettingsThatNeedNoCapture) {
  const Room room = makeRoom();
  RenderSettings s = test::settingsFor(32, 32, false);
  s.probe.size = 8;
  auto cpu = makeCpuRenderer();
  // source file: nothing captured.
  EXPECT_TRUE(resolveProbes(*cpu, room.scene, s).probe.captures.empty());
  // reflection raytrace: the probe is not used, nothing captured.
  s.probe.source = EnvSource::Probe;
  s.probe.reflection = ReflectionMethod::Raytrace;
  EXPECT_FALSE(probesWanted(s));
  EXPECT_TRUE(resolveProbes(*cpu, room.scene, s).probe.captures.empty());
  // A given point is used as is.
  s.probe.reflection = ReflectionMethod::Lookup;
  s.probe.point = glm::vec3(0.5f, -0.25f, 1.0f);
  const RenderSettings r = resolveProbes(*cpu, room.scene, s);
  ASSERT_EQ(r.probe.captures.size(), 1u);
  EXPECT_EQ(r.probe.captures[0].point, glm::vec3(0.5f, -0.25f, 1.0f));
}

}  // namespace
}  // namespace moire

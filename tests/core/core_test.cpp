// Core contracts: texture transform, projection conventions, scene flattening, draw order.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/camera.hpp"
#include "core/caps.hpp"
#include "core/error.hpp"
#include "core/image.hpp"
#include "core/scene.hpp"
#include "core/settings.hpp"

namespace moire {
namespace {

glm::vec2 apply(const TextureTransform& t, glm::vec2 uv) {
  return glm::vec2(t.matrix() * glm::vec3(uv, 1.0f));
}

TEST(CoreTextureTransform, MatchesTheExtensionsExample) {
  // KHR_texture_transform README, "Example JSON": offset [0, 1], rotation pi/2, scale 0.5 "utilizes
  // only the lower left quadrant of the source image, rotated clockwise 90 degrees". So the unit
  // square's corners land on the corners of u in [0, 0.5], v in [0.5, 1].
  TextureTransform t;
  t.offset = {0.0f, 1.0f};
  t.rotation = 1.57079632679f;
  t.scale = {0.5f, 0.5f};
  const glm::vec2 c00 = apply(t, {0, 0}), c10 = apply(t, {1, 0}), c01 = apply(t, {0, 1}),
                  c11 = apply(t, {1, 1});
  EXPECT_NEAR(c00.x, 0.0f, 1e-6f);
  EXPECT_NEAR(c00.y, 1.0f, 1e-6f);
  EXPECT_NEAR(c10.x, 0.0f, 1e-6f);
  EXPECT_NEAR(c10.y, 0.5f, 1e-6f);
  EXPECT_NEAR(c01.x, 0.5f, 1e-6f);
  EXPECT_NEAR(c01.y, 1.0f, 1e-6f);
  EXPECT_NEAR(c11.x, 0.5f, 1e-6f);
  EXPECT_NEAR(c11.y, 0.5f, 1e-6f);
}

TEST(CoreTextureTransform, IdentityByDefault) {
  const glm::vec2 uv = apply(TextureTransform{}, {0.3f, 0.7f});
  EXPECT_FLOAT_EQ(uv.x, 0.3f);
  EXPECT_FLOAT_EQ(uv.y, 0.7f);
}

glm::vec3 ndc(const glm::mat4& p, glm::vec3 v) {
  const glm::vec4 c = p * glm::vec4(v, 1.0f);
  return glm::vec3(c) / c.w;
}

TEST(CoreCamera, PerspectiveMapsNearToZeroFarToOneAndUpToTheTop) {
  const glm::mat4 p = perspectiveVk(glm::radians(90.0f), 2.0f, 0.5f, 10.0f);
  EXPECT_NEAR(ndc(p, {0, 0, -0.5f}).z, 0.0f, 1e-6f);
  EXPECT_NEAR(ndc(p, {0, 0, -10.0f}).z, 1.0f, 1e-6f);
  // tan(45 deg) = 1: a point at y = d on the frustum edge is at the top, y_ndc = -1 (Vulkan y
  // down).
  EXPECT_NEAR(ndc(p, {0, 3, -3}).y, -1.0f, 1e-6f);
  EXPECT_NEAR(ndc(p, {6, 0, -3}).x, 1.0f, 1e-6f);  // aspect 2
}

TEST(CoreCamera, InfinitePerspectiveApproachesOne) {
  const glm::mat4 p = perspectiveVk(1.0f, 1.0f, 0.1f, std::nullopt);
  EXPECT_NEAR(ndc(p, {0, 0, -0.1f}).z, 0.0f, 1e-6f);
  EXPECT_GT(ndc(p, {0, 0, -1e5f}).z, 0.999f);
  EXPECT_LT(ndc(p, {0, 0, -1e5f}).z, 1.0f);
}

TEST(CoreCamera, OrthographicMapsMagnitudesToTheEdges) {
  const glm::mat4 p = orthographicVk(4.0f, 2.0f, 1.0f, 11.0f);
  EXPECT_NEAR(ndc(p, {4, 2, -1}).x, 1.0f, 1e-6f);
  EXPECT_NEAR(ndc(p, {4, 2, -1}).y, -1.0f, 1e-6f);
  EXPECT_NEAR(ndc(p, {0, 0, -1}).z, 0.0f, 1e-6f);
  EXPECT_NEAR(ndc(p, {0, 0, -11}).z, 1.0f, 1e-6f);
}

Scene twoQuads() {
  Scene s;
  for (int i = 0; i < 3; ++i) {
    Material m;
    m.alphaMode = i == 0 ? AlphaMode::Opaque : AlphaMode::Blend;
    s.materials.push_back(m);
    Primitive p;
    for (glm::vec3 v : {glm::vec3(-1, -1, 0), glm::vec3(1, -1, 0), glm::vec3(0, 1, 0)}) {
      Vertex vx;
      vx.position = v;
      p.vertices.push_back(vx);
      p.bounds.extend(v);
    }
    p.indices = {0, 1, 2};
    p.material = i;
    s.meshes.push_back(Mesh{"m", {p}});
    Node n;
    n.mesh = i;
    // Blended quad 1 nearer the camera (z = -2) than blended quad 2 (z = -8).
    n.local = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0,
                                                        i == 1   ? -2.0f
                                                        : i == 2 ? -8.0f
                                                                 : -5.0f));
    s.nodes.push_back(n);
    s.roots.push_back(i);
  }
  return s;
}

TEST(CoreScene, DrawOrderPutsOpaqueFirstThenBlendBackToFront) {
  const Scene s = twoQuads();
  const auto items = flatten(s);
  ASSERT_EQ(items.size(), 3u);
  const auto order = drawOrder(s, items, glm::mat4(1.0f));  // camera at origin looking down -z
  EXPECT_EQ(order, (std::vector<int>{0, 2, 1}));
}

TEST(CoreScene, FlattenComposesTransformsAndFlagsMirroring) {
  Scene s = twoQuads();
  s.roots = {0};
  s.nodes[0].children = {1};
  s.nodes[0].local = glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1));
  const auto items = flatten(s);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_TRUE(items[0].mirrored);
  EXPECT_TRUE(items[1].mirrored);
  // Child translation (0,0,-2) under the parent's mirror in x stays at z = -2.
  EXPECT_NEAR(items[1].world[3].z, -2.0f, 1e-6f);
  EXPECT_NEAR(items[1].worldBounds.min.x, -1.0f, 1e-6f);
}

TEST(CoreCamera, FramingCameraSeesTheWholeScene) {
  const Scene s = twoQuads();
  RenderSettings rs;
  const ViewSetup v = resolveView(s, rs);
  EXPECT_STREQ(v.source, "framing");
  for (const DrawItem& it : flatten(s))
    for (int c = 0; c < 8; ++c) {
      const Aabb& b = it.worldBounds;
      const glm::vec3 p((c & 1) ? b.max.x : b.min.x, (c & 2) ? b.max.y : b.min.y,
                        (c & 4) ? b.max.z : b.min.z);
      const glm::vec3 n = ndc(v.proj * v.view, p);
      EXPECT_LE(std::abs(n.x), 1.0f);
      EXPECT_LE(std::abs(n.y), 1.0f);
      EXPECT_GE(n.z, 0.0f);
      EXPECT_LE(n.z, 1.0f);
    }
}

TEST(CoreCamera, MissingGltfCameraIndexIsAnInputError) {
  const Scene s = twoQuads();
  RenderSettings rs;
  rs.camera.index = 3;
  try {
    resolveView(s, rs);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "camera.index");
  }
}

TEST(CoreSettings, UnsupportedSampleCountListsSupportedOnes) {
  DeviceCaps caps;
  caps.name = "dev";
  caps.colorSampleCounts = {1, 2, 4, 8};
  caps.depthSampleCounts = {1, 4, 8};
  RenderSettings rs;
  rs.aa.samples = 2;
  try {
    validateAgainstDevice(rs, caps, "scene.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "render.aa.samples");
    EXPECT_NE(std::string(e.what()).find("1, 4, 8"), std::string::npos) << e.what();
  }
  rs.aa.samples = 8;
  EXPECT_NO_THROW(validateAgainstDevice(rs, caps, "scene.json"));
}

TEST(CoreImage, SrgbTransferFunctionMatchesTheStandard) {
  // IEC 61966-2-1 values: 0.5 encoded is 0.21404 linear; linear 0.0031308 is the knee.
  EXPECT_NEAR(srgbToLinear(0.5f), 0.214041f, 1e-5f);
  EXPECT_NEAR(linearToSrgb(0.214041f), 0.5f, 1e-5f);
  EXPECT_NEAR(linearToSrgb(0.0031308f), 0.0031308f * 12.92f, 1e-6f);
  EXPECT_EQ(linearToSrgb(-1.0f), 0.0f);
  EXPECT_EQ(linearToSrgb(2.0f), 1.0f);
}

}  // namespace
}  // namespace moire

// Untextured rendering of hand-built scenes: coverage at the quad's pixel edges (top-left rule,
// pixel centres), depth order, blending, culling and facing, MASK, lighting.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test_util.hpp"

namespace moire::gputest {
namespace {

using GpuRender = GpuFixture;

const glm::vec4 kBg{0.1f, 0.2f, 0.3f, 1.0f};

TEST_F(GpuRender, QuadHasBaseColourInsideAndBackgroundOutside) {
  Scene s = orthoScene();
  s.materials.push_back(flat({0.2f, 0.5f, 0.8f, 0.3f}));
  addPrimitive(s, quad(16, 12, 48, 36, 0, 0));
  const ImageF img = render(s, settings());
  // OPAQUE writes alpha 1 whatever the base alpha.
  const glm::vec4 c{0.2f, 0.5f, 0.8f, 1.0f};
  EXPECT_PIXEL(img, 32, 24, c, 1e-6f);
  // Pixel centres at +0.5: columns 16..47 and rows 12..35 are inside, their neighbours outside.
  EXPECT_PIXEL(img, 16, 24, c, 1e-6f);
  EXPECT_PIXEL(img, 47, 24, c, 1e-6f);
  EXPECT_PIXEL(img, 32, 12, c, 1e-6f);
  EXPECT_PIXEL(img, 32, 35, c, 1e-6f);
  EXPECT_PIXEL(img, 15, 24, kBg, 1e-6f);
  EXPECT_PIXEL(img, 48, 24, kBg, 1e-6f);
  EXPECT_PIXEL(img, 32, 11, kBg, 1e-6f);
  EXPECT_PIXEL(img, 32, 36, kBg, 1e-6f);
  EXPECT_PIXEL(img, 0, 0, kBg, 1e-6f);
  EXPECT_PIXEL(img, kW - 1, kH - 1, kBg, 1e-6f);
  int inside = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (near(img.at(x, y), c, 1e-6f)) ++inside;
  EXPECT_EQ(inside, 32 * 24);
}

TEST_F(GpuRender, EmptySceneIsTheBackground) {
  const ImageF img = render(orthoScene(), settings());
  for (int y = 0; y < kH; y += 7)
    for (int x = 0; x < kW; x += 5) EXPECT_PIXEL(img, x, y, kBg, 0.0f);
}

TEST_F(GpuRender, NearerQuadWinsInEitherDrawOrder) {
  for (bool nearFirst : {true, false}) {
    Scene s = orthoScene();
    s.materials.push_back(flat({1, 0, 0, 1}));
    s.materials.push_back(flat({0, 1, 0, 1}));
    const Primitive far = quad(8, 8, 40, 40, 0.0f, 0);
    const Primitive nearQ = quad(24, 4, 56, 30, 2.0f, 1);
    if (nearFirst) {
      addPrimitive(s, nearQ);
      addPrimitive(s, far);
    } else {
      addPrimitive(s, far);
      addPrimitive(s, nearQ);
    }
    const ImageF img = render(s, settings());
    SCOPED_TRACE(nearFirst ? "near quad drawn first" : "far quad drawn first");
    EXPECT_PIXEL(img, 30, 20, glm::vec4(0, 1, 0, 1), 0.0f);  // overlap: the near (green) one
    EXPECT_PIXEL(img, 10, 35, glm::vec4(1, 0, 0, 1), 0.0f);  // far only
    EXPECT_PIXEL(img, 50, 6, glm::vec4(0, 1, 0, 1), 0.0f);   // near only
    EXPECT_PIXEL(img, 50, 40, kBg, 0.0f);
  }
}

TEST_F(GpuRender, BlendQuadOverColour) {
  Scene s = orthoScene();
  s.materials.push_back(flat({0.2f, 0.4f, 0.6f, 1.0f}));
  s.materials.push_back(flat({1.0f, 0.5f, 0.0f, 0.25f}, AlphaMode::Blend));
  addPrimitive(s, quad(0, 0, 32, 48, 0.0f, 0));
  addPrimitive(s, quad(16, 8, 48, 40, 1.0f, 1));
  RenderSettings r = settings();
  r.background = {0.0f, 0.0f, 1.0f, 0.5f};
  const ImageF img = render(s, r);
  const float a = 0.25f;
  // colour = src * a + dst * (1 - a); alpha = a + dst.a * (1 - a)
  EXPECT_PIXEL(img, 20, 20,
               glm::vec4(1.0f * a + 0.2f * (1 - a), 0.5f * a + 0.4f * (1 - a), 0.6f * (1 - a),
                         a + 1.0f * (1 - a)),
               1e-4f);
  EXPECT_PIXEL(img, 40, 20, glm::vec4(1.0f * a, 0.5f * a, 1.0f * (1 - a), a + 0.5f * (1 - a)),
               1e-4f);
  EXPECT_PIXEL(img, 5, 5, glm::vec4(0.2f, 0.4f, 0.6f, 1.0f), 1e-6f);
}

TEST_F(GpuRender, BlendDoesNotWriteDepth) {
  // Red and green blended quads over an opaque black one. Green is tilted: its bounds' centre
  // (z = 1.5) is nearer than red's (z = 1), so the contract's back-to-front order draws it last,
  // but at the test pixel green lies behind red (z = 0.6875). Had red written depth, green would
  // fail the depth test there.
  Scene s = orthoScene();
  s.materials.push_back(flat({0, 0, 0, 1}));
  s.materials.push_back(flat({1, 0, 0, 0.5f}, AlphaMode::Blend));
  s.materials.push_back(flat({0, 1, 0, 0.5f}, AlphaMode::Blend));
  addPrimitive(s, quad(0, 0, 64, 48, 0.0f, 0));
  addPrimitive(s, quad(8, 8, 56, 40, 1.0f, 1));
  Primitive tilted = quad(8, 8, 56, 40, 0.0f, 2);
  for (Vertex& v : tilted.vertices) v.position.z = v.position.x < 0 ? 0.5f : 2.5f;
  tilted.bounds = Aabb{};
  for (const Vertex& v : tilted.vertices) tilted.bounds.extend(v.position);
  addPrimitive(s, tilted);
  const ImageF img = render(s, settings());
  // red over black: (0.5, 0, 0); green over that: (0.25, 0.5, 0)
  EXPECT_PIXEL(img, 12, 20, glm::vec4(0.25f, 0.5f, 0.0f, 1.0f), 1e-4f);
}

TEST_F(GpuRender, MaskDiscardsBelowCutoff) {
  Scene s = orthoScene();
  Material below = flat({0.9f, 0.1f, 0.1f, 0.3f}, AlphaMode::Mask);
  Material above = flat({0.1f, 0.9f, 0.1f, 0.7f}, AlphaMode::Mask);
  below.alphaCutoff = above.alphaCutoff = 0.5f;
  s.materials = {below, above};
  addPrimitive(s, quad(0, 0, 32, 48, 0.0f, 0));
  addPrimitive(s, quad(32, 0, 64, 48, 0.0f, 1));
  const ImageF img = render(s, settings());
  EXPECT_PIXEL(img, 10, 10, kBg, 0.0f);
  EXPECT_PIXEL(img, 50, 10, glm::vec4(0.1f, 0.9f, 0.1f, 1.0f), 1e-6f);
}

TEST_F(GpuRender, BackFacesAreCulledUnlessDoubleSided) {
  Scene s = orthoScene();
  Material single = flat({1, 1, 1, 1});
  Material twoSided = flat({1, 1, 1, 1});
  twoSided.doubleSided = true;
  s.materials = {single, twoSided};
  // Clockwise as seen by the camera: back faces. Their normals point away from the camera.
  addPrimitive(s, quad(0, 0, 32, 48, 0.0f, 0, true, {0, 0, -1}));
  addPrimitive(s, quad(32, 0, 64, 48, 0.0f, 1, true, {0, 0, -1}));
  RenderSettings r = settings();
  r.light.enabled = true;
  r.light.direction = {0, 0, -1};  // travels away from the camera: l = (0, 0, 1)
  r.light.color = {1, 1, 1};
  r.light.intensity = 0.5f;
  r.light.ambient = 0.25f;
  const ImageF img = render(s, r);
  EXPECT_PIXEL(img, 10, 10, kBg, 0.0f);
  // The back face of a double-sided material uses the negated normal (0, 0, 1): n.l = 1.
  const float lit = 0.25f + 0.5f * 1.0f;
  EXPECT_PIXEL(img, 50, 10, glm::vec4(lit, lit, lit, 1), 1e-5f);
}

TEST_F(GpuRender, MirroredNodeKeepsItsFrontFace) {
  Scene s = orthoScene();
  s.materials.push_back(flat({0.3f, 0.6f, 0.9f, 1}));
  // x -> -x reverses the winding on screen; the item is mirrored, so its front face is CLOCKWISE.
  // The quad spans pixels 8..24 in object space, 40..56 once mirrored.
  addPrimitive(s, quad(8, 10, 24, 30, 0.0f, 0), glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1)));
  const ImageF img = render(s, settings());
  EXPECT_PIXEL(img, 48, 20, glm::vec4(0.3f, 0.6f, 0.9f, 1), 1e-6f);
  EXPECT_PIXEL(img, 16, 20, kBg, 0.0f);
}

TEST_F(GpuRender, LambertWithLightAtAnAngle) {
  Scene s = orthoScene();
  s.materials.push_back(flat({0.8f, 0.6f, 0.4f, 1}));
  Material unlit = flat({0.8f, 0.6f, 0.4f, 1});
  unlit.unlit = true;
  s.materials.push_back(unlit);
  addPrimitive(s, quad(0, 0, 32, 48, 0.0f, 0));
  addPrimitive(s, quad(32, 0, 64, 48, 0.0f, 1));
  RenderSettings r = settings();
  r.light.enabled = true;
  // 60 degrees from the normal (0, 0, 1): n.l = cos 60 = 0.5.
  r.light.direction = {-std::sin(glm::radians(60.0f)), 0.0f, -std::cos(glm::radians(60.0f))};
  r.light.direction *= 3.0f;  // not normalized on purpose
  r.light.color = {1.0f, 0.5f, 0.25f};
  r.light.intensity = 2.0f;
  r.light.ambient = 0.1f;
  const ImageF img = render(s, r);
  const glm::vec3 k = 0.1f + 2.0f * glm::vec3(1.0f, 0.5f, 0.25f) * 0.5f;
  EXPECT_PIXEL(img, 10, 10, glm::vec4(0.8f * k.r, 0.6f * k.g, 0.4f * k.b, 1), 1e-5f);
  EXPECT_PIXEL(img, 50, 10, glm::vec4(0.8f, 0.6f, 0.4f, 1), 1e-6f);  // unlit: no Lambert
}

TEST_F(GpuRender, VertexColourMultipliesTheFactor) {
  Scene s = orthoScene();
  s.materials.push_back(flat({0.5f, 1.0f, 1.0f, 1}));
  Primitive p = quad(0, 0, 64, 48, 0.0f, 0);
  for (Vertex& v : p.vertices) v.color = {1.0f, 0.25f, 0.5f, 1.0f};
  addPrimitive(s, p);
  const ImageF img = render(s, settings());
  EXPECT_PIXEL(img, 31, 23, glm::vec4(0.5f, 0.25f, 0.5f, 1), 1e-6f);
}

TEST_F(GpuRender, RendersAgainAtAnotherSize) {
  Scene s = orthoScene();
  s.materials.push_back(flat({0.2f, 0.5f, 0.8f, 1}));
  addPrimitive(s, quad(16, 12, 48, 36, 0, 0));
  const ImageF a = render(s, settings());
  RenderSettings big = settings();
  big.width = 2 * kW;
  big.height = 2 * kH;  // same aspect; the ortho camera keeps its extents: 2 px per unit
  const ImageF b = render(s, big);
  EXPECT_PIXEL(b, 64, 48, glm::vec4(0.2f, 0.5f, 0.8f, 1), 1e-6f);
  EXPECT_PIXEL(b, 31, 48, kBg, 0.0f);
  EXPECT_PIXEL(b, 32, 48, glm::vec4(0.2f, 0.5f, 0.8f, 1), 1e-6f);
  const ImageF c = render(s, settings());
  EXPECT_EQ(a.pixels, c.pixels);
}

}  // namespace
}  // namespace moire::gputest

// The CPU reference renderer end to end on small hand-built scenes whose expected images follow
// from the rendering contract (docs/RENDERING.md) by hand: coverage of axis-aligned quads under an
// orthographic camera that maps one world unit to one pixel, depth test, blending, alpha mask,
// Lambert, culling, MSAA resolve, near-plane clipping, perspective-correct interpolation,
// texture LOD from quad derivatives, and thread-count determinism.
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "core/error.hpp"
#include "ref/cpu_renderer.hpp"

namespace moire {
namespace {

constexpr int kW = 32, kH = 32;

// An orthographic camera at z = 10 looking down -z with xmag = W/2, ymag = H/2: world (x, y) lands
// on framebuffer (x + W/2, H/2 - y).
Scene orthoScene(int w = kW, int h = kH) {
  Scene s;
  s.sourcePath = "test";
  Camera cam;
  cam.type = Camera::Type::Orthographic;
  cam.xmag = static_cast<float>(w) / 2.0f;
  cam.ymag = static_cast<float>(h) / 2.0f;
  cam.znear = 1.0f;
  cam.zfar = 100.0f;
  s.cameras.push_back(cam);
  Node n;
  n.camera = 0;
  n.local = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 10));
  s.nodes.push_back(n);
  s.roots.push_back(0);
  return s;
}

int addMaterial(Scene& s, glm::vec4 color, AlphaMode mode = AlphaMode::Opaque, bool unlit = true) {
  Material m;
  m.name = "m" + std::to_string(s.materials.size());
  m.baseColorFactor = color;
  m.alphaMode = mode;
  m.unlit = unlit;
  s.materials.push_back(m);
  return static_cast<int>(s.materials.size()) - 1;
}

// A quad facing +z (counter-clockwise seen from the camera), uv (0, 0) at its top-left corner.
// Returns the node index.
int addQuad(Scene& s, glm::vec2 lo, glm::vec2 hi, float z, int material, bool reverse = false,
            glm::mat4 local = glm::mat4(1.0f)) {
  Primitive p;
  p.material = material;
  const glm::vec3 pos[4] = {{lo.x, lo.y, z}, {hi.x, lo.y, z}, {hi.x, hi.y, z}, {lo.x, hi.y, z}};
  const glm::vec2 uv[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  for (int i = 0; i < 4; ++i) {
    Vertex v;
    v.position = pos[i];
    v.normal = {0, 0, 1};
    v.uv0 = uv[i];
    p.vertices.push_back(v);
    p.bounds.extend(pos[i]);
  }
  p.indices =
      reverse ? std::vector<uint32_t>{0, 2, 1, 0, 3, 2} : std::vector<uint32_t>{0, 1, 2, 0, 2, 3};
  Mesh m;
  m.primitives.push_back(p);
  s.meshes.push_back(m);
  Node n;
  n.mesh = static_cast<int>(s.meshes.size()) - 1;
  n.local = local;
  s.nodes.push_back(n);
  s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
  return static_cast<int>(s.nodes.size()) - 1;
}

RenderSettings settings(int w = kW, int h = kH, glm::vec4 bg = {0, 0, 0, 1}) {
  RenderSettings r;
  r.width = w;
  r.height = h;
  r.background = bg;
  return r;
}

void expectPixel(const ImageF& img, int x, int y, glm::vec4 v, float tol = 1e-6f) {
  const glm::vec4 p = img.at(x, y);
  for (int c = 0; c < 4; ++c)
    EXPECT_NEAR(p[c], v[c], tol) << "pixel " << x << "," << y << " channel " << c;
}

TEST(RefRenderer, CapsDescribeTheReference) {
  auto r = makeCpuRenderer();
  EXPECT_EQ(r->name(), "cpu");
  const DeviceCaps& c = r->caps();
  EXPECT_EQ(c.name, "moire CPU reference");
  EXPECT_EQ(c.deviceType, "cpu");
  EXPECT_EQ(c.colorSampleCounts, (std::vector<int>{1, 2, 4, 8, 16}));
  EXPECT_EQ(c.depthSampleCounts, (std::vector<int>{1, 2, 4, 8, 16}));
  EXPECT_FALSE(c.samplerAnisotropy);
  EXPECT_EQ(c.subPixelPrecisionBits, 8);
  EXPECT_EQ(c.subTexelPrecisionBits, 8);
  EXPECT_EQ(c.mipmapPrecisionBits, 4);
  EXPECT_EQ(c.maxImageDimension2D, 16384u);
}

TEST(RefRenderer, UnsupportedSettingsAreInputErrors) {
  Scene s = orthoScene();
  RenderSettings r = settings();
  r.aa.samples = 3;
  EXPECT_THROW(makeCpuRenderer()->render(s, r), InputError);
  r = settings();
  r.width = 20000;
  EXPECT_THROW(makeCpuRenderer()->render(s, r), InputError);
}

TEST(RefRenderer, EmptySceneIsTheBackground) {
  const glm::vec4 bg(0.1f, 0.2f, 0.3f, 0.4f);
  const ImageF img = makeCpuRenderer()->render(orthoScene(), settings(kW, kH, bg));
  ASSERT_EQ(img.width, kW);
  ASSERT_EQ(img.height, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) expectPixel(img, x, y, bg, 0.0f);
}

// Quad x in [-8, 8], y in [-4, 4] -> framebuffer x in [8, 24], y in [12, 20]: pixels 8..23 x
// 12..19 (no pixel centre lies on an edge).
TEST(RefRenderer, OrthoQuadCoversExactlyItsPixels) {
  Scene s = orthoScene();
  const glm::vec4 c(0.2f, 0.5f, 0.8f, 1.0f);
  addQuad(s, {-8, -4}, {8, 4}, 0, addMaterial(s, c));
  const ImageF img = makeCpuRenderer()->render(s, settings());
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool in = x >= 8 && x <= 23 && y >= 12 && y <= 19;
      expectPixel(img, x, y, in ? c : glm::vec4(0, 0, 0, 1), 0.0f);
    }
}

TEST(RefRenderer, DepthTestLessKeepsTheNearerSurface) {
  Scene s = orthoScene();
  const glm::vec4 red(1, 0, 0, 1), green(0, 1, 0, 1), blue(0, 0, 1, 1);
  addQuad(s, {-8, -8}, {0, 8}, 1.0f, addMaterial(s, red));       // near, drawn first
  addQuad(s, {-4, -8}, {8, 8}, -1.0f, addMaterial(s, green));    // far: hidden where they overlap
  addQuad(s, {-16, -16}, {-6, 16}, 1.0f, addMaterial(s, blue));  // equal depth: LESS fails
  const ImageF img = makeCpuRenderer()->render(s, settings());
  expectPixel(img, 13, 16, red, 0.0f);    // x = -3: both red and green; red is nearer
  expectPixel(img, 20, 16, green, 0.0f);  // x = 4: only green
  expectPixel(img, 9, 16, red, 0.0f);     // x = -7: red and blue at equal depth, red first
  expectPixel(img, 4, 16, blue, 0.0f);    // x = -12: only blue
}

TEST(RefRenderer, BlendUsesSourceAlphaOver) {
  Scene s = orthoScene();
  addQuad(s, {-8, -8}, {8, 8}, 0, addMaterial(s, {1, 0, 0, 0.25f}, AlphaMode::Blend));
  const ImageF img = makeCpuRenderer()->render(s, settings(kW, kH, {0.2f, 0.4f, 0.6f, 1.0f}));
  // rgb = src * 0.25 + dst * 0.75 = (0.25 + 0.15, 0.3, 0.45); a = 0.25 + 1 * 0.75 = 1. Every
  // pixel of the quad (8..23 squared) is blended exactly once, also along the shared diagonal
  // x + y = 31, whose pixel centres lie exactly on the edge (the top-left rule gives them to one
  // of the two triangles; covering them twice would darken them).
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool in = x >= 8 && x <= 23 && y >= 8 && y <= 23;
      expectPixel(img, x, y,
                  in ? glm::vec4(0.4f, 0.3f, 0.45f, 1.0f) : glm::vec4(0.2f, 0.4f, 0.6f, 1.0f),
                  in ? 1e-6f : 0.0f);
    }
}

TEST(RefRenderer, BlendedSurfacesCompositeBackToFront) {
  // drawOrder sorts blended items back to front: the green quad (z = 1) before the blue (z = 2).
  Scene s = orthoScene();
  addQuad(s, {-8, -8}, {8, 8}, 2.0f, addMaterial(s, {0, 0, 1, 0.5f}, AlphaMode::Blend));
  addQuad(s, {-8, -8}, {8, 8}, 1.0f, addMaterial(s, {0, 1, 0, 0.5f}, AlphaMode::Blend));
  const ImageF img = makeCpuRenderer()->render(s, settings(kW, kH, {1, 0, 0, 1}));
  // bg red; green over it: (0.5, 0.5, 0); blue over that: (0.25, 0.25, 0.5).
  expectPixel(img, 16, 16, {0.25f, 0.25f, 0.5f, 1.0f});
}

TEST(RefRenderer, BlendedSurfacesDoNotWriteDepth) {
  // A tilted blended quad A from z = -3 (left) to z = +1 (right) has its bounds' centre at z = -1,
  // behind the blended quad B at z = 0, so A is drawn first; right of x = 4 A is nearer than B.
  // B must still blend over A there: blending writes no depth. (With depth writes B would fail
  // the test and the pixel would stay A over the background.)
  Scene s = orthoScene();
  const int ma = addMaterial(s, {0, 1, 0, 0.5f}, AlphaMode::Blend);
  Primitive p;
  p.material = ma;
  for (glm::vec3 pos :
       {glm::vec3(-8, -8, -3), glm::vec3(8, -8, 1), glm::vec3(8, 8, 1), glm::vec3(-8, 8, -3)}) {
    Vertex v;
    v.position = pos;
    p.vertices.push_back(v);
    p.bounds.extend(pos);
  }
  p.indices = {0, 1, 2, 0, 2, 3};
  s.meshes.push_back({"tilted", {p}});
  Node n;
  n.mesh = static_cast<int>(s.meshes.size()) - 1;
  s.nodes.push_back(n);
  s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
  addQuad(s, {-8, -8}, {8, 8}, 0.0f, addMaterial(s, {0, 0, 1, 0.5f}, AlphaMode::Blend));
  const ImageF img = makeCpuRenderer()->render(s, settings(kW, kH, {1, 0, 0, 1}));
  // Pixel 22 is world x = 6.5, where A is at z = 0.625 > 0. Red, then green, then blue.
  expectPixel(img, 22, 16, {0.25f, 0.25f, 0.5f, 1.0f});
  expectPixel(img, 10, 16, {0.25f, 0.25f, 0.5f, 1.0f});  // x = -5.5: A behind B anyway
}

TEST(RefRenderer, MaskDiscardsBelowTheCutoff) {
  Scene s = orthoScene();
  addQuad(s, {-8, -8}, {0, 8}, 0, addMaterial(s, {1, 1, 0, 0.3f}, AlphaMode::Mask));
  addQuad(s, {0, -8}, {8, 8}, 0, addMaterial(s, {0, 1, 1, 0.7f}, AlphaMode::Mask));
  const ImageF img = makeCpuRenderer()->render(s, settings());
  expectPixel(img, 12, 16, {0, 0, 0, 1}, 0.0f);  // 0.3 < 0.5: discarded
  expectPixel(img, 20, 16, {0, 1, 1, 1}, 0.0f);  // kept, alpha written as 1
}

TEST(RefRenderer, LambertTerm) {
  Scene s = orthoScene();
  addQuad(s, {-8, -8}, {8, 8}, 0, addMaterial(s, {0.4f, 0.4f, 0.4f, 1}, AlphaMode::Opaque, false));
  RenderSettings r = settings();
  r.light.direction = {0, 0, -1};  // travels towards -z: l = (0, 0, 1), n.l = 1
  r.light.color = {1.0f, 0.5f, 0.25f};
  r.light.intensity = 2.0f;
  r.light.ambient = 0.25f;
  // rgb = 0.4 * (0.25 + 2 * (1, 0.5, 0.25)) = (0.9, 0.5, 0.3).
  expectPixel(makeCpuRenderer()->render(s, r), 16, 16, {0.9f, 0.5f, 0.3f, 1.0f}, 1e-6f);
  r.light.direction = {1, 0, 0};  // grazing: ambient only
  expectPixel(makeCpuRenderer()->render(s, r), 16, 16, {0.1f, 0.1f, 0.1f, 1.0f}, 1e-6f);
  r.light.enabled = false;
  expectPixel(makeCpuRenderer()->render(s, r), 16, 16, {0.4f, 0.4f, 0.4f, 1.0f}, 0.0f);
}

TEST(RefRenderer, BackFacesAreCulledUnlessDoubleSided) {
  RenderSettings r = settings();
  r.light.direction = {0, 0, -1};
  r.light.ambient = 0.25f;
  {
    Scene s = orthoScene();
    addQuad(s, {-8, -8}, {8, 8}, 0, addMaterial(s, {1, 1, 1, 1}, AlphaMode::Opaque, false), true);
    expectPixel(makeCpuRenderer()->render(s, r), 16, 16, {0, 0, 0, 1}, 0.0f);
  }
  {
    // Double-sided: drawn, and the normal is flipped for the back face: n.l = -1 -> ambient.
    Scene s = orthoScene();
    const int m = addMaterial(s, {1, 1, 1, 1}, AlphaMode::Opaque, false);
    s.materials[static_cast<size_t>(m)].doubleSided = true;
    addQuad(s, {-8, -8}, {8, 8}, 0, m, true);
    expectPixel(makeCpuRenderer()->render(s, r), 16, 16, {0.25f, 0.25f, 0.25f, 1}, 1e-6f);
  }
  {
    // Mirrored node (scale x by -1): its counter-clockwise quad appears clockwise but is a front
    // face (glTF 3.7.4), so it is drawn; the normal matrix keeps n = (0, 0, 1): fully lit.
    Scene s = orthoScene();
    addQuad(s, {-8, -8}, {8, 8}, 0, addMaterial(s, {1, 1, 1, 1}, AlphaMode::Opaque, false), false,
            glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1)));
    expectPixel(makeCpuRenderer()->render(s, r), 16, 16, {1.25f, 1.25f, 1.25f, 1}, 1e-6f);
  }
}

// A quad x in [-8, 0.5] ends at framebuffer x = 16.5, inside pixel 16. The standard positions
// with x offset < 0.5 are 1 of 2, 2 of 4, 4 of 8 and 8 of 16 (the 16x position (0.5, 0.0625) lies
// on the edge, a right edge, so it is out), so pixel 16 resolves to half white, half black.
TEST(RefRenderer, MsaaResolveAveragesTheCoveredSamples) {
  for (int n : {2, 4, 8, 16}) {
    Scene s = orthoScene();
    addQuad(s, {-8, -8}, {0.5f, 8}, 0, addMaterial(s, {1, 1, 1, 1}));
    RenderSettings r = settings(kW, kH, {0, 0, 0, 0});
    r.aa.samples = n;
    const ImageF img = makeCpuRenderer()->render(s, r);
    expectPixel(img, 16, 12, {0.5f, 0.5f, 0.5f, 0.5f}, 1e-6f);
    expectPixel(img, 12, 12, {1, 1, 1, 1}, 1e-6f);
    expectPixel(img, 8, 12, {1, 1, 1, 1}, 1e-6f);  // the left edge x = 8 owns its samples
    expectPixel(img, 17, 12, {0, 0, 0, 0}, 0.0f);
    expectPixel(img, 7, 12, {0, 0, 0, 0}, 0.0f);
  }
}

// Camera at the origin looking down -z (fov 45 degrees, 64x64), a floor y = -1 from z = +5
// (behind the camera) to z = -20. The part behind the near plane is clipped away and the rest
// must render. A floor point at distance d projects to framebuffer y = 32 + 32 / (d tan 22.5);
// the far edge (d = 20) lands at y = 35.86: rows 0..35 stay background, rows 36..63 are floor
// across the whole width (at d = 20 the view is 8.3 wide each side, the floor 50).
TEST(RefRenderer, GeometryCrossingTheNearPlaneRenders) {
  Scene s;
  s.sourcePath = "near";
  const int m = addMaterial(s, {1, 0, 0, 1});
  Primitive p;
  p.material = m;
  for (glm::vec3 pos : {glm::vec3(-50, -1, 5), glm::vec3(50, -1, 5), glm::vec3(50, -1, -20),
                        glm::vec3(-50, -1, -20)}) {
    Vertex v;
    v.position = pos;
    v.normal = {0, 1, 0};
    p.vertices.push_back(v);
    p.bounds.extend(pos);
  }
  p.indices = {0, 1, 2, 0, 2, 3};  // counter-clockwise seen from above: a front face
  s.meshes.push_back({"floor", {p}});
  Node n;
  n.mesh = 0;
  s.nodes.push_back(n);
  s.roots.push_back(0);
  RenderSettings r = settings(64, 64);
  r.camera.position = glm::vec3(0, 0, 0);
  r.camera.target = glm::vec3(0, 0, -1);
  r.camera.fovDegrees = 45.0f;
  r.camera.znear = 0.5f;
  r.camera.zfar = 100.0f;
  const ImageF img = makeCpuRenderer()->render(s, r);
  for (float v : img.pixels) ASSERT_FALSE(std::isnan(v));
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      expectPixel(img, x, y, y <= 35 ? glm::vec4(0, 0, 0, 1) : glm::vec4(1, 0, 0, 1), 0.0f);
}

// Perspective-correct interpolation: the same camera with fov 90 degrees (tan 45 = 1), a floor
// y = -1 from z = -1 to z = -9 whose vertex colour red runs 0 -> 1 with distance, r = (d - 1) / 8.
// The pixel centre y_f = y + 0.5 sees the floor at d = 32 / (y_f - 32), so its red is
// (32 / (y_f - 32) - 1) / 8 (screen-space linear interpolation would give a straight line in y).
TEST(RefRenderer, AttributesArePerspectiveCorrect) {
  Scene s;
  s.sourcePath = "floor";
  const int m = addMaterial(s, {1, 1, 1, 1});
  Primitive p;
  p.material = m;
  const glm::vec3 pos[4] = {{-20, -1, -1}, {20, -1, -1}, {20, -1, -9}, {-20, -1, -9}};
  for (int i = 0; i < 4; ++i) {
    Vertex v;
    v.position = pos[i];
    v.normal = {0, 1, 0};
    v.color = glm::vec4(i < 2 ? 0.0f : 1.0f, 0, 0, 1);
    p.vertices.push_back(v);
    p.bounds.extend(pos[i]);
  }
  p.indices = {0, 1, 2, 0, 2, 3};
  s.meshes.push_back({"floor", {p}});
  Node n;
  n.mesh = 0;
  s.nodes.push_back(n);
  s.roots.push_back(0);
  RenderSettings r = settings(64, 64);
  r.camera.position = glm::vec3(0, 0, 0);
  r.camera.target = glm::vec3(0, 0, -1);
  r.camera.fovDegrees = 90.0f;
  r.camera.znear = 0.5f;
  r.camera.zfar = 100.0f;
  const ImageF img = makeCpuRenderer()->render(s, r);
  for (int y = 37; y < 64; ++y) {
    const double yf = y + 0.5, d = 32.0 / (yf - 32.0);
    // Tolerance: vertices snap by up to 1/512 px, float interpolation.
    EXPECT_NEAR(img.at(32, y).r, (d - 1.0) / 8.0, 2e-3) << "row " << y;
  }
}

// A triangle reaching far outside the view (x = +-1e7 world units, 6e5 viewports away) is clipped
// to the guard band without overflow; the visible part renders, every value finite.
TEST(RefRenderer, HugeTrianglesRenderTheirVisiblePart) {
  Scene s = orthoScene();
  const int m = addMaterial(s, {0, 1, 0, 1});
  Primitive p;
  p.material = m;
  for (glm::vec3 pos :
       {glm::vec3(-1e7f, -1e7f, 0), glm::vec3(1e7f, -1e7f, 0), glm::vec3(0, 1e7f, 0)}) {
    Vertex v;
    v.position = pos;
    p.vertices.push_back(v);
    p.bounds.extend(pos);
  }
  p.indices = {0, 1, 2};
  s.meshes.push_back({"huge", {p}});
  Node n;
  n.mesh = static_cast<int>(s.meshes.size()) - 1;
  s.nodes.push_back(n);
  s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
  const ImageF img = makeCpuRenderer()->render(s, settings());
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) expectPixel(img, x, y, {0, 1, 0, 1}, 0.0f);
}

Image checker(int n) {
  Image img;
  img.name = "checker";
  img.width = img.height = n;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const uint8_t v = (x + y) % 2 ? 255 : 0;
      img.data.insert(img.data.end(), {v, v, v, 255});
    }
  return img;
}

int addTexturedMaterial(Scene& s, Image img, SamplerDesc sampler, bool srgb, float uvScale = 1.0f) {
  s.images.push_back(std::move(img));
  Texture t;
  t.image = static_cast<int>(s.images.size()) - 1;
  t.sampler = sampler;
  t.srgb = srgb;
  s.textures.push_back(t);
  const int m = addMaterial(s, {1, 1, 1, 1});
  s.materials[static_cast<size_t>(m)].baseColorTexture.texture =
      static_cast<int>(s.textures.size()) - 1;
  s.materials[static_cast<size_t>(m)].baseColorTexture.transform.scale = glm::vec2(uvScale);
  return m;
}

// A 2x2 texture (red, green / blue, white) magnified onto a 16x16-pixel quad with NEAREST: each
// texel is an 8x8 block. uv (0, 0) is the quad's top-left corner.
TEST(RefRenderer, NearestMagnifiedTexture) {
  Image img;
  img.width = img.height = 2;
  img.data = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
  SamplerDesc sd;
  sd.magFilter = sd.minFilter = Filter::Nearest;
  Scene s = orthoScene();
  addQuad(s, {-8, -8}, {8, 8}, 0, addTexturedMaterial(s, img, sd, true));
  const ImageF out = makeCpuRenderer()->render(s, settings());
  for (int y = 8; y < 24; ++y)
    for (int x = 8; x < 24; ++x) {
      const int tx = (x - 8) / 8, ty = (y - 8) / 8;
      const glm::vec4 e = tx == 0 ? (ty == 0 ? glm::vec4(1, 0, 0, 1) : glm::vec4(0, 0, 1, 1))
                                  : (ty == 0 ? glm::vec4(0, 1, 0, 1) : glm::vec4(1, 1, 1, 1));
      expectPixel(out, x, y, e, 0.0f);
    }
}

// A 64x64 one-texel UNORM checker on a 16-pixel quad: uv changes by 1/16 per pixel, rho = 4
// texels per pixel, lambda = 2. Every level >= 1 of the checker is 128 / 255 (each 2x2 box holds
// two 0s and two 255s: 127.5 rounds to 128; averages of 128 stay 128), so each pixel is 128/255.
// With KHR_texture_transform scale 0.25 applied before the derivatives, rho = 1, lambda = 0:
// magnified, NEAREST on level 0, the checker itself.
TEST(RefRenderer, QuadDerivativesAfterTheTextureTransformPickTheLevel) {
  SamplerDesc sd;
  sd.magFilter = sd.minFilter = Filter::Nearest;
  sd.mipmapMode = MipmapMode::Nearest;
  {
    Scene s = orthoScene();
    addQuad(s, {-8, -8}, {8, 8}, 0, addTexturedMaterial(s, checker(64), sd, false));
    const ImageF out = makeCpuRenderer()->render(s, settings());
    for (int y = 8; y < 24; ++y)
      for (int x = 8; x < 24; ++x)
        expectPixel(out, x, y, {128.0f / 255, 128.0f / 255, 128.0f / 255, 1});
  }
  {
    Scene s = orthoScene();
    addQuad(s, {-8, -8}, {8, 8}, 0, addTexturedMaterial(s, checker(64), sd, false, 0.25f));
    const ImageF out = makeCpuRenderer()->render(s, settings());
    for (int y = 8; y < 24; ++y)
      for (int x = 8; x < 24; ++x) {
        const float v = (x + y) % 2 ? 1.0f : 0.0f;
        expectPixel(out, x, y, {v, v, v, 1}, 0.0f);
      }
  }
}

// A random scene with textures, blending, double-sided and masked materials, rendered with 1, 2
// and 3 threads, with and without MSAA: the images must be bit-identical.
Scene randomScene() {
  Scene s;
  s.sourcePath = "random";
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), c(0.0f, 1.0f);
  Image img;
  img.width = 37;
  img.height = 23;
  for (int i = 0; i < 37 * 23 * 4; ++i) img.data.push_back(static_cast<uint8_t>(rng() & 255u));
  s.images.push_back(img);
  Texture t;
  t.image = 0;
  t.srgb = true;
  s.textures.push_back(t);
  for (int k = 0; k < 4; ++k) {
    Material m;
    m.baseColorFactor = {c(rng), c(rng), c(rng), 0.3f + 0.7f * c(rng)};
    m.alphaMode = static_cast<AlphaMode>(k % 3);
    m.doubleSided = k % 2 == 1;
    if (k != 1) m.baseColorTexture.texture = 0;
    m.baseColorTexture.transform.scale = {2.5f, 1.5f};
    m.baseColorTexture.transform.rotation = 0.3f;
    s.materials.push_back(m);
  }
  for (int k = 0; k < 4; ++k) {
    Primitive p;
    p.material = k;
    for (int i = 0; i < 150 * 3; ++i) {
      Vertex v;
      v.position = glm::vec3(u(rng), u(rng), u(rng)) * 2.0f;
      v.normal = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 0.01f));
      v.uv0 = {c(rng), c(rng)};
      v.color = {c(rng), c(rng), c(rng), 1.0f};
      p.vertices.push_back(v);
      p.indices.push_back(static_cast<uint32_t>(i));
      p.bounds.extend(v.position);
    }
    s.meshes.push_back({"m", {p}});
    Node n;
    n.mesh = k;
    n.local = glm::translate(glm::mat4(1.0f), glm::vec3(0.3f * static_cast<float>(k), 0, 0));
    s.nodes.push_back(n);
    s.roots.push_back(k);
  }
  return s;
}

TEST(RefRendererThreads, OutputIsIndependentOfTheThreadCount) {
  const Scene s = randomScene();
  for (int samples : {1, 4}) {
    RenderSettings r = settings(203, 141);
    r.aa.samples = samples;
    const ImageF one = makeCpuRenderer({1})->render(s, r);
    // The scene must actually draw something for the comparison to mean anything.
    size_t drawn = 0;
    for (int y = 0; y < r.height; ++y)
      for (int x = 0; x < r.width; ++x) drawn += one.at(x, y) != r.background;
    EXPECT_GT(drawn, static_cast<size_t>(r.width * r.height / 8));
    for (int threads : {2, 3}) {
      const ImageF many = makeCpuRenderer({threads})->render(s, r);
      ASSERT_EQ(many.pixels.size(), one.pixels.size());
      EXPECT_EQ(
          std::memcmp(many.pixels.data(), one.pixels.data(), one.pixels.size() * sizeof(float)), 0)
          << threads << " threads, " << samples << " samples";
    }
  }
}

}  // namespace
}  // namespace moire

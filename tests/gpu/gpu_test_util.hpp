#pragma once
// Hand-built scenes for the GPU tests: an orthographic glTF camera that maps one world unit to one
// pixel, so pixel (x, y) has its centre at world (x + 0.5 - W/2, H/2 - y - 0.5); quads in the
// z = const planes. Expected values in the tests come from this geometry, never from the renderer.
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/scene.hpp"
#include "core/settings.hpp"
#include "gpu/gpu_renderer.hpp"

namespace moire::gputest {

constexpr int kW = 64;
constexpr int kH = 48;

inline glm::vec2 toWorld(float px, float py) {
  return {px - 0.5f * kW, 0.5f * kH - py};
}

// An axis-aligned quad between pixel corners (px0, py0) and (px1, py1) at depth z (world; larger z
// is nearer the camera at z = 10). Counter-clockwise as seen by the camera unless `clockwise`.
inline Primitive quad(float px0, float py0, float px1, float py1, float z, int material,
                      bool clockwise = false, glm::vec3 normal = {0, 0, 1},
                      glm::vec2 uvScale = {1, 1}) {
  const glm::vec2 a = toWorld(px0, py1), b = toWorld(px1, py0);  // a: bottom-left, b: top-right
  Primitive p;
  auto v = [&](float x, float y, float u, float w) {
    Vertex vx;
    vx.position = {x, y, z};
    vx.normal = normal;
    vx.uv0 = {u * uvScale.x, w * uvScale.y};
    vx.uv1 = vx.uv0;
    return vx;
  };
  // uv (0,0) at the top-left corner, as glTF images are stored top row first.
  p.vertices = {v(a.x, a.y, 0, 1), v(b.x, a.y, 1, 1), v(b.x, b.y, 1, 0), v(a.x, b.y, 0, 0)};
  p.indices =
      clockwise ? std::vector<uint32_t>{0, 2, 1, 0, 3, 2} : std::vector<uint32_t>{0, 1, 2, 0, 2, 3};
  p.material = material;
  for (const Vertex& vx : p.vertices) p.bounds.extend(vx.position);
  return p;
}

inline Material flat(glm::vec4 c, AlphaMode mode = AlphaMode::Opaque) {
  Material m;
  m.baseColorFactor = c;
  m.alphaMode = mode;
  return m;
}

// A scene with the orthographic camera and no meshes yet.
inline Scene orthoScene() {
  Scene s;
  s.sourcePath = "test scene";
  Camera cam;
  cam.type = Camera::Type::Orthographic;
  cam.xmag = 0.5f * kW;
  cam.ymag = 0.5f * kH;
  cam.znear = 0.1f;
  cam.zfar = 100.0f;
  s.cameras.push_back(cam);
  Node n;
  n.name = "camera";
  n.camera = 0;
  n.local[3] = glm::vec4(0, 0, 10, 1);
  s.nodes.push_back(n);
  s.roots.push_back(0);
  return s;
}

// orthoScene() with `img` as image 0 and texture 0 (`sampler`, `srgb`), and material 0 white
// with that texture as its base colour, read from TEXCOORD_<texCoord>.
inline Scene texturedOrthoScene(Image img, const SamplerDesc& sampler, bool srgb = true,
                                int texCoord = 0) {
  Scene s = orthoScene();
  s.images.push_back(std::move(img));
  Texture t;
  t.image = 0;
  t.sampler = sampler;
  t.srgb = srgb;
  s.textures.push_back(t);
  Material m = flat({1, 1, 1, 1});
  m.baseColorTexture.texture = 0;
  m.baseColorTexture.texCoord = texCoord;
  s.materials.push_back(m);
  return s;
}

// Adds a mesh with one primitive and a root node placing it with `local`.
inline void addPrimitive(Scene& s, Primitive p, const glm::mat4& local = glm::mat4(1.0f)) {
  Mesh m;
  m.name = "mesh " + std::to_string(s.meshes.size());
  m.primitives.push_back(std::move(p));
  s.meshes.push_back(std::move(m));
  Node n;
  n.mesh = static_cast<int>(s.meshes.size()) - 1;
  n.local = local;
  s.nodes.push_back(n);
  s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
}

inline RenderSettings settings(int samples = 1) {
  RenderSettings r;
  r.width = kW;
  r.height = kH;
  r.background = {0.1f, 0.2f, 0.3f, 1.0f};
  r.light.enabled = false;
  r.aa.samples = samples;
  return r;
}

inline std::string str(glm::vec4 v) {
  std::ostringstream o;
  o << "(" << v.r << ", " << v.g << ", " << v.b << ", " << v.a << ")";
  return o.str();
}

inline ::testing::AssertionResult near(glm::vec4 actual, glm::vec4 expected, float tol) {
  for (int i = 0; i < 4; ++i)
    if (!(std::abs(actual[i] - expected[i]) <= tol))
      return ::testing::AssertionFailure()
             << "actual " << str(actual) << " expected " << str(expected) << " tol " << tol;
  return ::testing::AssertionSuccess();
}

// The largest difference of any channel of any pixel (the sizes must match).
inline float maxAbsDiff(const ImageF& a, const ImageF& b) {
  EXPECT_EQ(a.pixels.size(), b.pixels.size());
  float m = 0.0f;
  for (size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i)
    m = std::max(m, std::abs(a.pixels[i] - b.pixels[i]));
  return m;
}

#define EXPECT_PIXEL(img, x, y, expected, tol)                           \
  EXPECT_TRUE(::moire::gputest::near((img).at(x, y), (expected), (tol))) \
      << "pixel (" << (x) << ", " << (y) << ")"

// A renderer with validation forced on; TearDown fails the test on any validation message.
class GpuFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    GpuOptions o;
    o.validation = true;
    renderer_ = std::make_unique<GpuRenderer>(o);
  }
  void TearDown() override {
    if (!renderer_) return;
    const auto msgs = renderer_->validationMessages();
    std::string all;
    for (const auto& m : msgs) all += m + "\n";
    EXPECT_TRUE(msgs.empty()) << msgs.size() << " validation message(s):\n" << all;
  }
  // Renders and asserts that this render added no validation message.
  ImageF render(const Scene& s, const RenderSettings& r) {
    ImageF img = renderer_->render(s, r);
    const auto msgs = renderer_->validationMessages();
    EXPECT_TRUE(msgs.empty()) << (msgs.empty() ? "" : msgs.front());
    EXPECT_EQ(img.width, r.width);
    EXPECT_EQ(img.height, r.height);
    return img;
  }
  std::unique_ptr<GpuRenderer> renderer_;
};

}  // namespace moire::gputest

// MSAA 4x with the standard sample locations: interiors equal the single-sample render, a pixel
// cut by a vertical edge through its centre resolves to the average of its 2 + 2 samples, and an
// unsupported count is an InputError listing the supported ones.
#include "core/error.hpp"
#include "gpu_test_util.hpp"

namespace moire::gputest {
namespace {

using GpuMsaa = GpuFixture;

Scene triangleScene() {
  Scene s = orthoScene();
  s.materials.push_back(flat({0.9f, 0.45f, 0.15f, 1}));
  Primitive p;
  auto v = [](float px, float py) {
    Vertex vx;
    const glm::vec2 w = toWorld(px, py);
    vx.position = {w.x, w.y, 0.0f};
    return vx;
  };
  // Counter-clockwise on screen as the camera sees it (y up in world).
  p.vertices = {v(2, 46), v(62, 46), v(20, 3)};
  p.indices = {0, 1, 2};
  p.material = 0;
  for (const Vertex& vx : p.vertices) p.bounds.extend(vx.position);
  addPrimitive(s, p);
  return s;
}

TEST_F(GpuMsaa, InteriorEqualsSingleSample) {
  const Scene s = triangleScene();
  const ImageF one = render(s, settings(1));
  const ImageF four = render(s, settings(4));
  const glm::vec4 c{0.9f, 0.45f, 0.15f, 1};
  const glm::vec4 bg{0.1f, 0.2f, 0.3f, 1};
  EXPECT_PIXEL(one, 25, 35, c, 1e-6f);
  EXPECT_PIXEL(four, 25, 35, c, 1e-6f);
  EXPECT_PIXEL(four, 60, 5, bg, 1e-6f);
  int edge = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const glm::vec4 a = one.at(x, y), b = four.at(x, y);
      if (near(a, c, 0) && near(b, c, 1e-6f)) continue;
      if (near(a, bg, 0) && near(b, bg, 1e-6f)) continue;
      ++edge;  // an edge pixel: a resolve of object and background, between the two
      for (int i = 0; i < 3; ++i) {
        EXPECT_GE(b[i], std::min(c[i], bg[i]) - 1e-6f);
        EXPECT_LE(b[i], std::max(c[i], bg[i]) + 1e-6f);
      }
    }
  EXPECT_GT(edge, 0) << "4x MSAA produced no partially covered pixels";
}

TEST_F(GpuMsaa, HalfCoveredPixelAveragesItsSamples) {
  // The quad's right edge is at x = 40.5: of the standard 4x positions (0.375, 0.125),
  // (0.875, 0.375), (0.125, 0.625), (0.625, 0.875) two have x < 0.5, so pixel column 40 resolves
  // to exactly half object, half background.
  Scene s = orthoScene();
  s.materials.push_back(flat({1.0f, 0.6f, 0.2f, 1}));
  addPrimitive(s, quad(8, 8, 40.5f, 40, 0.0f, 0));
  const ImageF img = render(s, settings(4));
  const glm::vec4 c{1.0f, 0.6f, 0.2f, 1}, bg{0.1f, 0.2f, 0.3f, 1};
  EXPECT_PIXEL(img, 39, 20, c, 1e-6f);
  EXPECT_PIXEL(img, 40, 20, 0.5f * (c + bg), 1e-5f);
  EXPECT_PIXEL(img, 41, 20, bg, 1e-6f);
}

TEST_F(GpuMsaa, UnsupportedCountListsTheSupportedOnes) {
  Scene s = triangleScene();
  try {
    renderer_->render(s, settings(8));
    FAIL() << "8 samples accepted on lavapipe";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "render.aa.samples");
    EXPECT_NE(std::string(e.what()).find("1, 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace moire::gputest

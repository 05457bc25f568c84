// The device-resident frame (docs/FEATURES.md "How a frame is made"): what a steady frame keeps
// on the device, and the post pass run on the device image must be exactly the post pass run on
// the frame read back (the same shaders on the same values; only the route differs).
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "core/image.hpp"
#include "gpu_test_util.hpp"

namespace moire::gputest {
namespace {

using GpuFrameFlow = GpuFixture;

// A checker texture (minified, trilinear) and a slanted-edge quad: edges for FXAA and SMAA to
// find, texture detail for the filters.
Scene edgeScene() {
  Image img;
  img.name = "checker";
  img.width = img.height = 32;
  img.data.resize(32 * 32 * 4);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      uint8_t* t = &img.data[static_cast<size_t>(4 * (y * 32 + x))];
      const uint8_t v = ((x / 4 + y / 4) % 2) ? 230 : 20;
      t[0] = v;
      t[1] = static_cast<uint8_t>(255 - v);
      t[2] = 128;
      t[3] = 255;
    }
  SamplerDesc trilinear;
  trilinear.magFilter = trilinear.minFilter = Filter::Linear;
  trilinear.mipmapMode = MipmapMode::Linear;
  Scene s = texturedOrthoScene(img, trilinear);
  s.materials.push_back(flat({0.9f, 0.8f, 0.1f, 1}));
  addPrimitive(s, quad(4, 4, 30, 40, 0.0f, 0));
  Primitive tri = quad(28, 6, 60, 44, 1.0f, 1);
  tri.vertices[2].position.x -= 13.0f;  // a slanted right edge
  addPrimitive(s, tri);
  return s;
}

std::set<std::string> passNames(GpuRenderer& r) {
  std::set<std::string> out;
  for (const GpuPassTime& t : r.takePassTimes()) out.insert(t.pass);
  return out;
}

float maxAbsDiff(const ImageF& a, const ImageF& b) {
  EXPECT_EQ(a.pixels.size(), b.pixels.size());
  float m = 0.0f;
  for (size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i)
    m = std::max(m, std::abs(a.pixels[i] - b.pixels[i]));
  return m;
}

TEST_F(GpuFrameFlow, PostOnTheDeviceIsThePostOnTheFrameReadBack) {
  const Scene scene = edgeScene();
  struct Case {
    const char* name;
    PostMethod method;
    SmaaEdgeMode edges;
    bool overlay;
    int samples;
  };
  const Case cases[] = {{"fxaa", PostMethod::Fxaa, SmaaEdgeMode::Luma, false, 1},
                        {"fxaa + hud, msaa 4", PostMethod::Fxaa, SmaaEdgeMode::Luma, true, 4},
                        {"smaa luma", PostMethod::Smaa, SmaaEdgeMode::Luma, false, 1},
                        {"smaa colour, msaa 4", PostMethod::Smaa, SmaaEdgeMode::Color, false, 4},
                        {"hud alone", PostMethod::None, SmaaEdgeMode::Luma, true, 1}};
  renderer_->setProfiling(true);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    RenderSettings s = settings(c.samples);
    s.post.method = c.method;
    s.post.smaa.edgeMode = c.edges;
    s.post.overlay = c.overlay;
    renderer_->takePassTimes();
    const ImageF onDevice = render(scene, s);
    const std::set<std::string> devicePasses = passNames(*renderer_);
    RenderSettings plain = s;
    plain.post = PostSettings{};
    const ImageF frame = render(scene, plain);
    const ImageF viaHost = renderer_->postProcess(frame, s.post);
    const std::set<std::string> hostPasses = passNames(*renderer_);
    // The route: the device path copies the colour target in ("post input"), never reading the
    // frame back or uploading it; postProcess uploads it ("post upload"). Timestamps are what
    // shows it (lavapipe has them; a device without them cannot tell).
    if (renderer_->timestampsSupported()) {
      EXPECT_TRUE(devicePasses.count("post input"));
      EXPECT_FALSE(devicePasses.count("post upload"));
      EXPECT_FALSE(devicePasses.count("readback"));
      EXPECT_TRUE(hostPasses.count("post upload"));
    }
    // Exact: the same shaders on the same float values, the same dispatches.
    EXPECT_EQ(maxAbsDiff(onDevice, viaHost), 0.0f);
    // And the pass did something (the HUD and both AA methods change pixels of this scene).
    EXPECT_GT(maxAbsDiff(onDevice, frame), 0.01f);
  }
}

TEST_F(GpuFrameFlow, FramesInBandsRunThePostOnTheHost) {
  // A band budget below one frame's targets: the frame is made on the host from its bands, and
  // the post pass runs on that image (postProcess's route), exactly. (Banded and whole frames
  // differ by the band seams' rounding, GpuFrameCache.FrameInBandsIsTheWholeFrame.)
  const Scene scene = edgeScene();
  RenderSettings s = settings(4);
  s.post.method = PostMethod::Fxaa;
  renderer_->setFrameBandBudget(uint64_t{kW} * 8 * (16 + 16 + 16 + 64));
  renderer_->setProfiling(true);
  renderer_->takePassTimes();
  const ImageF banded = render(scene, s);
  if (renderer_->timestampsSupported()) {
    EXPECT_TRUE(passNames(*renderer_).count("post upload"));
  }
  RenderSettings plain = s;
  plain.post = PostSettings{};
  const ImageF viaHost = renderer_->postProcess(render(scene, plain), s.post);
  EXPECT_EQ(maxAbsDiff(banded, viaHost), 0.0f);
}

TEST_F(GpuFrameFlow, ASteadyFrameAllocatesNoDeviceMemory) {
  // The second frame of the same scene and settings finds its geometry, textures, targets,
  // frame buffers and post images on the device: no vkAllocateMemory at all. A changed scene
  // (one vertex moved) uploads its geometry again, and only that.
  Scene scene = edgeScene();
  RenderSettings s = settings(4);
  s.post.method = PostMethod::Fxaa;
  s.post.overlay = true;
  render(scene, s);
  const uint64_t before = gpuMemoryStats().allocationsMade;
  const ImageF a = render(scene, s);
  render(scene, s);
  EXPECT_EQ(gpuMemoryStats().allocationsMade, before);
  scene.meshes[1].primitives[0].vertices[1].position.y += 3.0f;
  const ImageF moved = render(scene, s);
  const uint64_t geometryUploads = gpuMemoryStats().allocationsMade - before;
  EXPECT_GE(geometryUploads, 1u);
  EXPECT_LE(geometryUploads, 3u);         // vertices, indices, distortion values
  EXPECT_GT(maxAbsDiff(a, moved), 0.1f);  // the moved vertex is seen, not a stale buffer
}

}  // namespace
}  // namespace moire::gputest

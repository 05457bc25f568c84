// The device-resident frame (docs/techniques/gpu-frame.md): what a steady frame keeps
// on the device, and the post pass run on the device image must be exactly the post pass run on
// the frame read back (the same shaders on the same values; only the route differs).
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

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

TEST_F(GpuFrameFlow, PostOnTheDeviceIsThePostOnTheFrameReadBack) {
  const Scene scene = edgeScene();
  struct Case {
    const char* name;
    PostMethod method;
    SmaaEdgeMode edges;
    bool overlay;
    int samples;
    TargetFormat format = TargetFormat::Rgba32f;
  };
  const Case cases[] = {
      {"fxaa", PostMethod::Fxaa, SmaaEdgeMode::Luma, false, 1},
      {"fxaa + hud, msaa 4", PostMethod::Fxaa, SmaaEdgeMode::Luma, true, 4},
      {"smaa luma", PostMethod::Smaa, SmaaEdgeMode::Luma, false, 1},
      {"smaa colour, msaa 4", PostMethod::Smaa, SmaaEdgeMode::Color, false, 4},
      {"hud alone", PostMethod::None, SmaaEdgeMode::Luma, true, 1},
      // The 16-bit target reaches the post pass by a converting blit (exact: halves are floats).
      {"fxaa, msaa 4, rgba16f", PostMethod::Fxaa, SmaaEdgeMode::Luma, false, 4,
       TargetFormat::Rgba16f}};
  renderer_->setProfiling(true);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    RenderSettings s = settings(c.samples);
    s.targetFormat = c.format;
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

TEST_F(GpuFrameFlow, FramesInFlightAreTheFramesRenderedOneByOne) {
  // Two frames in flight: frame i+1 is recorded and submitted before frame i is waited for, each
  // in its own slot (targets, shader data, sets, post pass). Each must be exactly render()'s
  // image of its own settings: a slot that read the other's buffers, or a frame waited for too
  // early, would show the other frame's background, camera or post pass.
  const Scene scene = edgeScene();
  std::vector<RenderSettings> frames;
  for (int i = 0; i < 6; ++i) {
    RenderSettings s = settings(i % 3 == 2 ? 1 : 4);
    s.background = glm::vec4(0.1f * static_cast<float>(i), 0.2f, 0.5f - 0.05f * i, 1.0f);
    s.camera.position = glm::vec3(0.5f * static_cast<float>(i), 0.0f, 10.0f);
    if (i % 2 == 1) s.post.method = PostMethod::Fxaa;
    if (i == 4) s.targetFormat = TargetFormat::Rgba16f;
    frames.push_back(s);
  }
  std::vector<ImageF> expected;
  for (const RenderSettings& s : frames) expected.push_back(render(scene, s));
  std::vector<uint64_t> ids;
  std::vector<ImageF> got(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    ids.push_back(renderer_->submitFrame(scene, frames[i]));
    if (i >= 1) got[i - 1] = renderer_->waitFrame(ids[i - 1]);  // one frame behind
  }
  got.back() = renderer_->waitFrame(ids.back());
  for (size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_EQ(got[i].width, kW);
    EXPECT_EQ(maxAbsDiff(got[i], expected[i]), 0.0f);
  }
  // Waited-for frames are gone; without readback a frame stays on the device.
  EXPECT_THROW(renderer_->waitFrame(ids.front()), std::invalid_argument);
  // Frames in flight are timed each in its half of the query pool: both frames' passes.
  renderer_->setProfiling(true);
  renderer_->takePassTimes();
  const uint64_t a = renderer_->submitFrame(scene, frames[1], false);
  const uint64_t b = renderer_->submitFrame(scene, frames[2], false);
  EXPECT_TRUE(renderer_->waitFrame(a).empty());  // no readback: the frame stays on the device
  renderer_->waitFrame(b);
  if (renderer_->timestampsSupported()) {
    double submissions = 0.0, geometry = 0.0;
    int geometryPasses = 0;
    for (const GpuPassTime& t : renderer_->takePassTimes()) {
      if (t.pass == "submission") submissions += t.ms;
      if (t.pass == "geometry") {
        geometry += t.ms;
        ++geometryPasses;
      }
    }
    EXPECT_EQ(geometryPasses, 1);  // summed over the two frames under one name
    EXPECT_GT(geometry, 0.0);
    EXPECT_LE(geometry, submissions * 1.0001 + 1e-6);
  }
  EXPECT_TRUE(renderer_->validationMessages().empty());
}

TEST_F(GpuFrameFlow, AFrameInBandsIsRenderedWholeBySubmitFrame) {
  // A frame over the band budget cannot stay on the device: submitFrame renders it band by band
  // and hands its pixels to waitFrame even without readback (the viewer then uploads them).
  const Scene scene = edgeScene();
  RenderSettings s = settings(4);
  s.post.method = PostMethod::Fxaa;
  renderer_->setFrameBandBudget(uint64_t{kW} * 8 * (16 + 16 + 16 + 64));
  const ImageF expected = render(scene, s);
  const ImageF got = renderer_->waitFrame(renderer_->submitFrame(scene, s, false));
  ASSERT_EQ(got.width, kW);
  EXPECT_EQ(maxAbsDiff(got, expected), 0.0f);
}

TEST_F(GpuFrameFlow, SteadyFramesInFlightAllocateNothing) {
  // Once both slots have made their targets and post images, a stream of frames of one scene
  // (the camera moving) allocates no device memory: everything is reused in place.
  const Scene scene = edgeScene();
  RenderSettings s = settings(4);
  s.post.method = PostMethod::Fxaa;
  const auto frameAt = [&](int i) {
    RenderSettings f = s;
    f.camera.position = glm::vec3(0.1f * static_cast<float>(i), 0.0f, 10.0f);
    return f;
  };
  for (int i = 0; i < 3; ++i) renderer_->submitFrame(scene, frameAt(i), false);
  const uint64_t before = gpuMemoryStats().allocationsMade;
  uint64_t last = 0;
  for (int i = 3; i < 12; ++i) last = renderer_->submitFrame(scene, frameAt(i), false);
  renderer_->waitFrame(last);
  EXPECT_EQ(gpuMemoryStats().allocationsMade, before);
}

// One unit in the last place of binary16 at |v| (10 fraction bits; 2^-24 below the normal range).
float halfUlp(float v) {
  const float a = std::abs(v);
  if (a < std::ldexp(1.0f, -14)) return std::ldexp(1.0f, -24);
  return std::ldexp(1.0f, static_cast<int>(std::floor(std::log2(a))) - 10);
}

TEST_F(GpuFrameFlow, HalfFloatTargetIsTheFloatTargetAtHalfPrecision) {
  // render.target_format = rgba16f stores each fragment's output rounded to binary16 (spec
  // "Fixed-Point Data Conversions" / 16-bit floats: round to nearest or toward zero, so up to one
  // ulp), and the MSAA resolve averages rounded samples and rounds once more (two ulps). The
  // values come from the 32-bit render of the same frame, not from the code under test.
  const Scene scene = edgeScene();
  for (int samples : {1, 4}) {
    SCOPED_TRACE(samples);
    RenderSettings s = settings(samples);
    const ImageF full = render(scene, s);
    s.targetFormat = TargetFormat::Rgba16f;
    const ImageF half = render(scene, s);
    ASSERT_EQ(full.pixels.size(), half.pixels.size());
    const float ulps = samples == 1 ? 1.0f : 2.0f;
    int over = 0, rounded = 0;
    for (size_t i = 0; i < full.pixels.size(); ++i) {
      const float d = std::abs(full.pixels[i] - half.pixels[i]);
      if (d > ulps * halfUlp(full.pixels[i])) ++over;
      if (d > 0.0f) ++rounded;
    }
    EXPECT_EQ(over, 0);
    // It is the 16-bit target: the texture's and the shading's values are not all halves.
    EXPECT_GT(rounded, 0);
  }
}

}  // namespace
}  // namespace moire::gputest

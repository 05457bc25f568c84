// What GpuRenderer keeps between renders and how it splits a frame (docs/PERFORMANCE.md): the
// texture cache must never hand out a stale texture (changed texels, changed mip settings), and a
// frame rendered in bands (setFrameBandBudget) must be the frame rendered whole.
#include <algorithm>
#include <cmath>
#include <memory>

#include "core/envmap.hpp"
#include "core/image.hpp"
#include "core/lightmap.hpp"
#include "core/smaa.hpp"
#include "core/special_maps.hpp"
#include "gpu_test_util.hpp"

namespace moire::gputest {
namespace {

using GpuFrameCache = GpuFixture;

// A 64x64 RGBA8 pattern with detail at every scale (rings of growing frequency), so that every
// level of its mip chain differs from the next and from a box chain made by another filter.
Image rings(uint8_t phase) {
  Image img;
  img.name = "rings";
  img.width = img.height = 64;
  img.data.resize(64 * 64 * 4);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const float r2 = static_cast<float>((x - 20) * (x - 20) + (y - 27) * (y - 27));
      const auto v = static_cast<uint8_t>(127.5f + 127.5f * std::cos(0.02f * r2 + phase));
      uint8_t* t = &img.data[static_cast<size_t>(4 * (y * 64 + x))];
      t[0] = v;
      t[1] = static_cast<uint8_t>(255 - v);
      t[2] = static_cast<uint8_t>((x * 4) ^ (y * 4));
      t[3] = 255;
    }
  return img;
}

// The 64x64 texture minified onto a 20x20-pixel quad (and repeated 3 times across a 40x14 one)
// with trilinear filtering, so the render samples levels 1 to 3 of the chain; plus a flat quad
// with a slanted edge (MSAA coverage).
Scene texturedScene(const Image& img) {
  SamplerDesc trilinear;
  trilinear.magFilter = trilinear.minFilter = Filter::Linear;
  trilinear.mipmapMode = MipmapMode::Linear;
  Scene s = texturedOrthoScene(img, trilinear);
  s.materials.push_back(flat({0.9f, 0.3f, 0.1f, 1}));
  addPrimitive(s, quad(4, 4, 24, 24, 0.0f, 0));
  addPrimitive(s, quad(22, 28, 62, 42, 0.5f, 0, false, {0, 0, 1}, {3, 1}));
  Primitive tri = quad(30, 2, 60, 26, 1.0f, 1);
  tri.vertices[2].position.x -= 9.0f;  // a slanted right edge
  addPrimitive(s, tri);
  return s;
}

// A second renderer with nothing cached (releaseCachedTargets empties its texture caches,
// targets and environment; made once, a device costs ~0.3 s): the reference for what a render of
// `s` must give.
ImageF freshRender(const Scene& s, const RenderSettings& r) {
  static GpuRenderer& fresh = *[] {
    GpuOptions o;
    o.validation = true;
    return new GpuRenderer(o);  // lives until the process ends, like the fixture's device
  }();
  fresh.releaseCachedTargets();
  ImageF img = fresh.render(s, r);
  EXPECT_TRUE(fresh.validationMessages().empty());
  return img;
}

TEST_F(GpuFrameCache, ChangedTexelsAreUploadedAgain) {
  Scene s = texturedScene(rings(0));
  const RenderSettings r = settings(4);
  const ImageF before = render(s, r);
  EXPECT_EQ(maxAbsDiff(render(s, r), before), 0.0f) << "the cached texture renders the same";
  // The same Image object, its texels changed in place (a reloaded texture file).
  s.images[0] = rings(2);
  const ImageF after = render(s, r);
  EXPECT_GT(maxAbsDiff(after, before), 0.1f) << "the change must show, or this test proves nothing";
  // Same device and settings: a render from a renderer with nothing cached is bit-identical.
  EXPECT_EQ(maxAbsDiff(after, freshRender(s, r)), 0.0f);
}

TEST_F(GpuFrameCache, MipSettingsChangeTheChain) {
  const Scene s = texturedScene(rings(0));
  RenderSettings blit = settings(1);
  const ImageF withBlit = render(s, blit);
  RenderSettings lanczos = blit;
  lanczos.texture.mipGeneration = MipGeneration::Compute;
  lanczos.texture.mipFilter = MipFilter::Lanczos;
  const ImageF withLanczos = render(s, lanczos);
  EXPECT_GT(maxAbsDiff(withLanczos, withBlit), 0.01f)
      << "a Lanczos chain differs from the blit's box, or this test proves nothing";
  EXPECT_EQ(maxAbsDiff(withLanczos, freshRender(s, lanczos)), 0.0f);
  RenderSettings box = lanczos;
  box.texture.mipFilter = MipFilter::Box;
  EXPECT_EQ(maxAbsDiff(render(s, box), freshRender(s, box)), 0.0f);
  // Back to the first settings: the blit chain again, not the compute one last used.
  EXPECT_EQ(maxAbsDiff(render(s, blit), withBlit), 0.0f);
}

TEST_F(GpuFrameCache, SrgbAndUnormOfOneImageAreTwoTextures) {
  Scene s = texturedScene(rings(0));
  const RenderSettings r = settings(1);
  const ImageF srgb = render(s, r);
  s.textures[0].srgb = false;
  const ImageF unorm = render(s, r);
  EXPECT_GT(maxAbsDiff(srgb, unorm), 0.05f);
  EXPECT_EQ(maxAbsDiff(unorm, freshRender(s, r)), 0.0f);
}

// The cache keeps what the last two renders used, no more: rendering a new texture every frame
// does not grow device memory (a 64x64 chain is ~22 KB; a leak of one per frame shows).
TEST_F(GpuFrameCache, CacheIsBoundedByTheLastTwoRenders) {
  const RenderSettings r = settings(1);
  Scene s = texturedScene(rings(0));
  render(s, r);
  s.images[0] = rings(1);
  render(s, r);
  const uint64_t steady = gpuMemoryStats().currentBytes;
  for (uint8_t phase = 2; phase < 8; ++phase) {
    s.images[0] = rings(phase);
    render(s, r);
    EXPECT_EQ(gpuMemoryStats().currentBytes, steady) << "after phase " << int{phase};
  }
}

TEST_F(GpuFrameCache, ChangedLightMapAndSpecialBlockAreUsed) {
  Scene s = texturedScene(rings(0));
  // The flat quad (material 1) with a light map; the textured ones (material 0) with contour
  // lines along y every 4 pixels (the orthographic camera: one world unit a pixel).
  LightmapSettings& lm = s.materials[1].lightmap;
  lm.enabled = true;
  lm.texcoord = 0;
  lm.mode = LightmapMode::Multiply;
  auto lightmap = [](float v) {
    auto img = std::make_shared<ImageF>(8, 8);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) img->set(x, y, glm::vec4(v * (x + 1) / 8.0f, v, 0.5f, 1.0f));
    return img;
  };
  lm.texels = lightmap(1.0f);
  SpecialMaps& sp = s.materials[0].special;
  sp.mode = SpecialMode::Contour;
  sp.spacing = 4.0f;
  sp.lineWidth = 0.3f;
  const RenderSettings r = settings(1);
  const ImageF before = render(s, r);
  EXPECT_EQ(maxAbsDiff(render(s, r), before), 0.0f);
  lm.texels = lightmap(0.5f);
  const ImageF newLightmap = render(s, r);
  EXPECT_GT(maxAbsDiff(newLightmap, before), 0.1f);
  EXPECT_EQ(maxAbsDiff(newLightmap, freshRender(s, r)), 0.0f);
  // The line colour is baked into the 1D texture (the spacing would only reach the shader).
  sp.lineColor = glm::vec3(1.0f, 0.0f, 0.0f);
  const ImageF newLines = render(s, r);
  EXPECT_GT(maxAbsDiff(newLines, newLightmap), 0.1f);
  EXPECT_EQ(maxAbsDiff(newLines, freshRender(s, r)), 0.0f);
}

// Bands: the viewport moved up by the band's first row y0 gives every vertex the full frame's
// position minus y0. The product p_y/2 * y_d is the same; the sum with o_y rounds at the band's
// magnitude instead of the frame's (at most half an ulp of 48, 2^-19 px, here), which can move
// an 8-bit bilinear weight or a 1/256 subpixel snap by one step: one texel step of this
// texture's contrast (1/256 of 1.0) at a few pixels. Coverage and flat colours are exact.
constexpr float kBandTolerance = 1.5f / 256.0f;

TEST_F(GpuFrameCache, FrameInBandsIsTheWholeFrame) {
  Scene s = texturedScene(rings(0));
  // Perspective (the z = 0 plane about as the orthographic camera shows it: tan(yfov / 2) =
  // 24 / 10), so that the background's view rays differ from row to row.
  s.cameras[0].type = Camera::Type::Perspective;
  s.cameras[0].yfov = 2.0f * std::atan(2.4f);
  for (int samples : {1, 4}) {
    SCOPED_TRACE(samples);
    RenderSettings r = settings(samples);
    // The environment as the background checks that its shader finds each band's rows.
    auto env = std::make_shared<EnvMap>();
    env->type = EnvMapType::LatLong;
    env->faces.emplace_back(16, 8);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 16; ++x)
        env->faces[0].set(x, y, glm::vec4(x / 15.0f, y / 7.0f, 0.5f, 1.0f));
    r.environment.map = env;
    r.environment.background = true;
    const ImageF whole = freshRender(s, r);
    // Bands of 7 rows: 48 rows in 7 bands, the last one 6 rows. Bytes per row as
    // bandRowsFor counts them: 64 x (16 + 16 + 4 samples (+ 16 x samples under MSAA)).
    const uint64_t perRow = 64u * (32u + 4u * samples + (samples > 1 ? 16u * samples : 0u));
    renderer_->setFrameBandBudget(7 * perRow);
    const ImageF banded = render(s, r);
    renderer_->setFrameBandBudget(0);
    EXPECT_LE(maxAbsDiff(banded, whole), kBandTolerance);
    // The flat quad and the background rows at the band seams (y = 7, 14, ...) exactly.
    for (int y : {6, 7, 13, 14, 20, 21}) {
      EXPECT_PIXEL(banded, 45, y, whole.at(45, y), 0.0f);  // flat quad rows 2..25
      EXPECT_PIXEL(banded, 2, y, whole.at(2, y), 1e-6f);   // background
    }
    for (int y : {41, 42, 44, 47}) EXPECT_PIXEL(banded, 2, y, whole.at(2, y), 1e-6f);
  }
}

TEST_F(GpuFrameCache, DepthForSmaaInBands) {
  const Scene s = texturedScene(rings(0));
  RenderSettings r = settings(4);
  r.post.method = PostMethod::Smaa;
  r.post.smaa.edgeMode = SmaaEdgeMode::Depth;
  ASSERT_TRUE(smaaNeedsDepth(r.post));
  const ImageF whole = freshRender(s, r);
  // Bands of 5 rows with the depth resolve and its readback (8 bytes a texel more).
  renderer_->setFrameBandBudget(5 * 64u * (32u + 16u + 64u + 8u));
  const ImageF banded = render(s, r);
  renderer_->setFrameBandBudget(0);
  EXPECT_LE(maxAbsDiff(banded, whole), kBandTolerance);
}

// FSAA box-filters each band as it is read back: a band must hold whole k x k blocks. Factor 3
// with a budget of 7 rows of the 192x144 frame: bands of 6 rows (7 would split blocks).
TEST_F(GpuFrameCache, FsaaInBands) {
  const Scene s = texturedScene(rings(0));
  RenderSettings r = settings(1);
  r.aa.method = AaMethod::Fsaa;
  r.aa.fsaaFactor = 3;
  for (bool depthEdges : {false, true}) {
    SCOPED_TRACE(depthEdges ? "SMAA depth edges" : "no post");
    if (depthEdges) {
      r.post.method = PostMethod::Smaa;
      r.post.smaa.edgeMode = SmaaEdgeMode::Depth;
    }
    const ImageF whole = freshRender(s, r);
    const uint64_t perRow = 192u * (32u + 4u + (depthEdges ? 4u : 0u));
    renderer_->setFrameBandBudget(7 * perRow);
    const ImageF banded = render(s, r);
    renderer_->setFrameBandBudget(0);
    EXPECT_LE(maxAbsDiff(banded, whole), kBandTolerance);
  }
}

}  // namespace
}  // namespace moire::gputest

// The filtering envelope (ref/envelope.hpp): its pieces against hand-computed values from the
// spec's formulas, and the whole judgement on CPU renders: it accepts what the spec allows and
// rejects images that are wrong (the parity tests rely on both).
#include <cmath>

#include <gtest/gtest.h>

#include "parity/procedural.hpp"
#include "ref/cpu_renderer.hpp"
#include "ref/envelope.hpp"
#include "ref/mip.hpp"
#include "ref/sampler.hpp"

namespace moire::ref {
namespace {

constexpr float kStep = 1.0f / 255.0f;

TEST(Envelope, SegmentWithinIntersectsTheChannels) {
  const glm::vec4 a(0.0f), b(1.0f, 0.0f, 0.0f, 0.0f);
  EXPECT_TRUE(segmentWithin(glm::vec4(0.5f, 0, 0, 0), a, b, 0.0f));       // on the segment
  EXPECT_TRUE(segmentWithin(glm::vec4(0.5f, 0.01f, 0, 0), a, b, 0.01f));  // beside it
  EXPECT_FALSE(segmentWithin(glm::vec4(0.5f, 0.02f, 0, 0), a, b, 0.01f));
  EXPECT_FALSE(segmentWithin(glm::vec4(1.02f, 0, 0, 0), a, b, 0.01f));  // beyond its end
  // Two channels that need different t: (0.2, 0.8) is not on the diagonal from 0 to (1, 1).
  EXPECT_FALSE(segmentWithin(glm::vec4(0.2f, 0.8f, 0, 0), a, glm::vec4(1, 1, 0, 0), 0.1f));
  EXPECT_TRUE(segmentWithin(glm::vec4(0.5f, 0.55f, 0, 0), a, glm::vec4(1, 1, 0, 0), 0.05f));
}

TEST(Envelope, LodRangeFollowsTheScaleFactorBounds) {
  EnvelopeLimits lim;  // mipmapPrecisionBits 4: +-1/16
  // One texel per pixel along each axis of a 64x64 texture: m = (1, 0; 0, 1), so
  // max|m| = 1 <= f <= sqrt(2) * 1: lambda in [0, 0.5], widened by 1/16.
  const glm::vec2 q[4] = {{0, 0}, {1.0f / 64, 0}, {0, 1.0f / 64}, {1.0f / 64, 1.0f / 64}};
  const glm::vec2 r = lodRange(q, 64, 64, lim);
  EXPECT_NEAR(r.x, -0.0625f, 1e-6f);
  EXPECT_NEAR(r.y, 0.5f + 0.0625f, 1e-6f);
  // A diagonal footprint: m_ux = m_vx = 2 (and the same for y): [log2 2, log2 (sqrt(2) 4)].
  const glm::vec2 d[4] = {
      {0, 0}, {2.0f / 64, 2.0f / 64}, {2.0f / 64, 2.0f / 64}, {4.0f / 64, 4.0f / 64}};
  const glm::vec2 rd = lodRange(d, 64, 64, lim);
  EXPECT_NEAR(rd.x, 1.0f - 0.0625f, 1e-6f);
  EXPECT_NEAR(rd.y, 2.5f + 0.0625f, 1e-6f);
  // The quad's other row / column count too: a bottom row twice as long widens the top.
  const glm::vec2 w[4] = {{0, 0}, {1.0f / 64, 0}, {0, 1.0f / 64}, {2.0f / 64, 1.0f / 64}};
  EXPECT_NEAR(lodRange(w, 64, 64, lim).y, std::log2(std::sqrt(2.0f) * 2.0f) + 0.0625f, 1e-6f);
}

// Two texels, black and white, NEAREST, magnified (one pixel = 1/8 texel).
MipChain twoTexels() {
  Image img;
  img.width = 2;
  img.height = 1;
  img.data = {0, 0, 0, 255, 255, 255, 255, 255};
  return buildMipChain(img, false, MipSpec{});
}

TEST(Envelope, NearestAcceptsTheNeighbourOnlyWithinTheCoordinateError) {
  const MipChain c = twoTexels();
  SamplerDesc d;
  d.magFilter = d.minFilter = Filter::Nearest;
  d.addressModeU = d.addressModeV = AddressMode::ClampToEdge;
  EnvelopeLimits lim;  // subTexelPrecisionBits 8: 1/256 texel
  auto values = [&](float u) {
    const glm::vec2 uv(u, 0.5f);
    const glm::vec2 q[4] = {uv, uv + glm::vec2(1.0f / 16, 0), uv + glm::vec2(0, 1.0f / 8),
                            uv + glm::vec2(1.0f / 16, 1.0f / 8)};
    std::vector<TexSegment> segs;
    allowedLookups(c, d, uv, q, lim, segs);
    bool black = false, white = false;
    for (const TexSegment& s : segs) {
      black = black || segmentWithin(glm::vec4(0, 0, 0, 1), s.a, s.b, 0.0f);
      white = white || segmentWithin(glm::vec4(1), s.a, s.b, 0.0f);
    }
    return std::make_pair(black, white);
  };
  // Texel coordinate 1 - 1/512 (u = 0.5 - 1/1024): within 1/256 of the edge, either texel.
  EXPECT_EQ(values(0.5f - 1.0f / 1024), std::make_pair(true, true));
  // 1 - 1/64: only the black texel.
  EXPECT_EQ(values(0.5f - 1.0f / 128), std::make_pair(true, false));
}

TEST(Envelope, BilinearRangeIsExactOverTheBox) {
  const MipChain c = twoTexels();
  SamplerDesc d;
  d.addressModeU = d.addressModeV = AddressMode::ClampToEdge;
  const MipLevel& l = c.levels.front();
  auto f = [&](glm::vec2 uv) { return sampleLevel(l, d, Filter::Linear, uv); };
  // Texel coordinate u in [0.75, 1.25] (u = 0.5 +- 1/8 of the 2-texel width): between the
  // centres 0.5 (black) and 1.5 (white) the value is u - 0.5, so [0.25, 0.75].
  const TexSegment r = bilinearRange(f, l, d, glm::vec2(0.5f, 0.5f), glm::vec2(0.125f, 0.1f));
  EXPECT_TRUE(r.range);
  EXPECT_NEAR(r.a.r, 0.25f, 1e-6f);
  EXPECT_NEAR(r.b.r, 0.75f, 1e-6f);
  EXPECT_TRUE(rangeWithin(glm::vec4(0.5f, 0.5f, 0.5f, 1.0f), r.a, r.b, 0.0f));
  EXPECT_FALSE(rangeWithin(glm::vec4(0.8f, 0.8f, 0.8f, 1.0f), r.a, r.b, 0.01f));
  // The box's interior extremes count too: [0.25, 1.75] reaches the white centre, 1.
  const TexSegment wide = bilinearRange(f, l, d, glm::vec2(0.5f, 0.5f), glm::vec2(0.375f, 0.1f));
  EXPECT_NEAR(wide.a.r, 0.0f, 1e-6f);
  EXPECT_NEAR(wide.b.r, 1.0f, 1e-6f);
}

// The grazing checker floor of the parity suite, trilinear.
RenderSettings floorSettings(float bias = 0.0f) {
  RenderSettings s = test::settingsFor(160, 120, false);
  s.camera.position = glm::vec3(0, 1.0f, 3.0f);
  s.camera.target = glm::vec3(0, 0.6f, -10.0f);
  s.texture.lodBias = bias;
  return s;
}

TEST(Envelope, JudgesWholeImages) {
  const Scene scene = test::checkerPlaneScene(Filter::Linear, MipmapMode::Linear, true);
  std::unique_ptr<Renderer> cpu = makeCpuRenderer();
  const EnvelopeLimits lim;  // lavapipe's bits, 4 steps
  const ImageF ideal = cpu->render(scene, floorSettings());

  // The reference's own image: nothing beyond the threshold.
  const EnvelopeReport self = judgeFilteredImage(scene, floorSettings(), ideal, lim);
  EXPECT_EQ(self.quickFailed, 0);
  EXPECT_EQ(self.invalid, 0);

  // A LOD off by 1/32 (within the 2^-4 rounding allowed): pixels may leave the quick threshold,
  // none the envelope.
  const ImageF nudged = cpu->render(scene, floorSettings(1.0f / 32));
  const EnvelopeReport ok = judgeFilteredImage(scene, floorSettings(), nudged, lim);
  EXPECT_EQ(ok.invalid, 0) << ok.toText();

  // A LOD two levels off: far outside what any conforming sampler returns.
  const ImageF blurred = cpu->render(scene, floorSettings(2.0f));
  const EnvelopeReport bad = judgeFilteredImage(scene, floorSettings(), blurred, lim);
  std::cout << "[envelope] bias 2 judged as bias 0: " << bad.toText() << "\n";
  EXPECT_GT(bad.invalid, bad.pixels / 100) << bad.toText();

  // One pixel 16 steps off on the near floor: exactly that pixel.
  ImageF one = ideal;
  glm::vec4 v = one.at(80, 110);
  v.g += 16 * kStep;
  one.set(80, 110, v);
  const EnvelopeReport single = judgeFilteredImage(scene, floorSettings(), one, lim);
  ASSERT_EQ(single.invalid, 1) << single.toText();
  EXPECT_EQ(single.invalidPixels[0], glm::ivec2(80, 110));

  // A background pixel changed: no fragment explains it.
  ImageF sky = ideal;
  sky.set(80, 2, glm::vec4(1.0f));
  EXPECT_EQ(judgeFilteredImage(scene, floorSettings(), sky, lim).invalid, 1);
}

TEST(Envelope, NearestMipRoundingAndPointSampling) {
  std::unique_ptr<Renderer> cpu = makeCpuRenderer();
  const EnvelopeLimits lim = EnvelopeLimits::of(DeviceCaps{}, 2 * kStep);
  const Scene nearest = test::checkerPlaneScene(Filter::Nearest, MipmapMode::Nearest, true);
  const ImageF img = cpu->render(nearest, floorSettings());
  EXPECT_EQ(judgeFilteredImage(nearest, floorSettings(), img, lim).invalid, 0);
  // The point-sampled image judged as trilinear: the aliasing is outside the envelope.
  const Scene tri = test::checkerPlaneScene(Filter::Linear, MipmapMode::Linear, true);
  const EnvelopeReport r = judgeFilteredImage(tri, floorSettings(), img, lim);
  std::cout << "[envelope] nearest judged as trilinear: " << r.toText() << "\n";
  EXPECT_GT(r.invalid, r.pixels / 100);
}

}  // namespace
}  // namespace moire::ref

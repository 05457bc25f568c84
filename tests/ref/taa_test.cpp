// The CPU reference's temporal AA resolve (ref/taa.hpp) on hand-made inputs whose results are
// known by hand: the first frame, the exponential blend, clamping and variance clipping of a
// ghost, the motion of a one-pixel clip-space shift, disocclusion.
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/enum_names.hpp"
#include "ref/taa.hpp"

namespace moire {
namespace {

constexpr int kW = 8, kH = 6;

TaaParams params(bool valid) {
  TaaParams p;
  p.width = kW;
  p.height = kH;
  p.historyValid = valid;
  return p;  // identity matrices: a static camera; linear depth = |z / w| = the depth value
}

ImageF flat(float v) {
  return ImageF(kW, kH, glm::vec4(v, v, v, 1.0f));
}

// A checkerboard of a and b, swapped when `odd`: every 3x3 neighbourhood holds both values.
ImageF checker(float a, float b, bool odd) {
  ImageF img(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const float v = ((x + y) % 2 == 0) != odd ? a : b;
      img.set(x, y, glm::vec4(v, v, v, 1.0f));
    }
  return img;
}

TEST(RefTaa, FirstFrameIsTheCurrentFrame) {
  ref::TaaHistory h;
  const ImageF c = checker(0.2f, 0.7f, false);
  const ImageF out = h.resolve(c, flat(0.5f), params(false));
  EXPECT_EQ(out.pixels, c.pixels);
}

// Static camera, clamp: the history is fetched at the pixel centre (Catmull-Rom weights 0, 1, 0,
// 0: the texel itself), lies within the neighbourhood [a, b], and blends as
// h_n = (1 - alpha) h_(n-1) + alpha c_n.
TEST(RefTaa, StaticBlendIsExponential) {
  ref::TaaHistory h;
  TaaParams p = params(false);
  p.settings.clip = TaaClip::Clamp;
  p.settings.space = TaaSpace::Rgb;
  const float a = 0.2f, b = 0.7f;
  (void)h.resolve(checker(a, b, false), flat(0.5f), p);
  p.historyValid = true;
  const ImageF o1 = h.resolve(checker(a, b, true), flat(0.5f), p);
  const ImageF o2 = h.resolve(checker(a, b, false), flat(0.5f), p);
  const float h1 = 0.9f * a + 0.1f * b;  // pixel (0, 0): a, then b, then a
  const float h2 = 0.9f * h1 + 0.1f * a;
  EXPECT_NEAR(o1.at(0, 0).r, h1, 1e-6f);
  EXPECT_NEAR(o2.at(0, 0).r, h2, 1e-6f);
}

// A ghost: the history holds 1.0 where the current frame is a uniform 0.2. Clamping and variance
// clipping (sigma 0: the box is the mean) both bring it to 0.2, so the output is 0.2.
TEST(RefTaa, ClampAndClipRemoveAGhost) {
  for (TaaClip clip : {TaaClip::Clamp, TaaClip::Variance})
    for (TaaSpace space : {TaaSpace::Rgb, TaaSpace::Ycocg}) {
      ref::TaaHistory h;
      TaaParams p = params(false);
      p.settings.clip = clip;
      p.settings.space = space;
      (void)h.resolve(flat(1.0f), flat(0.5f), p);
      p.historyValid = true;
      const ImageF out = h.resolve(flat(0.2f), flat(0.5f), p);
      EXPECT_NEAR(out.at(3, 3).r, 0.2f, 1e-5f) << enumName(clip) << " " << enumName(space);
      EXPECT_NEAR(out.at(3, 3).g, 0.2f, 1e-5f);
    }
}

// Variance clipping keeps a history inside mean +- gamma sigma untouched: on the checkerboard
// the centre's 3x3 holds 5 a and 4 b; a history of the mean lies inside the box.
TEST(RefTaa, VarianceClipKeepsAHistoryInsideTheBox) {
  ref::TaaHistory h;
  TaaParams p = params(false);
  p.settings.space = TaaSpace::Rgb;
  const float a = 0.2f, b = 0.7f, mean = (5 * a + 4 * b) / 9;
  (void)h.resolve(flat(mean), flat(0.5f), p);
  p.historyValid = true;
  const ImageF out = h.resolve(checker(a, b, false), flat(0.5f), p);
  const ImageF cur = checker(a, b, false);
  EXPECT_NEAR(out.at(3, 3).r, 0.9f * mean + 0.1f * cur.at(3, 3).r, 1e-5f);
}

// Current clip -> previous clip shifted by 2 / W in x: each pixel centre was one pixel to the
// right, so the motion is (+1, 0) and the history is the previous frame one pixel over; the last
// column came from off screen: rejected.
TEST(RefTaa, OnePixelShiftMotionAndHistory) {
  ref::TaaHistory h;
  TaaParams p = params(false);
  p.settings.clip = TaaClip::Clamp;
  p.settings.space = TaaSpace::Rgb;
  ImageF ramp(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) ramp.set(x, y, glm::vec4(0.1f * x, 0.1f * x, 0.1f * x, 1.0f));
  (void)h.resolve(ramp, flat(0.5f), p);
  p.historyValid = true;
  p.reproject = glm::translate(glm::mat4(1.0f), glm::vec3(2.0f / kW, 0.0f, 0.0f));
  ref::TaaHistory hm = h, hr = h;
  p.settings.debug = TaaDebug::Motion;
  const ImageF motion = hm.resolve(ramp, flat(0.5f), p);
  EXPECT_NEAR(motion.at(2, 2).r, 1.0f, 1e-5f);
  EXPECT_NEAR(motion.at(2, 2).g, 0.0f, 1e-5f);
  p.settings.debug = TaaDebug::Rejected;
  const ImageF rejected = hr.resolve(ramp, flat(0.5f), p);
  EXPECT_EQ(rejected.at(2, 2).r, 0.0f);
  EXPECT_EQ(rejected.at(kW - 1, 2).r, 1.0f);
  p.settings.debug = TaaDebug::None;
  const ImageF out = h.resolve(ramp, flat(0.5f), p);
  // Pixel 2: history = ramp at 3 (0.3), clamped to its neighbourhood [0.1, 0.3], blended with 0.2.
  EXPECT_NEAR(out.at(2, 2).r, 0.9f * 0.3f + 0.1f * 0.2f, 1e-6f);
  EXPECT_EQ(out.at(kW - 1, 2).r, ramp.at(kW - 1, 2).r);  // rejected: the current frame
}

// Disocclusion: the previous depth was 0.5 everywhere; now the left half is at 0.8 (the surface
// there was hidden). Outside 0.5 +- 5 %: rejected; the right half is kept.
TEST(RefTaa, DisocclusionRejectsTheHistory) {
  ref::TaaHistory h;
  TaaParams p = params(false);
  (void)h.resolve(flat(0.3f), flat(0.5f), p);
  p.historyValid = true;
  p.settings.debug = TaaDebug::Rejected;
  ImageF depth = flat(0.5f);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW / 2; ++x) depth.set(x, y, glm::vec4(0.8f, 0, 0, 1));
  const ImageF rejected = h.resolve(flat(0.3f), depth, p);
  EXPECT_EQ(rejected.at(1, 1).r, 1.0f);
  EXPECT_EQ(rejected.at(kW - 2, 1).r, 0.0f);
}

}  // namespace
}  // namespace moire

namespace moire {
namespace {

// An unmoved camera (TaaParams::cameraMoved false) disoccludes nothing: the depth test is
// skipped, so the half whose depth changed keeps its history (0.9 * 0.3 + 0.1 * 0.3 = 0.3 with
// a uniform frame; rejected would be the current frame, also 0.3: judged on the rejected view).
TEST(RefTaa, AnUnmovedCameraSkipsTheDepthTest) {
  ref::TaaHistory h;
  TaaParams p = params(false);
  (void)h.resolve(flat(0.3f), flat(0.5f), p);
  p.historyValid = true;
  p.cameraMoved = false;
  p.settings.debug = TaaDebug::Rejected;
  ImageF depth = flat(0.5f);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW / 2; ++x) depth.set(x, y, glm::vec4(0.8f, 0, 0, 1));
  const ImageF rejected = h.resolve(flat(0.3f), depth, p);
  EXPECT_EQ(rejected.at(1, 1).r, 0.0f);
}

}  // namespace
}  // namespace moire

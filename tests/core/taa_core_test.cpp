// Temporal AA's shared contract (core/taa.hpp) and the camera paths (core/camera_path.hpp).
// Expected values by hand: the Halton digits, the jitter's projection offset, the orbit's trig.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/camera.hpp"
#include "core/camera_path.hpp"
#include "core/taa.hpp"

namespace moire {
namespace {

TEST(TaaCore, HaltonPointsAreTheRadicalInverses) {
  // Base 2: 1 -> 0.1b, 2 -> 0.01b, 3 -> 0.11b; base 3: 1 -> 1/3, 2 -> 2/3, 3 -> 0.01 (1/9).
  EXPECT_FLOAT_EQ(radicalInverse(2, 1), 0.5f);
  EXPECT_FLOAT_EQ(radicalInverse(2, 2), 0.25f);
  EXPECT_FLOAT_EQ(radicalInverse(2, 3), 0.75f);
  EXPECT_FLOAT_EQ(radicalInverse(3, 1), 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(radicalInverse(3, 2), 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(radicalInverse(3, 3), 1.0f / 9.0f);
  TaaSettings s;
  const std::vector<glm::vec2> seq = taaSequence(s);
  ASSERT_EQ(seq.size(), 8u);
  // Snapped to 1/256: 1/3 -> 85/256, 2/3 -> 171/256.
  EXPECT_EQ(seq[0], glm::vec2(0.5f, 85.0f / 256.0f));
  EXPECT_EQ(seq[1], glm::vec2(0.25f, 171.0f / 256.0f));
  // Frame 9 is frame 1 again (length 8); the jitter is the point minus the centre.
  EXPECT_EQ(taaJitter(s, 9), seq[1] - glm::vec2(0.5f));
  EXPECT_EQ(taaJitter(s, 0), glm::vec2(0.0f, 85.0f / 256.0f - 0.5f));
}

TEST(TaaCore, PatternSequencesAreTheSamplePatterns) {
  TaaSettings s;
  s.sequence = TaaSequence::Pattern;
  s.pattern = SamplePattern::Rgss;
  s.length = 4;
  EXPECT_EQ(taaSequence(s).size(), 4u);
  s.pattern = SamplePattern::Queens8;  // 8 samples only
  EXPECT_THROW(taaSequence(s), std::invalid_argument);
}

TEST(TaaCore, JitterMovesTheProjectedPointByItsOffset) {
  Scene scene;
  RenderSettings s;
  s.width = 64;
  s.height = 32;
  s.camera.position = glm::vec3(0, 0, 5);
  const glm::vec4 p(0.3f, -0.2f, 0.0f, 1.0f);
  const auto pixel = [&](const RenderSettings& r) {
    const ViewSetup v = resolveView(scene, r);
    const glm::vec4 c = v.proj * v.view * p;
    return (glm::vec2(c) / c.w + 1.0f) * 0.5f * glm::vec2(64, 32);
  };
  RenderSettings j = s;
  j.jitter = glm::vec2(0.25f, -0.375f);
  // The scene moves by -jitter: the pixel centre then samples the scene at centre + jitter.
  const glm::vec2 d = pixel(j) - pixel(s);
  EXPECT_NEAR(d.x, -0.25f, 1e-4f);
  EXPECT_NEAR(d.y, 0.375f, 1e-4f);
  const RenderSettings f = taaFrameSettings([&] {
    RenderSettings t = s;
    t.post.method = PostMethod::Taa;
    t.frameIndex = 2;
    return t;
  }());
  EXPECT_EQ(f.post.method, PostMethod::None);
  EXPECT_EQ(f.jitter, taaJitter(TaaSettings{}, 2));
}

TEST(TaaCore, TrackerReprojectsByThePreviousCamera) {
  Scene scene;
  RenderSettings s;
  s.width = 32;
  s.height = 32;
  s.post.method = PostMethod::Taa;
  s.camera.position = glm::vec3(0, 0, 5);
  TaaTracker t;
  ViewSetup v = resolveView(scene, s);
  TaaParams p = t.begin(v, s);
  EXPECT_FALSE(p.historyValid);  // nothing before frame 0
  t.end(v, s);
  s.frameIndex = 1;
  p = t.begin(v, s);
  EXPECT_TRUE(p.historyValid);
  // A static camera: current clip -> previous clip is the identity.
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(p.reproject[c][r], c == r ? 1.0f : 0.0f, 1e-5f);
  EXPECT_FALSE(p.cameraMoved);
  RenderSettings moved = s;
  moved.camera.position = glm::vec3(0.1f, 0, 5);
  EXPECT_TRUE(t.begin(resolveView(scene, moved), moved).cameraMoved);
  // Frame 0 again, or a new size: a new history.
  s.frameIndex = 0;
  EXPECT_FALSE(t.begin(v, s).historyValid);
  s.frameIndex = 2;
  s.width = 16;
  EXPECT_FALSE(t.begin(v, s).historyValid);
}

TEST(TaaCore, CameraPaths) {
  RenderSettings s;
  s.cameraPath.type = CameraPathType::Orbit;
  s.cameraPath.center = glm::vec3(1, 0, 0);
  s.cameraPath.radius = 2.0f;
  s.cameraPath.height = 0.5f;
  s.cameraPath.degreesPerFrame = 90.0f;
  const CameraSettings c0 = cameraAtFrame(s, 0), c1 = cameraAtFrame(s, 1);
  ASSERT_TRUE(c0.position && c1.position);
  EXPECT_NEAR(glm::distance(*c0.position, glm::vec3(1, 0.5f, 2)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::distance(*c1.position, glm::vec3(3, 0.5f, 0)), 0.0f, 1e-5f);
  EXPECT_EQ(c1.target, glm::vec3(1, 0, 0));
  s.cameraPath.type = CameraPathType::Dolly;
  s.cameraPath.from = glm::vec3(0, 0, 4);
  s.cameraPath.to = glm::vec3(0, 0, 2);
  s.cameraPath.frames = 3;
  EXPECT_EQ(*cameraAtFrame(s, 1).position, glm::vec3(0, 0, 3));
  EXPECT_EQ(*cameraAtFrame(s, 7).position, glm::vec3(0, 0, 2));  // held at `to`
  EXPECT_EQ(settingsAtFrame(s, 7).frameIndex, 7);
  s.cameraPath.type = CameraPathType::None;
  EXPECT_FALSE(cameraAtFrame(s, 3).position.has_value());
}

}  // namespace
}  // namespace moire

// Parity tests: the GPU path on lavapipe against the CPU reference, compared in linear float.
// Each gate states why its numbers are what they are (starting values from
// ../shared/REFERENCE-NOTES.md, calibrated on lavapipe 22.3.6; the measured values are in each
// test's output line and in build/test-output/parity-summary.tsv).
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "io/gltf_loader.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "support/test_env.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;  // one 8-bit step, in linear units

// Untextured and magnified-texture scenes: both paths snap to 1/256 px with the same fill rule, so
// coverage is identical; colours differ by float rounding and by lavapipe's approximate sRGB decode
// (about +-0.35 of a step) and 8-bit bilinear weights (REFERENCE-NOTES: 4 steps for linear).
constexpr ParityGate kLinearGate{4 * kStep, 0.0, 4 * kStep,
                                 "bilinear/trilinear: 4 steps (lavapipe 8-bit weights, sRGB "
                                 "approximation), no pixel beyond"};

TEST(Parity, TexturedQuad) {
  expectParity(texturedQuadScene(), settingsFor(256, 192), kLinearGate);
}

// Nearest filtering: a pixel whose texture coordinate falls within 2^-7 texel of a texel edge may
// take either neighbour (subTexelPrecisionBits 8 on lavapipe vs float in the reference), so a few
// pixels may differ by a whole checker contrast; far away, the LOD envelope also picks either level.
TEST(Parity, CheckerPlaneNearest) {
  RenderSettings s = settingsFor(320, 240, false);
  s.camera.position = glm::vec3(0, 1.0f, 3.0f);
  s.camera.target = glm::vec3(0, 0.6f, -10.0f);
  const ParityGate gate{2 * kStep, 0.5, 1.0,
                        "nearest: 2 steps, and up to 0.5 % of pixels at texel edges may take the "
                        "neighbouring texel (REFERENCE-NOTES, nearest)"};
  expectParity(checkerPlaneScene(Filter::Nearest, MipmapMode::Nearest, false), s, gate);
}

TEST(Parity, CheckerPlaneTrilinear) {
  RenderSettings s = settingsFor(320, 240, false);
  s.camera.position = glm::vec3(0, 1.0f, 3.0f);
  s.camera.target = glm::vec3(0, 0.6f, -10.0f);
  // Trilinear: 4 steps plus the LOD envelope. lavapipe's log2 reads low by up to 0.043 levels
  // and it quantizes the mip blend weight to 8 bits, so near the horizon, where adjacent levels
  // differ strongly, a fraction of pixels differs by more.
  const ParityGate gate{4 * kStep, 1.0, 24 * kStep,
                        "trilinear: 4 steps; up to 1 % of pixels within the LOD envelope "
                        "(approximate log2, 0.043 levels) up to 24 steps"};
  expectParity(checkerPlaneScene(Filter::Linear, MipmapMode::Linear, true), s, gate);
}

TEST(Parity, CubeWithATexturePerFace) {
  RenderSettings s = settingsFor(256, 256);
  s.camera.position = glm::vec3(1.6f, 1.2f, 2.2f);
  expectParity(multiTextureCubeScene(), s, kLinearGate);
}

// The fill rule, on both paths: a fan of 16 triangles meeting at a pixel centre, with edges
// through pixel centres, covers exactly the 2h x 2h block of pixels (top and left boundaries in,
// bottom and right out), each pixel once: alpha 0.5 blending makes a double hit visible.
TEST(Parity, FanMeetingAtAPixelCentre) {
  const int w = 64, h = 64, cx = 31, cy = 30, half = 12;
  const Scene scene = fanScene(w, h, cx, cy, half);
  RenderSettings s = settingsFor(w, h, false);
  s.background = glm::vec4(0, 0, 0, 1);
  const ParityResult r = expectParity(scene, s, {1e-5, 0.0, 1e-5, "exact: same rule, no texture"});

  // Colours a pixel may have when covered exactly once: 0.5 * triangle colour over black.
  std::vector<glm::vec3> once;
  const Primitive& p = scene.meshes[0].primitives[0];
  for (size_t t = 0; t < p.vertices.size(); t += 3) once.push_back(0.5f * glm::vec3(p.vertices[t].color));
  for (const ImageF* img : {&r.gpu, &r.cpu}) {
    const char* path = img == &r.gpu ? "gpu" : "cpu";
    int wrong = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const bool inside = x >= cx - half && x < cx + half && y >= cy - half && y < cy + half;
        const glm::vec3 c(img->at(x, y));
        bool ok = false;
        if (!inside) ok = glm::length(c) < 1e-6f;
        else
          for (const glm::vec3& o : once) ok = ok || glm::length(c - o) < 1e-4f;
        if (!ok && ++wrong <= 5)
          ADD_FAILURE() << path << " pixel (" << x << ", " << y << ") " << (inside ? "inside" : "outside")
                        << " has (" << c.r << ", " << c.g << ", " << c.b << ")";
      }
    EXPECT_EQ(wrong, 0) << path << ": pixels drawn twice, missed or drawn outside the fan";
  }
}

// Geometry crossing the near plane must be clipped, not dropped or wrapped: the floor reaches the
// bottom rows and the wall cut by the near plane fills the left edge, on both paths.
TEST(Parity, GeometryCrossingTheNearPlane) {
  const Scene scene = nearPlaneScene();
  const RenderSettings s = settingsFor(256, 192);
  const ParityResult r = expectParity(scene, s, kLinearGate);
  for (const ImageF* img : {&r.gpu, &r.cpu}) {
    for (float v : img->pixels) ASSERT_TRUE(std::isfinite(v));
    const glm::vec4 bottom = img->at(128, 191), left = img->at(0, 96);
    EXPECT_GT(glm::length(glm::vec3(bottom) - glm::vec3(s.background)), 0.02f) << "floor missing";
    EXPECT_GT(glm::length(glm::vec3(left) - glm::vec3(s.background)), 0.02f) << "wall missing";
  }
}

// glTF sample models from ../shared/assets (CI has them; there, a missing one fails).
struct ModelCase {
  const char* name;
  ParityGate gate;
};

class ParityModel : public ::testing::TestWithParam<ModelCase> {};

TEST_P(ParityModel, MatchesReference) {
  const ModelCase& mc = GetParam();
  const std::string rel = std::string("models/") + mc.name + "/glTF/" + mc.name + ".gltf";
  MOIRE_REQUIRE_ASSET(path, rel);
  const Scene scene = loadGltf(path);
  expectParity(scene, settingsFor(320, 240), mc.gate);
}

// Textured models: trilinear minification over quads with the LOD envelope, as the checker plane.
constexpr ParityGate kModelGate{4 * kStep, 0.5, 32 * kStep,
                                "trilinear models: 4 steps; 0.5 % of pixels in the LOD envelope "
                                "or on texel edges of nearest samplers"};

INSTANTIATE_TEST_SUITE_P(
    Models, ParityModel,
    ::testing::Values(ModelCase{"BoxTextured", kModelGate},
                      ModelCase{"BoxTexturedNonPowerOfTwo", kModelGate},
                      ModelCase{"TextureCoordinateTest", kModelGate},
                      ModelCase{"TextureSettingsTest", kModelGate},
                      ModelCase{"VertexColorTest", kModelGate},
                      ModelCase{"AlphaBlendModeTest", kModelGate},
                      ModelCase{"MultiUVTest", kModelGate},
                      ModelCase{"TextureTransformTest", kModelGate}),
    [](const ::testing::TestParamInfo<ModelCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace moire::test

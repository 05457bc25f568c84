// Parity tests: the GPU path on lavapipe against the CPU reference, compared in linear float.
// Each gate states why its numbers are what they are (starting values from
// docs/CONVENTIONS.md, calibrated on lavapipe 22.3.6; the measured values are in each
// test's output line and in build/test-output/parity-summary.tsv).
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "support/test_env.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;  // one 8-bit step, in linear units

// The filtering envelope's colour thresholds (docs/CONVENTIONS.md, "How the conformance tests judge
// filtering": about 2 steps of 255 for nearest-only, about 4 for linear), +1 for sRGB textures
// (lavapipe's polynomial decode, +-0.35 step). Beyond the threshold a pixel must be explained by
// an allowed coordinate error, LOD or quad derivative (ref/envelope.hpp): zero pixels may not be.
constexpr EnvelopeGate kNearestEnvelope{3 * kStep,
                                        "nearest, sRGB texels: 2 + 1 steps, then the envelope"};
constexpr EnvelopeGate kLinearEnvelope{5 * kStep,
                                       "linear, sRGB texels: 4 + 1 steps, then the envelope"};

// Untextured and magnified-texture scenes: both paths snap to 1/256 px with the same fill rule, so
// coverage is identical; colours differ by float rounding and by lavapipe's approximate sRGB decode
// (about +-0.35 of a step) and 8-bit bilinear weights (docs/CONVENTIONS.md: 4 steps for linear).
constexpr ParityGate kLinearGate{4 * kStep, 0.0, 4 * kStep,
                                 "bilinear/trilinear: 4 steps (lavapipe 8-bit weights, sRGB "
                                 "approximation), no pixel beyond"};

TEST(Parity, TexturedQuad) {
  expectParity(texturedQuadScene(), settingsFor(256, 192), kLinearGate);
}

// Nearest filtering: a pixel whose texture coordinate falls within 2^-subTexelPrecisionBits texel
// of a texel edge may take either neighbour, so a few pixels differ by a whole checker contrast
// (measured 0.02 % beyond 2 steps); the envelope explains each of them or the test fails.
TEST(Parity, CheckerPlaneNearest) {
  RenderSettings s = settingsFor(320, 240, false);
  s.camera.position = glm::vec3(0, 1.0f, 3.0f);
  s.camera.target = glm::vec3(0, 0.6f, -10.0f);
  expectEnvelope(checkerPlaneScene(Filter::Nearest, MipmapMode::Nearest, false), s,
                 kNearestEnvelope);
}

TEST(Parity, CheckerPlaneTrilinear) {
  RenderSettings s = settingsFor(320, 240, false);
  s.camera.position = glm::vec3(0, 1.0f, 3.0f);
  s.camera.target = glm::vec3(0, 0.6f, -10.0f);
  // Trilinear: lavapipe's approximate log2 (up to 0.043 levels low) moves the mip blend weight,
  // but on this checker the levels blend smoothly, so 4 steps hold everywhere (measured 3.6).
  const ParityGate gate{4 * kStep, 0.0, 4 * kStep,
                        "trilinear: 4 steps (8-bit weights, approximate log2), no pixel beyond"};
  expectParity(checkerPlaneScene(Filter::Linear, MipmapMode::Linear, true), s, gate);
  expectEnvelope(checkerPlaneScene(Filter::Linear, MipmapMode::Linear, true), s, kLinearEnvelope);
}

// Every nearest / linear combination of min filter and mipmap mode on the grazing floor, judged
// by the envelope alone.
TEST(Parity, CheckerPlaneMipModesInEnvelope) {
  RenderSettings s = settingsFor(320, 240, false);
  s.camera.position = glm::vec3(0, 1.0f, 3.0f);
  s.camera.target = glm::vec3(0, 0.6f, -10.0f);
  for (const Filter f : {Filter::Nearest, Filter::Linear})
    for (const MipmapMode m : {MipmapMode::Nearest, MipmapMode::Linear}) {
      SCOPED_TRACE(std::string(toString(f)) + " / mipmap " + toString(m));
      expectEnvelope(checkerPlaneScene(f, m, true), s,
                     f == Filter::Nearest ? kNearestEnvelope : kLinearEnvelope);
    }
  // LINEAR without mips (maxLod 0.25, glTF's LINEAR min filter): bilinear on level 0 even at
  // the horizon, where the interpolation error spans texels (ranges, ref/envelope.hpp).
  SCOPED_TRACE("linear, no mips");
  expectEnvelope(checkerPlaneScene(Filter::Linear, MipmapMode::Nearest, false), s, kLinearEnvelope);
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
  for (size_t t = 0; t < p.vertices.size(); t += 3)
    once.push_back(0.5f * glm::vec3(p.vertices[t].color));
  for (const ImageF* img : {&r.gpu, &r.cpu}) {
    const char* path = img == &r.gpu ? "gpu" : "cpu";
    int wrong = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const bool inside = x >= cx - half && x < cx + half && y >= cy - half && y < cy + half;
        const glm::vec3 c(img->at(x, y));
        bool ok = false;
        if (!inside)
          ok = glm::length(c) < 1e-6f;
        else
          for (const glm::vec3& o : once) ok = ok || glm::length(c - o) < 1e-4f;
        if (!ok && ++wrong <= 5)
          ADD_FAILURE() << path << " pixel (" << x << ", " << y << ") "
                        << (inside ? "inside" : "outside") << " has (" << c.r << ", " << c.g << ", "
                        << c.b << ")";
      }
    EXPECT_EQ(wrong, 0) << path << ": pixels drawn twice, missed or drawn outside the fan";
  }
}

// Geometry crossing the near plane must be clipped, not dropped or wrapped: the floor reaches the
// bottom rows and the wall cut by the near plane fills the left edge, on both paths.
TEST(Parity, GeometryCrossingTheNearPlane) {
  const Scene scene = nearPlaneScene();
  const RenderSettings s = settingsFor(256, 192);
  // The floor recedes at a grazing angle, where the LOD (quad derivatives, approximate log2)
  // moves the trilinear weight of the grid's sharp lines (measured 0.11 % of pixels beyond 4
  // steps, the worst at 5.9): the envelope must explain every one.
  const EnvelopeResult r = expectEnvelope(scene, s, kLinearEnvelope);
  for (const ImageF* img : {&r.gpu, &r.report.reference}) {
    for (float v : img->pixels) ASSERT_TRUE(std::isfinite(v));
    const glm::vec4 bottom = img->at(128, 191), left = img->at(0, 96);
    EXPECT_GT(glm::length(glm::vec3(bottom) - glm::vec3(s.background)), 0.02f) << "floor missing";
    EXPECT_GT(glm::length(glm::vec3(left) - glm::vec3(s.background)), 0.02f) << "wall missing";
  }
}

// The shipped default scene (scenes/default.json) at a quarter of its size: magnified and
// strongly minified checker, a zone plate, grazing angles. Measured on lavapipe 22.3.6 at 960x540:
// max 6.1 steps, mean 0.08 steps.
TEST(Parity, DefaultScene) {
  const SceneFile sf =
      loadSceneFile(sourceDir() + "/scenes/default.json", {"image.width=480", "image.height=270"});
  const Scene scene = loadSceneGltf(sf);
  // Trilinear at grazing angles and on the zone plate (measured 0.25 % beyond 4 steps, up to
  // 10): every such pixel must lie in the envelope.
  expectEnvelope(scene, sf.settings, kLinearEnvelope);
}

// glTF sample models from ../shared/assets (CI has them; there, a missing one fails).
struct ModelCase {
  const char* name;
  ParityGate gate;
  // Judged by the envelope (zero invalid) instead of `gate`; false where alpha-cutoff flips
  // (MASK) decide pixels, which the envelope does not model.
  bool envelope = false;
  EnvelopeGate envelopeGate{};
};

// gtest prints the parameter in test listings; the model's name says it all.
void PrintTo(const ModelCase& c, std::ostream* os) {
  *os << c.name;
}

class ParityModel : public ::testing::TestWithParam<ModelCase> {};

TEST_P(ParityModel, MatchesReference) {
  const ModelCase& mc = GetParam();
  const std::string rel = std::string("models/") + mc.name + "/glTF/" + mc.name + ".gltf";
  MOIRE_REQUIRE_ASSET(path, rel);
  const Scene scene = loadGltf(path);
  if (mc.envelope)
    expectEnvelope(scene, settingsFor(320, 240), mc.envelopeGate);
  else
    expectParity(scene, settingsFor(320, 240), mc.gate);
}

// Models whose samplers filter linearly within a level (glTF defaults, LINEAR): 4 steps as the
// procedural scenes, with a handful of pixels for the LOD envelope at minified sharp edges
// (VertexColorTest: 1 pixel at 4.5 steps).
constexpr ParityGate kLinearModelGate{4 * kStep, 0.01, 8 * kStep,
                                      "linear samplers: 4 steps; 0.01 % of pixels in the LOD "
                                      "envelope up to 8 steps"};
// NEAREST_MIPMAP_LINEAR samplers (BoxTextured, TextureSettingsTest): the texel a pixel takes
// flips where the coordinate is within 2^-7 texel of a texel edge, a full texture contrast on
// these sharp-edged images (measured 0.09-0.11 % of pixels).
constexpr ParityGate kNearestModelGate{4 * kStep, 0.25, 1.0,
                                       "nearest-within-level samplers: 4 steps; 0.25 % of pixels "
                                       "at texel edges may take the neighbouring texel"};
// AlphaBlendModeTest: MASK materials discard where the sampled alpha crosses the cutoff, and a
// JPEG-textured stand minified 6x: pixels at the cutoff flip between background and surface
// (measured 0.34 %).
// Its wall is normal-mapped (glTF 2.0 3.9.3): the normal map's hardware trilinear lookup differs
// by up to the texture gate's 4 steps (lavapipe's 8-bit filter weights), and decoding
// (2 rgb - 1) doubles that before it tilts the normal, so the lit marble gets 8 steps (measured:
// 1.6 % of pixels over 4 steps, 0.17 % over 6, 0.01 % over 8 -- the cutoff pixels).
constexpr ParityGate kAlphaModelGate{8 * kStep, 0.5, 1.0,
                                     "alpha cutoff, normal-mapped wall: 8 steps (the normal "
                                     "map's 4-step lookup, doubled by its decode); 0.5 % of "
                                     "pixels where the sampled alpha is at the cutoff may flip"};

INSTANTIATE_TEST_SUITE_P(
    Models, ParityModel,
    ::testing::Values(ModelCase{"BoxTextured", kNearestModelGate, true, kNearestEnvelope},
                      ModelCase{"BoxTexturedNonPowerOfTwo", kNearestModelGate, true,
                                kNearestEnvelope},
                      ModelCase{"TextureCoordinateTest", kLinearModelGate, true, kLinearEnvelope},
                      ModelCase{"TextureSettingsTest", kNearestModelGate, true, kNearestEnvelope},
                      ModelCase{"VertexColorTest", kLinearModelGate, true, kLinearEnvelope},
                      ModelCase{"AlphaBlendModeTest", kAlphaModelGate},
                      ModelCase{"MultiUVTest", kLinearModelGate, true, kLinearEnvelope},
                      ModelCase{"TextureTransformTest", kLinearModelGate, true, kLinearEnvelope}),
    [](const ::testing::TestParamInfo<ModelCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace moire::test

// Light maps (docs/techniques/light-maps.md), GPU path vs CPU reference on a small generated light
// map, every mode and both UV sets; plus analytic checks both paths must meet (a constant light map
// gives exactly base x L) and the error for a light map that could not be read.
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.hpp"
#include "core/lightmap.hpp"
#include "parity_harness.hpp"
#include "procedural.hpp"

namespace {

using namespace moire;
using namespace moire::test;

// 8 x 8 texels with smooth and sharp changes (a gradient in red, a checker in green, blue
// constant), values above 1 included: float texels, no clamping on either path.
std::shared_ptr<const ImageF> testLightmap() {
  auto m = std::make_shared<ImageF>(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      m->set(
          x, y,
          glm::vec4(0.1f + 0.2f * static_cast<float>(x), ((x + y) % 2) ? 0.9f : 0.2f, 0.5f, 1.0f));
  return m;
}

// A lit quad, tilted so the interpolation is perspective-correct across it; TEXCOORD_1 is a
// rotated, shrunk copy of TEXCOORD_0 so the two UV sets give different images.
Scene lightmapScene(LightmapMode mode, int texcoord, std::shared_ptr<const ImageF> map) {
  Scene s;
  s.sourcePath = "procedural:lightmap";
  const int mat = addMaterial(s, -1, glm::vec4(0.8f, 0.6f, 0.9f, 1.0f));
  LightmapSettings& lm = s.materials[static_cast<size_t>(mat)].lightmap;
  lm.enabled = true;
  lm.texcoord = texcoord;
  lm.mode = mode;
  lm.intensity = 1.25f;
  lm.texels = std::move(map);
  Primitive p = quad({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, {1, 1}, mat);
  for (Vertex& v : p.vertices) v.uv1 = glm::vec2(0.15f + 0.7f * v.uv0.y, 0.1f + 0.8f * v.uv0.x);
  addPrimitive(s, p, glm::rotate(glm::mat4(1.0f), 0.5f, glm::vec3(1, 0.3f, 0)));
  Camera c;
  c.yfov = 0.9f;
  s.cameras.push_back(c);
  Node n;
  n.camera = 0;
  n.local = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 3));
  s.nodes.push_back(n);
  s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
  return s;
}

// Both paths interpolate the UV at the pixel centre and filter float texels bilinearly without
// quantization (lavapipe's float path for R32G32B32A32_SFLOAT; src/ref/lightmap.cpp), so they
// differ only by float rounding of the interpolated coordinate (and of the lighting terms):
// with texel steps up to 0.7 (x intensity 1.25) over 8 texels a coordinate difference of 1e-5
// moves L by ~1e-4. Measured on lavapipe 22.3.6: at most 4.6e-4 (0.12 of an 8-bit step) over the
// six renders; one 8-bit step leaves a margin of 8.
constexpr ParityGate kGate{1.0 / 255.0, 0.0, 1.0 / 255.0,
                           "float bilinear on both paths; only coordinate rounding differs"};

// Measured on lavapipe 22.3.6, 64 x 64: MSAA 4x + centroid 28 pixels (0.68 %) over one step, at
// most 2.7 steps; emulated RGSS 4 passes 3 pixels (0.07 %), at most 1.2 steps. The pixels that
// differ by 2 or more sRGB codes lie on triangle edges (the quad's rim and its diagonal), where
// the coverage-dependent shading point (the centroid; interpolateAtOffset extrapolating outside
// the triangle) is the implementation's choice. Elsewhere, as kGate.
constexpr ParityGate kAaGate{
    1.0 / 255.0, 1.0, 4.0 / 255.0,
    "as kGate inside; edge pixels shaded at other points: <= 1 %, 4 steps"};

TEST(LightmapParity, EveryModeAndUvSet) {
  for (LightmapMode mode : {LightmapMode::Multiply, LightmapMode::Ambient, LightmapMode::Only})
    for (int tc : {0, 1}) {
      SCOPED_TRACE(std::string(toString(mode)) + " TEXCOORD_" + std::to_string(tc));
      const ParityResult r =
          expectParity(lightmapScene(mode, tc, testLightmap()), settingsFor(64, 64), kGate);
      EXPECT_TRUE(r.passed);
    }
}

TEST(LightmapParity, MsaaCentroidAndEmulatedSampleLocations) {
  // The light-map coordinate goes through the same interpolation switches as the others
  // (centroid, interpolateAtOffset in emulated passes); kAaGate says what the rim allows.
  const Scene scene = lightmapScene(LightmapMode::Multiply, 1, testLightmap());
  RenderSettings msaa = settingsFor(64, 64);
  msaa.aa.samples = 4;
  msaa.aa.centroid = true;
  EXPECT_TRUE(expectParity(scene, msaa, kAaGate).passed);
  RenderSettings emu = settingsFor(64, 64);
  emu.aa.samples = 4;
  emu.aa.pattern = SamplePattern::Rgss;
  emu.aa.sampleLocations = SampleLocationsMode::Emulated;
  EXPECT_TRUE(expectParity(scene, emu, kAaGate).passed);
}

TEST(LightmapParity, ConstantLightMapGivesBaseTimesL) {
  // L = intensity 1.25 x (0.4, 0.8, 0.2) everywhere. mode only: the colour is L; multiply: the
  // base colour factor times L, whatever the light and normal. Checked at the image centre, which
  // the quad covers, on both paths.
  auto flat = std::make_shared<ImageF>(4, 4, glm::vec4(0.4f, 0.8f, 0.2f, 1.0f));
  const glm::vec3 L = 1.25f * glm::vec3(0.4f, 0.8f, 0.2f);
  for (Renderer* r : {&gpuRenderer(), &cpuRenderer()}) {
    SCOPED_TRACE(r->name());
    const ImageF only = r->render(lightmapScene(LightmapMode::Only, 1, flat), settingsFor(32, 32));
    const glm::vec4 o = only.at(16, 16);
    EXPECT_NEAR(o.r, L.r, 1e-6f);
    EXPECT_NEAR(o.g, L.g, 1e-6f);
    EXPECT_NEAR(o.b, L.b, 1e-6f);
    const ImageF mul =
        r->render(lightmapScene(LightmapMode::Multiply, 0, flat), settingsFor(32, 32));
    const glm::vec4 m = mul.at(16, 16);
    EXPECT_NEAR(m.r, 0.8f * L.r, 1e-6f);
    EXPECT_NEAR(m.g, 0.6f * L.g, 1e-6f);
    EXPECT_NEAR(m.b, 0.9f * L.b, 1e-6f);
  }
  EXPECT_TRUE(takeValidationMessages().empty());
}

TEST(LightmapParity, UnreadableLightMapIsAnInputErrorOnBothPaths) {
  Scene s = lightmapScene(LightmapMode::Multiply, 1, nullptr);
  LightmapSettings& lm = s.materials[0].lightmap;
  lm.errorFile = "model.gltf";
  lm.errorField = "materials[0].extras.moire.lightmap.image";
  lm.errorMessage = "file not found: \"missing.exr\"";
  for (Renderer* r : {&gpuRenderer(), &cpuRenderer()}) {
    SCOPED_TRACE(r->name());
    try {
      r->render(s, settingsFor(16, 16));
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), lm.errorField);
      EXPECT_NE(std::string(e.what()).find("missing.exr"), std::string::npos);
    }
  }
}

}  // namespace

// Emissive materials (docs/techniques/pbr-materials.md): GPU vs CPU in linear float on procedural
// scenes, and both paths against values derived from the glTF 2.0 spec on two Khronos test
// assets (TextureEncodingTest's emissive row, TextureLinearInterpolationTest's spheres).
#include <cmath>

#include <gtest/gtest.h>

#include "core/camera.hpp"
#include "io/gltf_loader.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "support/test_env.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;  // one 8-bit step, in linear units

// The sRGB decode of an 8-bit value (IEC 61966-2-1, the glTF 2.0 3.9.2 transfer function).
double srgbToLinear(int v) {
  const double c = v / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// A grazing checker floor (trilinear, mip-mapped: minification and quad derivatives matter)
// whose material has a grey base colour texture, and an emissive texture of its own (another
// image, TEXCOORD_1 with a KHR_texture_transform) at strength 1.5.
Scene emissiveFloorScene() {
  Scene s = checkerPlaneScene(Filter::Linear, MipmapMode::Linear, true);
  SamplerDesc smp;  // linear, trilinear, repeat
  Material& m = s.materials.front();
  m.baseColorFactor = glm::vec4(0.3f, 0.3f, 0.3f, 1.0f);
  m.emissiveFactor = glm::vec3(1.0f, 0.8f, 0.6f);
  m.emissiveStrength = 1.5f;
  m.emissiveTexture.texture = addTexture(s, gridImage(32, 4, 3), smp);
  m.emissiveTexture.texCoord = 1;
  m.emissiveTexture.transform.scale = glm::vec2(0.5f, 0.25f);
  m.emissiveTexture.transform.rotation = 0.3f;
  return s;
}

// Four quads side by side under the pixel camera: emissive factor only (lit, Lambert); the same
// unlit (KHR_materials_unlit); an emissive texture without a base colour texture; a MASK
// material whose base alpha discards half of it while the rest emits.
Scene emissiveQuadsScene(int width, int height) {
  Scene s;
  s.sourcePath = "procedural:emissive-quads";
  SamplerDesc smp;
  const int grid = addTexture(s, gridImage(16, 4), smp);
  const int alpha =
      addTexture(s,
                 makeImage(
                     8, 8, [](int x, int) { return glm::u8vec4(200, 200, 200, x < 4 ? 40 : 255); },
                     "alpha halves"),
                 smp);
  const float w = static_cast<float>(width) / 4.0f, h = static_cast<float>(height) * 0.8f;
  const int lit = addMaterial(s, -1, glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
  s.materials[static_cast<size_t>(lit)].emissiveFactor = glm::vec3(0.5f, 0.1f, 0.0f);
  const int unlit = addMaterial(s, -1, glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
  s.materials[static_cast<size_t>(unlit)].unlit = true;
  s.materials[static_cast<size_t>(unlit)].emissiveFactor = glm::vec3(0.1f, 0.5f, 0.0f);
  const int tex = addMaterial(s, -1, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  s.materials[static_cast<size_t>(tex)].emissiveFactor = glm::vec3(1.0f);
  s.materials[static_cast<size_t>(tex)].emissiveStrength = 2.0f;
  s.materials[static_cast<size_t>(tex)].emissiveTexture.texture = grid;
  const int mask = addMaterial(s, alpha, glm::vec4(1.0f), AlphaMode::Mask);
  s.materials[static_cast<size_t>(mask)].emissiveFactor = glm::vec3(0.0f, 0.3f, 0.3f);
  const int mats[4] = {lit, unlit, tex, mask};
  for (int i = 0; i < 4; ++i) {
    const float x0 = -static_cast<float>(width) / 2.0f + static_cast<float>(i) * w + 2.0f;
    addPrimitive(s, quad({x0, -h / 2, 0}, {w - 4.0f, 0, 0}, {0, h, 0}, {1, 1}, mats[i]));
  }
  addPixelCamera(s, width, height);
  return s;
}

// Emission adds up to factor x strength x (the texture lookup's error) on top of the base colour
// terms: the base colour's 4 steps (lavapipe's 8-bit bilinear weights and approximate sRGB
// decode, docs/CONVENTIONS.md) times its shading (<= 0.3 here) plus the emissive lookup's 4
// steps times 1.5 x 1.0: 5.2 steps. Pixels at the horizon in the LOD envelope of either texture
// (lavapipe's approximate log2) may exceed it: 0.2 % up to 10 steps.
constexpr ParityGate kEmissiveFloorGate{6 * kStep, 0.2, 10 * kStep,
                                        "base 4 steps x 0.3 + emissive 4 steps x 1.5; 0.2 % in "
                                        "the LOD envelope of two textures up to 10 steps"};

TEST(ParityEmissive, TexturedFloorTrilinear) {
  RenderSettings s = settingsFor(240, 160);
  s.camera.position = glm::vec3(0, 1.0f, 3.0f);
  s.camera.target = glm::vec3(0, 0.6f, -10.0f);
  expectParity(emissiveFloorScene(), s, kEmissiveFloorGate);
}

// Magnified lookups on axis-aligned quads: 4 steps for the emissive texture's bilinear lookup
// times strength 2 = 8 steps where it is textured, exact float elsewhere; the MASK quad's
// discard edge is a texel edge far from the cutoff (alpha 40 or 255), so no pixel flips.
constexpr ParityGate kEmissiveQuadsGate{8 * kStep, 0.0, 8 * kStep,
                                        "magnified bilinear emissive texture: 4 steps x strength "
                                        "2; everything else float rounding"};

TEST(ParityEmissive, QuadsLitUnlitTexturedMasked) {
  const int w = 192, h = 96;
  const Scene scene = emissiveQuadsScene(w, h);
  const ParityResult r = expectParity(scene, settingsFor(w, h), kEmissiveQuadsGate);
  // The values themselves, from the spec's rule (emission added to the lit colour, not lit):
  // the unlit quad is base + emission exactly.
  const glm::vec4 unlit = r.gpu.at(w * 3 / 8, h / 2);
  EXPECT_NEAR(unlit.r, 0.2 + 0.1, 1e-5);
  EXPECT_NEAR(unlit.g, 0.4 + 0.5, 1e-5);
  EXPECT_NEAR(unlit.b, 0.6, 1e-5);
}

// The same quads with filter_impl = shader: the emissive texture (no base colour texture on
// its quad) goes through filters.glsl / ref::shaderFilter, selected by its own slot's modes.
TEST(ParityEmissive, ShaderFilteredEmissiveTexture) {
  const int w = 192, h = 96;
  RenderSettings s = settingsFor(w, h);
  s.texture.filterImpl = FilterImpl::Shader;
  s.texture.filter = TextureFilter::Anisotropic;
  expectParity(emissiveQuadsScene(w, h), s, kEmissiveQuadsGate);
}

// Where world point p lands in the framebuffer (the renderers' own camera: the framing camera of
// a glTF without one); the expected colours below do not come from the renderers.
glm::ivec2 pixelOf(const Scene& scene, const RenderSettings& s, glm::vec3 p) {
  const ViewSetup v = resolveView(scene, s);
  const glm::vec4 c = v.proj * v.view * glm::vec4(p, 1.0f);
  return {static_cast<int>((c.x / c.w * 0.5f + 0.5f) * static_cast<float>(s.width)),
          static_cast<int>((c.y / c.w * 0.5f + 0.5f) * static_cast<float>(s.height))};
}

// Both paths' colour at world point p, for the expectations.
void expectColourAt(const Scene& scene, const RenderSettings& s, glm::vec3 p, glm::vec3 want,
                    double tol, const char* what) {
  const glm::ivec2 px = pixelOf(scene, s, p);
  for (Renderer* r : {&gpuRenderer(), &cpuRenderer()}) {
    const ImageF img = r->render(scene, s);
    const glm::vec4 got = img.at(px.x, px.y);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(got[c], want[c], tol) << what << " channel " << c << " on " << r->name()
                                        << " at (" << px.x << ", " << px.y << ")";
  }
  EXPECT_TRUE(takeValidationMessages().empty());
}

// TextureEncodingTest's middle row (README: "base color and emissive must be decoded from sRGB"):
// four spheres with black base colour and an emission of sRGB 136 green, as a factor
// (0.24620132670783548 in the JSON, the decoded value) or as 1x1 textures (plain, with a gAMA
// chunk, with an ICC profile: both must be ignored, glTF 2.0 3.9.2). Black base colour: the lit
// colour is 0 whatever the light, so every sphere centre is exactly the decoded emission. 2
// steps: lavapipe's polynomial sRGB decode (+-0.35 step) and 8-bit texel storage.
TEST(ModelsEmissive, TextureEncodingTestEmissiveRowIsGreen) {
  MOIRE_REQUIRE_ASSET(path, "models/TextureEncodingTest/glTF/TextureEncodingTest.gltf");
  const Scene scene = loadGltf(path);
  const RenderSettings s = settingsFor(320, 320);
  const double green = srgbToLinear(136);
  ASSERT_NEAR(green, 0.24620132670783548, 1e-6);  // the asset's own factor
  // Nodes 5-8: translation (2 + 3 i, 5, 0) under the root's (-4.75, -6, 0).
  for (int i = 0; i < 4; ++i)
    expectColourAt(scene, s, glm::vec3(-2.75f + 3.0f * static_cast<float>(i), -1.0f, 1.0f),
                   glm::vec3(0.0, green, 0.0), 2 * kStep, "emissive row sphere");
}

// TextureLinearInterpolationTest (README: "passes when two spheres are rendered with nearly the
// same color"): the left sphere emits the factor (0, 0.5, 0); the right samples a 2x1 texture
// (black, sRGB 255 green) at u = 0.5 for every vertex (the asset's TEXCOORD_0), half-way between
// the texel centres, LINEAR: 0.5 x 0 + 0.5 x 1 = 0.5 when filtered after the sRGB decode, 0.214
// when before (the README's "incorrect" screenshot). Black base colour, as above. 2 steps:
// lavapipe's 8-bit bilinear weights.
TEST(ModelsEmissive, TextureLinearInterpolationTestSpheresMatch) {
  MOIRE_REQUIRE_ASSET(
      path, "models/TextureLinearInterpolationTest/glTF/TextureLinearInterpolationTest.gltf");
  const Scene scene = loadGltf(path);
  const RenderSettings s = settingsFor(320, 240);
  expectColourAt(scene, s, glm::vec3(-1.5f, -1.0f, 1.0f), glm::vec3(0.0, 0.5, 0.0), 1e-5,
                 "factor sphere");
  expectColourAt(scene, s, glm::vec3(1.5f, -1.0f, 1.0f), glm::vec3(0.0, 0.5, 0.0), 2 * kStep,
                 "texture sphere");
}

}  // namespace
}  // namespace moire::test

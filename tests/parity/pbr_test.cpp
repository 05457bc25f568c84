// render.shading = pbr (docs/techniques/pbr-materials.md): the glTF 2.0 metallic-roughness BRDF
// (Appendix B), GPU vs CPU in linear float on spheres across metallic and roughness, and both
// paths against the closed form of the BRDF where it has one (light, view and normal aligned).
#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <glm/gtc/constants.hpp>

#include "io/envmap_io.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "support/test_env.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;  // one 8-bit step, in linear units

// Two rows of spheres, dielectric above and metal below, roughness 0.25 .. 1 left to right, and
// a fifth column whose roughness and metallic come from a UNORM texture (G and B) times factors,
// with an occlusion texture (R, a ramp around the sphere).
Scene pbrSpheresScene() {
  Scene s;
  s.sourcePath = "procedural:pbr-spheres";
  SamplerDesc smp;
  const int mr = addTexture(s,
                            makeImage(
                                16, 16,
                                [](int x, int y) {
                                  return glm::u8vec4(0, static_cast<uint8_t>(60 + 12 * x),
                                                     static_cast<uint8_t>(y < 8 ? 0 : 255), 255);
                                },
                                "metal-rough"),
                            smp, false);
  const int ao = addTexture(
      s,
      makeImage(
          16, 16, [](int x, int) { return glm::u8vec4(static_cast<uint8_t>(16 * x), 0, 0, 255); },
          "occlusion"),
      smp, false);
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 5; ++col) {
      const int m = addMaterial(s, -1, glm::vec4(0.9f, 0.55f, 0.25f, 1.0f));
      Material& mat = s.materials[static_cast<size_t>(m)];
      mat.metallicFactor = col == 4 ? 1.0f : static_cast<float>(row);
      mat.roughnessFactor = col == 4 ? 1.0f : 0.25f * static_cast<float>(col + 1);
      if (col == 4) mat.metallicRoughnessTexture.texture = mr;
      if (col == 4) mat.occlusionTexture.texture = ao;
      addPrimitive(
          s, uvSphere({-4.4f + 2.2f * static_cast<float>(col), 1.1f - 2.2f * row, 0.0f}, 1.0f, m));
    }
  return s;
}

RenderSettings pbrSettings(int w, int h) {
  RenderSettings s = settingsFor(w, h);
  s.shading = ShadingModel::Pbr;
  s.camera.position = glm::vec3(0.0f, 0.5f, 9.0f);
  s.camera.target = glm::vec3(0.0f);
  s.light.direction = glm::vec3(-0.5f, -0.6f, -0.6f);
  s.light.intensity = 2.0f;
  return s;
}

// Both paths evaluate the same formulas in float from the same interpolated normal; they differ
// by float rounding and by llvmpipe's pow / sqrt / normalize approximations. Off the highlights
// that is under 4 steps. The highlight centres of the smooth metals are far above 1 (roughness
// 0.25: D = 1 / (pi alpha^2) = 81 at its peak, radiance ~100 under intensity 2), where the same
// relative error is many absolute steps: 0.1 % of pixels may exceed 4 steps, bounded by the
// relative check below (checkRelative), not by an absolute cap.
constexpr ParityGate kPbrGate{4 * kStep, 0.1, 1e30,
                              "float BRDF on both paths: 4 steps; 0.1 % of pixels (highlight "
                              "centres, values up to ~100) held by a relative bound instead"};

// Every channel within 4 steps plus 1 % of its value: at a lobe's peak d ln D / d(N.H) =
// 4 (1 - alpha^2) / alpha^2, about 1000 at roughness 0.25, so a 1e-5 difference in the
// interpolated, normalized n (float rounding, llvmpipe's rsqrt) is 1 % of the value (measured:
// 0.3 % at the roughness-0.25 metal's peak).
void checkRelative(const ParityResult& r) {
  double worst = 0.0;
  for (int y = 0; y < r.gpu.height; ++y)
    for (int x = 0; x < r.gpu.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double g = r.gpu.at(x, y)[c], v = r.cpu.at(x, y)[c];
        worst = std::max(worst, std::abs(g - v) / (4 * kStep + 1e-2 * std::max(g, v)));
      }
  EXPECT_LE(worst, 1.0) << "worst |gpu - cpu| / (4 steps + 1 % of the value)";
  std::cout << "[parity] relative bound used: " << worst << " of 1\n";
}

TEST(ParityPbr, SpheresAcrossMetallicAndRoughness) {
  checkRelative(expectParity(pbrSpheresScene(), pbrSettings(320, 160), kPbrGate));
}

TEST(ParityPbr, SpheresShaderFilteredTexture) {
  RenderSettings s = pbrSettings(320, 160);
  s.texture.filterImpl = FilterImpl::Shader;
  s.texture.filter = TextureFilter::Trilinear;
  checkRelative(expectParity(pbrSpheresScene(), s, kPbrGate));
}

// With n = l = v (a quad facing an orthographic camera, the light travelling down the view)
// h = n, |V.H| = 1, so Schlick's F is F0, D = 1 / (pi alpha^2), the separable Smith V = 1 / 4,
// and glTF's Appendix B gives f = (1 - 0.04) c_diff / pi + F0 / (4 pi alpha^2); moire scales
// by pi x intensity (pbr.glsl) and adds ambient x (c_diff + F0). Values from that formula, not
// from the renderers.
// The fifth quad takes metallic and roughness from a 1x1 UNORM texture (B 255, G 128: linear
// data, 3.9.2) times factors 1 and 0.9; the sixth has an occlusion texture (R 64, strength 0.5:
// the ambient term times 1 + 0.5 (64 / 255 - 1), 3.9.6).
TEST(ParityPbr, HeadOnQuadsMatchTheClosedForm) {
  const int w = 240, h = 40;
  Scene s;
  s.sourcePath = "procedural:pbr-head-on";
  const glm::vec3 c(0.6f, 0.3f, 0.1f);
  const float metal[6] = {0.0f, 0.0f, 1.0f, 0.5f, 1.0f, 0.0f},
              rough[6] = {0.5f, 1.0f, 0.7f, 0.8f, 0.9f * 128.0f / 255.0f, 0.5f};
  const double occlusion[6] = {1, 1, 1, 1, 1, 1.0 + 0.5 * (64.0 / 255.0 - 1.0)};
  const int mr = addTexture(s,
                            makeImage(
                                1, 1, [](int, int) { return glm::u8vec4(0, 128, 255, 255); }, "mr"),
                            SamplerDesc{}, false);
  const int ao = addTexture(s,
                            makeImage(
                                1, 1, [](int, int) { return glm::u8vec4(64, 0, 0, 255); }, "ao"),
                            SamplerDesc{}, false);
  for (int i = 0; i < 6; ++i) {
    const int m = addMaterial(s, -1, glm::vec4(c, 1.0f));
    s.materials[static_cast<size_t>(m)].metallicFactor = i == 4 ? 1.0f : metal[i];
    s.materials[static_cast<size_t>(m)].roughnessFactor = i == 4 ? 0.9f : rough[i];
    if (i == 4) s.materials[static_cast<size_t>(m)].metallicRoughnessTexture.texture = mr;
    if (i == 5) {
      s.materials[static_cast<size_t>(m)].occlusionTexture.texture = ao;
      s.materials[static_cast<size_t>(m)].occlusionStrength = 0.5f;
    }
    addPrimitive(s, quad({-120.0f + 40.0f * static_cast<float>(i) + 2.0f, -18.0f, 0.0f},
                         {36.0f, 0.0f, 0.0f}, {0.0f, 36.0f, 0.0f}, {1, 1}, m));
  }
  addPixelCamera(s, w, h);
  RenderSettings rs = settingsFor(w, h);
  rs.shading = ShadingModel::Pbr;
  rs.light.direction = glm::vec3(0.0f, 0.0f, -1.0f);
  rs.light.intensity = 0.5f;
  rs.light.ambient = 0.1f;
  const ParityResult r = expectParity(
      s, rs, ParityGate{1e-5, 0.0, 1e-5, "float rounding only: one normal, no texture gradient"});
  for (int i = 0; i < 6; ++i) {
    const double a = std::max(double(rough[i]) * rough[i], 1e-3), a2 = a * a;
    for (int ch = 0; ch < 3; ++ch) {
      const double cd = c[ch] * (1.0 - metal[i]);
      const double f0 = 0.04 * (1.0 - metal[i]) + c[ch] * metal[i];
      const double want = 0.1 * occlusion[i] * (cd + f0) + 0.5 * (0.96 * cd + f0 / (4.0 * a2));
      for (const ImageF* img : {&r.gpu, &r.cpu})
        EXPECT_NEAR(img->at(20 + 40 * i, h / 2)[ch], want, 2e-5 * std::max(1.0, want))
            << "quad " << i << " channel " << ch;
    }
  }
}

// render.environment.lighting (docs/techniques/image-based-lighting.md): the spheres lit by the
// shared Poly Haven venice_sunset_1k.hdr at full HDR range, each path baking its own maps (small
// sizes: a 32 source cube, 64 specular samples). The bakes agree to 1e-4 (IblParity.*); what is
// left is the shading's float math, the same as under the directional light, so the same gate:
// 4 steps off the highlights, 4 steps + 1 % of the value at the smooth metals' reflections of the
// sun (values up to ~40).
RenderSettings iblSettings(const std::string& map, IrradianceMode mode, bool light,
                           float rotation) {
  RenderSettings s = pbrSettings(320, 160);
  s.environment.file = map;
  s.environment.map = std::make_shared<const EnvMap>(readEnvMap(map));
  IblSettings& l = s.environment.lighting;
  l.enabled = true;
  l.irradiance = mode;
  l.rotationDeg = rotation;
  l.sourceSize = 32;
  l.irradianceSize = 8;
  l.specularSize = 32;
  l.specularSamples = 64;
  l.lutSize = 16;
  l.lutSamples = 256;
  s.light.enabled = light;
  return s;
}

TEST(ParityIbl, SpheresLitByTheEnvironmentSh9AndTheLight) {
  MOIRE_REQUIRE_ASSET(map, "env/polyhaven/venice_sunset_1k.hdr");
  const ParityResult r =
      expectParity(pbrSpheresScene(), iblSettings(map, IrradianceMode::Sh9, true, 0.0f), kPbrGate);
  checkRelative(r);
  // Not the constant ambient: the environment's light differs from light.ambient's grey 0.25
  // (the sky is blue-orange and brighter).
  const RenderSettings constant = pbrSettings(320, 160);
  const ParityResult c = expectParity(pbrSpheresScene(), constant, kPbrGate);
  double diff = 0.0;
  for (size_t i = 0; i < r.cpu.pixels.size(); ++i)
    diff += std::abs(r.cpu.pixels[i] - c.cpu.pixels[i]);
  EXPECT_GT(diff / double(r.cpu.pixels.size()), 0.01);
}

TEST(ParityIbl, SpheresLitByTheIrradianceCubeRotatedLightOff) {
  MOIRE_REQUIRE_ASSET(map, "env/polyhaven/venice_sunset_1k.hdr");
  checkRelative(expectParity(pbrSpheresScene(),
                             iblSettings(map, IrradianceMode::Cube, false, 90.0f), kPbrGate));
}

}  // namespace
}  // namespace moire::test

// Normal mapping (glTF 2.0 3.9.3 normalTexture; docs/techniques/pbr-materials.md "Normal
// mapping"): both paths against the closed form on head-on quads (the tangent frame's
// handedness, the scale, a mirroring world matrix), GPU vs CPU in linear float on bump-mapped
// spheres under both shading models and both filter paths, and a shared Khronos model with its
// own TANGENT (WaterBottle) and one without (SheenChair: generated tangents) under the
// environment lighting.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/tangents.hpp"
#include "io/envmap_io.hpp"
#include "io/gltf_loader.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "support/test_env.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;  // one 8-bit step, in linear units

// The normal map's one texel of the closed-form test, and what 3.9.3 decodes it to.
constexpr int kTexel[3] = {200, 90, 220};
glm::dvec3 decoded(double scale) {
  return {(2.0 * kTexel[0] / 255.0 - 1.0) * scale, (2.0 * kTexel[1] / 255.0 - 1.0) * scale,
          2.0 * kTexel[2] / 255.0 - 1.0};
}

// Quads facing an orthographic camera, the normal map a 1x1 UNORM texture, the tangent set by
// hand. Expected normals from 3.9.3 and 3.7.2.1, written out: with N = +z and T = +x,
// B = w cross(N, T) = w (+y), so n = normalize(m.x x + w m.y y + m.z z); under the world matrix
// diag(-1, 1, 1) the tangent becomes -x and mesh.vert negates w (the frame of a mirrored object),
// so B = -w cross(z, -x) = w (+y) and n = normalize(-m.x x + w m.y y + m.z z).
TEST(ParityNormalMap, HeadOnQuadsMatchTheClosedForm) {
  const int w = 240, h = 40;
  Scene s;
  s.sourcePath = "procedural:normal-map-head-on";
  const int nm = addTexture(
      s,
      makeImage(
          1, 1, [](int, int) { return glm::u8vec4(kTexel[0], kTexel[1], kTexel[2], 255); },
          "normal"),
      SamplerDesc{}, false);
  const glm::vec3 c(0.6f, 0.5f, 0.4f);
  // Per quad: normal-mapped, the tangent's w, the scale, mirrored world.
  struct Case {
    bool mapped;
    float w, scale;
    bool mirrored;
  };
  const Case cases[6] = {{false, 1, 1, false},   {true, 1, 1, false}, {true, -1, 1, false},
                         {true, 1, 0.5f, false}, {true, 1, 0, false}, {true, 1, 1, true}};
  for (int i = 0; i < 6; ++i) {
    const int m = addMaterial(s, -1, glm::vec4(c, 1.0f));
    if (cases[i].mapped) {
      s.materials[static_cast<size_t>(m)].normalTexture.texture = nm;
      s.materials[static_cast<size_t>(m)].normalScale = cases[i].scale;
    }
    const float x0 = -120.0f + 40.0f * static_cast<float>(i) + 2.0f;
    // Mirrored: the object at -x so that diag(-1, 1, 1) puts it in its column; its winding is
    // reversed too, which the renderer undoes for a negative determinant (glTF 3.7.4).
    Primitive p = quad({cases[i].mirrored ? -x0 - 36.0f : x0, -18.0f, 0.0f}, {36.0f, 0.0f, 0.0f},
                       {0.0f, 36.0f, 0.0f}, {1, 1}, m);
    for (Vertex& v : p.vertices) v.tangent = glm::vec4(1.0f, 0.0f, 0.0f, cases[i].w);
    p.hasTangents = true;
    addPrimitive(
        s, p,
        cases[i].mirrored ? glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1)) : glm::mat4(1.0f));
  }
  addPixelCamera(s, w, h);
  RenderSettings rs = settingsFor(w, h);
  rs.light.direction = glm::vec3(-0.3f, -0.4f, -0.5f);
  rs.light.color = glm::vec3(1.0f);
  rs.light.intensity = 0.8f;
  rs.light.ambient = 0.1f;
  const ParityResult r = expectParity(
      s, rs,
      ParityGate{1e-5, 0.0, 1e-5, "float rounding only: one texel, one tangent frame per quad"});
  const glm::dvec3 l = -glm::normalize(glm::dvec3(rs.light.direction));
  for (int i = 0; i < 6; ++i) {
    glm::dvec3 n(0, 0, 1);
    if (cases[i].mapped) {
      const glm::dvec3 m = decoded(cases[i].scale);
      n = glm::normalize(glm::dvec3(cases[i].mirrored ? -m.x : m.x, cases[i].w * m.y, m.z));
    }
    const double lit = 0.1 + 0.8 * std::max(0.0, glm::dot(n, l));
    for (int ch = 0; ch < 3; ++ch)
      for (const ImageF* img : {&r.gpu, &r.cpu})
        EXPECT_NEAR(img->at(20 + 40 * i, h / 2)[ch], c[ch] * lit, 2e-5)
            << "quad " << i << " channel " << ch << (img == &r.gpu ? " gpu" : " cpu");
  }
  // The cases differ from each other where they should (a sign or scale that had no effect
  // would pass the formula above only by accident of the light direction): w and the mirror
  // flip the tilt, the scale 0 quad equals the unmapped one.
  const auto at = [&](int i) { return r.cpu.at(20 + 40 * i, h / 2)[0]; };
  EXPECT_GT(std::abs(at(1) - at(2)), 0.02);
  EXPECT_GT(std::abs(at(1) - at(5)), 0.02);
  EXPECT_GT(std::abs(at(1) - at(3)), 0.005);
  EXPECT_NEAR(at(4), at(0), 1e-6);
}

// A UV sphere with generated tangents (core/tangents.hpp, as the loader makes them).
Primitive bumpySphere(glm::vec3 centre, float r, int material) {
  Primitive p = uvSphere(centre, r, material, 48, 24);
  generateTangents(p);
  p.hasTangents = true;
  return p;
}

// Three spheres with a bump normal map (the height sin(2 pi 6 u) sin(2 pi 3 v) encoded as
// 3.9.3 normals in a 64 x 64 UNORM image, mipmapped, repeat): scale 1, scale -1 (the bumps
// inverted) and scale 2.
Scene bumpScene() {
  Scene s;
  s.sourcePath = "procedural:normal-map-spheres";
  const int nm = addTexture(
      s,
      makeImage(
          64, 64,
          [](int x, int y) {
            const double u = (x + 0.5) / 64.0, v = (y + 0.5) / 64.0, k = 0.15;
            const double tau = 2.0 * glm::pi<double>();
            const double du = k * 6 * tau * std::cos(tau * 6 * u) * std::sin(tau * 3 * v);
            const double dv = k * 3 * tau * std::sin(tau * 6 * u) * std::cos(tau * 3 * v);
            // Tangent-space +Y points up the image (-v), so its slope is +dh/dv.
            const glm::dvec3 n = glm::normalize(glm::dvec3(-du, dv, 1.0));
            const auto enc = [](double a) {
              return static_cast<uint8_t>(std::lround(127.5 * (a + 1.0)));
            };
            return glm::u8vec4(enc(n.x), enc(n.y), enc(n.z), 255);
          },
          "bumps"),
      SamplerDesc{}, false);
  const float scales[3] = {1.0f, -1.0f, 2.0f};
  for (int i = 0; i < 3; ++i) {
    const int m = addMaterial(s, -1, glm::vec4(0.8f, 0.6f, 0.4f, 1.0f));
    Material& mat = s.materials[static_cast<size_t>(m)];
    mat.normalTexture.texture = nm;
    mat.normalScale = scales[i];
    mat.metallicFactor = i == 2 ? 1.0f : 0.0f;
    mat.roughnessFactor = 0.5f;
    addPrimitive(s, bumpySphere({-2.4f + 2.4f * static_cast<float>(i), 0.0f, 0.0f}, 1.0f, m));
  }
  return s;
}

RenderSettings bumpSettings(ShadingModel shading) {
  RenderSettings s = settingsFor(320, 128);
  s.shading = shading;
  s.camera.position = glm::vec3(0.0f, 0.5f, 7.0f);
  s.camera.target = glm::vec3(0.0f);
  s.light.direction = glm::vec3(-0.5f, -0.6f, -0.6f);
  s.light.intensity = 2.0f;
  return s;
}

// The hardware sampler's trilinear lookup of the normal map differs between the paths by up to
// the texture gate's 4 steps (lavapipe's 8-bit filter weights), and decoding (2 rgb - 1) doubles
// it before it tilts the normal: 6 steps hold the lit interior (measured, printed). At the
// silhouettes helper invocations extrapolate the coordinate far outside the triangle, so the LOD
// of those quads is sensitive and a pixel may take another level of a bump map whose levels
// differ strongly (as the special maps' rim and the model gates), and under pbr the metal's
// highlight (values above 1) moves with the normal: 0.5 % may differ by anything (measured
// 0.15-0.17 % over 6 steps).
constexpr ParityGate kHardwareGate{6 * kStep, 0.5, 1e30,
                                   "normal map through lavapipe's 8-bit trilinear weights: "
                                   "6 steps (the 4-step lookup x 2 for its decode); 0.5 % at "
                                   "silhouettes, where helper lanes give another LOD"};
// The shader-side trilinear filter is float arithmetic on both paths: what is left is the float
// BRDF's rounding (ParityPbr's 4 steps), and the silhouettes and the highlight as above
// (measured 0.13 % over 4 steps).
constexpr ParityGate kShaderGate{4 * kStep, 0.5, 1e30,
                                 "shader trilinear (float on both paths): 4 steps; 0.5 % at "
                                 "silhouettes, where helper lanes give another LOD"};

TEST(ParityNormalMap, BumpySpheresLambert) {
  expectParity(bumpScene(), bumpSettings(ShadingModel::Lambert), kHardwareGate);
}

TEST(ParityNormalMap, BumpySpheresPbr) {
  expectParity(bumpScene(), bumpSettings(ShadingModel::Pbr), kHardwareGate);
}

TEST(ParityNormalMap, BumpySpheresPbrShaderFiltered) {
  RenderSettings s = bumpSettings(ShadingModel::Pbr);
  s.texture.filterImpl = FilterImpl::Shader;
  s.texture.filter = TextureFilter::Trilinear;
  const ParityResult r = expectParity(bumpScene(), s, kShaderGate);
  // The normal map matters: without it the spheres shade differently (mean over the image).
  Scene flat = bumpScene();
  for (Material& m : flat.materials) m.normalTexture = {};
  const ImageF plain = cpuRenderer().render(flat, s);
  double diff = 0.0;
  for (size_t i = 0; i < plain.pixels.size(); ++i)
    diff += std::abs(plain.pixels[i] - r.cpu.pixels[i]);
  EXPECT_GT(diff / static_cast<double>(plain.pixels.size()), 0.01);
}

// The environment lighting of the shared Poly Haven map, small bakes (as ParityIbl.*).
RenderSettings modelIblSettings(const std::string& map, int w, int h) {
  RenderSettings s = settingsFor(w, h);
  s.shading = ShadingModel::Pbr;
  s.environment.file = map;
  s.environment.map = std::make_shared<const EnvMap>(readEnvMap(map));
  IblSettings& l = s.environment.lighting;
  l.enabled = true;
  l.sourceSize = 32;
  l.irradianceSize = 8;
  l.specularSize = 32;
  l.specularSamples = 64;
  l.lutSize = 16;
  l.lutSamples = 256;
  return s;
}

// A shared Khronos model lit by the environment and the light: normal map, metallic-roughness,
// occlusion and emissive textures through the hardware sampler on both paths. WaterBottle ships
// TANGENT; SheenChair has none, so the loader generates them (one loader run, both paths read
// the same frames).
void expectModel(const char* name, const ParityGate& gate) {
  MOIRE_REQUIRE_ASSET(map, "env/polyhaven/venice_sunset_1k.hdr");
  const std::string rel = std::string("models/") + name + "/glTF/" + name + ".gltf";
  MOIRE_REQUIRE_ASSET(path, rel);
  const Scene scene = loadGltf(path);
  const RenderSettings s = modelIblSettings(map, 240, 240);
  const ParityResult r = expectParity(scene, s, gate);
  // Within 6 steps + 2 % of the value but for 1 % of the channels: the reflection of the sun
  // on the metal reaches ~40 (ParityPbr's relative reason); the 2048^2 maps minified ~8x take
  // lavapipe's LOD with 4 fractional bits, which moves the blend between two levels of a normal
  // map by up to 1/32 (the envelope's mipmapPrecisionBits); and the mirror direction turns by
  // twice the normal's difference across the prefiltered sun's steep gradient. Measured: 0.50 %
  // on WaterBottle (without its normal map 0.17 % of pixels over 6 steps, with it 1.5 %), 0.003 %
  // on SheenChair.
  size_t over = 0, n = 0;
  for (int y = 0; y < r.gpu.height; ++y)
    for (int x = 0; x < r.gpu.width; ++x)
      for (int c = 0; c < 3; ++c, ++n) {
        const double g = r.gpu.at(x, y)[c], v = r.cpu.at(x, y)[c];
        over += std::abs(g - v) > 6 * kStep + 0.02 * std::max(g, v);
      }
  std::cout << "[parity] " << name << ": " << 100.0 * static_cast<double>(over) / n
            << " % of channels beyond 6 steps + 2 % of the value\n";
  EXPECT_LE(static_cast<double>(over) / n, 0.01);
  Scene flat = scene;
  for (Material& m : flat.materials) m.normalTexture = {};
  const ImageF plain = cpuRenderer().render(flat, s);
  double diff = 0.0;
  for (size_t i = 0; i < plain.pixels.size(); ++i)
    diff += std::abs(plain.pixels[i] - r.cpu.pixels[i]);
  // Measured 8.2e-4 on WaterBottle (a subtle map), more on SheenChair's fabric.
  EXPECT_GT(diff / static_cast<double>(plain.pixels.size()), 3e-4) << "the normal map shows";
}

// The absolute gate is the relative bound's floor, over every pixel but the 2 % nearest the
// highlight and the minified maps' LOD steps (measured: WaterBottle 1.2 % over 6 steps, 0.2 %
// over 12; SheenChair 1.6 % over 6 steps).
constexpr ParityGate kModelGate{6 * kStep, 2.5, 1e30,
                                "models: 6 steps; 2.5 % held by the relative bound (6 steps + "
                                "2 % of the value, 1 % beyond) instead"};

TEST(ParityNormalMap, WaterBottleUnderTheEnvironment) {
  expectModel("WaterBottle", kModelGate);
}

TEST(ParityNormalMap, SheenChairGeneratedTangents) {
  expectModel("SheenChair", kModelGate);
}

}  // namespace
}  // namespace moire::test

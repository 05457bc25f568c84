// Special texture maps (docs/techniques/special-maps.md): the GPU path on lavapipe against the CPU
// reference for every mode of the material block `special`, and the measurement that
// post-classification draws a thin isoline where the analytic contour lies while pre-classification
// loses it.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/special_maps.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;  // one 8-bit step, in linear units
constexpr float kPi = 3.14159265f;

// A UV sphere (outward normals, counter-clockwise seen from outside).
Primitive sphere(float radius, int segments, int rings, int material) {
  Primitive p;
  p.material = material;
  for (int r = 0; r <= rings; ++r) {
    const float theta = kPi * static_cast<float>(r) / static_cast<float>(rings);
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * kPi * static_cast<float>(s) / static_cast<float>(segments);
      const glm::vec3 d(std::sin(theta) * std::cos(phi), std::cos(theta),
                        -std::sin(theta) * std::sin(phi));
      Vertex v;
      v.position = radius * d;
      v.normal = d;
      v.uv0 = glm::vec2(static_cast<float>(s) / static_cast<float>(segments),
                        static_cast<float>(r) / static_cast<float>(rings));
      p.vertices.push_back(v);
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const auto a = static_cast<uint32_t>(r * (segments + 1) + s);
      const auto b = a + static_cast<uint32_t>(segments + 1);
      for (uint32_t i : {a, b, a + 1, a + 1, b, b + 1}) p.indices.push_back(i);
    }
  return p;
}

// An n x n grid over [-half, half]^2 in z = 0, facing +z (the pixel camera's view).
Primitive grid(float half, int n, int material) {
  Primitive p;
  p.material = material;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      Vertex v;
      v.position =
          glm::vec3(-half + 2.0f * half * static_cast<float>(i) / static_cast<float>(n),
                    -half + 2.0f * half * static_cast<float>(j) / static_cast<float>(n), 0.0f);
      v.normal = glm::vec3(0, 0, 1);
      p.vertices.push_back(v);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<uint32_t>(j * (n + 1) + i);
      const auto b = a + static_cast<uint32_t>(n + 1);
      for (uint32_t k : {a, a + 1, b + 1, a, b + 1, b}) p.indices.push_back(k);
    }
  return p;
}

Scene sphereScene(const SpecialMaps& sp, glm::vec4 factor = glm::vec4(1.0f)) {
  Scene s;
  s.sourcePath = std::string("procedural:special-") + toString(sp.mode);
  const int mat = addMaterial(s, -1, factor);
  s.materials[static_cast<size_t>(mat)].special = sp;
  addPrimitive(s, sphere(1.0f, 32, 16, mat),
               glm::rotate(glm::mat4(1.0f), 0.4f, glm::vec3(0.3f, 1.0f, 0.1f)));
  return s;
}

RenderSettings sphereSettings(bool lit = true) {
  RenderSettings r = settingsFor(96, 96, lit);
  r.camera.position = glm::vec3(0.0f, 0.4f, 3.2f);
  r.camera.target = glm::vec3(0.0f);
  r.light.direction = glm::vec3(-0.5f, -0.8f, -0.6f);
  return r;
}

// Parity with the silhouette set apart. At the rim of a curved object 2x2 quads straddle the edge:
// their helper pixels extrapolate the normal or the position far outside the triangle, where the
// GPU's float plane equations and the reference's double barycentrics part, and the 1D
// coordinate's derivatives (hence the LOD) are large and sensitive; a rim pixel then may blend
// other mip levels (measured: 1 of 9216 px, up to 19 steps, for isophotes and toon). The gate:
// every pixel away
// from the background (its 3 x 3 neighbourhood covered in the reference) within `maxAbs`, and at
// most `rimPercent` % of all pixels beyond it, which the harness reports.
void expectSpecialParity(const Scene& scene, const RenderSettings& s, double maxAbs,
                         double rimPercent, const char* reason, int rimWidth = 1) {
  const ParityResult r = expectParity(scene, s, ParityGate{maxAbs, rimPercent, 1.0, reason});
  int bad = 0, firstX = -1, firstY = -1;
  double worst = 0.0;
  for (int y = 0; y < r.cpu.height; ++y)
    for (int x = 0; x < r.cpu.width; ++x) {
      bool rim = false;
      for (int dy = -rimWidth; dy <= rimWidth; ++dy)
        for (int dx = -rimWidth; dx <= rimWidth; ++dx) {
          const int u = x + dx, v = y + dy;
          rim = rim || u < 0 || v < 0 || u >= r.cpu.width || v >= r.cpu.height ||
                r.cpu.at(u, v) == s.background;
        }
      if (rim) continue;
      const glm::vec4 d = glm::abs(r.gpu.at(x, y) - r.cpu.at(x, y));
      const double m = std::max(std::max(d.r, d.g), d.b);
      if (m > maxAbs) {
        if (bad++ == 0) firstX = x, firstY = y;
        worst = std::max(worst, m);
      }
    }
  EXPECT_EQ(bad, 0) << "interior pixels beyond " << maxAbs * 255.0 << " steps, worst "
                    << worst * 255.0 << " steps, first at (" << firstX << ", " << firstY << ")";
}

// 1D modes: R8G8B8A8_UNORM texels, LINEAR in the texture and between levels, with the LOD the
// shader computes exactly (special_maps.glsl): lavapipe's fixed-point path quantizes the linear
// weights and the mip weight to 8 bits (docs/CONVENTIONS.md "bilinear, REPEAT / CLAMP_TO_EDGE": 4
// steps). The 1D coordinate is float math on interpolated normals on both paths (rounding ~1e-7,
// i.e. 2.6e-5 texel at 256 texels): no visible difference.
constexpr ParityGate k1DGate{4 * kStep, 0.0, 4 * kStep,
                             "1D linear + mips, UNORM8, explicit exact LOD: 4 steps (8-bit "
                             "weights), no pixel beyond"};
// Rim: 0.1 % of 96 x 96 is 9 pixels (measured 1).
constexpr double kRimPercent = 0.1;
constexpr const char* k1DRimReason =
    "1D linear + mips, UNORM8, explicit exact LOD: 4 steps (8-bit weights) inside; rim pixels "
    "(helper extrapolation, see expectSpecialParity) up to 0.1 %";

TEST(SpecialParity, Isophotes) {
  SpecialMaps sp;
  sp.mode = SpecialMode::Isophote;
  sp.stripes = 10;
  expectSpecialParity(sphereScene(sp), sphereSettings(), 4 * kStep, kRimPercent, k1DRimReason);
}

TEST(SpecialParity, Toon) {
  SpecialMaps sp;
  sp.mode = SpecialMode::Toon;
  sp.steps = 4;
  sp.colorA = glm::vec3(0.1f, 0.1f, 0.2f);
  sp.colorB = glm::vec3(1.0f, 0.95f, 0.8f);
  expectSpecialParity(sphereScene(sp, glm::vec4(0.9f, 0.4f, 0.2f, 1.0f)), sphereSettings(),
                      4 * kStep, kRimPercent, k1DRimReason);
}

TEST(SpecialParity, ContourLinesObjectAndWorld) {
  SpecialMaps sp;
  sp.mode = SpecialMode::Contour;
  sp.spacing = 0.2f;
  sp.axis = glm::vec3(0.2f, 1.0f, 0.0f);
  for (const HeightSpace space : {HeightSpace::Object, HeightSpace::World}) {
    SCOPED_TRACE(space == HeightSpace::Object ? "object" : "world");
    sp.space = space;
    expectSpecialParity(sphereScene(sp), sphereSettings(), 4 * kStep, kRimPercent, k1DRimReason);
  }
}

// 4x MSAA (coverage per sample, shading once per pixel at the centre): the special varyings and
// derivatives as without MSAA. Centroid and emulated sample locations are not at parity yet
// (docs/techniques/special-maps.md, "Limits").
TEST(SpecialParity, ContourLinesUnderMsaa) {
  SpecialMaps sp;
  sp.mode = SpecialMode::Contour;
  sp.spacing = 0.2f;
  RenderSettings s = sphereSettings();
  s.aa.samples = 4;
  expectSpecialParity(sphereScene(sp), s, 4 * kStep, kRimPercent, k1DRimReason);
}

// 3D: one level, LINEAR in three dimensions; lavapipe's 8-bit weights on three axes (4 steps as
// bilinear; measured below it). Positions are interpolated object-space varyings on both paths.
TEST(SpecialParity, WoodVolume) {
  SpecialMaps sp;
  sp.mode = SpecialMode::Wood;
  sp.size = 32;  // small: the bake runs in every test process
  sp.colorA = glm::vec3(0.25f, 0.12f, 0.05f);
  sp.colorB = glm::vec3(0.8f, 0.6f, 0.35f);
  sp.boxMin = glm::vec3(-1.0f);
  sp.boxMax = glm::vec3(1.0f);
  expectParity(sphereScene(sp), sphereSettings(),
               ParityGate{4 * kStep, 0.0, 4 * kStep,
                          "3D linear, UNORM8: 4 steps (8-bit weights), no pixel beyond"});
}

// Classification of the scalar x (object space) over a 4 x 4 grid of 16 px cells on a 64 x 64
// image (pixel camera: one unit per pixel). range [-32, 32] -> [0, 1]; 4 isolines at the
// normalised values (k + 0.5) / 4, i.e. at x = -24, -8, 8, 24, which lie between the grid's
// vertices (x = -32, -16, 0, 16, 32).
Scene classificationScene(SpecialMode mode) {
  Scene s;
  s.sourcePath = std::string("procedural:special-") + toString(mode);
  addPixelCamera(s, 64, 64);
  const int mat = addMaterial(s, -1);
  SpecialMaps sp;
  sp.mode = mode;
  sp.scalar = ScalarSource::Height;
  sp.axis = glm::vec3(1, 0, 0);
  sp.range = glm::vec2(-32.0f, 32.0f);
  sp.stripes = 4;
  sp.lineWidth = 0.15f;  // 0.15 * 16 px = 2.4 px wide lines
  sp.colorA = glm::vec3(0.2f, 0.3f, 0.9f);
  sp.colorB = glm::vec3(0.9f, 0.8f, 0.2f);
  sp.lineColor = glm::vec3(0.0f);
  s.materials[static_cast<size_t>(mat)].special = sp;
  addPrimitive(s, grid(32.0f, 4, mat));
  return s;
}

TEST(SpecialParity, PreAndPostClassification) {
  for (const SpecialMode m : {SpecialMode::PreClassification, SpecialMode::PostClassification}) {
    SCOPED_TRACE(toString(m));
    expectParity(classificationScene(m), settingsFor(64, 64, false), k1DGate);
  }
}

// Luminance-like sum of a row's pixel, the test's measure of "how dark".
float rowValue(const ImageF& img, int x, int y) {
  const glm::vec4 c = img.at(x, y);
  return (c.r + c.g + c.b) / 3.0f;
}

// What a contour looks like across x at row y: the darkest value within +-3 px of the analytic
// isoline x_iso (pixel centres at x + 0.5 - 32 in world units), the position of that minimum
// and the largest step between neighbouring pixels in the window (the gradient magnitude).
struct ContourProfile {
  float minValue = 1e9f;
  float minAt = 0.0f;
  float maxStep = 0.0f;
};
ContourProfile profile(const ImageF& img, int y, float xIso) {
  ContourProfile p;
  const int centre = static_cast<int>(std::floor(xIso + 32.0f));
  for (int x = centre - 3; x <= centre + 3; ++x) {
    const float v = rowValue(img, x, y);
    if (v < p.minValue) {
      p.minValue = v;
      p.minAt = static_cast<float>(x) + 0.5f - 32.0f;
    }
    p.maxStep = std::max(p.maxStep, std::fabs(rowValue(img, x + 1, y) - v));
  }
  return p;
}

// Post-classification interpolates the scalar, so the transfer function's thin isoline band
// appears where the scalar takes the isoline value: at the analytic x (within a pixel), dark
// (the line colour, black), with a step of about the ramp's brightness on each side.
// Pre-classification looks the transfer function up at the vertices only, none of which lies on
// an isoline, and interpolates colours: the band is gone, only the ramp's gentle slope is left.
// Measured on the CPU reference and on the GPU alike.
TEST(SpecialParity, PostClassificationKeepsSharpContours) {
  const RenderSettings s = settingsFor(64, 64, false);
  for (const bool gpu : {false, true}) {
    SCOPED_TRACE(gpu ? "gpu" : "cpu");
    Renderer& r = gpu ? gpuRenderer() : cpuRenderer();
    const ImageF pre = r.render(classificationScene(SpecialMode::PreClassification), s);
    const ImageF post = r.render(classificationScene(SpecialMode::PostClassification), s);
    // The measured extremes over the 16 profiles, printed for docs/techniques/special-maps.md.
    float preMin = 1e9f, postMax = 0.0f, preStep = 0.0f, postStep = 1e9f, offBy = 0.0f;
    for (const float xIso : {-24.0f, -8.0f, 8.0f, 24.0f})
      for (const int y : {5, 20, 40, 60}) {
        const ContourProfile a = profile(pre, y, xIso), b = profile(post, y, xIso);
        preMin = std::min(preMin, a.minValue);
        postMax = std::max(postMax, b.minValue);
        preStep = std::max(preStep, a.maxStep);
        postStep = std::min(postStep, b.maxStep);
        offBy = std::max(offBy, std::fabs(b.minAt - xIso));
        // The ramp between its ends has a value of at least 0.43 ((0.2+0.3+0.9)/3 .. (0.9+0.8+
        // 0.2)/3, mixed); the 2.4 px line covers at least one pixel centre completely.
        EXPECT_LT(b.minValue, 0.05f) << "x_iso " << xIso << " row " << y;
        EXPECT_LE(std::fabs(b.minAt - xIso), 1.0f) << "x_iso " << xIso << " row " << y;
        EXPECT_GT(a.minValue, 0.4f) << "pre-classification kept a line at " << xIso;
        // Gradient across the contour: the post band's edges step by the ramp's value (> 0.3);
        // the pre ramp (the mean of its channels goes from 0.467 to 0.633 over 64 px) by 0.0026
        // per px.
        EXPECT_GT(b.maxStep, 0.3f);
        EXPECT_LT(a.maxStep, 0.02f);
        EXPECT_GT(b.maxStep, 10.0f * a.maxStep);
      }
    std::printf(
        "[contours] %s: darkest at an isoline: post <= %.4f (at most %.2f px from the "
        "analytic x), pre >= %.4f; largest neighbour step: post >= %.4f, pre <= %.4f\n",
        gpu ? "gpu" : "cpu", postMax, offBy, preMin, postStep, preStep);
  }
}

}  // namespace
}  // namespace moire::test

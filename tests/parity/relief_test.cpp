// Relief mapping (docs/techniques/relief-mapping.md): the GPU path on lavapipe against the CPU
// reference, relief (binary refinement) and parallax occlusion mapping, single-sampled, with
// MSAA 4x, and with MSAA 4x + sample-rate shading, on a floor seen at a grazing angle. The floor
// carries raised tiles (a height map with steps), self-shadowing and the silhouette discard, and
// a flat quad between the tiles' tops and the grout: it shows only where the relief's written
// depth lies behind it, so both paths' depth replacement is compared too.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/tangents.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;  // one 8-bit step, in linear units

// 4 x 4 raised tiles per texture: height 1 inside, a bevel falling to 0 over 0.2 of the tile, 0
// (the grout) between.
Image tileHeights() {
  return makeImage(
      64, 64,
      [](int x, int y) -> glm::u8vec4 {
        const float fx = static_cast<float>(x % 16) / 15.0f,
                    fy = static_cast<float>(y % 16) / 15.0f;
        const float d = 2.0f * std::max(std::abs(fx - 0.5f), std::abs(fy - 0.5f));
        const float h = d < 0.7f ? 1.0f : d < 0.9f ? (0.9f - d) / 0.2f : 0.0f;
        const auto v = static_cast<uint8_t>(std::lround(h * 255.0f));
        return {v, v, v, 255};
      },
      "tile-heights");
}

Scene reliefScene(ReliefMethod method, bool orthographic) {
  Scene s;
  s.sourcePath = std::string("procedural:relief-floor-") + toString(method);
  SamplerDesc smp;  // linear, trilinear mips, repeat
  const int color = addTexture(s, gridImage(64, 4), smp);
  const int height = addTexture(s, tileHeights(), smp, false);
  const int mat = addMaterial(s, color);
  ReliefMapping& r = s.materials[static_cast<size_t>(mat)].relief;
  r.method = method;
  r.heightTexture = height;
  r.scale = 0.08f;  // 0.16 world units on this 2-unit floor
  r.linearSteps = 24;
  r.binarySteps = 5;
  r.shadow = true;
  r.silhouette = true;
  // The floor y = 0 over x, z in [-1, 1], texture coordinate [0, 1]^2 (u along +x, v along -z).
  Primitive floor = quad({-1, 0, 1}, {2, 0, 0}, {0, 0, -2}, {1, 1}, mat);
  generateTangents(floor);
  floor.hasTangents = true;
  addPrimitive(s, floor);
  // A flat red quad 0.06 below the floor, inside it: visible only through the grout (0.16 deep).
  const int red = addMaterial(s, -1, glm::vec4(0.9f, 0.05f, 0.05f, 1.0f));
  addPrimitive(s, quad({-0.8f, -0.06f, 0.8f}, {1.6f, 0, 0}, {0, 0, -1.6f}, {1, 1}, red));
  if (orthographic) {
    // An orthographic camera 20 degrees above the floor: w = 1, so perspective-correct and
    // linear interpolation agree (the GPU's per-sample interpolation bug, common to every
    // perspective view, is sidestepped).
    Camera c;
    c.type = Camera::Type::Orthographic;
    c.xmag = 1.2f;
    c.ymag = 0.9f;
    c.znear = 0.1f;
    c.zfar = 20.0f;
    s.cameras.push_back(c);
    Node n;
    n.camera = 0;
    const glm::vec3 eye(0.0f, 3.0f * std::sin(0.35f), 3.0f * std::cos(0.35f));
    n.local = glm::inverse(glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0, 1, 0)));
    s.nodes.push_back(n);
    s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
  }
  return s;
}

RenderSettings reliefSettings(bool orthographic) {
  RenderSettings s = settingsFor(160, 120, true);
  if (!orthographic) {
    s.camera.position = glm::vec3(0.0f, 0.55f, 2.1f);  // about 15 degrees above the far half
    s.camera.target = glm::vec3(0.0f, 0.0f, -0.2f);
  }
  s.light.direction = glm::vec3(-1.0f, -0.45f, 0.3f);  // low light: long relief shadows
  return s;
}

// Both paths run the same float march on the same bilinear lookups; the mean difference is
// ~9e-5. The march is discontinuous, though: where a linear step's or a bisection's comparison
// (t >= depth) falls within the paths' rounding (interpolated coordinate, filter weights), the
// hit lands on another step of the height field -- another texel, the grout, or the other side of
// a shadow edge -- and the pixel takes that colour. Measured: 4-5 of 19200 px (0.026 %), up to
// 74 steps, single-sampled and MSAA 4x alike (the shading is per pixel in both). 0.2 % of the
// pixels may differ by anything.
constexpr ParityGate kGate{2 * kStep, 0.2, 1.0,
                           "relief: a step decision within rounding picks another step of the "
                           "height field, up to 0.2 % of the pixels"};
// Sample shading: the march runs at each of the 4 samples, so 4x the decisions per pixel can flip
// (each flip is a quarter of a pixel's colour); measured on the orthographic view 16-18 px
// (0.094 %), up to 55 steps. 0.4 % may differ by anything.
constexpr ParityGate kSampleGate{2 * kStep, 0.4, 1.0,
                                 "relief, sample shading: 4 march decisions per pixel, up to "
                                 "0.4 % of the pixels"};

int redPixels(const ImageF& im) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const glm::vec4 c = im.at(x, y);
      if (c.r > 0.2f && c.g < 0.05f && c.b < 0.05f) ++n;
    }
  return n;
}

class ReliefParity : public ::testing::TestWithParam<ReliefMethod> {};

TEST_P(ReliefParity, SingleSampled) {
  const ParityResult r = expectParity(reliefScene(GetParam(), false), reliefSettings(false), kGate);
  // The written depth: the red quad shows through the grout on both paths.
  EXPECT_GT(redPixels(r.cpu), 50) << "no grout: the relief's depth is not written (CPU)";
  EXPECT_GT(redPixels(r.gpu), 50) << "no grout: the relief's depth is not written (GPU)";
}

TEST_P(ReliefParity, Msaa4) {
  RenderSettings s = reliefSettings(false);
  s.aa.samples = 4;
  expectParity(reliefScene(GetParam(), false), s, kGate);
}

TEST_P(ReliefParity, SampleShadingOrthographic) {
  RenderSettings s = reliefSettings(true);
  s.aa.samples = 4;
  s.aa.sampleShading = true;
  const ParityResult r = expectParity(reliefScene(GetParam(), true), s, kSampleGate);
  EXPECT_GT(redPixels(r.gpu), 50) << "no grout: the relief's depth is not written (GPU)";
}

INSTANTIATE_TEST_SUITE_P(Methods, ReliefParity,
                         ::testing::Values(ReliefMethod::Relief, ReliefMethod::Pom),
                         [](const ::testing::TestParamInfo<ReliefMethod>& i) {
                           return std::string(toString(i.param));
                         });

}  // namespace
}  // namespace moire::test

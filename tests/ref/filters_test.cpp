// The CPU reference's hand-written texture filters (src/ref/filters): expected values by hand or
// from the spec's definitions, never from the code under test.
#include <cmath>

#include <gtest/gtest.h>

#include "ref/filters.hpp"
#include "ref/mip.hpp"

namespace moire::ref {
namespace {

// A float chain whose level 0 is `w` x `h` with texel (x, y) = (x, y, 0, 1) and coarser levels
// of constant value (level index, 0, 0, 1): which level a filter read is visible.
MipChain rampChain(int w, int h) {
  MipChain c;
  c.encoding = TexelEncoding::Float32;
  std::vector<glm::vec4> t;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) t.emplace_back(float(x), float(y), 0.0f, 1.0f);
  c.levels.push_back(makeLevelLinear(w, h, t, TexelEncoding::Float32));
  for (int i = 1; i < mipLevelCount(w, h); ++i) {
    const glm::ivec2 s = mipLevelSize(w, h, i);
    c.levels.push_back(makeLevelLinear(
        s.x, s.y, std::vector<glm::vec4>(size_t(s.x * s.y), glm::vec4(float(i), 0, 0, 1)),
        TexelEncoding::Float32));
  }
  return c;
}

TEST(RefFilters, BilinearIsTheCourseFormula) {
  const MipChain c = rampChain(8, 8);
  SamplerDesc s;
  s.addressModeU = s.addressModeV = AddressMode::ClampToEdge;
  // u = 0.3 -> u * 8 - 1/2 = 1.9: i = 1, alpha = 0.9 -> 1 + 0.9 = 1.9 on a linear ramp.
  const glm::vec4 v = filterBilinear(c.levels[0], s, {0.3f, 0.55f});
  EXPECT_NEAR(v.x, 1.9f, 1e-5f);
  EXPECT_NEAR(v.y, 3.9f, 1e-5f);
  // Periodic: at u = 0 the texels -1 (= 7) and 0 are averaged.
  s.addressModeU = AddressMode::Repeat;
  EXPECT_NEAR(filterBilinear(c.levels[0], s, {0.0f, 0.55f}).x, 3.5f, 1e-5f);
  // Border: half border colour (opaque white, x = 1) and half texel 0 (x = 0).
  s.addressModeU = AddressMode::ClampToBorder;
  s.borderColor = BorderColor::OpaqueWhite;
  EXPECT_NEAR(filterBilinear(c.levels[0], s, {0.0f, 0.55f}).x, 0.5f, 1e-5f);
}

TEST(RefFilters, NearestAndTrilinearLevels) {
  const MipChain c = rampChain(8, 8);
  SamplerDesc s;
  EXPECT_EQ(filterNearest(c, s, {0.3f, 0.6f}), glm::vec4(2, 4, 0, 1));  // floor(2.4), floor(4.8)
  // 2 texels per pixel in x (ddx = 2/8): lambda = 1 -> level 1 exactly.
  EXPECT_NEAR(filterTrilinear(c, s, {0.5f, 0.5f}, {0.25f, 0}, {0, 0.25f}).x, 1.0f, 1e-5f);
  // lambda = log2(2.83) = 1.5: halfway between levels 1 and 2.
  const float d = std::pow(2.0f, 1.5f) / 8.0f;
  EXPECT_NEAR(filterTrilinear(c, s, {0.5f, 0.5f}, {d, 0}, {0, d}).x, 1.5f, 1e-4f);
  // Bias and clamp (spec "LOD Operation"): maxLod 1 keeps level 1.
  s.maxLod = 1.0f;
  EXPECT_NEAR(filterTrilinear(c, s, {0.5f, 0.5f}, {d, 0}, {0, d}).x, 1.0f, 1e-5f);
}

TEST(RefFilters, AnisotropicProbesTheMajorAxis) {
  const MipChain c = rampChain(64, 64);
  SamplerDesc s;
  // rho_x = 8 texels, rho_y = 1: eta = 8, N = 8 probes at lambda = log2(8 / 8) = 0 (level 0),
  // spread over x: the average of the ramp over the footprint is its centre, x = 31.5 at u = 0.5.
  const glm::vec4 v = filterAnisotropic(c, s, {0.5f, 0.5f}, {8.0f / 64, 0}, {0, 1.0f / 64}, 16);
  EXPECT_NEAR(v.x, 31.5f, 1e-3f);
  EXPECT_NEAR(v.y, 31.5f, 1e-3f);
  // maxAniso 2 caps eta: lambda = log2(8 / 2) = 2, level 2 (constant 2).
  EXPECT_NEAR(filterAnisotropic(c, s, {0.5f, 0.5f}, {8.0f / 64, 0}, {0, 1.0f / 64}, 2).x, 2.0f,
              1e-5f);
}

// filter = anisotropic_lod: the same probes, each a lookup of the sampler itself at
// lambda_base = log2(rho_max / eta), so the sampler's filters and bias apply.
TEST(RefFilters, AnisotropicLodProbesThroughTheSampler) {
  const MipChain c = rampChain(64, 64);
  SamplerDesc s;  // LINEAR / LINEAR / mip LINEAR: trilinear probes
  // As above: 8 probes on level 0 average to the footprint's centre, (31.5, 31.5).
  const glm::vec4 v = filterAnisotropicLod(c, s, {0.5f, 0.5f}, {8.0f / 64, 0}, {0, 1.0f / 64}, 16);
  EXPECT_NEAR(v.x, 31.5f, 1e-3f);
  EXPECT_NEAR(v.y, 31.5f, 1e-3f);
  EXPECT_NEAR(filterAnisotropicLod(c, s, {0.5f, 0.5f}, {8.0f / 64, 0}, {0, 1.0f / 64}, 2).x, 2.0f,
              1e-5f);
  // The sampler's bias is added to lambda_base (spec "Level-of-Detail Operation"): 2 - 1 = 1.
  s.mipLodBias = -1.0f;
  EXPECT_NEAR(filterAnisotropicLod(c, s, {0.5f, 0.5f}, {8.0f / 64, 0}, {0, 1.0f / 64}, 2).x, 1.0f,
              1e-5f);
  // The sampler's own filter: lambda 0 magnifies, NEAREST reads texel floor(0.5 * 64) = 32 in y
  // (LINEAR: 31.5) and texels 28..35 in x (their mean 31.5).
  s.mipLodBias = 0.0f;
  s.magFilter = Filter::Nearest;
  const glm::vec4 n = filterAnisotropicLod(c, s, {0.5f, 0.5f}, {8.0f / 64, 0}, {0, 1.0f / 64}, 16);
  EXPECT_NEAR(n.x, 31.5f, 1e-4f);
  EXPECT_NEAR(n.y, 32.0f, 1e-4f);
  // Through shaderFilter by name, and with a FilterChoice (ref/envelope): 2 probes forced, at
  // t = -+1/4 of the 8-texel footprint, texel coordinates 32 -+ 2, NEAREST texels 30 and 34.
  EXPECT_EQ(shaderFilter(c, s, TextureFilter::AnisotropicLod, {0.5f, 0.5f}, {8.0f / 64, 0},
                         {0, 1.0f / 64}, 16),
            n);
  FilterChoice two;
  two.probes = 2;
  EXPECT_NEAR(shaderFilter(c, s, TextureFilter::AnisotropicLod, {0.5f, 0.5f}, {8.0f / 64, 0},
                           {0, 1.0f / 64}, 16, two)
                  .x,
              32.0f, 1e-4f);
}

TEST(RefFilters, EwaIsANormalisedWeightedAverage) {
  MipChain c;
  c.encoding = TexelEncoding::Float32;
  c.levels.push_back(
      makeLevelLinear(16, 16, std::vector<glm::vec4>(256, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f)),
                      TexelEncoding::Float32));
  SamplerDesc s;
  // A constant texture stays constant whatever the ellipse (the weights are normalised).
  const glm::vec4 v = filterEwa(c, s, {0.4f, 0.6f}, {0.3f / 16, 0.1f / 16}, {0, 0.02f}, 16);
  EXPECT_NEAR(v.x, 0.25f, 1e-6f);
  EXPECT_NEAR(v.z, 0.75f, 1e-6f);
  // On the ramp, a footprint symmetric about a texel centre averages to that centre's value.
  const MipChain r = rampChain(16, 16);
  const glm::vec4 w = filterEwa(r, s, {8.5f / 16, 8.5f / 16}, {1.0f / 16, 0}, {0, 1.0f / 16}, 16);
  EXPECT_NEAR(w.x, 8.0f, 1e-4f);
  EXPECT_NEAR(w.y, 8.0f, 1e-4f);
}

TEST(RefFilters, DebugColours) {
  SamplerDesc s;
  // 4 texels per pixel on a 64 texture: lambda 2 -> palette entry 2.
  EXPECT_EQ(debugColor(TextureDebug::MipLevel, s, {4.0f / 64, 0}, {0, 4.0f / 64}, 64, 64),
            debugPalette(2));
  // Ratio 16 (log2 = 4) is the top of the heat scale (red); isotropic the bottom (blue).
  EXPECT_EQ(debugColor(TextureDebug::Anisotropy, s, {16.0f / 64, 0}, {0, 1.0f / 64}, 64, 64),
            glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(debugColor(TextureDebug::Anisotropy, s, {1.0f / 64, 0}, {0, 1.0f / 64}, 64, 64),
            glm::vec4(0, 0, 1, 1));
  // One texel per pixel is the middle of the density scale (green).
  EXPECT_EQ(debugColor(TextureDebug::TexelDensity, s, {1.0f / 64, 0}, {0, 1.0f / 64}, 64, 64),
            glm::vec4(0, 1, 0, 1));
}

}  // namespace
}  // namespace moire::ref

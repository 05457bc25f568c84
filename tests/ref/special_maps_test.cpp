// Special texture maps (docs/techniques/special-maps.md), pure CPU: the baked 1D textures and wood
// volume (core) and the reference's coordinates and lookups (ref). Expected values are computed by
// hand from the rules in docs/techniques/special-maps.md.
#include <cmath>

#include <gtest/gtest.h>

#include "core/special_maps.hpp"
#include "ref/special_maps.hpp"

namespace moire {
namespace {

glm::ivec3 rgb(const Texture1DLevel& l, int i) {
  return {l.bytes[4 * i], l.bytes[4 * i + 1], l.bytes[4 * i + 2]};
}

TEST(SpecialMaps, IsophoteStripesAndMipChain) {
  SpecialMaps s;
  s.mode = SpecialMode::Isophote;
  s.size = 64;
  s.stripes = 4;        // 16 texels per stripe
  s.lineWidth = 0.25f;  // the first 4 texels of each stripe
  s.lineColor = glm::vec3(0.0f);
  s.colorB = glm::vec3(1.0f);
  const auto levels = bakeTexture1D(s);
  ASSERT_EQ(levels.size(), 7u);  // 64, 32, ..., 1
  for (size_t i = 0; i < levels.size(); ++i) EXPECT_EQ(levels[i].width, 64 >> i);
  for (int i = 0; i < 64; ++i)
    EXPECT_EQ(rgb(levels[0], i).x, (i % 16) < 4 ? 0 : 255) << "texel " << i;
  // Level 1 is the rounded pair average: texels 0..1 of level 1 cover the line (0), 2.. white.
  EXPECT_EQ(rgb(levels[1], 0).x, 0);
  EXPECT_EQ(rgb(levels[1], 2).x, 255);
  // Level 3 texel 0 covers level-0 texels 0..7 (4 black, 4 white): level 1 has 0, 0, 255, 255,
  // level 2 0, 255, level 3 the rounded average (0 + 255 + 1) / 2 = 128.
  EXPECT_EQ(rgb(levels[3], 0).x, 128);
  SpecialMaps noMips = s;
  noMips.mipmaps = false;
  EXPECT_EQ(bakeTexture1D(noMips).size(), 1u);
  EXPECT_EQ(texture1DSampler(s, 7).maxLod, 6.0f);
  EXPECT_EQ(texture1DSampler(s, 7).addressModeU, AddressMode::ClampToEdge);
}

TEST(SpecialMaps, ContourLineCentredOnThePeriodAndRepeats) {
  SpecialMaps s;
  s.mode = SpecialMode::Contour;
  s.size = 16;
  s.lineWidth = 0.25f;  // |x| < 0.125 from the integer: texels 0, 1 and 14, 15
  const auto l0 = bakeTexture1D(s)[0];
  for (int i = 0; i < 16; ++i)
    EXPECT_EQ(rgb(l0, i).x, (i <= 1 || i >= 14) ? 5 : 255) << i;  // 0.02 * 255 = 5.1 -> 5
  EXPECT_EQ(texture1DSampler(s, 1).addressModeU, AddressMode::Repeat);
}

TEST(SpecialMaps, ToonRampLevels) {
  SpecialMaps s;
  s.mode = SpecialMode::Toon;
  s.size = 16;
  s.steps = 4;  // 0, 1/3, 2/3, 1 over 4 texels each
  s.colorA = glm::vec3(0.0f);
  s.colorB = glm::vec3(1.0f);
  const auto l0 = bakeTexture1D(s)[0];
  const int want[4] = {0, 85, 170, 255};
  for (int i = 0; i < 16; ++i) EXPECT_EQ(rgb(l0, i).x, want[i / 4]) << i;
}

TEST(SpecialMaps, TransferFunctionRampWithIsolines) {
  SpecialMaps s;
  s.mode = SpecialMode::PostClassification;
  s.size = 32;
  s.stripes = 2;        // isolines at 0.25 and 0.75
  s.lineWidth = 0.25f;  // phase within 0.125 of 0.5: 2 texels each side of the line centre
  s.colorA = glm::vec3(0.0f);
  s.colorB = glm::vec3(1.0f);
  s.lineColor = glm::vec3(0.0f, 1.0f, 0.0f);
  const auto l0 = bakeTexture1D(s)[0];
  for (int i = 0; i < 32; ++i) {
    const bool line = (i >= 6 && i <= 9) || (i >= 22 && i <= 25);
    const float x = (static_cast<float>(i) + 0.5f) / 32.0f;
    if (line) {
      EXPECT_EQ(rgb(l0, i), glm::ivec3(0, 255, 0)) << i;
    } else {
      EXPECT_EQ(rgb(l0, i).x, static_cast<int>(std::floor(x * 255.0f + 0.5f))) << i;
    }
  }
}

TEST(SpecialMaps, ValueNoiseIsDeterministicBoundedAndInterpolatesTheLattice) {
  float lo = 1.0f, hi = 0.0f;
  for (int i = 0; i < 1000; ++i) {
    const glm::vec3 p(0.37f * static_cast<float>(i), 0.11f * static_cast<float>(i % 17),
                      -0.23f * static_cast<float>(i % 29));
    const float v = valueNoise3(p, 7);
    EXPECT_EQ(v, valueNoise3(p, 7));
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GE(lo, 0.0f);
  EXPECT_LT(hi, 1.0f);
  EXPECT_GT(hi - lo, 0.5f);  // not constant
  // Between two lattice points along x the fade makes the midpoint the plain average.
  const float a = valueNoise3({2, 3, 4}, 7), b = valueNoise3({3, 3, 4}, 7);
  EXPECT_NEAR(valueNoise3({2.5f, 3, 4}, 7), 0.5f * (a + b), 1e-6f);
  EXPECT_NE(valueNoise3({2, 3, 4}, 8), a);  // the seed matters
}

TEST(SpecialMaps, WoodVolumeRingsAroundTheAxis) {
  SpecialMaps s;
  s.mode = SpecialMode::Wood;
  s.size = 16;
  s.noise = 0.0f;  // pure rings: the colour depends on the radius from the axis only
  s.rings = 2.0f;
  s.colorA = glm::vec3(0.0f);
  s.colorB = glm::vec3(1.0f);
  const std::vector<uint8_t> v = bakeWoodVolume(s);
  ASSERT_EQ(v.size(), 16u * 16u * 16u * 4u);
  auto at = [&](int i, int j, int k) { return v[((k * 16 + j) * 16 + i) * 4]; };
  // Along the y axis (woodAxis y) nothing changes.
  for (int j = 0; j < 16; ++j) EXPECT_EQ(at(3, j, 9), at(3, 0, 9));
  // Voxel (12, *, 8): q = (0.5625, ., 0.0625), r = 0.56596, ring 1.13192, phase 0.13192, late
  // wood ((1 + cos(2 pi 0.13192)) / 2)^6 = 0.34592 -> 255 * (1 - 0.34592) = 166.79 -> 167.
  EXPECT_EQ(at(12, 5, 8), 167);
  // Voxel (15, *, 8): q.x = 0.9375, r = 0.93958, phase 0.87916, late 0.41218 -> 149.89 -> 150.
  EXPECT_EQ(at(15, 5, 8), 150);
  EXPECT_EQ(bakeWoodVolume(s), v);  // deterministic
}

TEST(SpecialMapsRef, AngleBetweenUnitVectors) {
  // Across [0, pi], and down to 1e-5 rad where acos(float(n . l)) has lost everything: the
  // angle stays within 1e-6 rad (absolute) and 2 % (relative) of the exact one.
  for (double a : {0.0, 1e-5, 1e-4, 1e-3, 0.1, 0.5, 1.0, 1.5, 1.5707963, 2.0, 3.0, 3.14159}) {
    const glm::vec3 l(0.0f, 1.0f, 0.0f);
    const glm::vec3 n(static_cast<float>(std::sin(a)), static_cast<float>(std::cos(a)), 0.0f);
    const double got = ref::angleBetween(n, l);
    EXPECT_NEAR(got, a, 1e-6) << a;
    if (a > 0.0 && a < 0.01) {
      EXPECT_NEAR(got / a, 1.0, 0.02) << a;
    }
  }
}

TEST(SpecialMapsRef, CoordinatesByMode) {
  SpecialMaps p;
  p.mode = SpecialMode::Contour;
  p.axis = glm::vec3(0, 2, 0);  // normalised on use
  p.spacing = 0.5f;
  p.offset = 0.25f;
  ref::SpecialState s = ref::makeSpecialState(p);
  EXPECT_FLOAT_EQ(ref::vertexCoord(s, {9, 1.25f, 9}, {0, 0, 0}, {}), 2.0f);
  p.space = HeightSpace::World;
  s = ref::makeSpecialState(p);
  EXPECT_FLOAT_EQ(ref::vertexCoord(s, {9, 1.25f, 9}, {0, -0.25f, 0}, {}), -1.0f);
  p.mode = SpecialMode::PostClassification;
  p.scalar = ScalarSource::Radius;
  p.range = glm::vec2(1.0f, 3.0f);
  s = ref::makeSpecialState(p);
  EXPECT_FLOAT_EQ(ref::vertexCoord(s, {0, 0, 2}, {}, {}), 0.5f);
  p.scalar = ScalarSource::Uv1U;
  s = ref::makeSpecialState(p);
  EXPECT_FLOAT_EQ(ref::vertexCoord(s, {}, {}, {2.5f, 0.0f}), 0.75f);
  p.mode = SpecialMode::Isophote;
  s = ref::makeSpecialState(p);
  EXPECT_NEAR(ref::fragmentCoord(s, {0, 1, 0}, {0, 1, 0}), 0.0f, 1e-6f);
  EXPECT_NEAR(ref::fragmentCoord(s, {1, 0, 0}, {0, 1, 0}), 0.5f, 1e-6f);
  EXPECT_NEAR(ref::fragmentCoord(s, {0, -1, 0}, {0, 1, 0}), 1.0f, 1e-6f);
  p.mode = SpecialMode::Toon;
  s = ref::makeSpecialState(p);
  EXPECT_FLOAT_EQ(ref::fragmentCoord(s, {0, -1, 0}, {0, 1, 0}), 0.0f);
  EXPECT_FLOAT_EQ(ref::fragmentCoord(s, {0.6f, 0.8f, 0}, {0, 1, 0}), 0.8f);
}

TEST(SpecialMapsRef, Lookups1DWithLod) {
  SpecialMaps p;
  p.mode = SpecialMode::Isophote;
  p.size = 16;
  p.stripes = 1;
  p.lineWidth = 0.5f;  // texels 0..7 the line (black), 8..15 white
  p.lineColor = glm::vec3(0.0f);
  const ref::SpecialState s = ref::makeSpecialState(p);
  // Magnified (derivatives of 1/64 per pixel: rho 0.25, lambda -2): bilinear on level 0. At
  // t = 8/16 the coordinate u - 0.5 = 7.5: halfway between texel 7 (0) and texel 8 (255).
  EXPECT_NEAR(ref::sample1D(s, 0.5f, 1.0f / 64.0f, 0.0f).r, 0.5f, 1e-6f);
  EXPECT_NEAR(ref::sample1DLevel0(s, 0.5f).r, 0.5f, 1e-6f);
  // rho = 2 (lambda 1): level 1 (8 texels: 0,0,0,0,255,...), at t = 0.5 u - 0.5 = 3.5 -> 0.5.
  EXPECT_NEAR(ref::sample1D(s, 0.5f, 2.0f / 16.0f, 0.0f).r, 0.5f, 1e-6f);
  // rho = 16 (lambda 4): level 4, one texel, the average (0 + 255 + 1) / 2 = 128.
  EXPECT_NEAR(ref::sample1D(s, 0.1f, 0.0f, 1.0f).r, 128.0f / 255.0f, 1e-6f);
  // Clamp to edge below 0.
  EXPECT_NEAR(ref::sample1DLevel0(s, -3.0f).r, 0.0f, 1e-6f);
}

TEST(SpecialMapsRef, VolumeIsTrilinear) {
  SpecialMaps p;
  p.mode = SpecialMode::Wood;
  p.size = 4;
  ref::SpecialState s = ref::makeSpecialState(p);
  // Replace the texels by a known ramp: value = (i + 4 j + 16 k) / 63 in red.
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        s.volume[static_cast<size_t>((k * 4 + j) * 4 + i)] =
            glm::vec4(static_cast<float>(i + 4 * j + 16 * k) / 63.0f, 0, 0, 1);
  // A linear function is reproduced exactly inside: at texel-space (1.25, 2.5, 0.75) + 0.5.
  const glm::vec3 u(1.25f, 2.5f, 0.75f);
  EXPECT_NEAR(ref::sampleVolume(s, (u + 0.5f) / 4.0f).r, (1.25f + 10.0f + 12.0f) / 63.0f, 1e-6f);
  // Clamped outside: below 0 in every axis is texel (0, 0, 0).
  EXPECT_NEAR(ref::sampleVolume(s, glm::vec3(-1.0f)).r, 0.0f, 1e-6f);
  EXPECT_NEAR(ref::woodCoord(s, glm::vec3(0.0f)).x, 0.5f, 1e-6f);
}

}  // namespace
}  // namespace moire

// The reference sampler against hand-computed values from the Vulkan spec's formulas ("Texel
// Coordinate Systems", "Wrapping Operation", "Texel Filtering", "LOD Operation", "Image Level(s)
// Selection"). Every failure prints the sampler state.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ref/mip.hpp"
#include "ref/sampler.hpp"

namespace moire::ref {
namespace {

// A 4x1 float texture with red = 0, 0.25, 0.5, 1 (green = blue = red, alpha 1).
MipChain row4() {
  MipChain c;
  c.encoding = TexelEncoding::Float32;
  std::vector<glm::vec4> t;
  for (float v : {0.0f, 0.25f, 0.5f, 1.0f}) t.emplace_back(v, v, v, 1.0f);
  c.levels.push_back(makeLevelLinear(4, 1, t, TexelEncoding::Float32));
  return c;
}

SamplerDesc desc(Filter f, AddressMode u, AddressMode v = AddressMode::ClampToEdge) {
  SamplerDesc d;
  d.magFilter = d.minFilter = f;
  d.mipmapMode = MipmapMode::Nearest;
  d.addressModeU = u;
  d.addressModeV = v;
  return d;
}

// Level 0 only: explicit LOD 0 is magnification, magFilter.
float red(const MipChain& c, const SamplerDesc& d, float s, float t = 0.5f) {
  return sampleExplicitLod(c, d, {s, t}, 0.0f).r;
}

TEST(RefSamplerWrap, IntegerWrapModes) {
  // Spec "Wrapping Operation", size 4.
  EXPECT_EQ(wrapTexel(AddressMode::Repeat, -1, 4), 3);
  EXPECT_EQ(wrapTexel(AddressMode::Repeat, 4, 4), 0);
  EXPECT_EQ(wrapTexel(AddressMode::Repeat, 5, 4), 1);
  EXPECT_EQ(wrapTexel(AddressMode::Repeat, -5, 4), 3);
  // Mirrored repeat: 0 1 2 3 | 3 2 1 0 | 0 1 ...; to the left -1 -> 0, -2 -> 1.
  EXPECT_EQ(wrapTexel(AddressMode::MirroredRepeat, 3, 4), 3);
  EXPECT_EQ(wrapTexel(AddressMode::MirroredRepeat, 4, 4), 3);
  EXPECT_EQ(wrapTexel(AddressMode::MirroredRepeat, 5, 4), 2);
  EXPECT_EQ(wrapTexel(AddressMode::MirroredRepeat, 7, 4), 0);
  EXPECT_EQ(wrapTexel(AddressMode::MirroredRepeat, 8, 4), 0);
  EXPECT_EQ(wrapTexel(AddressMode::MirroredRepeat, -1, 4), 0);
  EXPECT_EQ(wrapTexel(AddressMode::MirroredRepeat, -2, 4), 1);
  EXPECT_EQ(wrapTexel(AddressMode::ClampToEdge, -3, 4), 0);
  EXPECT_EQ(wrapTexel(AddressMode::ClampToEdge, 9, 4), 3);
  EXPECT_EQ(wrapTexel(AddressMode::ClampToBorder, -1, 4), -1);
  EXPECT_EQ(wrapTexel(AddressMode::ClampToBorder, 4, 4), -1);
  EXPECT_EQ(wrapTexel(AddressMode::ClampToBorder, 2, 4), 2);
  // Mirror clamp to edge: mirror once around 0, then clamp.
  EXPECT_EQ(wrapTexel(AddressMode::MirrorClampToEdge, -1, 4), 0);
  EXPECT_EQ(wrapTexel(AddressMode::MirrorClampToEdge, -2, 4), 1);
  EXPECT_EQ(wrapTexel(AddressMode::MirrorClampToEdge, -4, 4), 3);
  EXPECT_EQ(wrapTexel(AddressMode::MirrorClampToEdge, -9, 4), 3);
  EXPECT_EQ(wrapTexel(AddressMode::MirrorClampToEdge, 5, 4), 3);
}

TEST(RefSamplerFilter, NearestAndLinearInside) {
  const MipChain c = row4();
  const SamplerDesc n = desc(Filter::Nearest, AddressMode::Repeat);
  const SamplerDesc l = desc(Filter::Linear, AddressMode::Repeat);
  // u = 0.3 * 4 = 1.2: NEAREST floor -> texel 1 = 0.25.
  EXPECT_FLOAT_EQ(red(c, n, 0.3f), 0.25f) << n.to_string();
  // LINEAR: u - 0.5 = 0.7 -> i0 = 0, alpha = 0.7: 0.3 * 0 + 0.7 * 0.25 = 0.175.
  EXPECT_NEAR(red(c, l, 0.3f), 0.175f, 1e-6f) << l.to_string();
  // At a texel centre (u = 2.5) linear returns the texel: 0.5.
  EXPECT_FLOAT_EQ(red(c, l, 2.5f / 4.0f), 0.5f) << l.to_string();
  // Halfway between texels 2 and 3 (u = 3.0): 0.75.
  EXPECT_FLOAT_EQ(red(c, l, 0.75f), 0.75f) << l.to_string();
}

TEST(RefSamplerWrap, LinearAtTheEdgesPerMode) {
  const MipChain c = row4();
  // s = 0: u - 0.5 = -0.5 -> i0 = -1, i1 = 0, alpha = 0.5.
  SamplerDesc d = desc(Filter::Linear, AddressMode::Repeat);
  EXPECT_FLOAT_EQ(red(c, d, 0.0f), 0.5f) << d.to_string();  // (T3 + T0) / 2
  d.addressModeU = AddressMode::ClampToEdge;
  EXPECT_FLOAT_EQ(red(c, d, 0.0f), 0.0f) << d.to_string();  // (T0 + T0) / 2
  d.addressModeU = AddressMode::MirroredRepeat;
  EXPECT_FLOAT_EQ(red(c, d, 0.0f), 0.0f) << d.to_string();  // -1 mirrors to 0
  // s = 1: u - 0.5 = 3.5 -> i0 = 3, i1 = 4.
  d.addressModeU = AddressMode::Repeat;
  EXPECT_FLOAT_EQ(red(c, d, 1.0f), 0.5f) << d.to_string();  // (T3 + T0) / 2
  d.addressModeU = AddressMode::MirroredRepeat;
  EXPECT_FLOAT_EQ(red(c, d, 1.0f), 1.0f) << d.to_string();  // 4 mirrors to 3
  d.addressModeU = AddressMode::MirrorClampToEdge;
  EXPECT_FLOAT_EQ(red(c, d, 1.0f), 1.0f) << d.to_string();  // clamped to 3
}

TEST(RefSamplerWrap, NearestOutsideTheImage) {
  const MipChain c = row4();
  SamplerDesc d = desc(Filter::Nearest, AddressMode::Repeat);
  // s = 1.3: u = 5.2 -> 5.
  EXPECT_FLOAT_EQ(red(c, d, 1.3f), 0.25f) << d.to_string();  // 5 mod 4 = 1
  d.addressModeU = AddressMode::MirroredRepeat;
  EXPECT_FLOAT_EQ(red(c, d, 1.3f), 0.5f) << d.to_string();  // 5 -> 2
  d.addressModeU = AddressMode::ClampToEdge;
  EXPECT_FLOAT_EQ(red(c, d, 1.3f), 1.0f) << d.to_string();  // 3
  d.addressModeU = AddressMode::MirrorClampToEdge;
  // s = -0.3: u = -1.2 -> -2 -> mirror 1.
  EXPECT_FLOAT_EQ(red(c, d, -0.3f), 0.25f) << d.to_string();
  // s = -2: u = -8 -> mirror 7 -> clamp 3.
  EXPECT_FLOAT_EQ(red(c, d, -2.0f), 1.0f) << d.to_string();
  d.addressModeU = AddressMode::Repeat;
  EXPECT_FLOAT_EQ(red(c, d, -0.3f), 0.5f) << d.to_string();  // -2 mod 4 = 2
}

TEST(RefSamplerWrap, BorderColours) {
  const MipChain c = row4();
  SamplerDesc d = desc(Filter::Linear, AddressMode::ClampToBorder);
  // s = 0: half texel -1 (border), half texel 0 (0, 0, 0, 1).
  d.borderColor = BorderColor::OpaqueWhite;
  glm::vec4 v = sampleExplicitLod(c, d, {0.0f, 0.5f}, 0.0f);
  EXPECT_FLOAT_EQ(v.r, 0.5f) << d.to_string();
  EXPECT_FLOAT_EQ(v.a, 1.0f) << d.to_string();
  d.borderColor = BorderColor::TransparentBlack;
  v = sampleExplicitLod(c, d, {0.0f, 0.5f}, 0.0f);
  EXPECT_FLOAT_EQ(v.r, 0.0f) << d.to_string();
  EXPECT_FLOAT_EQ(v.a, 0.5f) << d.to_string();
  d.borderColor = BorderColor::OpaqueBlack;
  v = sampleExplicitLod(c, d, {1.0f, 0.5f}, 0.0f);  // half texel 3 (1, 1, 1, 1), half border
  EXPECT_FLOAT_EQ(v.r, 0.5f) << d.to_string();
  EXPECT_FLOAT_EQ(v.a, 1.0f) << d.to_string();
  // NEAREST outside: the border colour itself.
  d = desc(Filter::Nearest, AddressMode::ClampToBorder);
  d.borderColor = BorderColor::OpaqueWhite;
  EXPECT_EQ(sampleExplicitLod(c, d, {-0.1f, 0.5f}, 0.0f), glm::vec4(1.0f)) << d.to_string();
  // Inside, NEAREST never sees the border.
  EXPECT_FLOAT_EQ(red(c, d, 0.1f), 0.0f) << d.to_string();
}

TEST(RefSamplerWrap, VUsesAddressModeV) {
  // 1x4 column 0, 0.25, 0.5, 1. t = 0: v - 0.5 = -0.5 -> rows -1 and 0, beta = 0.5.
  MipChain c;
  c.encoding = TexelEncoding::Float32;
  std::vector<glm::vec4> t;
  for (float v : {0.0f, 0.25f, 0.5f, 1.0f}) t.emplace_back(v, v, v, 1.0f);
  c.levels.push_back(makeLevelLinear(1, 4, t, TexelEncoding::Float32));
  SamplerDesc d = desc(Filter::Linear, AddressMode::ClampToBorder, AddressMode::Repeat);
  EXPECT_FLOAT_EQ(red(c, d, 0.5f, 0.0f), 0.5f) << d.to_string();  // (T3 + T0) / 2
  d.addressModeV = AddressMode::ClampToEdge;
  EXPECT_FLOAT_EQ(red(c, d, 0.5f, 0.0f), 0.0f) << d.to_string();
}

TEST(RefSamplerSrgb, DecodesBeforeFiltering) {
  // Two sRGB texels 0 and 255: decoded 0 and 1, so the midpoint filters to 0.5 in linear (if
  // filtered before decoding it would be srgbToLinear(0.5) = 0.214).
  const uint8_t bytes[8] = {0, 0, 0, 255, 255, 255, 255, 255};
  MipChain c;
  c.encoding = TexelEncoding::Srgb8;
  c.levels.push_back(makeLevel(2, 1, bytes, TexelEncoding::Srgb8));
  const SamplerDesc d = desc(Filter::Linear, AddressMode::ClampToEdge);
  const glm::vec4 v = sampleExplicitLod(c, d, {0.5f, 0.5f}, 0.0f);
  EXPECT_NEAR(v.r, 0.5f, 1e-6f) << d.to_string();
  EXPECT_NEAR(v.a, 1.0f, 1e-6f) << d.to_string();
  // Alpha of an sRGB format is linear: 128 stays 128 / 255.
  const uint8_t a[4] = {188, 188, 188, 128};
  MipChain c2;
  c2.encoding = TexelEncoding::Srgb8;
  c2.levels.push_back(makeLevel(1, 1, a, TexelEncoding::Srgb8));
  const glm::vec4 w = sampleExplicitLod(c2, d, {0.5f, 0.5f}, 0.0f);
  EXPECT_NEAR(w.a, 128.0f / 255.0f, 1e-6f);
  // 188 / 255 = 0.737255 decodes to ((0.737255 + 0.055) / 1.055)^2.4 = 0.50289.
  EXPECT_NEAR(w.r, 0.50289f, 2e-5f);
}

// A four-level float chain (8x8, 4x4, 2x2, 1x1) whose level i is the constant 0.1 * i, so the
// value says which level(s) the LOD picked.
MipChain levelsChain() {
  MipChain c;
  c.encoding = TexelEncoding::Float32;
  for (int i = 0; i < 4; ++i) {
    const int s = 8 >> i;
    c.levels.push_back(makeLevelLinear(
        s, s,
        std::vector<glm::vec4>(static_cast<size_t>(s * s), glm::vec4(0.1f * static_cast<float>(i))),
        TexelEncoding::Float32));
  }
  return c;
}

TEST(RefSamplerLod, ExplicitLodNearestMipmap) {
  const MipChain c = levelsChain();
  SamplerDesc d = desc(Filter::Linear, AddressMode::Repeat);
  d.mipmapMode = MipmapMode::Nearest;
  auto at = [&](float lod) { return sampleExplicitLod(c, d, {0.3f, 0.6f}, lod).r; };
  // d = 0 if lambda <= 0.5, else ceil(lambda + 0.5) - 1, clamped to q = 3.
  EXPECT_FLOAT_EQ(at(-1.0f), 0.0f) << d.to_string();
  EXPECT_FLOAT_EQ(at(0.5f), 0.0f) << d.to_string();
  EXPECT_FLOAT_EQ(at(0.6f), 0.1f) << d.to_string();
  EXPECT_FLOAT_EQ(at(1.5f), 0.1f) << d.to_string();  // ceil(2) - 1: x.5 rounds down
  EXPECT_FLOAT_EQ(at(1.51f), 0.2f) << d.to_string();
  EXPECT_FLOAT_EQ(at(2.9f), 0.3f) << d.to_string();
  EXPECT_FLOAT_EQ(at(7.0f), 0.3f) << d.to_string();
}

TEST(RefSamplerLod, ExplicitLodLinearMipmapBiasAndClamp) {
  const MipChain c = levelsChain();
  SamplerDesc d = desc(Filter::Linear, AddressMode::Repeat);
  d.mipmapMode = MipmapMode::Linear;
  auto at = [&](float lod) { return sampleExplicitLod(c, d, {0.3f, 0.6f}, lod).r; };
  EXPECT_NEAR(at(1.25f), 0.75f * 0.1f + 0.25f * 0.2f, 1e-6f) << d.to_string();
  EXPECT_NEAR(at(2.5f), 0.25f, 1e-6f) << d.to_string();
  EXPECT_NEAR(at(5.0f), 0.3f, 1e-6f) << d.to_string();
  // lambda' = lod + mipLodBias: 0.75 + 1 = 1.75 -> 0.25 * 0.1 + 0.75 * 0.2.
  d.mipLodBias = 1.0f;
  EXPECT_NEAR(at(0.75f), 0.175f, 1e-6f) << d.to_string();
  // Clamp to [minLod, maxLod].
  d.mipLodBias = 0.0f;
  d.minLod = 2.0f;
  EXPECT_NEAR(at(0.0f), 0.2f, 1e-6f) << d.to_string();
  d.minLod = 0.0f;
  d.maxLod = 1.5f;
  EXPECT_NEAR(at(3.0f), 0.15f, 1e-6f) << d.to_string();
}

TEST(RefSamplerLod, NonMipmappedMappingUsesLevelZeroWithMinFilter) {
  // glTF's non-mipmapped minification: mipmapMode NEAREST, maxLod 0.25. A minified lookup gets
  // lambda = 0.25 > 0, so minFilter (LINEAR here) on level 0; magnification uses magFilter.
  MipChain c = levelsChain();
  std::vector<glm::vec4> l0(64, glm::vec4(0.0f));
  l0[0] = glm::vec4(1.0f);  // texel (0, 0) white, its neighbours black
  c.levels[0] = makeLevelLinear(8, 8, l0, TexelEncoding::Float32);
  SamplerDesc d = desc(Filter::Nearest, AddressMode::ClampToEdge);
  d.minFilter = Filter::Linear;
  d.maxLod = 0.25f;
  const glm::vec2 uv(1.0f / 8.0f, 0.5f / 8.0f);  // on the border of texels 0 and 1 in x
  // Magnified (lod 0): NEAREST, u = 1.0 -> texel 1 = black.
  EXPECT_FLOAT_EQ(sampleExplicitLod(c, d, uv, 0.0f).r, 0.0f) << d.to_string();
  // Minified by a lot: still level 0, LINEAR: half texel 0 (1) and half texel 1 (0).
  EXPECT_FLOAT_EQ(sampleExplicitLod(c, d, uv, 6.0f).r, 0.5f) << d.to_string();
}

TEST(RefSamplerLod, DerivativesSelectTheLevel) {
  const MipChain c = levelsChain();  // base 8x8
  SamplerDesc d = desc(Filter::Linear, AddressMode::Repeat);
  d.mipmapMode = MipmapMode::Nearest;
  const glm::vec2 uv(0.4f, 0.4f), zero(0.0f);
  // rho = |ddx * 8|: 1 texel per pixel -> lambda 0 -> level 0.
  EXPECT_FLOAT_EQ(sampleGrad(c, d, uv, {1.0f / 8.0f, 0.0f}, zero).r, 0.0f) << d.to_string();
  EXPECT_FLOAT_EQ(sampleGrad(c, d, uv, {2.0f / 8.0f, 0.0f}, zero).r, 0.1f) << d.to_string();
  EXPECT_FLOAT_EQ(sampleGrad(c, d, uv, zero, {0.0f, 4.0f / 8.0f}).r, 0.2f) << d.to_string();
  // rho = max(rho_x, rho_y): rho_y = 8 wins -> lambda 3.
  EXPECT_FLOAT_EQ(sampleGrad(c, d, uv, {1.0f / 8.0f, 0.0f}, {0.0f, 1.0f}).r, 0.3f);
  // rho_x = |(3, 4)| = 5 -> lambda = log2(5) = 2.321928: nearest level ceil(2.82) - 1 = 2;
  // linear 0.2 + 0.321928 * 0.1.
  const glm::vec2 dx(3.0f / 8.0f, 4.0f / 8.0f);
  EXPECT_NEAR(lodFromDerivatives(d, dx, zero, 8, 8), 2.321928f, 1e-5f);
  EXPECT_FLOAT_EQ(sampleGrad(c, d, uv, dx, zero).r, 0.2f) << d.to_string();
  d.mipmapMode = MipmapMode::Linear;
  EXPECT_NEAR(sampleGrad(c, d, uv, dx, zero).r, 0.2321928f, 1e-5f) << d.to_string();
  // Non-square base: the v derivative scales by the height.
  EXPECT_NEAR(lodFromDerivatives(d, zero, {0.0f, 0.25f}, 2, 16), 2.0f, 1e-6f);
  // No derivative at all: magnified, clamped to minLod.
  EXPECT_FLOAT_EQ(lodFromDerivatives(d, zero, zero, 8, 8), 0.0f);
  // A broken derivative does not produce NaN.
  const float nan = std::nanf("");
  EXPECT_FALSE(std::isnan(sampleGrad(c, d, uv, {nan, 0.0f}, zero).r));
}

TEST(RefSamplerFilter, ConstantTextureIsConstantUnderEveryFilter) {
  const uint8_t px[4] = {90, 180, 30, 200};
  Image img;
  img.width = 5;
  img.height = 3;
  img.format = PixelFormat::RGBA8_UNORM;
  for (int i = 0; i < 15; ++i) img.data.insert(img.data.end(), px, px + 4);
  const MipChain c = buildMipChain(img, true);
  const glm::vec4 expected(  // sRGB decode of 90, 180, 30 (hand: ((c/255 + 0.055) / 1.055)^2.4)
      0.102242f, 0.456411f, 0.012983f, 200.0f / 255.0f);
  for (Filter f : {Filter::Nearest, Filter::Linear})
    for (MipmapMode m : {MipmapMode::Nearest, MipmapMode::Linear})
      for (AddressMode a : {AddressMode::Repeat, AddressMode::MirroredRepeat,
                            AddressMode::ClampToEdge, AddressMode::MirrorClampToEdge}) {
        SamplerDesc d = desc(f, a, a);
        d.mipmapMode = m;
        for (float lod : {-1.0f, 0.0f, 0.7f, 1.5f, 3.0f})
          for (glm::vec2 uv : {glm::vec2(0.1f, 0.9f), glm::vec2(-1.37f, 2.2f), glm::vec2(0.5f)}) {
            const glm::vec4 v = sampleExplicitLod(c, d, uv, lod);
            for (int k = 0; k < 4; ++k)
              EXPECT_NEAR(v[k], expected[k], 2e-5f) << d.to_string() << " lod " << lod;
          }
      }
}

TEST(RefSamplerDesc, ToStringNamesEveryField) {
  SamplerDesc d;
  d.addressModeU = AddressMode::MirrorClampToEdge;
  const std::string s = d.to_string();
  EXPECT_NE(s.find("mirror_clamp_to_edge"), std::string::npos) << s;
  EXPECT_NE(s.find("lod=[0,1000]"), std::string::npos) << s;
}

}  // namespace
}  // namespace moire::ref

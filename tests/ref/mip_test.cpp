// Mip chains by the blit rule (Vulkan 1.3 spec, "Image Copies with Scaling", VK_FILTER_LINEAR):
// level sizes for odd and non-square images, constant images stay constant, 2:1 is the exact 2x2
// box average (in linear for sRGB), odd sizes resample bilinearly. Values worked out by hand.
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "ref/mip.hpp"

namespace moire::ref {
namespace {

Image constantImage(int w, int h, const uint8_t px[4]) {
  Image img;
  img.name = "constant";
  img.width = w;
  img.height = h;
  img.format = PixelFormat::RGBA8_UNORM;
  for (int i = 0; i < w * h; ++i) img.data.insert(img.data.end(), px, px + 4);
  return img;
}

struct SizeCase {
  int w, h;
  std::vector<glm::ivec2> levels;  // max(1, floor(n / 2^i)) down to 1x1
};

TEST(RefMip, LevelSizesFollowTheSpec) {
  const SizeCase cases[] = {
      {1, 7, {{1, 7}, {1, 3}, {1, 1}}}, {5, 3, {{5, 3}, {2, 1}, {1, 1}}},
      {7, 1, {{7, 1}, {3, 1}, {1, 1}}}, {6, 10, {{6, 10}, {3, 5}, {1, 2}, {1, 1}}},
      {4, 4, {{4, 4}, {2, 2}, {1, 1}}}, {1, 1, {{1, 1}}},
  };
  const uint8_t px[4] = {1, 2, 3, 4};
  for (const SizeCase& c : cases) {
    EXPECT_EQ(mipLevelCount(c.w, c.h), static_cast<int>(c.levels.size())) << c.w << "x" << c.h;
    const MipChain chain = buildMipChain(constantImage(c.w, c.h, px), false);
    ASSERT_EQ(chain.levelCount(), static_cast<int>(c.levels.size())) << c.w << "x" << c.h;
    for (size_t i = 0; i < c.levels.size(); ++i) {
      EXPECT_EQ(chain.levels[i].width, c.levels[i].x) << c.w << "x" << c.h << " level " << i;
      EXPECT_EQ(chain.levels[i].height, c.levels[i].y) << c.w << "x" << c.h << " level " << i;
      EXPECT_EQ(mipLevelSize(c.w, c.h, static_cast<int>(i)), c.levels[i]);
    }
  }
}

TEST(RefMip, ConstantImageStaysConstantAtEveryLevel) {
  const uint8_t px[4] = {200, 100, 50, 128};
  for (bool srgb : {false, true})
    for (glm::ivec2 s : {glm::ivec2(1, 7), glm::ivec2(5, 3), glm::ivec2(7, 1), glm::ivec2(6, 10),
                         glm::ivec2(4, 4), glm::ivec2(13, 11)}) {
      const MipChain chain = buildMipChain(constantImage(s.x, s.y, px), srgb);
      for (const MipLevel& l : chain.levels)
        for (size_t i = 0; i < l.bytes.size(); ++i)
          ASSERT_EQ(l.bytes[i], px[i % 4])
              << s.x << "x" << s.y << (srgb ? " sRGB" : " UNORM") << " level " << l.width << "x"
              << l.height << " byte " << i;
    }
}

// 4x4 -> 2x2 -> 1x1, sRGB. The top-left 2x2 block of level 0 holds
//   R: 0, 255 / 0, 255     -> linear 0, 1, 0, 1 -> mean 0.5  -> sRGB 187.516 -> 188
//   G: 0, 0 / 0, 255       -> linear mean 0.25            -> sRGB 136.960 -> 137
//   B: 128 everywhere      -> unchanged                    -> 128
//   A: 0, 255 / 255, 255   -> alpha is linear: 191.25      -> 191
// (sRGB encode: 1.055 l^(1/2.4) - 0.055, times 255, rounded.) Had the box been averaged in sRGB
// space, R would be 128 and G 64.
TEST(RefMip, SrgbTwoToOneIsTheLinearBoxAverage) {
  Image img;
  img.width = img.height = 4;
  img.format = PixelFormat::RGBA8_SRGB;
  img.data.assign(4 * 4 * 4, 0);
  auto set = [&](int x, int y, uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
    uint8_t* p = &img.data[static_cast<size_t>((y * 4 + x) * 4)];
    p[0] = r, p[1] = g, p[2] = b, p[3] = a;
  };
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) set(x, y, 64, 64, 64, 255);  // the other blocks: constant
  set(0, 0, 0, 0, 128, 0);
  set(1, 0, 255, 0, 128, 255);
  set(0, 1, 0, 0, 128, 255);
  set(1, 1, 255, 255, 128, 255);
  const MipChain chain = buildMipChain(img, true);
  ASSERT_EQ(chain.encoding, TexelEncoding::Srgb8);
  const MipLevel& l1 = chain.levels[1];
  ASSERT_EQ(l1.width, 2);
  EXPECT_EQ(l1.bytes[0], 188);
  EXPECT_EQ(l1.bytes[1], 137);
  EXPECT_EQ(l1.bytes[2], 128);
  EXPECT_EQ(l1.bytes[3], 191);
  for (int i = 4; i < 16; ++i) EXPECT_EQ(l1.bytes[static_cast<size_t>(i)], i % 4 == 3 ? 255 : 64);
}

TEST(RefMip, UnormTwoToOneIsTheBoxAverage) {
  Image img;
  img.width = 2;
  img.height = 2;
  img.data = {0, 10, 200, 0, 255, 20, 200, 255, 255, 30, 100, 255, 255, 40, 100, 255};
  const MipChain chain = buildMipChain(img, false);
  ASSERT_EQ(chain.levelCount(), 2);
  // R: (0 + 255 * 3) / 4 = 191.25 -> 191; G: 25; B: 150; A: 191.25 -> 191.
  const std::vector<uint8_t> expected = {191, 25, 150, 191};
  EXPECT_EQ(chain.levels[1].bytes, expected);
}

// Odd sizes: 5x1 -> 2x1 with scale 2.5. Destination texel 0 samples u = 0.5 * 2.5 - 0.5 = 0.75:
// 0.25 * t0 + 0.75 * t1; texel 1: u = 1.5 * 2.5 - 0.5 = 3.25: 0.75 * t3 + 0.25 * t4. Then
// 2x1 -> 1x1: u = 0.5 * 2 - 0.5 = 0.5, the mean.
TEST(RefMip, OddWidthResamplesBilinearly) {
  Image img;
  img.width = 5;
  img.height = 1;
  for (uint8_t r : {0, 40, 80, 120, 160}) img.data.insert(img.data.end(), {r, 0, 0, 255});
  const MipChain chain = buildMipChain(img, false);
  ASSERT_EQ(chain.levelCount(), 3);
  EXPECT_EQ(chain.levels[1].bytes[0], 30);   // 0.75 * 40
  EXPECT_EQ(chain.levels[1].bytes[4], 130);  // 0.75 * 120 + 0.25 * 160
  EXPECT_EQ(chain.levels[2].bytes[0], 80);   // (30 + 130) / 2
}

// 1x7 -> 1x3 (scale 7/3): rows at v = (j + 0.5) * 7/3 - 0.5 = 0.667, 3.0, 5.333.
TEST(RefMip, OddHeightResamplesBilinearly) {
  Image img;
  img.width = 1;
  img.height = 7;
  for (uint8_t r : {0, 10, 20, 30, 40, 50, 60}) img.data.insert(img.data.end(), {r, 0, 0, 255});
  const MipChain chain = buildMipChain(img, false);
  ASSERT_EQ(chain.levelCount(), 3);
  EXPECT_EQ(chain.levels[1].bytes[0], 7);   // 0.667 * 10 = 6.67
  EXPECT_EQ(chain.levels[1].bytes[4], 30);  // texel 3
  EXPECT_EQ(chain.levels[1].bytes[8], 53);  // 0.667 * 50 + 0.333 * 60 = 53.33
  EXPECT_EQ(chain.levels[2].bytes[0], 30);  // 1x3 -> 1x1: v = 1.0, the middle texel
}

TEST(RefMip, EncodeRoundsToNearest) {
  EXPECT_EQ(encodeUnorm8(0.0f), 0);
  EXPECT_EQ(encodeUnorm8(1.0f), 255);
  EXPECT_EQ(encodeUnorm8(2.0f), 255);
  EXPECT_EQ(encodeUnorm8(-1.0f), 0);
  EXPECT_EQ(encodeUnorm8(100.4f / 255.0f), 100);
  EXPECT_EQ(encodeUnorm8(100.6f / 255.0f), 101);
  EXPECT_EQ(encodeSrgb8(0.5f), 188);
  EXPECT_EQ(encodeSrgb8(0.25f), 137);
  EXPECT_FLOAT_EQ(decodeSrgb8(255), 1.0f);
  EXPECT_FLOAT_EQ(decodeSrgb8(0), 0.0f);
  EXPECT_NEAR(decodeSrgb8(10), 10.0f / 255.0f / 12.92f, 1e-7f);  // linear segment
}

TEST(RefMip, TruncatedImageDataIsAnInputError) {
  Image img;
  img.name = "short.png";
  img.width = 4;
  img.height = 4;
  img.data.assign(10, 0);
  EXPECT_THROW(buildMipChain(img, true), InputError);
}

}  // namespace
}  // namespace moire::ref

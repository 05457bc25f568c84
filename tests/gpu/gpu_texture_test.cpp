// Textures: a 2x2 checker mapped texel-to-pixel with nearest filtering, sRGB decoding, the second
// texture coordinate set, and the GPU-generated mip chain (sizes, constant images, 2:1 box).
#include <cmath>

#include "core/image.hpp"
#include "gpu_test_util.hpp"

namespace moire::gputest {
namespace {

using GpuTexture = GpuFixture;
using GpuMip = GpuFixture;

Image checker2x2(uint8_t a, uint8_t b) {
  Image img;
  img.name = "checker";
  img.width = img.height = 2;
  // texel (0,0) and (1,1) = a, (1,0) and (0,1) = b; alpha 255
  img.data = {a, a, a, 255, b, b, b, 255, b, b, b, 255, a, a, a, 255};
  return img;
}

SamplerDesc nearestLevel0() {
  SamplerDesc d;
  d.magFilter = d.minFilter = Filter::Nearest;
  d.mipmapMode = MipmapMode::Nearest;
  d.maxLod = 0.25f;  // the glTF loader's mapping of non-mipmapped filters: level 0 only
  return d;
}

// A 16x16-pixel quad at pixels [16, 32) x [8, 24) whose uv runs 0..8: one texel per pixel, every
// pixel centre on a texel centre, the 2x2 texture repeated 4 times each way.
Scene checkerScene(const Image& img, bool srgb, int texCoord = 0) {
  Scene s = texturedOrthoScene(img, nearestLevel0(), srgb, texCoord);
  Primitive p = quad(16, 8, 32, 24, 0.0f, 0, false, {0, 0, 1}, {8, 8});
  if (texCoord == 1)
    for (Vertex& v : p.vertices) {
      v.uv1 = v.uv0;
      v.uv0 = {0.5f, 0.5f};  // would give one constant texel if it were used
    }
  addPrimitive(s, p);
  return s;
}

void expectChecker(const ImageF& img, float a, float b, float tol) {
  for (int y = 8; y < 24; ++y)
    for (int x = 16; x < 32; ++x) {
      const bool even = ((x - 16) + (y - 8)) % 2 == 0;
      const float v = even ? a : b;
      EXPECT_PIXEL(img, x, y, glm::vec4(v, v, v, 1), tol);
    }
}

TEST_F(GpuTexture, CheckerNearestMapsTexelsToPixels) {
  const ImageF img = render(checkerScene(checker2x2(51, 204), false), settings());
  expectChecker(img, 51 / 255.0f, 204 / 255.0f, 1e-6f);
  EXPECT_PIXEL(img, 15, 10, glm::vec4(0.1f, 0.2f, 0.3f, 1), 0.0f);
}

TEST_F(GpuTexture, SrgbTextureIsDecodedToLinear) {
  const ImageF img = render(checkerScene(checker2x2(64, 200), true), settings());
  // lavapipe decodes sRGB with a polynomial good to about 0.35 of an 8-bit step.
  expectChecker(img, srgbToLinear(64 / 255.0f), srgbToLinear(200 / 255.0f), 1.0f / 255.0f);
}

TEST_F(GpuTexture, SecondTexCoordSet) {
  const ImageF img = render(checkerScene(checker2x2(0, 255), false, 1), settings());
  expectChecker(img, 0.0f, 1.0f, 1e-6f);
}

TEST_F(GpuTexture, TextureTransformOffsetsTheLookup) {
  // Offset by one texel (0.5 in uv): the checker's phase flips.
  Scene s = checkerScene(checker2x2(0, 255), false);
  s.materials[0].baseColorTexture.transform.offset = {0.5f, 0.0f};
  const ImageF img = render(s, settings());
  expectChecker(img, 1.0f, 0.0f, 1e-6f);
}

TEST_F(GpuTexture, MissingTextureSamplesWhite) {
  Scene s = orthoScene();
  s.materials.push_back(flat({0.25f, 0.5f, 0.75f, 1}));
  addPrimitive(s, quad(0, 0, 64, 48, 0.0f, 0));
  EXPECT_PIXEL(render(s, settings()), 20, 20, glm::vec4(0.25f, 0.5f, 0.75f, 1), 1e-6f);
}

// --- mip chain ---------------------------------------------------------------------------------

Image constantImage(int w, int h, glm::u8vec4 c) {
  Image img;
  img.name = std::to_string(w) + "x" + std::to_string(h);
  img.width = w;
  img.height = h;
  for (int i = 0; i < w * h; ++i) img.data.insert(img.data.end(), {c.r, c.g, c.b, c.a});
  return img;
}

TEST_F(GpuMip, OddSizesFollowTheFloorRule) {
  struct Case {
    int w, h;
    std::vector<std::pair<int, int>> levels;  // max(1, floor(n / 2^i)) down to 1x1
  };
  const std::vector<Case> cases = {
      {1, 7, {{1, 7}, {1, 3}, {1, 1}}},
      {5, 3, {{5, 3}, {2, 1}, {1, 1}}},
      {7, 1, {{7, 1}, {3, 1}, {1, 1}}},
      {6, 10, {{6, 10}, {3, 5}, {1, 2}, {1, 1}}},
  };
  const glm::u8vec4 c{200, 100, 37, 180};
  for (const Case& k : cases)
    for (bool srgb : {false, true}) {
      SCOPED_TRACE(std::to_string(k.w) + "x" + std::to_string(k.h) + (srgb ? " srgb" : " unorm"));
      const std::vector<Image> levels =
          renderer_->textureMipChain(constantImage(k.w, k.h, c), srgb);
      ASSERT_EQ(levels.size(), k.levels.size());
      for (size_t i = 0; i < levels.size(); ++i) {
        EXPECT_EQ(levels[i].width, k.levels[i].first) << "level " << i;
        EXPECT_EQ(levels[i].height, k.levels[i].second) << "level " << i;
        ASSERT_EQ(levels[i].data.size(),
                  static_cast<size_t>(levels[i].width * levels[i].height * 4));
        // A constant image stays constant on every level (within one 8-bit step).
        for (size_t j = 0; j < levels[i].data.size(); ++j)
          ASSERT_LE(std::abs(int(levels[i].data[j]) - int(c[static_cast<int>(j % 4)])), 1)
              << "level " << i << " byte " << j;
      }
    }
  EXPECT_TRUE(renderer_->validationMessages().empty());
}

TEST_F(GpuMip, ExactHalvingIsTheBoxAverage) {
  // A 4x4 pattern with distinct texels; level 1 (2x2) is the 2x2 box of level 0, averaged in
  // linear space for sRGB (spec "Image Copies with Scaling" + sRGB decode/encode).
  Image img;
  img.name = "pattern";
  img.width = img.height = 4;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      img.data.insert(
          img.data.end(),
          {static_cast<uint8_t>(17 * x + 40 * y), static_cast<uint8_t>(250 - 60 * y),
           static_cast<uint8_t>((x * 97 + y * 31) % 256), static_cast<uint8_t>(255 - 30 * x)});
  for (bool srgb : {false, true}) {
    SCOPED_TRACE(srgb ? "srgb" : "unorm");
    const std::vector<Image> levels = renderer_->textureMipChain(img, srgb);
    ASSERT_EQ(levels.size(), 3u);
    EXPECT_EQ(levels[0].data, img.data);
    ASSERT_EQ(levels[1].width, 2);
    ASSERT_EQ(levels[1].height, 2);
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x)
        for (int ch = 0; ch < 4; ++ch) {
          double sum = 0;
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
              const double v =
                  img.data[static_cast<size_t>(((2 * y + dy) * 4 + 2 * x + dx) * 4 + ch)] / 255.0;
              sum += (srgb && ch < 3) ? srgbToLinear(static_cast<float>(v)) : v;
            }
          double expected = sum / 4.0;
          if (srgb && ch < 3) expected = linearToSrgb(static_cast<float>(expected));
          const double got = levels[1].data[static_cast<size_t>((y * 2 + x) * 4 + ch)] / 255.0;
          EXPECT_NEAR(got, expected, 1.0 / 255.0 + 1e-9)
              << "texel " << x << "," << y << " ch " << ch;
        }
  }
}

}  // namespace
}  // namespace moire::gputest

// Mip generation by the compute shader (render.texture.mip_generation = compute): per
// level parity against a CPU downsample of the PREVIOUS GPU level (the conformance tests' rule,
// docs/CONVENTIONS.md: 2 steps of 255 for 8-bit), odd sizes, constant images, and the
// Lanczos filter's stronger attenuation above the destination's Nyquist frequency.
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/image.hpp"
#include "gpu_test_util.hpp"
#include "io/scene_file.hpp"
#include "ref/cpu_renderer.hpp"
#include "ref/mip.hpp"

namespace moire::gputest {
namespace {

using GpuMipCompute = GpuFixture;

const MipSpec kBox{MipGeneration::Compute, MipFilter::Box};
const MipSpec kLanczos{MipGeneration::Compute, MipFilter::Lanczos};

const char* name(const MipSpec& m) {
  return m.filter == MipFilter::Lanczos ? "lanczos" : "box";
}

// Deterministic texels covering the 8-bit range (a hash, not a smooth ramp, so every filter tap
// matters).
Image noiseImage(int w, int h) {
  Image img;
  img.name = std::to_string(w) + "x" + std::to_string(h);
  img.width = w;
  img.height = h;
  uint32_t state = 12345u + static_cast<uint32_t>(w * 131 + h);
  for (int i = 0; i < w * h * 4; ++i) {
    state = state * 1664525u + 1013904223u;
    img.data.push_back(static_cast<uint8_t>(state >> 24));
  }
  return img;
}

// A checker of `cell`-texel squares, 0 and 255.
Image checker(int w, int h, int cell) {
  Image img;
  img.name = "checker";
  img.width = w;
  img.height = h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint8_t v = ((x / cell + y / cell) % 2) ? 255 : 0;
      img.data.insert(img.data.end(), {v, v, v, 255});
    }
  return img;
}

ref::TexelEncoding encodingOf(bool srgb) {
  return srgb ? ref::TexelEncoding::Srgb8 : ref::TexelEncoding::Unorm8;
}

// The largest difference in 8-bit steps between GPU level i and the CPU's downsample of GPU
// level i-1, over every level i >= 1.
int maxLevelStep(const std::vector<Image>& gpu, bool srgb, const MipSpec& spec) {
  int worst = 0;
  for (size_t i = 1; i < gpu.size(); ++i) {
    const ref::MipLevel prev = ref::makeLevel(gpu[i - 1].width, gpu[i - 1].height,
                                              gpu[i - 1].data.data(), encodingOf(srgb));
    const ref::MipLevel want =
        ref::downsampleLevel(prev, gpu[i].width, gpu[i].height, encodingOf(srgb), spec);
    EXPECT_EQ(want.bytes.size(), gpu[i].data.size()) << "level " << i;
    for (size_t j = 0; j < std::min(want.bytes.size(), gpu[i].data.size()); ++j)
      worst = std::max(worst, std::abs(int(want.bytes[j]) - int(gpu[i].data[j])));
  }
  return worst;
}

TEST_F(GpuMipCompute, EveryLevelMatchesTheCpuDownsampleOfThePreviousGpuLevel) {
  const std::vector<std::pair<int, int>> sizes = {{1, 7},  {7, 1},   {5, 3},
                                                  {6, 10}, {33, 17}, {64, 64}};
  for (const MipSpec& spec : {kBox, kLanczos})
    for (bool srgb : {false, true})
      for (auto [w, h] : sizes) {
        SCOPED_TRACE(std::string(name(spec)) + " " + std::to_string(w) + "x" + std::to_string(h) +
                     (srgb ? " srgb" : " unorm"));
        const Image img = noiseImage(w, h);
        const std::vector<Image> gpu = renderer_->textureMipChain(img, srgb, spec);
        ASSERT_EQ(static_cast<int>(gpu.size()), ref::mipLevelCount(w, h));
        EXPECT_EQ(gpu[0].data, img.data);
        for (size_t i = 0; i < gpu.size(); ++i) {
          const glm::ivec2 s = ref::mipLevelSize(w, h, static_cast<int>(i));
          EXPECT_EQ(gpu[i].width, s.x);
          EXPECT_EQ(gpu[i].height, s.y);
        }
        // Gate: 2 steps of 255 (docs/CONVENTIONS.md, 8-bit mip levels): float rounding of the
        // weights and of pow() in the sRGB transfer functions can move a value across one
        // rounding boundary; measured: 1 step at most.
        const int step = maxLevelStep(gpu, srgb, spec);
        EXPECT_LE(step, 2);
        std::printf("mip parity %s %s %dx%d: max %d step(s)\n", name(spec), srgb ? "srgb" : "unorm",
                    w, h, step);
      }
}

TEST_F(GpuMipCompute, AConstantImageStaysConstantOnEveryLevel) {
  const glm::u8vec4 c{200, 100, 37, 180};
  for (const MipSpec& spec : {kBox, kLanczos})
    for (bool srgb : {false, true})
      for (auto [w, h] : std::vector<std::pair<int, int>>{{1, 7}, {7, 1}, {5, 3}, {33, 17}}) {
        SCOPED_TRACE(std::string(name(spec)) + " " + std::to_string(w) + "x" + std::to_string(h) +
                     (srgb ? " srgb" : " unorm"));
        Image img;
        img.name = "constant";
        img.width = w;
        img.height = h;
        for (int i = 0; i < w * h; ++i) img.data.insert(img.data.end(), {c.r, c.g, c.b, c.a});
        const std::vector<Image> gpu = renderer_->textureMipChain(img, srgb, spec);
        // Both filters' weights sum to 1, so every level is the constant itself.
        for (size_t i = 0; i < gpu.size(); ++i)
          for (size_t j = 0; j < gpu[i].data.size(); ++j)
            ASSERT_EQ(int(gpu[i].data[j]), int(c[static_cast<int>(j % 4)]))
                << "level " << i << " byte " << j;
      }
}

// RMS deviation from the mean of a level's red channel, in linear [0, 1].
double contrast(const Image& l) {
  double sum = 0, sum2 = 0;
  const size_t n = static_cast<size_t>(l.width) * static_cast<size_t>(l.height);
  for (size_t i = 0; i < n; ++i) {
    const double v = l.data[i * 4] / 255.0;
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / static_cast<double>(n);
  return std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean));
}

TEST_F(GpuMipCompute, LanczosAttenuatesTheLevelOneNyquistCheckerMoreThanBox) {
  // A 64x64 checker of 2x2-texel cells is level 1's Nyquist frequency (one texel per cell there),
  // above what level 1 can hold without aliasing: the aligned box keeps it at full contrast,
  // a low-pass closer to the ideal removes about half of it. Level 0's contrast is 0.5.
  const Image img = checker(64, 64, 2);
  const double box = contrast(renderer_->textureMipChain(img, false, kBox)[1]);
  const double lanczos = contrast(renderer_->textureMipChain(img, false, kLanczos)[1]);
  std::printf("level-1 Nyquist checker, level 1 contrast (level 0: 0.5): box %.4f lanczos %.4f\n",
              box, lanczos);
  EXPECT_GT(box, 0.45);
  // Measured on lavapipe: box 0.5000 (no attenuation), lanczos 0.2616.
  EXPECT_LT(lanczos, 0.6 * box);
}

// A 64x64 noise texture on a 16x16-pixel quad, sampled NEAREST_MIPMAP_NEAREST at LOD 2: the
// render shows level 2 of whichever chain render.texture.mip_generation selects.
Scene minifiedNoise() {
  SamplerDesc nearest;
  nearest.magFilter = nearest.minFilter = Filter::Nearest;
  nearest.mipmapMode = MipmapMode::Nearest;
  Scene s = texturedOrthoScene(noiseImage(64, 64), nearest);
  addPrimitive(s, quad(16, 8, 32, 24, 0.0f, 0, false, {0, 0, 1}, {1, 1}));
  return s;
}

TEST_F(GpuMipCompute, TheSceneSettingSelectsTheChainOnBothPaths) {
  const Scene scene = minifiedNoise();
  RenderSettings blit = settings(), box = settings(), lanczos = settings();
  box.texture.mipGeneration = lanczos.texture.mipGeneration = MipGeneration::Compute;
  lanczos.texture.mipFilter = MipFilter::Lanczos;
  const std::unique_ptr<Renderer> cpu = makeCpuRenderer();
  float lanczosVsBox = 0.0f;
  for (const RenderSettings* r : {&blit, &box, &lanczos}) {
    const ImageF g = render(scene, *r);
    const ImageF c = cpu->render(scene, *r);
    // Same chain on both paths (levels within 2 steps, see above): the texel reads agree.
    float worst = 0.0f;
    for (size_t i = 0; i < g.pixels.size(); ++i)
      worst = std::max(worst, std::abs(g.pixels[i] - c.pixels[i]));
    EXPECT_LE(worst, 2.0f / 255.0f + 1e-4f);
    if (r == &lanczos) {
      const ImageF b = render(scene, box);
      for (size_t i = 0; i < g.pixels.size(); ++i)
        lanczosVsBox = std::max(lanczosVsBox, std::abs(g.pixels[i] - b.pixels[i]));
    }
  }
  EXPECT_GT(lanczosVsBox, 0.05f);  // the setting reaches the GPU's chain
}

}  // namespace

TEST(MipSettings, BadInputNamesTheField) {
  const std::string head = R"({"gltf": "x.gltf", "render": {"texture": )";
  try {
    parseSceneFile(head + R"({"mip_filter": "lanczos"}}})", "s.json");
    ADD_FAILURE() << "mip_filter without compute was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "render.texture.mip_filter");
  }
  try {
    parseSceneFile(head + R"({"mip_generation": "gpu"}}})", "s.json");
    ADD_FAILURE() << "an unknown mip_generation was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "render.texture.mip_generation");
  }
  const SceneFile ok = parseSceneFile(
      head + R"({"mip_generation": "compute", "mip_filter": "lanczos"}}})", "s.json");
  EXPECT_EQ(mipSpec(ok.settings.texture), (MipSpec{MipGeneration::Compute, MipFilter::Lanczos}));
  EXPECT_EQ(mipSpec(TextureSettings{}), MipSpec{});  // absent: blit, today's chain
  try {
    parseTextureOverrides(R"({"mip_generation": "compute"})", "m.gltf", "materials[0].extras");
    ADD_FAILURE() << "a per-material mip_generation was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "materials[0].extras.mip_generation");
  }
}

// The CPU box filter against hand-computed area weights (not the code under test's own output).
TEST(MipBoxWeights, OddSourcesUseTheExactAreaWeights) {
  // 5 -> 2: destination texel 0 covers source [0, 2.5): weights 2/5, 2/5, 1/5; texel 1 covers
  // [2.5, 5): 1/5, 2/5, 2/5. 3 -> 1: 1/3 each.
  std::vector<glm::vec4> row = {glm::vec4(0.0f), glm::vec4(0.25f), glm::vec4(0.5f),
                                glm::vec4(0.75f), glm::vec4(1.0f)};
  const ref::MipLevel src = ref::makeLevelLinear(5, 1, row, ref::TexelEncoding::Float32);
  const ref::MipLevel d = ref::downsampleBox(src, 2, 1, ref::TexelEncoding::Float32);
  EXPECT_NEAR(d.at(0, 0).r, 0.4f * 0.0f + 0.4f * 0.25f + 0.2f * 0.5f, 1e-6f);
  EXPECT_NEAR(d.at(1, 0).r, 0.2f * 0.5f + 0.4f * 0.75f + 0.4f * 1.0f, 1e-6f);
  const ref::MipLevel three = ref::makeLevelLinear(
      1, 3, {glm::vec4(0.0f), glm::vec4(0.3f), glm::vec4(0.9f)}, ref::TexelEncoding::Float32);
  EXPECT_NEAR(ref::downsampleBox(three, 1, 1, ref::TexelEncoding::Float32).at(0, 0).g, 0.4f, 1e-6f);
  // Even sources: the 2x2 average.
  const ref::MipLevel four = ref::makeLevelLinear(
      2, 2, {glm::vec4(0.0f), glm::vec4(0.2f), glm::vec4(0.4f), glm::vec4(1.0f)},
      ref::TexelEncoding::Float32);
  EXPECT_NEAR(ref::downsampleBox(four, 1, 1, ref::TexelEncoding::Float32).at(0, 0).b, 0.4f, 1e-6f);
}

TEST(MipLanczos, KernelValuesAndNormalisation) {
  // An impulse at texel 8 of 16 -> 8: destination texels 3 and 4 (centres 7 and 9 in source
  // units, 1.5 and 0.5 texels... from the impulse centre 8.5) get L(0.25) and L(0.75) / sum,
  // with L(t) = sinc(t) sinc(t / 3) (Duchon 1979) and sum = sum over the taps of one texel.
  std::vector<glm::vec4> row(16, glm::vec4(0.0f));
  row[8] = glm::vec4(1.0f);
  const ref::MipLevel src = ref::makeLevelLinear(16, 1, row, ref::TexelEncoding::Float32);
  const ref::MipLevel d = ref::downsampleLanczos(src, 8, 1, ref::TexelEncoding::Float32);
  auto L = [](double t) {
    const double a = 3.14159265358979323846 * t;
    return t == 0 ? 1.0 : std::sin(a) / a * std::sin(a / 3) / (a / 3);
  };
  // Taps of an interior destination texel: offsets (j + 0.5 - c) / 2 for j in c-6..c+6.
  double sum = 0;
  for (int k = -6; k < 6; ++k) sum += L((k + 0.5) / 2.0);
  EXPECT_NEAR(d.at(4, 0).r, L(0.25) / sum, 1e-5);   // centre 9, impulse centre 8.5: t = -0.25
  EXPECT_NEAR(d.at(3, 0).r, L(0.75) / sum, 1e-5);   // centre 7: t = 0.75
  EXPECT_NEAR(d.at(5, 0).r, L(-1.25) / sum, 1e-5);  // centre 11: t = -1.25 (negative lobe)
  EXPECT_LT(d.at(5, 0).r, 0.0f);
}

}  // namespace moire::gputest

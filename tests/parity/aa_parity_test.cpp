// Geometry AA parity (docs/techniques/fsaa-and-sample-shading.md): FSAA and sample-rate shading on
// lavapipe against the CPU reference, in linear float. Gates from docs/CONVENTIONS.md
// ("MSAA 4x, standard positions: interior 1 step; edge pixels within one sample's worth of contrast
// + 1"); both paths snap to 1/256 px with the same fill rule and the same sample positions, so
// coverage agrees and the texture filtering tolerance (4 steps, lavapipe's 8-bit bilinear weights)
// dominates.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/aa_metrics.hpp"
#include "core/sample_patterns.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "ref/cpu_renderer.hpp"
#include "support/test_env.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;
constexpr ParityGate kTexGate{4 * kStep, 0.0, 4 * kStep,
                              "textured: 4 steps (lavapipe 8-bit bilinear weights, sRGB decode "
                              "approximation); same coverage, so edges add nothing"};
constexpr ParityGate kExactGate{1e-5, 0.0, 1e-5, "untextured: same rule, float rounding only"};

double maxDiff(const ImageF& a, const ImageF& b) {
  double m = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    m = std::max(m, static_cast<double>(std::abs(a.pixels[i] - b.pixels[i])));
  return m;
}

// Percent of pixels where some channel differs by more than `t`.
double percentBeyond(const ImageF& a, const ImageF& b, double t) {
  size_t n = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4) {
    double d = 0.0;
    for (size_t c = 0; c < 4; ++c)
      d = std::max(d, static_cast<double>(std::abs(a.pixels[i + c] - b.pixels[i + c])));
    n += d > t ? 1 : 0;
  }
  return 100.0 * static_cast<double>(n) / static_cast<double>(a.pixels.size() / 4);
}

TEST(AaParity, FsaaBoxFilterAnyFactor) {
  for (int k : {2, 3}) {
    SCOPED_TRACE("fsaa_factor " + std::to_string(k));
    RenderSettings s = settingsFor(96, 72);
    s.aa.method = AaMethod::Fsaa;
    s.aa.fsaaFactor = k;
    const ParityResult r = expectParity(texturedQuadScene(), s, kTexGate);
    // The CPU FSAA image equals the CPU render at k times the size, box-filtered by hand.
    RenderSettings big = settingsFor(96 * k, 72 * k);
    const ImageF hi = cpuRenderer().render(texturedQuadScene(), big);
    double worst = 0.0;
    for (int y = 0; y < 72; ++y)
      for (int x = 0; x < 96; ++x) {
        glm::vec4 sum(0.0f);
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i) sum += hi.at(x * k + i, y * k + j);
        const glm::vec4 d = r.cpu.at(x, y) - sum / static_cast<float>(k * k);
        worst =
            std::max({worst, std::abs(double(d.r)), std::abs(double(d.g)), std::abs(double(d.b))});
      }
    EXPECT_LT(worst, 1e-5);
  }
}

TEST(AaParity, FsaaOnTheFanEdges) {
  const Scene scene = fanScene(64, 64, 31, 30, 12);
  RenderSettings s = settingsFor(64, 64, false);
  s.aa.method = AaMethod::Fsaa;
  s.aa.fsaaFactor = 4;
  const ParityResult r = expectParity(scene, s, kExactGate);
  // Edge pixels got intermediate values (the filter did something).
  RenderSettings plain = settingsFor(64, 64, false);
  EXPECT_GT(maxDiff(r.cpu, cpuRenderer().render(scene, plain)), 0.05);
}

// Sample-rate shading. Measured on lavapipe 22.3.6: with sampleShadingEnable and
// minSampleShading 1, inputs without the `sample` qualifier stay interpolated at the pixel centre,
// so the image equalled once-per-pixel shading bit for bit; the CPU reference shades at each
// sample's position (spec 28.5). Pipelines that shade per sample therefore use mesh.frag's
// per-sample variant (interpolateAtSample at gl_SampleID), and every case is compared below.
TEST(AaParity, SampleRateShadingMsaa4) {
  const Scene scene = texturedQuadScene();
  RenderSettings s = settingsFor(96, 72);
  s.aa.samples = 4;
  const ParityResult once = expectParity(scene, s, kTexGate);
  s.aa.sampleShading = true;
  // ceil(4 * 0.25) = 1: once per pixel on both paths (lavapipe is all or nothing).
  s.aa.minSampleShading = 0.25f;
  const ParityResult quarter = expectParity(scene, s, kTexGate);
  EXPECT_LT(maxDiff(quarter.gpu, once.gpu), 1e-6);
  EXPECT_LT(maxDiff(quarter.cpu, once.cpu), 1e-6);
  // ceil(4 * 1) = 4: both paths shade every sample at its position (the GPU through the
  // per-sample variant of mesh.frag, interpolateAtSample), which changes interior pixels of the
  // magnified texture; the two agree within the textured gate.
  s.aa.minSampleShading = 1.0f;
  const ParityResult per = expectParity(scene, s, kTexGate);
  EXPECT_GT(maxDiff(once.cpu, per.cpu), 0.02);
  EXPECT_GT(maxDiff(once.gpu, per.gpu), 0.02);
  // ceil(4 * 0.5) = 2 > 1: lavapipe shades all or nothing, and so does the reference.
  s.aa.minSampleShading = 0.5f;
  const ParityResult half = expectParity(scene, s, kTexGate);
  EXPECT_LT(maxDiff(half.gpu, per.gpu), 1e-6);
}

// Emulated sample locations (render.aa.sample_locations = emulated): one single-sample pass per
// sample with the projection offset, averaged. With the standard 4x pattern and shading at the
// pixel centre it computes what hardware 4x MSAA computes: same coverage (both snap to 1/256,
// the pattern's offsets are multiples of 1/256, so the offset projection moves vertices exactly),
// same depth per sample, the colour interpolated at the pixel centre.
RenderSettings emulated(RenderSettings s, SamplePattern p, int samples) {
  s.aa.samples = samples;
  s.aa.pattern = p;
  s.aa.sampleLocations = SampleLocationsMode::Emulated;
  return s;
}

constexpr ParityGate kEmuTexGate{4 * kStep, 0.2, 5 * kStep,
                                 "textured, emulated vs CPU: 4 steps as kTexGate inside; at the "
                                 "quad's edge pixels the centre is outside the triangle and "
                                 "lavapipe's interpolateAtOffset extrapolates it: measured up to "
                                 "4.8 steps on <= 0.12 % of the pixels"};
constexpr ParityGate kEmuExactGate{1e-5, 0.0, 1e-5,
                                   "untextured fan, emulated vs CPU: same coverage rule and "
                                   "positions, the mean of N passes vs the reference's resolve: "
                                   "float rounding only"};

TEST(AaEmulation, Standard4MatchesHardwareMsaa4OnLavapipe) {
  for (const bool textured : {false, true}) {
    SCOPED_TRACE(textured ? "textured quad" : "fan");
    const Scene scene = textured ? texturedQuadScene() : fanScene(64, 64, 31, 30, 12);
    RenderSettings hw = textured ? settingsFor(96, 72) : settingsFor(64, 64, false);
    hw.aa.samples = 4;
    const ImageF hardware = gpuRenderer().render(scene, hw);
    const ImageF emu = gpuRenderer().render(scene, emulated(hw, SamplePattern::Standard, 4));
    EXPECT_TRUE(takeValidationMessages().empty());
    // Gate (lavapipe 22.3.6): coverage and depth agree exactly, so the fan (flat colours) is
    // float rounding only. On the textured quad the colour at the centre comes from
    // interpolateAtOffset instead of the centre interpolation: a last-bit difference of the
    // coordinate moves lavapipe's 8-bit bilinear weights by a step inside the quad; at the
    // quad's edge pixels the centre lies outside the triangle (extrapolated), where measured
    // differences reach 3.6 steps; 0.9 % of the pixels differ by more than 1 step (gate 1.5 %).
    EXPECT_LT(maxDiff(hardware, emu), textured ? 4 * kStep : 1e-5);
    EXPECT_LE(percentBeyond(hardware, emu, 1.01 * kStep), textured ? 1.5 : 0.0);
    // The emulation is not a no-op: it differs from one sample at the centre.
    RenderSettings one = hw;
    one.aa.samples = 1;
    EXPECT_GT(maxDiff(gpuRenderer().render(scene, one), emu), 0.05);
    // And both agree with the CPU reference.
    expectParity(scene, hw, textured ? kTexGate : kExactGate);
    expectParity(scene, emulated(hw, SamplePattern::Standard, 4),
                 textured ? kEmuTexGate : kEmuExactGate);
  }
}

TEST(AaEmulation, CustomPatternsMatchTheReference) {
  const Scene fan = fanScene(64, 64, 31, 30, 12);
  const Scene quad = texturedQuadScene();
  for (const auto& [p, n] :
       std::vector<std::pair<SamplePattern, int>>{{SamplePattern::Rgss, 4},
                                                  {SamplePattern::OrderedGrid, 4},
                                                  {SamplePattern::NRooks, 4},
                                                  {SamplePattern::NRooks, 8},
                                                  {SamplePattern::OrderedGrid, 9}}) {
    SCOPED_TRACE(samplePatternNames()[static_cast<size_t>(p)] + " " + std::to_string(n));
    const RenderSettings s = emulated(settingsFor(64, 64, false), p, n);
    const ParityResult r = expectParity(fan, s, kEmuExactGate);
    // n_rooks is not point-symmetric: a wrong sign of the projection offset would move every
    // edge's coverage, so this parity also pins the direction of the offset.
    EXPECT_GT(maxDiff(r.gpu, cpuRenderer().render(fan, settingsFor(64, 64, false))), 0.05);
    expectParity(quad, emulated(settingsFor(96, 72), p, n), kEmuTexGate);
  }
}

TEST(AaEmulation, PerSampleShadingShadesAtTheSamplePosition) {
  // Supersampling semantics: sample shading with min 1 shades every pass at its own sample
  // position, which is what the reference does per covered sample (spec 28.5).
  const Scene scene = texturedQuadScene();
  RenderSettings s = emulated(settingsFor(96, 72), SamplePattern::Rgss, 4);
  const ImageF centre = gpuRenderer().render(scene, s);
  s.aa.sampleShading = true;
  s.aa.minSampleShading = 1.0f;
  const ParityResult r = expectParity(scene, s, kTexGate);
  // Interior pixels of the magnified texture change (unlike lavapipe's hardware sample shading).
  EXPECT_GT(maxDiff(centre, r.gpu), 0.02);
}

// The course's claim on scenes/aa_near_horizontal.json and aa_near_vertical.json (tools/
// make_scenes.py places the edge so that it crosses the ordered grid's rows at integer x): an
// ordered 2x2 grid has two distinct rows, so the edge shows one intermediate grey; RGSS has four
// rows and shows three. Counted on the CPU reference and on the GPU emulation (and the
// hardware's standard 4x pattern, which is a rotated grid too).
TEST(AaEmulation, OrderedGridOneGreyLevelRgssThree) {
  for (const char* name : {"aa_near_horizontal", "aa_near_vertical"}) {
    SCOPED_TRACE(name);
    const SceneFile sf = loadSceneFile(sourceDir() + "/scenes/" + name + ".json", {});
    const Scene scene = loadSceneGltf(sf);
    const RenderSettings ordered = emulated(sf.settings, SamplePattern::OrderedGrid, 4);
    const RenderSettings rgss = emulated(sf.settings, SamplePattern::Rgss, 4);
    EXPECT_EQ(edgeGreyLevels(cpuRenderer().render(scene, ordered)), 1);
    EXPECT_EQ(edgeGreyLevels(gpuRenderer().render(scene, ordered)), 1);
    EXPECT_EQ(edgeGreyLevels(cpuRenderer().render(scene, rgss)), 3);
    EXPECT_EQ(edgeGreyLevels(gpuRenderer().render(scene, rgss)), 3);
    RenderSettings hw = sf.settings;
    hw.aa.samples = 4;
    EXPECT_EQ(edgeGreyLevels(gpuRenderer().render(scene, hw)), 3);
    EXPECT_TRUE(takeValidationMessages().empty());
    // The ground truth (1024 stratified samples) resolves the edge into many levels, and RGSS
    // is closer to it than the ordered grid.
    const ImageF truth = renderAaGroundTruth(scene, sf.settings);
    EXPECT_GE(edgeGreyLevels(truth, 1), 20);
    EXPECT_GT(psnrRgb(cpuRenderer().render(scene, rgss), truth),
              psnrRgb(cpuRenderer().render(scene, ordered), truth));
  }
}

// Every shipped geometry-AA scene, emulated patterns and hardware 4x, against the reference:
// flat white on black, so any coverage difference is a whole sample (0.25 at 4x). The scenes keep
// every vertex inside the image: lavapipe clips primitives that reach outside the viewport in
// float, which flipped a sample 1/2048 px from an edge in an earlier version of the scenes.
TEST(AaEmulation, ShippedScenesMatchTheReference) {
  for (const char* name :
       {"aa_near_horizontal", "aa_near_vertical", "aa_diagonal45", "aa_thin", "aa_wheel"}) {
    const SceneFile sf = loadSceneFile(sourceDir() + "/scenes/" + name + ".json", {});
    const Scene scene = loadSceneGltf(sf);
    for (const SamplePattern p :
         {SamplePattern::OrderedGrid, SamplePattern::Rgss, SamplePattern::NRooks}) {
      SCOPED_TRACE(std::string(name) + " " + samplePatternNames()[static_cast<size_t>(p)]);
      expectParity(scene, emulated(sf.settings, p, 4), kEmuExactGate);
    }
    RenderSettings hw = sf.settings;
    hw.aa.samples = 4;
    expectParity(scene, hw, kExactGate);
  }
}

// The centroid test's quad (world = pixel units, see addPixelCamera): rotated so its edges cross
// pixels at every sub-pixel offset.
constexpr glm::vec3 kCentroidOrigin(-21.3f, -18.7f, 0.0f);
constexpr glm::vec3 kCentroidU(41.0f, 7.0f, 0.0f);
constexpr glm::vec3 kCentroidV(-6.0f, 37.0f, 0.0f);

// render.aa.centroid ("the texture-at-the-edge effect"): a quad with a NEAREST, REPEAT
// texture whose first column is red and last column blue, at 4x MSAA. A pixel on the quad's
// u = 0 edge whose centre lies outside the quad is still shaded at the centre, where u < 0 wraps
// to the blue column: blue bleeds onto the red edge. With centroid interpolation the pixel is
// shaded at a covered sample (u >= 0), so the bleed is gone, on both paths.
Scene centroidScene(int w, int h) {
  Scene s;
  s.sourcePath = "procedural:centroid";
  addPixelCamera(s, w, h);
  SamplerDesc nearest;
  nearest.magFilter = nearest.minFilter = Filter::Nearest;
  nearest.mipmapMode = MipmapMode::Nearest;
  const Image img = makeImage(
      4, 4,
      [](int x, int) {
        return x == 0   ? glm::u8vec4(255, 0, 0, 255)
               : x == 3 ? glm::u8vec4(0, 0, 255, 255)
                        : glm::u8vec4(0, 255, 0, 255);
      },
      "red | green green | blue");
  const int mat = addMaterial(s, addTexture(s, img, nearest, false));
  addPrimitive(s, quad(kCentroidOrigin, kCentroidU, kCentroidV, glm::vec2(1.0f), mat));
  return s;
}

TEST(AaParity, CentroidRemovesWrapBleedAtEdges) {
  constexpr int W = 64, H = 64;
  const Scene scene = centroidScene(W, H);
  RenderSettings s = settingsFor(W, H, false);
  s.background = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  s.aa.samples = 4;
  // Gate: both paths snap and cover alike and interpolate at the same point (the centre, or the
  // covered sample of lowest index, docs/RENDERING.md "Centroid"); NEAREST picks one of the
  // three colours, so a pixel is exact unless its coordinate lies within lavapipe's 8-bit
  // sub-texel precision of a texel edge, where either texel is allowed (docs/CONVENTIONS.md
  // "nearest"): one sample's worth (1/4) of a full colour change, on at most 2 % of the pixels.
  const ParityGate gate{1e-5, 2.0, 0.26,
                        "nearest 4x: exact but where a shading point lies within 2^-8 texel of a "
                        "texel edge (either texel allowed), one sample's worth"};
  const ParityResult centre = expectParity(scene, s, gate);
  s.aa.centroid = true;
  const ParityResult centroid = expectParity(scene, s, gate);

  // Pixels whose centre lies just outside / on the u = 0 edge, away from the v edges.
  const glm::vec2 e0(kCentroidU), e1(kCentroidV), o(kCentroidOrigin);
  const float det = e0.x * e1.y - e0.y * e1.x;
  int edgePixels = 0, bleedCentre[2] = {0, 0}, bleedCentroid[2] = {0, 0};
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const glm::vec2 p = glm::vec2(x + 0.5f - W / 2.0f, H / 2.0f - (y + 0.5f)) - o;
      const float a = (p.x * e1.y - p.y * e1.x) / det, b = (e0.x * p.y - e0.y * p.x) / det;
      if (a > 0.0f || a < -1.0f / glm::length(e0) || b < 0.2f || b > 0.8f) continue;
      ++edgePixels;
      const ImageF* img[2][2] = {{&centre.gpu, &centre.cpu}, {&centroid.gpu, &centroid.cpu}};
      for (int k = 0; k < 2; ++k) {
        bleedCentre[k] += img[0][k]->at(x, y).b > 0.01f ? 1 : 0;
        bleedCentroid[k] += img[1][k]->at(x, y).b > 0.01f ? 1 : 0;
      }
    }
  ASSERT_GT(edgePixels, 10);
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k == 0 ? "gpu" : "cpu");
    // Without centroid, those of these pixels that have a covered sample are shaded at u < 0
    // (measured: 7 of 21 on both paths; the rest lie up to 1 px out and cover nothing).
    EXPECT_GE(bleedCentre[k], edgePixels / 4);
    EXPECT_EQ(bleedCentroid[k], 0);
  }
  // Centroid changes only partially covered pixels: the interior is identical.
  EXPECT_GT(maxDiff(centre.gpu, centroid.gpu), 0.2);
  for (int y = 24; y < 40; ++y)
    for (int x = 24; x < 40; ++x) EXPECT_EQ(centre.gpu.at(x, y), centroid.gpu.at(x, y));
}

// render.aa.sample_locations = extension (VK_EXT_sample_locations). lavapipe 22.3.6 does not
// implement the extension, so on the CI machine this test is skipped and says so; on a device
// with it, every pattern the device can represent exactly must equal the CPU reference and the
// emulation (same snapped positions, same fill rule), flat colours to float rounding.
TEST(AaExtension, CustomLocationsMatchTheReferenceWhereOffered) {
  const DeviceCaps caps = gpuRenderer().caps();
  if (!caps.sampleLocations)
    GTEST_SKIP() << caps.name << " does not offer VK_EXT_sample_locations (lavapipe does not "
                 << "implement it); the extension path runs only on devices that do";
  const Scene fan = fanScene(64, 64, 31, 30, 12);
  int tried = 0;
  for (const auto& [p, n] :
       std::vector<std::pair<SamplePattern, int>>{{SamplePattern::Rgss, 4},
                                                  {SamplePattern::OrderedGrid, 4},
                                                  {SamplePattern::NRooks, 8},
                                                  {SamplePattern::Rgss, 16}}) {
    RenderSettings s = emulated(settingsFor(64, 64, false), p, n);
    s.aa.sampleLocations = SampleLocationsMode::Extension;
    if (!extensionLimitation(s.aa, caps).empty()) continue;
    SCOPED_TRACE(samplePatternNames()[static_cast<size_t>(p)] + " " + std::to_string(n));
    ++tried;
    const ParityResult r = expectParity(fan, s, kEmuExactGate);
    RenderSettings e = s;
    e.aa.sampleLocations = SampleLocationsMode::Emulated;
    EXPECT_LT(maxDiff(r.gpu, gpuRenderer().render(fan, e)), 1e-5);
    // The locations are in effect: the image differs from the standard pattern's.
    RenderSettings standard = s;
    standard.aa.pattern = SamplePattern::Standard;
    EXPECT_GT(maxDiff(r.gpu, gpuRenderer().render(fan, standard)), 0.05);
    EXPECT_TRUE(takeValidationMessages().empty());
  }
  EXPECT_GT(tried, 0) << "no pattern fits " << caps.name << "'s sample location limits";
}

}  // namespace
}  // namespace moire::test

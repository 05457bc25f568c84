// Parity for render.texture (docs/techniques/texture-filtering.md): affine interpolation, wrap
// modes with border colours and mirror-clamp-to-edge, LOD bias and clamp, hardware anisotropy
// (judged as the conformance tests do, and perceptually against the reference's EWA), the filters
// written in the shader against the CPU reference's own versions, and the debug visualisations.
// Gates: docs/CONVENTIONS.md, each calibrated on lavapipe 22.3.6 (measured values in the [parity]
// lines).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.hpp"
#include "io/flip.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "support/test_env.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;

// The grazing checker floor of the parity suite, trilinear, at a small size.
RenderSettings floorSettings() {
  RenderSettings s = settingsFor(200, 150, false);
  s.camera.position = glm::vec3(0, 1.0f, 3.0f);
  s.camera.target = glm::vec3(0, 0.6f, -10.0f);
  return s;
}
Scene floorScene() {
  return checkerPlaneScene(Filter::Linear, MipmapMode::Linear, true);
}

// A magnified quad whose texture coordinate runs over [-1, 2] (KHR_texture_transform), so every
// wrap mode shows its three periods; UNORM texels, so lavapipe's float path is exact to 1 step.
Scene wrapScene() {
  Scene s;
  s.sourcePath = "procedural:wrap-quad";
  const int tex = addTexture(s, gridImage(16, 4), SamplerDesc{}, false);
  const int mat = addMaterial(s, tex);
  s.materials[static_cast<size_t>(mat)].baseColorTexture.transform.offset = glm::vec2(-1.0f);
  s.materials[static_cast<size_t>(mat)].baseColorTexture.transform.scale = glm::vec2(3.0f);
  addPrimitive(s, quad({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, {1, 1}, mat),
               glm::rotate(glm::mat4(1.0f), 0.3f, glm::vec3(1, 0.2f, 0)));
  return s;
}

double meanAbsDiff(const ImageF& a, const ImageF& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(a.pixels[i] - b.pixels[i]);
  return sum / static_cast<double>(a.pixels.size());
}
// The p-th percentile of the per-pixel max channel difference.
double percentileDiff(const ImageF& a, const ImageF& b, double p) {
  std::vector<float> d;
  for (size_t i = 0; i + 3 < a.pixels.size(); i += 4) {
    float m = 0.0f;
    for (size_t c = 0; c < 4; ++c) m = std::max(m, std::abs(a.pixels[i + c] - b.pixels[i + c]));
    d.push_back(m);
  }
  std::sort(d.begin(), d.end());
  return d[static_cast<size_t>(p * static_cast<double>(d.size() - 1))];
}

// A tilted quad that stays in front of the near plane (clipping a noperspective attribute is
// done in window space by the GPU, which the reference does not model: see the notes).
TEST(TextureParity, AffineInterpolation) {
  RenderSettings s = settingsFor(256, 192);
  s.texture.interpolation = TexInterpolation::Affine;
  const ParityResult r = expectParity(
      texturedQuadScene(), s, {4 * kStep, 0.0, 4 * kStep, "affine bilinear/trilinear: 4 steps"});
  // The affine image must differ from the perspective-correct one (it distorts visibly).
  const ImageF persp = cpuRenderer().render(texturedQuadScene(), settingsFor(256, 192));
  EXPECT_GT(meanAbsDiff(r.cpu, persp), 0.005);
}

// The shipped demo (scenes/affine_quad.json, which sets affine): both interpolations judged by the
// filtering envelope, and the affine image visibly distorted.
TEST(TextureParity, AffineDemoSceneBothInterpolations) {
  const SceneFile sf = loadSceneFile(sourceDir() + "/scenes/affine_quad.json");
  const Scene scene = loadSceneGltf(sf);
  ASSERT_EQ(sf.settings.texture.interpolation, TexInterpolation::Affine);
  const EnvelopeResult affine =
      expectEnvelope(scene, sf.settings, {5 * kStep, "trilinear, sRGB: 4 + 1 steps"});
  RenderSettings p = sf.settings;
  p.texture.interpolation = TexInterpolation::Perspective;
  const EnvelopeResult persp =
      expectEnvelope(scene, p, {5 * kStep, "trilinear, sRGB: 4 + 1 steps"});
  // Measured mean abs difference 0.1 (checks bent along the shared diagonal).
  EXPECT_GT(meanAbsDiff(affine.gpu, persp.gpu), 0.02);
}

struct WrapCase {
  const char* name;
  AddressMode mode;
  BorderColor border;
  double gate;
};

class TextureWrap : public ::testing::TestWithParam<WrapCase> {};

TEST_P(TextureWrap, MatchesReference) {
  const WrapCase& c = GetParam();
  RenderSettings s = settingsFor(160, 120, false);
  s.camera.position = glm::vec3(0, 0, 2.6f);
  s.texture.wrapU = c.mode;
  s.texture.wrapV = c.mode;
  s.texture.borderColor = c.border;
  // Bilinear magnified, UNORM: mirror / border 1 step (lavapipe's float path), repeat / clamp
  // 4 (its 8-bit weights), then the filtering envelope; 1 px on the quad's silhouette differs in
  // every mode including the default repeat (coverage, not wrapping).
  expectEnvelope(wrapScene(), s,
                 {c.gate, "wrap modes, bilinear magnified: the step gate, then the envelope", 1});
}

INSTANTIATE_TEST_SUITE_P(
    Modes, TextureWrap,
    ::testing::Values(
        WrapCase{"Repeat", AddressMode::Repeat, BorderColor::TransparentBlack, 4 * kStep},
        WrapCase{"MirroredRepeat", AddressMode::MirroredRepeat, BorderColor::TransparentBlack,
                 1 * kStep},
        WrapCase{"ClampToEdge", AddressMode::ClampToEdge, BorderColor::TransparentBlack, 4 * kStep},
        WrapCase{"BorderOpaqueWhite", AddressMode::ClampToBorder, BorderColor::OpaqueWhite,
                 1 * kStep},
        WrapCase{"BorderOpaqueBlack", AddressMode::ClampToBorder, BorderColor::OpaqueBlack,
                 1 * kStep},
        WrapCase{"MirrorClampToEdge", AddressMode::MirrorClampToEdge, BorderColor::TransparentBlack,
                 1 * kStep}),
    [](const ::testing::TestParamInfo<WrapCase>& i) { return std::string(i.param.name); });

// Wrap modes per axis (spec "Wrapping Operation" applies addressModeU and V independently).
TEST(TextureParity, WrapPerAxis) {
  struct Axes {
    AddressMode u, v;
  };
  for (const Axes a : {Axes{AddressMode::MirroredRepeat, AddressMode::ClampToBorder},
                       Axes{AddressMode::ClampToEdge, AddressMode::Repeat},
                       Axes{AddressMode::MirrorClampToEdge, AddressMode::MirroredRepeat}}) {
    SCOPED_TRACE(std::string(toString(a.u)) + " x " + toString(a.v));
    RenderSettings s = settingsFor(160, 120, false);
    s.camera.position = glm::vec3(0, 0, 2.6f);
    s.texture.wrapU = a.u;
    s.texture.wrapV = a.v;
    s.texture.borderColor = BorderColor::OpaqueWhite;
    // Judged by the envelope (1 step on lavapipe's float path for mirror / border modes, 4 on
    // its 8-bit fixed-point path for repeat x clamp to edge); the quad's silhouette pixel of
    // TextureWrap is coverage.
    const bool fixedPoint = a.v == AddressMode::Repeat;
    const EnvelopeResult r = expectEnvelope(
        wrapScene(), s,
        {(fixedPoint ? 4 : 1) * kStep, "per-axis wrap, UNORM, magnified; 1 silhouette px", 1});
    RenderSettings same = s;
    same.texture.wrapV = a.u;
    EXPECT_GT(meanAbsDiff(r.report.reference, cpuRenderer().render(wrapScene(), same)), 0.002)
        << "V's mode made no difference";
  }
}

TEST(TextureParity, LodBiasAndClamp) {
  RenderSettings s = floorSettings();
  s.texture.lodBias = 1.5f;
  s.texture.minLod = 1.0f;
  s.texture.maxLod = 3.0f;
  // Measured 0.97 % of pixels beyond 4 steps (approximate log2 where the clamp and bias move
  // the blend): each must lie in the envelope.
  const EnvelopeResult r = expectEnvelope(
      floorScene(), s, {5 * kStep, "trilinear, sRGB texels, bias and clamp: 4 + 1 steps"});
  const ImageF plain = cpuRenderer().render(floorScene(), floorSettings());
  EXPECT_GT(meanAbsDiff(r.report.reference, plain), 0.005) << "bias and clamp changed nothing";
}

// The envelope must be able to fail on the device's images: a GPU render with a LOD bias of 2,
// judged as if it had none, and the GPU's point-sampled floor judged as trilinear.
TEST(TextureParity, EnvelopeRejectsWrongGpuImages) {
  const ref::EnvelopeLimits lim = ref::EnvelopeLimits::of(gpuRenderer().caps(), 5 * kStep);
  RenderSettings biased = floorSettings();
  biased.texture.lodBias = 2.0f;
  const ImageF g = gpuRenderer().render(floorScene(), biased);
  const ref::EnvelopeReport r = ref::judgeFilteredImage(floorScene(), floorSettings(), g, lim);
  std::cout << "[envelope] gpu bias 2 judged as bias 0: " << r.toText() << "\n";
  EXPECT_GT(r.invalid, r.pixels / 100);
  const Scene point = checkerPlaneScene(Filter::Nearest, MipmapMode::Nearest, false);
  const ImageF gp = gpuRenderer().render(point, floorSettings());
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
  const ref::EnvelopeReport rp = ref::judgeFilteredImage(floorScene(), floorSettings(), gp, lim);
  std::cout << "[envelope] gpu point sampling judged as trilinear: " << rp.toText() << "\n";
  EXPECT_GT(rp.invalid, rp.pixels / 100);
}

// Hardware anisotropic filtering is implementation-defined (spec "Texel Anisotropic
// Filtering"). As the conformance tests: the aniso image is fuzzily similar to the iso one and
// differs from it somewhere; and perceptually close to the reference's EWA.
TEST(TextureParity, HardwareAnisotropy) {
  const RenderSettings iso = floorSettings();
  RenderSettings aniso = iso;
  aniso.texture.maxAnisotropy = 16;
  const ImageF gIso = gpuRenderer().render(floorScene(), iso);
  const ImageF gAniso = gpuRenderer().render(floorScene(), aniso);
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
  const double isoMean = meanAbsDiff(gIso, gAniso);
  const double isoMax = percentileDiff(gIso, gAniso, 1.0);
  std::cout << "[aniso] gpu aniso vs iso: mean " << isoMean << ", max " << isoMax << "\n";
  EXPECT_LT(isoMean, 0.05) << "not fuzzily similar to the isotropic image";
  EXPECT_GT(isoMax, 8 * kStep) << "anisotropy changed nothing";
  const ImageF cAniso = cpuRenderer().render(floorScene(), aniso);
  const double mean = meanAbsDiff(gAniso, cAniso), p95 = percentileDiff(gAniso, cAniso, 0.95);
  const FlipStats flip = flipCompare(cAniso, gAniso);
  const FlipStats flipIso = flipCompare(cAniso, gIso);
  std::cout << "[aniso] gpu aniso vs cpu EWA: mean abs " << mean << ", p95 abs " << p95
            << "; FLIP mean " << flip.mean << ", p95 " << flip.p95 << ", max " << flip.max
            << " (gpu iso vs cpu EWA: FLIP mean " << flipIso.mean << ", p95 " << flipIso.p95
            << ")\n";
  // Perceptual gate, docs/CONVENTIONS.md: FLIP mean <= 0.05, p95 <= 0.15 against the reference's
  // scheme. Kept at those values, not tightened to lavapipe's numbers (measured FLIP mean 0.010,
  // p95 0.063, max 0.28: lavapipe runs the same EWA with its own approximate exp and level
  // choice), because the scheme is implementation-defined and another conforming driver must
  // pass. The absolute gate alone would also pass the isotropic image (measured mean 0.019,
  // p95 0.129), so the anisotropic image must also be closer to the EWA than the isotropic one
  // is: otherwise anisotropy did not move the image towards integrating the footprint.
  EXPECT_LE(flip.mean, 0.05);
  EXPECT_LE(flip.p95, 0.15);
  EXPECT_LT(flip.mean, flipIso.mean) << "aniso is no closer to the EWA than iso";
  EXPECT_LT(flip.p95, flipIso.p95) << "aniso is no closer to the EWA than iso";
  if (HasFailure()) {
    writeTestImage(gAniso, "gpu.png");
    writeTestImage(cAniso, "cpu.png");
  }
}

// Non-power-of-two textures (scenes/mip_filters.json, a 250x250 zone plate): the same perceptual
// gate. lavapipe 22.3.6 fails it (docs/techniques/anisotropic-filtering.md: measured at 160x90 FLIP
// mean 0.092, p95 0.35 against the EWA; at 320x180, 21.5 dB against the ground truth), so on that
// driver the test pins the deviation instead; when a driver update fixes it, this test fails and
// should become the plain gate.
TEST(TextureParity, HardwareAnisotropyNonPowerOfTwo) {
  SceneFile sf = loadSceneFile(sourceDir() + "/scenes/mip_filters.json",
                               {"image.width=160", "image.height=90"});
  const Scene scene = loadSceneGltf(sf);
  sf.settings.texture.maxAnisotropy = 16;
  const ImageF g = gpuRenderer().render(scene, sf.settings);
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
  const ImageF c = cpuRenderer().render(scene, sf.settings);
  const FlipStats flip = flipCompare(c, g);
  const DeviceCaps& caps = gpuRenderer().caps();
  const bool knownBad = caps.name.find("llvmpipe") != std::string::npos &&
                        caps.driver.find("Mesa 22.3") != std::string::npos;
  std::cout << "[aniso] npot gpu aniso vs cpu EWA: FLIP mean " << flip.mean << ", p95 " << flip.p95
            << " (" << caps.driver << (knownBad ? ": known deviation" : "") << ")\n";
  if (knownBad) {
    EXPECT_GT(flip.mean, 0.05) << "lavapipe's NPOT anisotropy now passes: make this the gate";
  } else {
    EXPECT_LE(flip.mean, 0.05);
    EXPECT_LE(flip.p95, 0.15);
  }
}

struct FilterCase {
  const char* name;
  TextureFilter filter;
  ParityGate gate;
};

class ShaderFilter : public ::testing::TestWithParam<FilterCase> {};

TEST_P(ShaderFilter, MatchesReference) {
  RenderSettings s = floorSettings();
  s.texture.filterImpl = FilterImpl::Shader;
  s.texture.filter = GetParam().filter;
  expectParity(floorScene(), s, GetParam().gate);
}

// The shader's nearest and bilinear read level 0 at the interpolated coordinate with the same
// float arithmetic on both paths: the pixels the percentage gates above let through (0.6 % and
// 3.4 % at the horizon) must each be explained by the coordinate's interpolation error.
// The shader's N-probe anisotropic filter: an average of trilinear probes, so the linear
// filters' 4 steps (+1 sRGB), then its decisions near their boundaries (major axis, probe count:
// ref/filters.hpp FilterChoice). Measured: its 7 px beyond 2 steps (max 4.2) are all within.
// EWA keeps its percentage gate above: with its level choice modelled too, 24 of 30000 px
// remain 5-6 steps off, where a texel at the ellipse's edge (Q ~ F, weight e^-2) is in on one
// path and out on the other, a decision per texel that the envelope does not enumerate.
TEST(TextureParity, ShaderAnisotropicInEnvelope) {
  RenderSettings s = floorSettings();
  s.texture.filterImpl = FilterImpl::Shader;
  s.texture.filter = TextureFilter::Anisotropic;
  expectEnvelope(floorScene(), s,
                 {5 * kStep,
                  "shader anisotropic, sRGB: 4 + 1 steps, then the decisions within "
                  "2^-10 of their boundaries"});
}

// filter = anisotropic_lod: the N-probe scheme with each probe one textureLod through the
// (trilinear) sampler; the CPU sums the same probes through ref/sampler's sampleExplicitLod. On
// the sRGB floor lavapipe samples on its float path (unquantized weights, polynomial sRGB decode:
// docs/CONVENTIONS.md), on the UNORM floor on its 8-bit fixed-point path (bilinear weights rounded
// to 1/256, rounded lerps, mip blend weight trunc(frac * 256)), which the reference does not model:
// a probe may then differ by the weight rounding plus the blend truncation (up to 1/256 of the
// two levels' difference, under 1 step here). The average of N probes differs by no more than
// its worst probe, so the linear filters' 4 steps hold, +1 for sRGB decode on the float path
// and +1 for the unmodelled rounding on the fixed-point one. Where the probe count or the major
// axis flip between the paths (ceil(eta) or rho_x >= rho_y within a rounding of the boundary,
// ShaderAnisotropicInEnvelope's decisions) a pixel may differ more: the envelope explains those.
Scene unormFloorScene() {
  Scene s;
  s.sourcePath = "procedural:checker-plane-unorm";
  SamplerDesc smp;
  smp.magFilter = Filter::Linear;
  smp.minFilter = Filter::Linear;
  smp.mipmapMode = MipmapMode::Linear;
  const int tex =
      addTexture(s, checkerImage(64, 8, {230, 230, 230, 255}, {20, 20, 20, 255}), smp, false);
  const int mat = addMaterial(s, tex);
  addPrimitive(s, quad({-200, 0, 200}, {400, 0, 0}, {0, 0, -400}, {50, 50}, mat));
  return s;
}

TEST(TextureParity, ShaderAnisotropicLod) {
  for (const bool srgb : {true, false}) {
    SCOPED_TRACE(srgb ? "sRGB" : "UNORM");
    const Scene scene = srgb ? floorScene() : unormFloorScene();
    RenderSettings s = floorSettings();
    s.texture.filterImpl = FilterImpl::Shader;
    s.texture.filter = TextureFilter::AnisotropicLod;
    s.texture.maxAnisotropy = 16;
    // Measured: sRGB max 4.24 steps, 0 px beyond 5; UNORM max 4.29, 2 px (0.007 %) beyond 4
    // (at (99, 78-79): not a decision, the fixed-point rounding, so the UNORM gate is 4 + 1).
    const ParityResult r = expectParity(
        scene, s,
        {5 * kStep, 0.05, 8 * kStep,
         srgb ? "anisotropic_lod, sRGB (float path): 4 + 1 (sRGB decode) steps; 0.05 % up to "
                "8 where a decision flips"
              : "anisotropic_lod, UNORM (8-bit fixed point): 4 + 1 (unmodelled weight and "
                "blend rounding) steps; 0.05 % up to 8 where a decision flips"});
    // The same scheme as filter = anisotropic (texelFetch probes): on the float path the two GPU
    // images agree to float rounding (measured p99.9 1.5e-5 steps), on the fixed-point path to
    // the sampler's weight rounding (0.51 steps): 2 steps at the 99.9th percentile (the 0.1 %
    // left are where the two shaders' decisions may flip). And anisotropy must have done
    // something: the trilinear image differs (measured max 91-95 steps).
    RenderSettings fetch = s;
    fetch.texture.filter = TextureFilter::Anisotropic;
    RenderSettings tri = s;
    tri.texture.filter = TextureFilter::Trilinear;
    const ImageF gFetch = gpuRenderer().render(scene, fetch);
    const ImageF gTri = gpuRenderer().render(scene, tri);
    for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
    const double vsFetch = percentileDiff(r.gpu, gFetch, 0.999);
    const double vsTri = percentileDiff(r.gpu, gTri, 1.0);
    std::cout << "[aniso-lod] " << (srgb ? "sRGB" : "UNORM") << ": gpu lod vs gpu texelFetch p99.9 "
              << vsFetch / kStep << " steps; vs trilinear max " << vsTri / kStep << " steps\n";
    EXPECT_LE(vsFetch, 2 * kStep);
    // Then as ShaderAnisotropicInEnvelope: every pixel beyond the threshold explained by a
    // decision (probe count, major axis) taken the other way near its boundary.
    expectEnvelope(scene, s,
                   {5 * kStep, srgb ? "anisotropic_lod, sRGB: 4 + 1 steps, then the decisions"
                                    : "anisotropic_lod, UNORM: 4 + 1 steps, then the decisions"});
    EXPECT_GT(vsTri, 16 * kStep) << "anisotropic_lod changed nothing against trilinear";
  }
}

TEST(TextureParity, ShaderNearestAndBilinearInEnvelope) {
  for (const TextureFilter f : {TextureFilter::Nearest, TextureFilter::Bilinear}) {
    SCOPED_TRACE(toString(f));
    RenderSettings s = floorSettings();
    s.texture.filterImpl = FilterImpl::Shader;
    s.texture.filter = f;
    expectEnvelope(floorScene(), s,
                   {3 * kStep,
                    "shader nearest / bilinear, sRGB texels (texelFetch decode): 2 + 1 "
                    "steps, then the interpolation error"});
  }
}

// The same formulas on both sides over the same blit-built levels: texelFetch's sRGB decode
// (lavapipe's polynomial, +-0.35 step) and float rounding leave 2 steps (trilinear measured 0.58).
// Nearest, bilinear (no mips) and the N-probe anisotropic filter are judged by the envelope
// below: at the horizon the first two alias, 0.6 % and 3.4 % of the pixels differ by up to 200
// steps. EWA's level (rounded from lambda), its texels at the ellipse's edge and its Gaussian
// weights (lavapipe's approximate exp) add a few steps on a few pixels.
constexpr ParityGate kTight{2 * kStep, 0.0, 2 * kStep, "shader filter: 2 steps, no pixel beyond"};
INSTANTIATE_TEST_SUITE_P(
    Filters, ShaderFilter,
    ::testing::Values(FilterCase{"Trilinear", TextureFilter::Trilinear, kTight},
                      FilterCase{
                          "Ewa",
                          TextureFilter::Ewa,
                          {2 * kStep, 0.6, 16 * kStep,
                           "EWA: 2 steps; 0.6 % up to 16 where the level rounds (measured 0.44 %, "
                           "14.5 steps)"}}),
    [](const ::testing::TestParamInfo<FilterCase>& i) { return std::string(i.param.name); });

struct DebugCase {
  const char* name;
  TextureDebug mode;
  double maxAbs;
};
class TextureDebugView : public ::testing::TestWithParam<DebugCase> {};

TEST_P(TextureDebugView, MatchesReference) {
  RenderSettings s = floorSettings();
  s.texture.debug = GetParam().mode;
  // Colours from the same footprint formulas; level boundaries may flip (palette colours); the
  // anisotropy ratio at the horizon amplifies last-bit derivative differences (measured 28 steps).
  expectParity(floorScene(), s,
               {GetParam().maxAbs, 0.5, 1.0,
                "debug colours: 2 steps (anisotropy: 32); 0.5 % where a level rounds"});
}
INSTANTIATE_TEST_SUITE_P(
    Modes, TextureDebugView,
    ::testing::Values(DebugCase{"MipLevel", TextureDebug::MipLevel, 2 * kStep},
                      DebugCase{"Anisotropy", TextureDebug::Anisotropy, 32 * kStep},
                      DebugCase{"TexelDensity", TextureDebug::TexelDensity, 2 * kStep}),
    [](const ::testing::TestParamInfo<DebugCase>& i) { return std::string(i.param.name); });

// The shader filters where the texture is magnified (the tight case): every filter, wrapped.
TEST(TextureParity, ShaderFiltersMagnified) {
  for (TextureFilter f : {TextureFilter::Bilinear, TextureFilter::Trilinear,
                          TextureFilter::Anisotropic, TextureFilter::Ewa}) {
    SCOPED_TRACE(toString(f));
    RenderSettings s = settingsFor(160, 120, false);
    s.camera.position = glm::vec3(0, 0, 2.6f);
    s.texture.filterImpl = FilterImpl::Shader;
    s.texture.filter = f;
    s.texture.wrapU = AddressMode::MirroredRepeat;
    s.texture.wrapV = AddressMode::ClampToBorder;
    expectParity(wrapScene(), s,
                 {2 * kStep, 0.05, 1.0,
                  "shader filter magnified: 2 steps; 0.05 % (measured 4 px): the silhouette "
                  "pixel of TextureWrap and pixels on the border's edge"});
  }
}

// Odd texture sizes on both paths (1xN, Nx1, non-power-of-two, non-square): four
// tilted quads, each with its own texture, minified and magnified, trilinear over the blit
// chain and over the compute chain (box and Lanczos), judged by the envelope.
Scene oddSizeScene() {
  Scene s;
  s.sourcePath = "procedural:odd-sizes";
  const glm::ivec2 sizes[4] = {{1, 37}, {37, 1}, {5, 3}, {33, 17}};
  for (int i = 0; i < 4; ++i) {
    const glm::ivec2 n = sizes[i];
    const Image img = makeImage(
        n.x, n.y,
        [&](int x, int y) {
          // A hash, so every level differs from its neighbours (a smooth image would hide a
          // wrong level or a wrong tap).
          const unsigned h = (static_cast<unsigned>(x) * 73856093u) ^
                             (static_cast<unsigned>(y) * 19349663u) ^
                             (static_cast<unsigned>(i) << 7);
          return glm::u8vec4(h * 2654435761u >> 24, h * 40503u >> 8 & 255u, (x * 255) / n.x, 255);
        },
        "odd" + std::to_string(n.x) + "x" + std::to_string(n.y));
    const int tex = addTexture(s, img, SamplerDesc{}, i % 2 == 0);
    const int mat = addMaterial(s, tex);
    const float x0 = -2.0f + static_cast<float>(i);
    // uv over [0, 6]: every texture repeats and is minified towards the top of the quad.
    addPrimitive(s, quad({x0, -1.0f, 0.0f}, {0.9f, 0, 0}, {0, 0, -30.0f}, {6, 6}, mat));
  }
  return s;
}

TEST(TextureParity, OddSizedTexturesInEnvelope) {
  RenderSettings s = settingsFor(200, 150, false);
  s.camera.position = glm::vec3(0, 0.0f, 2.5f);
  s.camera.target = glm::vec3(0, -1.0f, -10.0f);
  for (const char* gen : {"blit", "compute-box", "compute-lanczos"}) {
    SCOPED_TRACE(gen);
    RenderSettings r = s;
    if (std::string(gen) != "blit") {
      r.texture.mipGeneration = MipGeneration::Compute;
      r.texture.mipFilter = std::string(gen) == "compute-box" ? MipFilter::Box : MipFilter::Lanczos;
    }
    expectEnvelope(oddSizeScene(), r,
                   {5 * kStep, "trilinear, half sRGB: 4 + 1 steps, then the envelope"});
  }
}

TEST(TextureParity, GroundTruthIsCpuOnly) {
  RenderSettings s = floorSettings();
  s.texture.filter = TextureFilter::GroundTruth;
  try {
    gpuRenderer().render(floorScene(), s);
    ADD_FAILURE() << "the GPU path rendered ground_truth";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "render.texture.filter");
  }
  // The CPU's ground truth is close to the best filter and far from point sampling; at half the
  // size (the converged ground truth takes up to 65536 lookups a pixel towards the horizon).
  s.width /= 2;
  s.height /= 2;
  const ImageF gt = cpuRenderer().render(floorScene(), s);
  s.texture.filter = TextureFilter::Ewa;
  s.texture.filterImpl = FilterImpl::Shader;
  const ImageF ewa = cpuRenderer().render(floorScene(), s);
  s.texture.filter = TextureFilter::Nearest;
  const ImageF point = cpuRenderer().render(floorScene(), s);
  EXPECT_LT(meanAbsDiff(gt, ewa), meanAbsDiff(gt, point));
}

}  // namespace
}  // namespace moire::test

namespace moire::test {
namespace {

// glTF sample models (../shared/assets; under CI a missing one fails) with the shader-side
// trilinear filter and with hardware anisotropy, the minified 2048^2 textures of WaterBottle and
// Avocado included.
class TextureModel : public ::testing::TestWithParam<const char*> {};

TEST_P(TextureModel, ShaderTrilinearAndHardwareAnisotropy) {
  const std::string name = GetParam();
  MOIRE_REQUIRE_ASSET(path, "models/" + name + "/glTF/" + name + ".gltf");
  const Scene scene = loadGltf(path);
  RenderSettings s = settingsFor(320, 240);
  s.texture.filterImpl = FilterImpl::Shader;
  s.texture.filter = TextureFilter::Trilinear;
  // Silhouette and alpha-cutoff pixels follow the foundation's model gates; inside, the shader
  // trilinear of both paths agrees to 2 steps (+1 for sRGB, docs/CONVENTIONS.md).
  expectParity(scene, s,
               {3 * kStep, 0.5, 1.0,
                "shader trilinear on models: 3 steps; 0.5 % at silhouettes and alpha cutoffs "
                "(as the foundation's model gates)"});
  RenderSettings a = settingsFor(320, 240);
  a.texture.maxAnisotropy = 16;
  const ImageF g = gpuRenderer().render(scene, a);
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
  const ImageF c = cpuRenderer().render(scene, a);
  const double mean = meanAbsDiff(g, c), p95 = percentileDiff(g, c, 0.95);
  const FlipStats flip = flipCompare(c, g);
  std::cout << "[aniso] " << name << " gpu aniso vs cpu EWA: mean abs " << mean << ", p95 abs "
            << p95 << "; FLIP mean " << flip.mean << ", p95 " << flip.p95 << ", max " << flip.max
            << "\n";
  // docs/CONVENTIONS.md's perceptual gate for anisotropic filtering.
  EXPECT_LE(flip.mean, 0.05);
  EXPECT_LE(flip.p95, 0.15);
  // The models' own glTF samplers on the hardware path, judged by the filtering envelope.
  // Measured: TextureEncodingTest has 3 pixels on a quad's edge that the GPU leaves background
  // (coverage, as the foundation's model gates allow at silhouettes).
  // The envelope bounds the base colour's sampler only; a normal map's lookup moves the lighting
  // by its own filter difference (ParityNormalMap.* gate that), so it is left out here.
  Scene flat = scene;
  for (Material& m : flat.materials) m.normalTexture = {};
  expectEnvelope(flat, settingsFor(320, 240),
                 {5 * kStep,
                  "the models' samplers, sRGB: 4 + 1 steps, then the envelope; up to 4 px of "
                  "silhouette coverage",
                  4});
}

INSTANTIATE_TEST_SUITE_P(Models, TextureModel,
                         ::testing::Values("TextureSettingsTest", "TextureLinearInterpolationTest",
                                           "TextureEncodingTest", "BoxTexturedNonPowerOfTwo",
                                           "WaterBottle", "Avocado"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           return std::string(i.param);
                         });

}  // namespace
}  // namespace moire::test

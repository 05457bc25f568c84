// Image-based lighting's bake, GPU (shaders/ibl_*.comp through GpuIblBaker) vs the CPU reference
// (ref::bakeIbl), map by map and level by level in linear float (docs/techniques/
// image-based-lighting.md). The environment is the shared Poly Haven venice_sunset_1k.hdr, at full
// HDR range (its sun is ~40x the sky): the case filtered importance sampling is for. Sizes are
// small (a 32 source cube) so that the CPU bake takes well under a second.
//
// The error measure is relative: |gpu - cpu| / max(cpu, floor) per channel, floor = 1 % of the
// map's mean (where a value is near 0 an absolute difference is what matters). Each gate is
// written next to its reason. Every device runs with validation; any message fails the test.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "gpu/ibl_gpu.hpp"
#include "io/envmap_io.hpp"
#include "ref/ibl.hpp"
#include "support/test_env.hpp"

using namespace moire;

namespace {

GpuIblBaker& gpu() {
  static std::unique_ptr<GpuIblBaker> g = [] {
    GpuOptions o;
    o.validation = true;
    return std::make_unique<GpuIblBaker>(o);
  }();
  return *g;
}

void expectNoValidationMessages() {
  static size_t seen = 0;
  const std::vector<std::string> all = gpu().validationMessages();
  for (size_t i = seen; i < all.size(); ++i) ADD_FAILURE() << "validation: " << all[i];
  seen = all.size();
}

IblSettings smallSettings() {
  IblSettings s;
  s.sourceSize = 32;
  s.irradianceSize = 8;
  s.specularSize = 32;  // levels 32, 16, 8, 4: roughness 0, 1/3, 2/3, 1
  s.specularSamples = 64;
  s.lutSize = 16;
  s.lutSamples = 256;
  return s;
}

double meanRgb(const EnvMap& m) {
  double sum = 0.0;
  size_t n = 0;
  for (const ImageF& f : m.faces)
    for (size_t i = 0; i < f.pixels.size(); i += 4, ++n)
      sum += (f.pixels[i] + f.pixels[i + 1] + f.pixels[i + 2]) / 3.0;
  return n ? sum / double(n) : 0.0;
}

// The largest relative difference over every texel and rgb channel of two maps of one shape.
double maxRelative(const EnvMap& gpuMap, const EnvMap& cpuMap, double floor) {
  double worst = 0.0;
  EXPECT_EQ(gpuMap.faces.size(), cpuMap.faces.size());
  for (size_t f = 0; f < std::min(gpuMap.faces.size(), cpuMap.faces.size()); ++f) {
    const ImageF &a = gpuMap.faces[f], &b = cpuMap.faces[f];
    EXPECT_EQ(a.width, b.width);
    if (a.width != b.width || a.height != b.height) return 1e9;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
      if (i % 4 == 3) continue;
      const double d = std::abs(double(a.pixels[i]) - b.pixels[i]);
      worst = std::max(worst, d / std::max(double(std::abs(b.pixels[i])), floor));
    }
  }
  return worst;
}

struct Baked {
  IblMaps gpu, cpu;
};

const Baked& venice() {
  static const Baked b = [] {
    Baked r;
    const std::string path = test::assetPath("env/polyhaven/venice_sunset_1k.hdr");
    if (path.empty()) return r;
    const EnvMap env = readEnvMap(path);
    r.gpu = gpu().bake(env, smallSettings());
    r.cpu = ref::bakeIbl(env, smallSettings(), 2);
    return r;
  }();
  return b;
}

}  // namespace

TEST(IblParity, SourceCubeEveryLevel) {
  MOIRE_REQUIRE_ASSET(path, "env/polyhaven/venice_sunset_1k.hdr");
  const Baked& b = venice();
  ASSERT_EQ(b.gpu.source.size(), b.cpu.source.size());
  const double floor = 0.01 * meanRgb(b.cpu.source[0]);
  for (size_t l = 0; l < b.cpu.source.size(); ++l) {
    // Level 0 is envmap_convert.comp's trilinear read of the map's LOD-3 chain (4 steps of 255 on
    // an 8-bit map by docs/CONVENTIONS.md's conversion gate; here 3.6e-4 relative measured, at
    // the sun's edge where lavapipe's bilinear weights and the CPU's differ in the last bits).
    // The chain below it is the blit chain on both paths (ref::blitLinear): 1e-4 measured at
    // level 1, falling with each level as the box filter averages the differences.
    const double e = maxRelative(b.gpu.source[l], b.cpu.source[l], floor);
    const double gate = l == 0 ? 2e-3 : 5e-4;
    EXPECT_LE(e, gate) << "source level " << l;
    std::printf("source level %zu: max relative %.3g (gate %.3g)\n", l, e, gate);
  }
  expectNoValidationMessages();
}

TEST(IblParity, IrradianceCubeAndSh) {
  MOIRE_REQUIRE_ASSET(path, "env/polyhaven/venice_sunset_1k.hdr");
  const Baked& b = venice();
  const double floor = 0.01 * meanRgb(b.cpu.irradiance);
  // Both sum the same 6 x 8^2 texels of source level 2 with the same solid angles; the GPU in
  // float, the CPU in double: 4.9e-6 measured, the gate 20x that.
  const double e = maxRelative(b.gpu.irradiance, b.cpu.irradiance, floor);
  EXPECT_LE(e, 1e-4);
  std::printf("irradiance cube: max relative %.3g (gate 1e-4)\n", e);
  double worst = 0.0;
  for (size_t k = 0; k < 9; ++k)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(double(b.gpu.sh[k][c]) - b.cpu.sh[k][c]) /
                                  std::max(std::abs(double(b.cpu.sh[0][c])), 1e-6));
  // The same sum over level 0's 6 x 32^2 texels, reduced in float on the GPU: 2.9e-6 of L00.
  EXPECT_LE(worst, 1e-4);
  std::printf("sh9: max difference / L00 %.3g (gate 1e-4)\n", worst);
  expectNoValidationMessages();
}

TEST(IblParity, EverySpecularLevel) {
  MOIRE_REQUIRE_ASSET(path, "env/polyhaven/venice_sunset_1k.hdr");
  const Baked& b = venice();
  ASSERT_EQ(b.gpu.specular.size(), b.cpu.specular.size());
  for (size_t l = 0; l < b.cpu.specular.size(); ++l) {
    const double floor = 0.01 * meanRgb(b.cpu.specular[l]);
    // Level 0 is one trilinear lookup of the source (as source level 0: 3.6e-4 measured); the
    // prefiltered levels average 64 trilinear lookups each, which averages the per-lookup
    // differences down: 6.7e-6 measured at level 1, the gate 15x that.
    const double e = maxRelative(b.gpu.specular[l], b.cpu.specular[l], floor);
    const double gate = l == 0 ? 2e-3 : 1e-4;
    EXPECT_LE(e, gate) << "specular level " << l;
    std::printf("specular level %zu: max relative %.3g (gate %.3g)\n", l, e, gate);
  }
  expectNoValidationMessages();
}

TEST(IblParity, BrdfLut) {
  MOIRE_REQUIRE_ASSET(path, "env/polyhaven/venice_sunset_1k.hdr");
  const Baked& b = venice();
  // A, B and the diffuse weight are means of 256 terms in [0, ~4]; float on the GPU, double on
  // the CPU: 6.1e-5 measured (the diffuse weight's channel), the gate 3x that. One texel is apart:
  // (n.v, roughness) = (0, 0), the mirror at exact grazing, where the sampled l.z is the difference
  // of two near-equal floats: 5.4e-4 measured there, its gate 2e-3.
  double worst = 0.0, corner = 0.0;
  for (size_t i = 0; i < b.cpu.lut.pixels.size(); ++i) {
    if (i % 4 == 3) continue;
    const double d = std::abs(double(b.gpu.lut.pixels[i]) - b.cpu.lut.pixels[i]);
    (i < 4 ? corner : worst) = std::max(i < 4 ? corner : worst, d);
  }
  EXPECT_LE(worst, 2e-4);
  EXPECT_LE(corner, 2e-3);
  std::printf("lut: max absolute %.3g (gate 2e-4), at (0, 0) %.3g (gate 2e-3)\n", worst, corner);
  expectNoValidationMessages();
}

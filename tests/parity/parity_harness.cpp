#include "parity/parity_harness.hpp"

#include <fstream>
#include <iostream>
#include <mutex>

#include <gtest/gtest.h>

#include "gpu/gpu_renderer.hpp"
#include "io/image_io.hpp"
#include "ref/cpu_renderer.hpp"
#include "support/test_env.hpp"

namespace moire::test {

namespace {
GpuRenderer* gGpu = nullptr;
size_t gSeenMessages = 0;
}  // namespace

Renderer& gpuRenderer() {
  static std::unique_ptr<GpuRenderer> r = [] {
    GpuOptions o;
    o.validation = true;
    auto g = std::make_unique<GpuRenderer>(o);
    gGpu = g.get();
    return g;
  }();
  return *r;
}

Renderer& cpuRenderer() {
  static std::unique_ptr<Renderer> r = makeCpuRenderer();
  return *r;
}

std::vector<std::string> takeValidationMessages() {
  gpuRenderer();
  const std::vector<std::string> all = gGpu->validationMessages();
  std::vector<std::string> fresh(
      all.begin() + static_cast<std::ptrdiff_t>(std::min(gSeenMessages, all.size())), all.end());
  gSeenMessages = all.size();
  return fresh;
}

void writeTestImage(const ImageF& image, const std::string& file) {
  writeImage(image, testOutputDir(currentTestName()) + "/" + file);
}

ParityResult expectParity(const Scene& scene, const RenderSettings& settings,
                          const ParityGate& gate) {
  ParityResult r;
  r.gpu = gpuRenderer().render(scene, settings);
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
  r.cpu = cpuRenderer().render(scene, settings);
  r.metrics = compareImages(r.gpu, r.cpu, gate.maxAbs, "gpu", "cpu");
  r.worstAbs = r.metrics.maxAbs;
  r.passed = r.metrics.failPercent <= gate.maxFailPercent && r.metrics.maxAbs <= gate.hardMaxAbs;

  const std::string name = currentTestName();
  std::cout << "[parity] " << name << ": max " << r.metrics.maxAbs << " (" << r.metrics.maxAbs * 255
            << "/255), mean " << r.metrics.meanAbs << ", " << r.metrics.failCount << " px ("
            << r.metrics.failPercent << " %) over " << gate.maxAbs << "; gate: " << gate.reason
            << "\n";
  {
    static std::mutex mu;
    std::lock_guard<std::mutex> lock(mu);
    std::ofstream tsv(binaryDir() + "/test-output/parity-summary.tsv", std::ios::app);
    testOutputDir("");  // make sure the folder exists
    tsv << name << "\t" << r.metrics.maxAbs << "\t" << r.metrics.meanAbs << "\t"
        << r.metrics.failPercent << "\t" << gate.maxAbs << "\t" << gate.maxFailPercent << "\n";
  }
  if (!r.passed || std::getenv("MOIRE_TEST_IMAGES")) {
    writeTestImage(r.gpu, "gpu.png");
    writeTestImage(r.cpu, "cpu.png");
    writeTestImage(differenceHeatmap(r.gpu, r.cpu), "heatmap.png");
  }
  EXPECT_TRUE(r.passed) << "parity failed for " << name << " (" << gate.reason << ")\n"
                        << r.metrics.toText() << "images in " << testOutputDir(name);
  return r;
}

EnvelopeResult expectEnvelope(const Scene& scene, const RenderSettings& settings,
                              const EnvelopeGate& gate) {
  EnvelopeResult r;
  r.gpu = gpuRenderer().render(scene, settings);
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
  const ref::EnvelopeLimits lim =
      ref::EnvelopeLimits::of(gpuRenderer().caps(), static_cast<float>(gate.threshold));
  r.report = ref::judgeFilteredImage(scene, settings, r.gpu, lim);
  r.metrics = compareImages(r.gpu, r.report.reference, gate.threshold, "gpu", "cpu");
  const std::string name = currentTestName();
  std::cout << "[envelope] " << name << ": " << r.report.toText() << "; max "
            << r.metrics.maxAbs * 255 << "/255, mean " << r.metrics.meanAbs << "; threshold "
            << gate.threshold * 255 << "/255, subTexelPrecisionBits " << lim.subTexelPrecisionBits
            << ", mipmapPrecisionBits " << lim.mipmapPrecisionBits << "; " << gate.reason << "\n";
  {
    static std::mutex mu;
    std::lock_guard<std::mutex> lock(mu);
    testOutputDir("");
    std::ofstream tsv(binaryDir() + "/test-output/parity-summary.tsv", std::ios::app);
    tsv << name << "\t" << r.metrics.maxAbs << "\t" << r.metrics.meanAbs << "\t"
        << r.metrics.failPercent << "\t" << gate.threshold << "\tenvelope invalid "
        << r.report.invalid << "\n";
  }
  const long long allowed = std::min(r.report.silhouette, gate.maxSilhouette);
  if (r.report.invalid != allowed || std::getenv("MOIRE_TEST_IMAGES")) {
    writeTestImage(r.gpu, "gpu.png");
    writeTestImage(r.report.reference, "cpu.png");
    writeTestImage(differenceHeatmap(r.gpu, r.report.reference), "heatmap.png");
    writeTestImage(r.report.invalidMask(), "invalid.png");
  }
  EXPECT_EQ(r.report.invalid - allowed, 0)
      << "pixels outside the filtering envelope in " << name << " (" << gate.reason
      << "): " << r.report.toText() << "\nimages in " << testOutputDir(name);
  return r;
}

}  // namespace moire::test

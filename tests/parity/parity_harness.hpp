#pragma once
// The parity harness: render one scene on the GPU path and on the CPU reference, compare in
// linear float, and on failure write gpu.png, cpu.png and heatmap.png under
// build/test-output/<test name>/ and print the metrics. Every device this creates runs with the
// validation layer; any validation message fails the test.
#include <string>

#include "core/renderer.hpp"
#include "io/compare.hpp"
#include "ref/envelope.hpp"

namespace moire::test {

// A parity tolerance. `maxAbs` is the per-channel linear difference a pixel may have; at most
// `maxFailPercent` percent of the pixels may exceed it, and none may exceed `hardMaxAbs`.
// `reason` says why the numbers are what they are; it is printed with every result.
struct ParityGate {
  double maxAbs = 0.0;
  double maxFailPercent = 0.0;
  double hardMaxAbs = 1.0;
  const char* reason = "";
};

struct ParityResult {
  ImageF gpu, cpu;
  CompareMetrics metrics;
  double worstAbs = 0.0;  // == metrics.maxAbs
  bool passed = false;
};

// One GPU renderer (validation on) and one CPU renderer shared by every test of the process.
Renderer& gpuRenderer();
Renderer& cpuRenderer();
// Validation messages the GPU renderer reported since the last call (and clears them).
std::vector<std::string> takeValidationMessages();

// Renders on both paths and checks the gate with gtest assertions (EXPECT), writes the images on
// failure, appends a line to build/test-output/parity-summary.tsv, and returns the result.
ParityResult expectParity(const Scene& scene, const RenderSettings& settings,
                          const ParityGate& gate);

// The conformance tests' rule (docs/CONVENTIONS.md "How the conformance tests judge filtering"):
// zero pixels outside the envelope the reference computes from the GPU's
// subTexelPrecisionBits and mipmapPrecisionBits, the quad's derivatives and both nearest-mip
// roundings (ref/envelope.hpp). `threshold` is the colour threshold in linear units on the shaded
// value; `reason` says why.
struct EnvelopeGate {
  double threshold = 0.0;
  const char* reason = "";
  // Invalid pixels allowed on the rim of the reference's coverage (rasterization decides them,
  // not filtering); 0 unless the test says why.
  long long maxSilhouette = 0;
};
struct EnvelopeResult {
  ImageF gpu;
  ref::EnvelopeReport report;
  CompareMetrics metrics;  // GPU vs the reference's ideal image, for the summary
};
// Renders on the GPU and judges the image with ref::judgeFilteredImage (EXPECT zero invalid),
// writes gpu.png, cpu.png, heatmap.png and invalid.png on failure, appends a summary line.
EnvelopeResult expectEnvelope(const Scene& scene, const RenderSettings& settings,
                              const EnvelopeGate& gate);

// Writes an image as PNG under build/test-output/<test name>/<file>.
void writeTestImage(const ImageF& image, const std::string& file);

}  // namespace moire::test

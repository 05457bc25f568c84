// render.aa.method = csaa on the GPU (docs/techniques/msaa-and-sample-patterns.md): the choice of
// mixed-sample extension and the configuration it takes, for devices described by hand (lavapipe
// has neither extension). The expected values come from the extensions' rules as
// core/mixed_samples.hpp cites them.
#include "core/mixed_samples.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/settings.hpp"

namespace moire {
namespace {

AaSettings csaa(int samples, int colorSamples) {
  AaSettings aa;
  aa.method = AaMethod::Csaa;
  aa.samples = samples;
  aa.colorSamples = colorSamples;
  return aa;
}

DeviceCaps device(const char* name, std::vector<int> color, std::vector<int> depth) {
  DeviceCaps c;
  c.name = name;
  c.colorSampleCounts = std::move(color);
  c.depthSampleCounts = std::move(depth);
  return c;
}

TEST(MixedSamples, NoExtensionKeepsTheCpuOnlyMessage) {
  const DeviceCaps lvp = device("llvmpipe", {1, 4}, {1, 4});
  const MixedSamplesPlan p = planMixedSamples(csaa(4, 2), lvp);
  EXPECT_FALSE(p.ok());
  EXPECT_EQ(p.extension, MixedSamplesExtension::None);
  EXPECT_EQ(p.whyNot,
            "llvmpipe offers neither VK_AMD_mixed_attachment_samples nor "
            "VK_NV_framebuffer_mixed_samples");
  RenderSettings s;
  s.aa = csaa(4, 2);
  try {
    validateAgainstDevice(s, lvp, "scene.json");
    ADD_FAILURE() << "csaa accepted on a device without mixed samples";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "render.aa.method");
    EXPECT_NE(std::string(e.what()).find("csaa runs on the CPU reference only (--backend cpu): "
                                         "llvmpipe offers neither"),
              std::string::npos)
        << e.what();
  }
}

TEST(MixedSamples, AmdRasterizesAtTheDepthCount) {
  // An EQAA-class device: colour 1/2/4/8, depth up to 16.
  DeviceCaps amd = device("amd", {1, 2, 4, 8}, {1, 2, 4, 8, 16});
  amd.mixedSamples = amd.mixedSamplesAmd = true;
  const MixedSamplesPlan p = planMixedSamples(csaa(16, 4), amd);
  ASSERT_TRUE(p.ok()) << p.whyNot;
  EXPECT_EQ(p.extension, MixedSamplesExtension::Amd);
  // VUID-VkGraphicsPipelineCreateInfo-subpass-01505: rasterizationSamples = the largest
  // attachment count (the depth's).
  EXPECT_EQ(p.rasterizationSamples, 16);
  EXPECT_EQ(p.depthSamples, 16);
  EXPECT_EQ(p.colorSamples, 4);
  EXPECT_FALSE(p.coverageModulationOff);  // NV-only state
  EXPECT_FALSE(p.coverageReductionMerge);
  RenderSettings s;
  s.aa = csaa(16, 4);
  // 16 is not a colour count of this device, and still accepted: only the depth has 16 samples.
  EXPECT_NO_THROW(validateAgainstDevice(s, amd, "scene.json"));
}

TEST(MixedSamples, NvTurnsModulationOffAndChecksTheReductionCombinations) {
  DeviceCaps nv = device("nv", {1, 2, 4, 8}, {1, 2, 4, 8, 16});
  nv.mixedSamples = nv.mixedSamplesNv = true;
  MixedSamplesPlan p = planMixedSamples(csaa(8, 2), nv);
  ASSERT_TRUE(p.ok()) << p.whyNot;
  EXPECT_EQ(p.extension, MixedSamplesExtension::Nv);
  EXPECT_EQ(p.rasterizationSamples, 8);
  EXPECT_EQ(p.depthSamples, 8);  // -01411: depth test needs depth samples = rasterization
  EXPECT_EQ(p.colorSamples, 2);  // -01412: colour <= rasterization
  EXPECT_TRUE(p.coverageModulationOff);
  EXPECT_FALSE(p.coverageReductionMerge);  // without VK_NV_coverage_reduction_mode: default

  // With VK_NV_coverage_reduction_mode the combination must be listed for MERGE.
  nv.coverageReductionNv = true;
  nv.coverageMergeCombinations = {{8, 2, 8}, {16, 4, 16}};
  p = planMixedSamples(csaa(8, 2), nv);
  ASSERT_TRUE(p.ok()) << p.whyNot;
  EXPECT_TRUE(p.coverageReductionMerge);
  p = planMixedSamples(csaa(8, 4), nv);
  EXPECT_FALSE(p.ok());
  EXPECT_NE(p.whyNot.find("lists no MERGE coverage reduction for 8 rasterization / 4 colour"),
            std::string::npos)
      << p.whyNot;
  RenderSettings s;
  s.aa = csaa(8, 4);
  EXPECT_THROW(validateAgainstDevice(s, nv, "scene.json"), InputError);
}

TEST(MixedSamples, CountsPatternsAndAlphaToCoverageTheDeviceCannotDo) {
  DeviceCaps amd = device("amd", {1, 2, 4}, {1, 2, 4, 8});
  amd.mixedSamples = amd.mixedSamplesAmd = true;
  MixedSamplesPlan p = planMixedSamples(csaa(16, 4), amd);
  EXPECT_FALSE(p.ok());
  EXPECT_NE(p.whyNot.find("no 16-sample depth attachments (framebufferDepthSampleCounts: 1, 2, "
                          "4, 8)"),
            std::string::npos)
      << p.whyNot;
  amd.colorSampleCounts = {1, 4};
  p = planMixedSamples(csaa(8, 2), amd);
  EXPECT_NE(p.whyNot.find("no 2-sample colour attachments"), std::string::npos) << p.whyNot;
  amd.colorSampleCounts = {1, 2, 4};
  AaSettings rg = csaa(8, 2);
  rg.pattern = SamplePattern::Rgss;
  EXPECT_NE(planMixedSamples(rg, amd).whyNot.find("render.aa.pattern must be standard"),
            std::string::npos);
  AaSettings emu = csaa(8, 2);
  emu.sampleLocations = SampleLocationsMode::Emulated;  // one pass per sample: no csaa there
  EXPECT_FALSE(planMixedSamples(emu, amd).ok());
  AaSettings a2c = csaa(8, 2);
  a2c.alphaToCoverage = true;
  EXPECT_FALSE(planMixedSamples(a2c, amd).ok());
  EXPECT_TRUE(planMixedSamples(csaa(8, 1), amd).ok()) << "one colour sample: no resolve needed";
}

}  // namespace
}  // namespace moire

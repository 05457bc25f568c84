// render.aa in the scene file (docs/techniques/msaa-and-sample-patterns.md): defaults keep plain
// MSAA, each field parses, bad values name their field.
#include <gtest/gtest.h>

#include "core/caps.hpp"
#include "expect_input_error.hpp"
#include "io/scene_file.hpp"

namespace moire {
namespace {

SceneFile parse(const std::string& aa) {
  return parseSceneFile(R"({"gltf": "m.gltf", "render": {"aa": )" + aa + "}}", "s.json", {});
}

TEST(IoAaSettings, DefaultsArePlainMsaa) {
  const AaSettings aa = parse("{}").settings.aa;
  EXPECT_EQ(aa.method, AaMethod::Msaa);
  EXPECT_EQ(aa.samples, 1);
  EXPECT_FALSE(aa.sampleShading);
  EXPECT_FALSE(aa.centroid);
  EXPECT_EQ(aa.pattern, SamplePattern::Standard);
  EXPECT_EQ(aa.sampleLocations, SampleLocationsMode::Auto);
  EXPECT_EQ(aa.rasterSamples(), 1);
}

TEST(IoAaSettings, FieldsParse) {
  const AaSettings aa =
      parse(R"({"method": "fsaa", "fsaa_factor": 3, "samples": 4, "sample_shading": true,
                "min_sample_shading": 0.5, "centroid": true, "sample_locations": "emulated",
                "pattern": "custom", "positions": [[0.1, 0.2], [0.3, 0.4], [0.5, 0.6], [0.7, 0.8]],
                "seed": 9})")
          .settings.aa;
  EXPECT_EQ(aa.method, AaMethod::Fsaa);
  EXPECT_EQ(aa.fsaaFactor, 3);
  EXPECT_TRUE(aa.sampleShading);
  EXPECT_FLOAT_EQ(aa.minSampleShading, 0.5f);
  EXPECT_TRUE(aa.centroid);
  EXPECT_EQ(aa.sampleLocations, SampleLocationsMode::Emulated);
  ASSERT_EQ(aa.positions.size(), 4u);
  EXPECT_FLOAT_EQ(aa.positions[3].y, 0.8f);
  EXPECT_EQ(aa.seed, 9u);
  EXPECT_EQ(parse(R"({"method": "none", "samples": 4})").settings.aa.rasterSamples(), 1);
}

TEST(IoAaSettings, BadValuesNameTheField) {
  EXPECT_INPUT_ERROR(parse(R"({"fsaa_factor": 1})"), "render.aa.fsaa_factor", "out of range");
  EXPECT_INPUT_ERROR(parse(R"({"method": "ssaa"})"), "render.aa.method", "not allowed");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "queens8", "samples": 4})"), "render.aa.pattern",
                     "queens8 has 8 samples");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "ordered_grid", "samples": 8})"), "render.aa.pattern",
                     "square sample count");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "custom", "samples": 2})"), "render.aa.positions",
                     "needs render.aa.positions");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "custom", "samples": 2, "positions": [[0.5, 0.5]]})"),
                     "render.aa.positions", "1 positions for 2 samples");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "custom", "samples": 1, "positions": [[1.0, 0.5]]})"),
                     "render.aa.positions", "out of range");
  EXPECT_INPUT_ERROR(parse(R"({"positions": [[0.5]]})"), "render.aa.positions", "[x, y] pairs");
  EXPECT_INPUT_ERROR(parse(R"({"positions": [[0.5, 0.5]]})"), "render.aa.positions",
                     "only with render.aa.pattern custom");
}

TEST(IoAaSettings, DeviceChecks) {
  DeviceCaps lvp;
  lvp.name = "llvmpipe";
  lvp.colorSampleCounts = lvp.depthSampleCounts = {1, 4};
  RenderSettings s;
  s.aa.samples = 8;
  EXPECT_INPUT_ERROR(validateAgainstDevice(s, lvp, "f.json"), "render.aa.samples", "1, 4");
  s.aa.sampleLocations = SampleLocationsMode::Emulated;  // one pass per sample: any count
  EXPECT_NO_THROW(validateAgainstDevice(s, lvp, "f.json"));
  EXPECT_EQ(locationsPath(s.aa, lvp, ""), LocationsPath::Emulated);
  s.aa.sampleLocations = SampleLocationsMode::Extension;
  EXPECT_INPUT_ERROR(validateAgainstDevice(s, lvp, "f.json"), "render.aa.sample_locations",
                     "VK_EXT_sample_locations");
  s.aa.sampleLocations = SampleLocationsMode::Auto;
  s.aa.samples = 4;
  s.aa.pattern = SamplePattern::Rgss;
  EXPECT_EQ(locationsPath(s.aa, lvp, ""), LocationsPath::Emulated);
  lvp.sampleLocations = true;  // with limits that take RGSS 4 exactly
  lvp.sampleLocationLimits.sampleCounts = {4};
  lvp.sampleLocationLimits.rangeMax = 1.0f;
  lvp.sampleLocationLimits.subPixelBits = 8;
  EXPECT_EQ(locationsPath(s.aa, lvp, ""), LocationsPath::Extension);
  s.aa.pattern = SamplePattern::Standard;
  EXPECT_EQ(locationsPath(s.aa, lvp, ""), LocationsPath::Hardware);
}

// Where VK_EXT_sample_locations can take a pattern exactly (core/settings extensionLimitation),
// on a made-up device with the limits of a typical desktop driver: counts 1-16, a 1/16 px grid,
// coordinates in [0, 0.9375].
TEST(IoAaSettings, ExtensionLimitsDecideThePath) {
  DeviceCaps gpu;
  gpu.name = "desktop";
  gpu.colorSampleCounts = gpu.depthSampleCounts = {1, 2, 4, 8, 16};
  gpu.sampleLocations = true;
  gpu.sampleLocationLimits.sampleCounts = {2, 4, 8};
  gpu.sampleLocationLimits.maxGridWidth = gpu.sampleLocationLimits.maxGridHeight = 1;
  gpu.sampleLocationLimits.rangeMin = 0.0f;
  gpu.sampleLocationLimits.rangeMax = 0.9375f;
  gpu.sampleLocationLimits.subPixelBits = 4;
  RenderSettings s;
  s.aa.samples = 4;
  s.aa.pattern = SamplePattern::OrderedGrid;  // (1/4, 3/4) grid: on the 1/16 grid
  EXPECT_EQ(extensionLimitation(s.aa, gpu), "");
  EXPECT_EQ(locationsPath(s.aa, gpu, ""), LocationsPath::Extension);
  // 16 samples: not in sampleLocationSampleCounts, so auto emulates and extension says why.
  s.aa.samples = 16;
  EXPECT_EQ(locationsPath(s.aa, gpu, ""), LocationsPath::Emulated);
  s.aa.sampleLocations = SampleLocationsMode::Extension;
  EXPECT_INPUT_ERROR(locationsPath(s.aa, gpu, "f.json"), "render.aa.sample_locations",
                     "sampleLocationSampleCounts (2, 4, 8)");
  // A position off the 1/16 grid (1/256 snapping keeps 0.5 + 1/256).
  s.aa.samples = 2;
  s.aa.pattern = SamplePattern::Custom;
  s.aa.positions = {{0.25f, 0.25f}, {0.5f + 1.0f / 256.0f, 0.75f}};
  EXPECT_INPUT_ERROR(locationsPath(s.aa, gpu, "f.json"), "render.aa.sample_locations",
                     "sampleLocationSubPixelBits = 4");
  s.aa.sampleLocations = SampleLocationsMode::Auto;
  EXPECT_EQ(locationsPath(s.aa, gpu, ""), LocationsPath::Emulated);
  // Outside sampleLocationCoordinateRange.
  s.aa.positions = {{0.25f, 0.25f}, {0.96875f, 0.75f}};
  EXPECT_NE(extensionLimitation(s.aa, gpu).find("sampleLocationCoordinateRange"),
            std::string::npos);
  s.aa.positions = {{0.25f, 0.25f}, {0.9375f, 0.75f}};
  EXPECT_EQ(locationsPath(s.aa, gpu, ""), LocationsPath::Extension);
}

}  // namespace
}  // namespace moire

// Device creation and capabilities on lavapipe (values from docs/CONVENTIONS.md and
// vulkaninfo on Mesa 22.3.6), device selection errors, and the no-device message.
#include <cstdlib>

#include "core/error.hpp"
#include "gpu_test_util.hpp"

namespace moire::gputest {
namespace {

const DeviceCaps* findLavapipe(const std::vector<DeviceCaps>& devices) {
  for (const DeviceCaps& d : devices)
    if (d.name.find("llvmpipe") != std::string::npos) return &d;
  return nullptr;
}

TEST(GpuDevice, EnumerateReportsLavapipe) {
  const std::vector<DeviceCaps> devices = enumerateDevices();
  ASSERT_FALSE(devices.empty());
  const DeviceCaps* lvp = findLavapipe(devices);
  ASSERT_NE(lvp, nullptr) << "lavapipe (mesa-vulkan-drivers) is not installed";
  EXPECT_EQ(lvp->deviceType, "cpu");
  EXPECT_NE(lvp->driver.find("llvmpipe"), std::string::npos) << lvp->driver;
  EXPECT_NE(lvp->driver.find("Mesa"), std::string::npos) << lvp->driver;
  EXPECT_EQ(lvp->apiVersion.rfind("1.3.", 0), 0u) << lvp->apiVersion;
  EXPECT_EQ(lvp->colorSampleCounts, (std::vector<int>{1, 4}));
  EXPECT_EQ(lvp->depthSampleCounts, (std::vector<int>{1, 4}));
  EXPECT_EQ(lvp->supportedSampleCounts(), (std::vector<int>{1, 4}));
  EXPECT_FALSE(lvp->sampleLocations);
  EXPECT_TRUE(lvp->samplerAnisotropy);
  EXPECT_FLOAT_EQ(lvp->maxSamplerAnisotropy, 16.0f);
  EXPECT_EQ(lvp->subPixelPrecisionBits, 8);
  EXPECT_EQ(lvp->subTexelPrecisionBits, 8);
  EXPECT_EQ(lvp->mipmapPrecisionBits, 4);
  EXPECT_GE(lvp->maxImageDimension2D, 4096u);
}

TEST(GpuDevice, RendererPicksLavapipeWithValidation) {
  GpuOptions o;
  o.validation = true;
  GpuRenderer r(o);
  EXPECT_EQ(r.name(), "gpu");
  EXPECT_TRUE(r.validationEnabled());
  EXPECT_NE(r.caps().name.find("llvmpipe"), std::string::npos) << r.caps().name;
  EXPECT_EQ(r.caps().colorSampleCounts, (std::vector<int>{1, 4}));
  EXPECT_TRUE(r.validationMessages().empty());
}

TEST(GpuDevice, ValidationComesFromTheEnvironmentToo) {
  // ctest runs this binary with MOIRE_VALIDATION=1 (tests/CMakeLists.txt).
  const char* env = std::getenv("MOIRE_VALIDATION");
  if (!env || std::string(env) != "1") GTEST_SKIP() << "MOIRE_VALIDATION=1 not set";
  GpuRenderer r;  // options.validation left false
  EXPECT_TRUE(r.validationEnabled());
  EXPECT_TRUE(r.validationMessages().empty());
}

TEST(GpuDevice, OutOfRangeIndexIsAnInputErrorListingDevices) {
  GpuOptions o;
  o.deviceIndex = 99;
  try {
    GpuRenderer r(o);
    FAIL() << "no error for device 99";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--device");
    const std::string m = e.what();
    EXPECT_NE(m.find("99"), std::string::npos) << m;
    EXPECT_NE(m.find("llvmpipe"), std::string::npos) << m;
    EXPECT_NE(m.find("0: "), std::string::npos) << m;
  }
}

TEST(GpuDevice, MoireDeviceEnvironmentVariable) {
  ::setenv("MOIRE_DEVICE", "42", 1);
  EXPECT_THROW(GpuRenderer r, InputError);
  ::setenv("MOIRE_DEVICE", "zero", 1);
  EXPECT_THROW(GpuRenderer r, InputError);
  ::unsetenv("MOIRE_DEVICE");
}

// Runs in a re-executed child (death-test "threadsafe" style), so the driver variables never
// reach this process's loader.
TEST(GpuDevice, NoDriverGivesTheInstallHint) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  auto child = [] {
    ::setenv("VK_DRIVER_FILES", "/nonexistent/moire-no-such-icd.json", 1);
    ::setenv("VK_ICD_FILENAMES", "/nonexistent/moire-no-such-icd.json", 1);
    int code = 1;
    try {
      enumerateDevices();
    } catch (const DeviceError& e) {
      std::fprintf(stderr, "enumerate: %s\n", e.what());
      code = 3;
    }
    try {
      GpuOptions o;
      o.validation = true;
      GpuRenderer r(o);
      code = 1;
    } catch (const DeviceError& e) {
      std::fprintf(stderr, "renderer: %s\n", e.what());
    }
    std::fflush(stderr);
    std::_Exit(code);
  };
  EXPECT_EXIT(child(), ::testing::ExitedWithCode(3),
              "enumerate: no Vulkan device found; on Debian install mesa-vulkan-drivers "
              "\\(lavapipe\\) and libvulkan1");
  EXPECT_EXIT(child(), ::testing::ExitedWithCode(3),
              "renderer: no Vulkan device found; on Debian install mesa-vulkan-drivers");
}

}  // namespace
}  // namespace moire::gputest

// What `moire bench` relies on in src/gpu (docs/PERFORMANCE.md): the persisted VkPipelineCache (its
// header checked against VkPipelineCacheHeaderVersionOne, corrupt or foreign files ignored and
// replaced), pass timestamps, and the device-memory accounting of the resources layer.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "gpu/shader_compiler.hpp"
#include "gpu/vk_context.hpp"
#include "gpu_test_util.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace moire::gputest {
namespace {

fs::path freshDir() {
  const fs::path d = fs::path(test::testOutputDir(test::currentTestName()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<uint8_t> readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A header as the spec lays it out (VkPipelineCacheHeaderVersionOne), built here by hand.
std::vector<uint8_t> header(uint32_t size, uint32_t version, uint32_t vendor, uint32_t device,
                            uint8_t uuidByte) {
  std::vector<uint8_t> h(32 + 8, 0xAB);  // 8 bytes of "payload" after the header
  std::memcpy(h.data(), &size, 4);
  std::memcpy(h.data() + 4, &version, 4);
  std::memcpy(h.data() + 8, &vendor, 4);
  std::memcpy(h.data() + 12, &device, 4);
  std::memset(h.data() + 16, uuidByte, VK_UUID_SIZE);
  return h;
}

TEST(PipelineCacheHeader, AcceptsOnlyThisDevicesVersionOneHeader) {
  VkPhysicalDeviceProperties p{};
  p.vendorID = 0x10005;
  p.deviceID = 42;
  std::memset(p.pipelineCacheUUID, 7, VK_UUID_SIZE);
  EXPECT_TRUE(gpu::validPipelineCacheHeader(header(32, 1, 0x10005, 42, 7), p));
  EXPECT_FALSE(gpu::validPipelineCacheHeader(header(32, 1, 0x1002, 42, 7), p)) << "vendor";
  EXPECT_FALSE(gpu::validPipelineCacheHeader(header(32, 1, 0x10005, 43, 7), p)) << "device";
  EXPECT_FALSE(gpu::validPipelineCacheHeader(header(32, 1, 0x10005, 42, 8), p)) << "uuid";
  EXPECT_FALSE(gpu::validPipelineCacheHeader(header(32, 2, 0x10005, 42, 7), p)) << "version";
  EXPECT_FALSE(gpu::validPipelineCacheHeader(header(16, 1, 0x10005, 42, 7), p)) << "size < 32";
  EXPECT_FALSE(gpu::validPipelineCacheHeader(header(4096, 1, 0x10005, 42, 7), p))
      << "headerSize beyond the file";
  std::vector<uint8_t> truncated = header(32, 1, 0x10005, 42, 7);
  truncated.resize(31);
  EXPECT_FALSE(gpu::validPipelineCacheHeader(truncated, p)) << "truncated";
  EXPECT_FALSE(gpu::validPipelineCacheHeader({}, p)) << "empty";
}

TEST(PipelineCache, PersistedBesideTheSpirvCacheAndRobustToBadFiles) {
  const fs::path d = freshDir();
  GpuOptions o;
  o.validation = true;
  o.cacheDir = (d / "spirv").string();
  const fs::path file = gpu::pipelineCachePath(o.cacheDir);
  EXPECT_EQ(file, d / "spirv" / "pipeline_cache.bin");

  Scene s = orthoScene();
  addPrimitive(s, quad(8, 8, 40, 30, 0, -1));
  const auto renderOnce = [&](bool expectLoaded) {
    GpuRenderer r(o);
    EXPECT_EQ(r.pipelineCacheLoaded(), expectLoaded);
    const ImageF img = r.render(s, settings());
    EXPECT_PIXEL(img, 20, 20, glm::vec4(1.0f), 0.0f);  // the default material is white
    EXPECT_TRUE(r.validationMessages().empty())
        << (r.validationMessages().empty() ? "" : r.validationMessages().front());
  };

  renderOnce(false);  // no file yet
  ASSERT_TRUE(fs::exists(file));
  const std::vector<uint8_t> good = readFile(file);
  ASSERT_GE(good.size(), 32u);
  renderOnce(true);  // the file written by the first run

  // Garbage, a truncated header, and another device's header: ignored, then replaced by a good
  // one on exit (no temp files left).
  const std::vector<std::vector<uint8_t>> bad = {
      std::vector<uint8_t>(100, 0x5A), std::vector<uint8_t>(good.begin(), good.begin() + 20),
      header(32, 1, 0xDEAD, 0xBEEF, 1)};
  for (const std::vector<uint8_t>& b : bad) {
    std::ofstream(file, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    renderOnce(false);
    const std::vector<uint8_t> now = readFile(file);
    ASSERT_GE(now.size(), 32u);
    EXPECT_TRUE(std::equal(now.begin(), now.begin() + 32, good.begin())) << "header rewritten";
  }
  for (const auto& e : fs::directory_iterator(d / "spirv"))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

class GpuBenchSupport : public GpuFixture {};

TEST_F(GpuBenchSupport, PassTimestampsOnlyWhileProfiling) {
  Scene s = orthoScene();
  addPrimitive(s, quad(8, 8, 40, 30, 0, -1));
  render(s, settings(4));
  EXPECT_TRUE(renderer_->takePassTimes().empty()) << "profiling is off by default";
  if (!renderer_->timestampsSupported()) GTEST_SKIP() << "queue has no timestamps";
  EXPECT_GT(renderer_->timestampPeriodNs(), 0.0);
  renderer_->setProfiling(true);
  render(s, settings(4));
  std::map<std::string, double> t;
  for (const GpuPassTime& p : renderer_->takePassTimes()) t[p.pass] = p.ms;
  for (const char* pass : {"submission", "geometry", "resolve", "readback"}) {
    ASSERT_TRUE(t.count(pass)) << pass;
    EXPECT_GE(t[pass], 0.0) << pass;
  }
  // The passes lie inside the submission (sums of non-overlapping spans within it).
  EXPECT_LE(t["geometry"] + t["resolve"] + t["readback"], t["submission"] * 1.0001 + 1e-6);
  EXPECT_TRUE(renderer_->takePassTimes().empty()) << "take empties the list";
  renderer_->setProfiling(false);
}

TEST_F(GpuBenchSupport, DeviceMemoryIsCountedAndFreed) {
  const GpuMemoryStats before = gpuMemoryStats();
  Scene s = orthoScene();
  addPrimitive(s, quad(8, 8, 40, 30, 0, -1));
  RenderSettings r = settings(4);
  r.width = 256;
  r.height = 128;
  resetGpuMemoryPeak();
  render(s, r);
  const GpuMemoryStats after = gpuMemoryStats();
  // At least the kept render targets: 4-sample RGBA32F colour, its 1-sample resolve, 4-sample
  // D32 depth and the RGBA32F readback buffer, from the sizes alone (alignment only adds).
  const uint64_t targets = uint64_t{256} * 128 * (16 * 4 + 16 + 4 * 4 + 16);
  EXPECT_GE(after.peakBytes, targets);
  EXPECT_GE(after.currentBytes, before.currentBytes);
  {
    GpuRenderer other{GpuOptions{}};
    EXPECT_GT(gpuMemoryStats().allocations, after.allocations) << "white texture, ...";
  }
  EXPECT_EQ(gpuMemoryStats().allocations, after.allocations) << "freed with its renderer";
  EXPECT_EQ(gpuMemoryStats().currentBytes, after.currentBytes);
}

}  // namespace
}  // namespace moire::gputest

// What `moire bench` relies on in src/gpu (issue 9): the persisted VkPipelineCache (its header
// checked against VkPipelineCacheHeaderVersionOne, corrupt or foreign files ignored and
// replaced), pass timestamps, the device-memory accounting of the resources layer, and the
// mip-chain disk cache of start-up.
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <vector>

#include "gpu/mip_disk_cache.hpp"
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

// The mip-chain disk cache (src/gpu/mip_disk_cache): a blit chain is stored after its first
// render and uploaded from the file by the next renderer; the stored levels are what is sampled
// (a doctored level shows in the picture); a corrupt, cut, foreign or other image's file is
// refused, the chain blitted again and the file rewritten; $MOIRE_CACHE=0 turns it off.

// 16 x 16, a different grey in each 4 x 4 block: level 2 (4 x 4) is the blocks' greys.
Image blocks() {
  Image img;
  img.name = "blocks";
  img.width = img.height = 16;
  img.data.resize(16 * 16 * 4);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const auto v = static_cast<uint8_t>(20 + 14 * ((y / 4) * 4 + x / 4));
      uint8_t* p = &img.data[static_cast<size_t>(y * 16 + x) * 4];
      p[0] = p[1] = p[2] = v;
      p[3] = 255;
    }
  return img;
}

// The quad samples level 2 only (minLod = maxLod = 2), nearest.
Scene levelTwoScene(const Image& img) {
  SamplerDesc d;
  d.magFilter = d.minFilter = Filter::Nearest;
  d.mipmapMode = MipmapMode::Nearest;
  d.minLod = d.maxLod = 2.0f;
  Scene s = texturedOrthoScene(img, d, false);
  addPrimitive(s, quad(16, 8, 32, 24, 0.0f, 0, false, {0, 0, 1}, {1, 1}));
  return s;
}

std::string onlyFile(const fs::path& dir) {
  std::string found;
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    found = e.path().string();
    ++n;
  }
  return n == 1 ? found : "";
}

ImageF renderOnce(const GpuOptions& o, const Scene& s) {
  GpuRenderer r(o);
  ImageF img = r.render(s, settings());
  const auto msgs = r.validationMessages();
  EXPECT_TRUE(msgs.empty()) << (msgs.empty() ? "" : msgs.front());
  return img;
}

TEST(GpuMipCache, StoredChainIsUsedAndBadFilesAreRewritten) {
  const fs::path d = freshDir();
  GpuOptions o;
  o.validation = true;
  o.cacheDir = (d / "cache").string();
  const Image img = blocks();
  const Scene scene = levelTwoScene(img);
  gpu::MipCacheStats s0 = gpu::mipCacheStats();
  const ImageF first = renderOnce(o, scene);
  EXPECT_EQ(gpu::mipCacheStats().writes, s0.writes + 1);
  const std::string file = onlyFile(fs::path(o.cacheDir) / "mips");
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(fs::file_size(file), 72u + gpu::mipChainBytes(16, 16));

  // A second renderer (a new process, as far as the device goes) reads the chain: same image.
  s0 = gpu::mipCacheStats();
  EXPECT_EQ(maxAbsDiff(renderOnce(o, scene), first), 0.0f);
  EXPECT_EQ(gpu::mipCacheStats().hits, s0.hits + 1);
  EXPECT_EQ(gpu::mipCacheStats().writes, s0.writes);

  // What is sampled is the file's level 2: a valid file whose level 2 is white shows white.
  const std::optional<gpu::MipCacheDevice> dev = gpu::mipChainFileDevice(file);
  ASSERT_TRUE(dev.has_value());
  std::vector<uint8_t> chain;
  ASSERT_TRUE(gpu::readMipChainFile(file, *dev, img, false, &chain));
  const size_t level2 = (16 * 16 + 8 * 8) * 4;
  std::fill(chain.begin() + level2, chain.begin() + level2 + 4 * 4 * 4, uint8_t{255});
  gpu::writeMipChainFile(file, *dev, 16, 16, false, chain.data());
  EXPECT_PIXEL(renderOnce(o, scene), 20, 12, glm::vec4(1, 1, 1, 1), 0.0f);
  EXPECT_LT(first.at(20, 12).x, 0.9f) << "the blit chain's level 2 is grey there";

  // A flipped byte (checksum), a cut file, another device's file: refused, blitted, rewritten.
  const auto rewrite = [&](const std::vector<uint8_t>& bytes) {
    std::ofstream(file, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
  };
  gpu::writeMipChainFile(file, *dev, 16, 16, false, chain.data());
  std::vector<uint8_t> bytes = readFile(file);
  bytes[100] ^= 1;
  std::vector<uint8_t> cut(bytes.begin(), bytes.end() - 9);
  gpu::MipCacheDevice other = *dev;
  ++other.driverVersion;
  for (int k = 0; k < 3; ++k) {
    if (k == 0) rewrite(bytes);
    if (k == 1) rewrite(cut);
    if (k == 2) gpu::writeMipChainFile(file, other, 16, 16, false, chain.data());
    s0 = gpu::mipCacheStats();
    EXPECT_EQ(maxAbsDiff(renderOnce(o, scene), first), 0.0f) << "case " << k;
    EXPECT_EQ(gpu::mipCacheStats().rejected, s0.rejected + 1) << "case " << k;
    EXPECT_EQ(gpu::mipCacheStats().writes, s0.writes + 1) << "case " << k;
    std::vector<uint8_t> again;
    EXPECT_TRUE(gpu::readMipChainFile(file, *dev, img, false, &again)) << "case " << k;
  }
  // Another image with the same name and size is not served this chain (level 0 is compared).
  Image other16 = img;
  other16.data[0] ^= 1;
  EXPECT_FALSE(gpu::readMipChainFile(file, *dev, other16, false, &chain));
}

TEST(GpuMipCache, CacheOffWritesNothing) {
  const fs::path d = freshDir();
  const char* was = std::getenv("XDG_CACHE_HOME");
  const std::string before = was ? was : "";
  setenv("XDG_CACHE_HOME", d.c_str(), 1);
  setenv("MOIRE_CACHE", "0", 1);
  GpuOptions o;
  o.validation = true;
  EXPECT_EQ(gpu::resolveCacheDir(""), "");
  const gpu::MipCacheStats s0 = gpu::mipCacheStats();
  renderOnce(o, levelTwoScene(blocks()));
  unsetenv("MOIRE_CACHE");
  EXPECT_EQ(gpu::mipCacheStats().writes, s0.writes);
  EXPECT_FALSE(fs::exists(d / "moire"));  // Mesa and the validation layer keep theirs there
  EXPECT_EQ(gpu::resolveCacheDir(""), (d / "moire" / "spirv").string());
  if (was)
    setenv("XDG_CACHE_HOME", before.c_str(), 1);
  else
    unsetenv("XDG_CACHE_HOME");
}

}  // namespace
}  // namespace moire::gputest

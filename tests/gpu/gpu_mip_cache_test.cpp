// The mip-chain disk cache (src/gpu/mip_disk_cache): a blit chain is stored after its first
// render and uploaded from the file by the next renderer; the stored levels are what is sampled
// (a doctored level shows in the picture); a corrupt, cut, foreign or other image's file is
// refused, the chain blitted again and the file rewritten; $MOIRE_CACHE=0 turns it off.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <vector>

#include "gpu/mip_disk_cache.hpp"
#include "gpu/shader_compiler.hpp"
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

std::vector<uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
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
  EXPECT_TRUE(fs::is_empty(d));
  EXPECT_EQ(gpu::resolveCacheDir(""), (d / "moire" / "spirv").string());
  if (was)
    setenv("XDG_CACHE_HOME", before.c_str(), 1);
  else
    unsetenv("XDG_CACHE_HOME");
}

}  // namespace
}  // namespace moire::gputest

#include "app/reliability_cmd.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "gpu/gpu_renderer.hpp"
#include "gpu/memory_stats.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "ref/cpu_renderer.hpp"

namespace moire {
namespace {

struct Flags {
  uint32_t maxImageSize = LoadLimits{}.maxImageSize;
  uint64_t maxBufferBytes = LoadLimits{}.maxBufferBytes;
  uint64_t maxAssetMemory = LoadLimits{}.maxAssetMemory;
  bool allowExternalUris = false;
  double timeout = -1.0;  // < 0: MOIRE_TIMEOUT or the default
} g_flags;

struct SoakOptions {
  std::string input, backend = "gpu", size = "32x32";
  int renders = 1000, warmup = 50, threads = 0;
  double maxRssGrowthMb = 5.0;
  bool json = false;
  CLI::App* cmd = nullptr;
} g_soak;

// FNV-1a over the float bits: equal hashes for byte-identical images (and, in practice, only
// for those).
uint64_t imageHash(const ImageF& img) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  mix(&img.width, sizeof img.width);
  mix(&img.height, sizeof img.height);
  mix(img.pixels.data(), img.pixels.size() * sizeof(float));
  return h;
}

}  // namespace

void addReliabilityFlags(CLI::App& app) {
  // fallthrough: `moire render x.gltf -o y.png --timeout 5` works as well as before `render`.
  app.fallthrough();
  for (CLI::App* sub : app.get_subcommands({})) sub->fallthrough();
  app.add_option("--max-image-size", g_flags.maxImageSize,
                 "Largest width or height of any image read or rendered (default 16384)")
      ->check(CLI::Range(uint32_t{1}, UINT32_MAX).description(""));
  app.add_option("--max-buffer-bytes", g_flags.maxBufferBytes,
                 "Largest glTF buffer, in bytes (default 1 GiB)")
      ->check(CLI::Range(uint64_t{1}, UINT64_MAX).description(""));
  app.add_option("--max-asset-memory", g_flags.maxAssetMemory,
                 "Most memory one glTF may bring in: buffers, decoded images, vertex data "
                 "(bytes, default 4 GiB)")
      ->check(CLI::Range(uint64_t{1}, UINT64_MAX).description(""));
  app.add_flag("--allow-external-uris", g_flags.allowExternalUris,
               "Let a glTF's relative URIs lead outside its own folder (refused by default)");
  app.add_option("--timeout", g_flags.timeout,
                 "Seconds a GPU submission may take before the command fails (default 60, "
                 "0: no limit; also MOIRE_TIMEOUT)")
      ->check(CLI::NonNegativeNumber);
}

namespace {
void printFaultPoints() {
  const gpu::VkCallCounts c = gpu::vkCallCounts();
  std::fprintf(stderr, "moire: fault points: %llu checked calls, %llu fence waits\n",
               static_cast<unsigned long long>(c.checked),
               static_cast<unsigned long long>(c.fenceWaits));
}
}  // namespace

void applyReliabilityFlags() {
  // MOIRE_FAULT=count: report at exit how many injection points the command passed, so a test
  // can sweep a fault over every one of them (tests/reliability/run_faults.py).
  if (const char* f = std::getenv("MOIRE_FAULT"); f && std::string(f) == "count")
    std::atexit(printFaultPoints);
  LoadLimits& l = loadLimits();
  l.maxImageSize = g_flags.maxImageSize;
  l.maxBufferBytes = g_flags.maxBufferBytes;
  l.maxAssetMemory = g_flags.maxAssetMemory;
  l.allowExternalUris = g_flags.allowExternalUris;
  if (g_flags.timeout >= 0.0) gpu::setFenceTimeoutSeconds(g_flags.timeout);
}

CLI::App* addSoakCommand(CLI::App& app) {
  auto* s = app.add_subcommand("soak", "Render one scene many times in one process");
  s->group("");  // hidden: a test tool, not a user command
  s->add_option("input", g_soak.input, "Scene file or glTF")->required();
  s->add_option("--renders", g_soak.renders, "Renders after the warm-up (default 1000)")
      ->check(CLI::PositiveNumber);
  s->add_option("--warmup", g_soak.warmup,
                "Renders before the first measurement (caches, allocator pools; default 50)")
      ->check(CLI::NonNegativeNumber);
  s->add_option("--backend", g_soak.backend, "gpu or cpu")->check(CLI::IsMember({"gpu", "cpu"}));
  s->add_option("--size", g_soak.size, "WIDTHxHEIGHT (default 32x32)");
  s->add_option("--threads", g_soak.threads, "CPU reference threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  s->add_option("--max-rss-growth-mb", g_soak.maxRssGrowthMb,
                "Fail (exit 1) when resident memory grows by more (default 5)");
  s->add_flag("--json", g_soak.json, "Print the result as JSON");
  g_soak.cmd = s;
  return s;
}

int runSoakCommand() {
  if (!g_soak.cmd || !*g_soak.cmd) return -1;
  const std::string& size = g_soak.size;
  const auto x = size.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= size.size() ||
      size.find_first_not_of("0123456789x") != std::string::npos)
    throw InputError("", "--size", "'" + size + "' is not WIDTHxHEIGHT");
  const SceneFile sf = loadSceneOrGltf(
      g_soak.input, {"image.width=" + size.substr(0, x), "image.height=" + size.substr(x + 1)});
  const Scene scene = loadSceneGltf(sf);
  std::unique_ptr<Renderer> r;
  if (g_soak.backend == "cpu")
    r = makeCpuRenderer(CpuOptions{g_soak.threads});
  else
    r = std::make_unique<GpuRenderer>(GpuOptions{});

  uint64_t firstHash = 0;
  int differing = 0;
  auto once = [&](int i) {
    const ImageF img = r->render(scene, sf.settings);
    const uint64_t h = imageHash(img);
    if (i == 0) firstHash = h;
    if (h != firstHash) ++differing;
  };
  int i = 0;
  for (; i < g_soak.warmup; ++i) once(i);
  const uint64_t rss0 = gpu::residentBytes();
  const gpu::DeviceMemoryUse dev0 = gpu::liveDeviceMemory();
  uint64_t rssPeak = rss0;
  for (int k = 0; k < g_soak.renders; ++k, ++i) {
    once(i);
    rssPeak = std::max(rssPeak, gpu::residentBytes());
  }
  const uint64_t rss1 = gpu::residentBytes();
  const gpu::DeviceMemoryUse dev1 = gpu::liveDeviceMemory();
  const double growthMb = (static_cast<double>(rss1) - static_cast<double>(rss0)) / (1 << 20);
  const bool rssOk = growthMb < g_soak.maxRssGrowthMb;
  const bool devOk = dev0.bytes == dev1.bytes && dev0.allocations == dev1.allocations;
  const bool same = differing == 0;
  nlohmann::json j = {{"backend", g_soak.backend},
                      {"renders", g_soak.renders},
                      {"warmup", g_soak.warmup},
                      {"size", size},
                      {"rss_start_bytes", rss0},
                      {"rss_end_bytes", rss1},
                      {"rss_peak_bytes", rssPeak},
                      {"rss_growth_mb", growthMb},
                      {"max_rss_growth_mb", g_soak.maxRssGrowthMb},
                      {"device_memory_start_bytes", dev0.bytes},
                      {"device_memory_end_bytes", dev1.bytes},
                      {"device_allocations_start", dev0.allocations},
                      {"device_allocations_end", dev1.allocations},
                      {"outputs_differing_from_first", differing},
                      {"pass", rssOk && devOk && same}};
  if (g_soak.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "soak " << g_soak.backend << " " << size << ": " << g_soak.renders
              << " renders after " << g_soak.warmup << " warm-up\n"
              << "  resident memory " << rss0 / 1024 << " KiB -> " << rss1 / 1024 << " KiB (growth "
              << growthMb << " MB, limit " << g_soak.maxRssGrowthMb << ")\n"
              << "  device memory   " << dev0.bytes << " -> " << dev1.bytes << " bytes in "
              << dev0.allocations << " -> " << dev1.allocations << " allocations\n"
              << "  outputs differing from the first: " << differing << "\n"
              << (rssOk && devOk && same ? "PASS" : "FAIL") << "\n";
  }
  return rssOk && devOk && same ? 0 : 1;
}

}  // namespace moire

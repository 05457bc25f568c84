#include "app/bench_cmd.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/tessellate.hpp"
#include "gpu/envmap_gpu.hpp"
#include "gpu/gpu_renderer.hpp"
#include "gpu/ibl_gpu.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "ref/cpu_renderer.hpp"
#include "ref/ibl.hpp"

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;

namespace moire {

namespace {

// ---------------------------------------------------------------------------------------------
// The configurations. One line each: a name, what it is, and the scene-file fields (as --set
// would give them) that select it. A configuration the device cannot do (an MSAA count it lacks)
// is reported as skipped with the renderer's own message, so the list can name every count.
// New features add one line here (SMAA: {"smaa", "...", {"render.post.method=smaa"}}).
struct BenchConfig {
  const char* name;
  const char* what;
  std::vector<std::string> set;
  bool inDefault;  // run when no --config is given (the list)
};

// clang-format off
#define MOIRE_TRILINEAR "render.texture.mag_filter=linear", "render.texture.min_filter=linear_mip_linear"
const std::vector<BenchConfig>& benchConfigs() {
  static const std::vector<BenchConfig> configs = {
      {"none_bilinear", "no AA, bilinear (level 0)", {"render.aa.method=none", "render.texture.mag_filter=linear", "render.texture.min_filter=linear"}, true},
      {"none_trilinear", "no AA, trilinear", {"render.aa.method=none", MOIRE_TRILINEAR}, true},
      {"aniso16_hw", "no AA, trilinear + hardware anisotropic 16", {"render.aa.method=none", MOIRE_TRILINEAR, "render.texture.max_anisotropy=16"}, true},
      {"aniso16_shader", "no AA, shader N-probe anisotropic 16", {"render.aa.method=none", "render.texture.filter_impl=shader", "render.texture.filter=anisotropic", "render.texture.max_anisotropy=16"}, true},
      {"aniso16_shader_lod", "no AA, shader N-probe anisotropic 16, probes by textureLod", {"render.aa.method=none", MOIRE_TRILINEAR, "render.texture.filter_impl=shader", "render.texture.filter=anisotropic_lod", "render.texture.max_anisotropy=16"}, true},
      {"msaa2", "MSAA 2x, trilinear", {"render.aa.samples=2", MOIRE_TRILINEAR}, false},
      {"msaa4", "MSAA 4x, trilinear", {"render.aa.samples=4", MOIRE_TRILINEAR}, true},
      {"msaa8", "MSAA 8x, trilinear", {"render.aa.samples=8", MOIRE_TRILINEAR}, false},
      {"msaa4_fxaa", "MSAA 4x + FXAA, trilinear", {"render.aa.samples=4", MOIRE_TRILINEAR, "render.post.method=fxaa"}, true},
      // render.target_format = rgba16f: half the bytes of every target, resolve and readback.
      {"none_trilinear_16f", "no AA, trilinear, rgba16f target", {"render.aa.method=none", MOIRE_TRILINEAR, "render.target_format=rgba16f"}, false},
      {"msaa4_16f", "MSAA 4x, trilinear, rgba16f target", {"render.aa.samples=4", MOIRE_TRILINEAR, "render.target_format=rgba16f"}, false},
      {"fxaa", "no AA + FXAA, trilinear", {"render.aa.method=none", MOIRE_TRILINEAR, "render.post.method=fxaa"}, false},
      {"fsaa2", "FSAA 2x2 (4 samples/pixel), trilinear", {"render.aa.method=fsaa", "render.aa.fsaa_factor=2", MOIRE_TRILINEAR}, true},
      {"fsaa3", "FSAA 3x3 (9 samples/pixel), trilinear", {"render.aa.method=fsaa", "render.aa.fsaa_factor=3", MOIRE_TRILINEAR}, false},
      {"sample_shading4", "MSAA 4x with sample-rate shading, trilinear", {"render.aa.samples=4", "render.aa.sample_shading=true", MOIRE_TRILINEAR}, false},
      {"emulated_rgss4", "emulated custom sample locations (RGSS 4x), trilinear", {"render.aa.samples=4", "render.aa.sample_locations=emulated", "render.aa.pattern=rgss", MOIRE_TRILINEAR}, true},
      {"smaa", "no AA + SMAA", {"render.aa.method=none", MOIRE_TRILINEAR, "render.post.method=smaa"}, true},
      // Temporal AA (docs/techniques/taa.md): the jittered frame read back with its depth, the
      // resolve against the device-resident history.
      {"taa", "no AA + TAA (Halton 8, variance clip in YCoCg)", {"render.aa.method=none", MOIRE_TRILINEAR, "render.post.method=taa"}, true},
      // Procedural textures (scenes/procedural_*.json): every material's block analytically prefiltered.
      {"procedural_analytic", "no AA, procedural patterns analytically prefiltered", {"render.aa.method=none", "materials.*.procedural.filter=analytic"}, false},
      // Environment mapping: every material reflective (factor 0.8, roughness 0.3: the
      // trilinear blurred lookup) in the shipped lat-long map, drawn as the background. The map
      // is an override, so its path is relative to the working directory: run from the checkout.
      {"envmap_reflective", "reflective materials (lat-long, roughness 0.3) + environment background, trilinear", {MOIRE_TRILINEAR, "render.environment.map=scenes/envmap/env_latlong.png", "render.environment.background=true", "materials.*.reflection.factor=0.8", "materials.*.reflection.roughness=0.3"}, true},
  };
  return configs;
}
#undef MOIRE_TRILINEAR
// clang-format on

struct Options {
  std::vector<std::string> scenes;
  std::vector<std::string> configs;
  std::vector<std::string> sizes;
  std::vector<int> triangles;
  int frames = 5;
  // Frames submitted back to back with two in flight (GpuRenderer::submitFrame), no readback:
  // the throughput a viewer or a frame sequence sees. 0: not measured.
  int throughputFrames = 100;
  int cpuFrames = 1;
  int threads = 0;
  // GpuRenderer::setFrameBandBudget in MiB (0: the renderer's default, 96).
  uint64_t bandBudgetMb = 0;
  bool noCpu = false;
  bool json = false;
  bool scaling = false, startup = false, rss = false, mips = false, envmap = false, ibl = false,
       all = false;
  int startupRuns = 3;
  int startupWarmRuns = 5;
  bool sectionsOnly = false;
  int mipSize = 2048;
  int envSize = 512;
  std::vector<int> iblSizes{32, 64, 128};
  std::string rssSize = "1920x1080";
  std::optional<int> device;
};
Options g_opt;
CLI::App* g_cmd = nullptr;

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double minimum(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}
json stats(const std::vector<double>& v) {
  return {{"median", median(v)}, {"min", minimum(v)}};
}

// Peak resident set size of this process (VmHWM, /proc/self/status), bytes; 0 if unknown.
uint64_t peakRssBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  return 0;
}
// Writing 5 to clear_refs resets VmHWM to the current RSS (proc(5)), so each configuration's
// peak is its own; false when the kernel refuses (then peaks only grow).
bool resetPeakRss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

std::pair<int, int> parseSize(const std::string& size) {
  const auto x = size.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= size.size() ||
      size.find_first_not_of("0123456789x") != std::string::npos ||
      size.find('x', x + 1) != std::string::npos)
    throw InputError("", "--size", "'" + size + "' is not WIDTHxHEIGHT (for example 1920x1080)");
  const int w = std::stoi(size.substr(0, x)), h = std::stoi(size.substr(x + 1));
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384)
    throw InputError("", "--size", "'" + size + "' must be 1..16384 on each side");
  return {w, h};
}

// ---------------------------------------------------------------------------------------------
// Progress on a terminal: a bar on stderr, shown only once the run has lasted a second.
class Progress {
 public:
  Progress(int total, bool enabled) : total_(total), enabled_(enabled && isatty(2)) {}
  void step(const std::string& label) {
    ++done_;
    if (!enabled_ || msSince(start_) < 1000.0) return;
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? std::min(kWidth, done_ * kWidth / total_) : kWidth;
    std::cerr << "\r[" << std::string(static_cast<size_t>(filled), '#')
              << std::string(static_cast<size_t>(kWidth - filled), ' ') << "] " << done_ << "/"
              << total_ << " " << label.substr(0, 40) << "\033[K" << std::flush;
    shown_ = true;
  }
  void finish() {
    if (shown_) std::cerr << "\r\033[K" << std::flush;
  }

 private:
  int total_, done_ = 0;
  bool enabled_, shown_ = false;
  Clock::time_point start_ = Clock::now();
};

// ---------------------------------------------------------------------------------------------
// Memory bandwidth: the best of several memcpy of a buffer far larger than the caches, counted
// as read + write bytes (2 x size), on one thread and on every hardware thread (each copying
// its own slice). The larger is the bound full-screen passes are compared with.
json measureBandwidth() {
  constexpr size_t kBytes = size_t{256} << 20;
  std::vector<char> a(kBytes, 1), b(kBytes, 2);  // written, so the pages are resident
  const auto run = [&](int threads) {
    double best = 1e30;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = Clock::now();
      if (threads == 1) {
        std::memcpy(b.data(), a.data(), kBytes);
      } else {
        std::vector<std::thread> pool;
        const size_t slice = kBytes / static_cast<size_t>(threads);
        for (int i = 0; i < threads; ++i)
          pool.emplace_back([&, i] {
            std::memcpy(b.data() + static_cast<size_t>(i) * slice,
                        a.data() + static_cast<size_t>(i) * slice, slice);
          });
        for (auto& t : pool) t.join();
      }
      best = std::min(best, msSince(t0));
      a[static_cast<size_t>(rep) * 4096] = b[static_cast<size_t>(rep) * 8192];  // keep it live
    }
    return 2.0 * static_cast<double>(kBytes) / (best * 1e-3) / 1e9;  // GB/s
  };
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const double one = run(1), all = run(hw);
  return {{"buffer_bytes", kBytes},
          {"gb_per_s_1_thread", one},
          {"threads", hw},
          {"gb_per_s_all_threads", all},
          {"gb_per_s", std::max(one, all)}};
}

// Bytes a full-screen pass reads and writes (its images, once each), for the bandwidth bound.
// fxaa (src/gpu/post_pass.cpp): prepare reads the RGBA32F input (16 bytes a pixel) and writes
// the RGBA32F encoded image and the R32F luma (16 + 4); detect reads the luma (4) and clears the
// D16 edge marks (2); FXAA's depth test reads the marks (2): 44 bytes a pixel. The marks
// written and FXAA's own reads and writes happen at edge pixels only (FXAA draws in place on the
// input), a share that depends on the image and is left out: the bound is a lower bound.
// resolve: N RGBA32F samples read, one RGBA32F pixel written.
std::optional<double> passBytes(const std::string& pass, int w, int h, int samples) {
  const double px = static_cast<double>(w) * h;
  if (pass == "fxaa") return px * (16.0 + 16.0 + 4.0 + 4.0 + 2.0 + 2.0);
  if (pass == "resolve") return px * 16.0 * (samples + 1);
  // smaa: edges (read the input, write the edge image), weights (read edges, write weights),
  // blending (read the input and the weights, write the output), every image RGBA32F; the small
  // area / search tables are left out.
  if (pass == "smaa") return px * 16.0 * 7.0;
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
json machineJson() {
  json m;
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      m["cpu"] = line.substr(line.find(':') + 2);
      break;
    }
  m["hardware_threads"] = std::thread::hardware_concurrency();
  std::ifstream la("/proc/loadavg");
  double l1 = 0, l5 = 0, l15 = 0;
  if (la >> l1 >> l5 >> l15) m["load_average"] = {l1, l5, l15};
  std::ifstream os("/etc/os-release");
  while (std::getline(os, line))
    if (line.rfind("PRETTY_NAME=", 0) == 0) m["os"] = line.substr(13, line.size() - 14);
  return m;
}

struct Loaded {
  SceneFile file;
  Scene scene;
};

int spp(const RenderSettings& s) {
  const int k = s.aa.method == AaMethod::Fsaa ? s.aa.fsaaFactor : 1;
  return s.aa.rasterSamples() * k * k;
}

// Frames in flight: throughputFrames frames of the configuration submitted back to back (two in
// flight, the host recording one while the device runs the other), none read back, after two
// warm-up frames (one per slot). frames / s over the whole run, wall clock.
json throughput(GpuRenderer& gpu, const Scene& scene, const RenderSettings& s) {
  for (int i = 0; i < 2; ++i) gpu.waitFrame(gpu.submitFrame(scene, s, false));
  const auto t0 = Clock::now();
  uint64_t last = 0;
  for (int i = 0; i < g_opt.throughputFrames; ++i) last = gpu.submitFrame(scene, s, false);
  gpu.waitFrame(last);
  const double ms = msSince(t0);
  return {{"frames", g_opt.throughputFrames},
          {"in_flight", gpu.keepsInFlight(s) ? 2 : 1},
          {"ms", ms},
          {"frames_per_s", 1000.0 * g_opt.throughputFrames / std::max(ms, 1e-9)}};
}

// One scene x size x triangle factor x configuration.
json benchOne(GpuRenderer& gpu, Renderer* cpu, const Loaded& l, const std::string& sceneName,
              const BenchConfig& c, int w, int h, int factor, double bandwidth,
              Progress& progress) {
  json r;
  r["scene"] = sceneName;
  r["config"] = c.name;
  r["what"] = c.what;
  r["set"] = c.set;
  r["width"] = w;
  r["height"] = h;
  r["triangle_factor"] = factor;
  r["triangles"] = triangleCount(l.scene);
  std::vector<std::string> set = c.set;
  set.push_back("image.width=" + std::to_string(w));
  set.push_back("image.height=" + std::to_string(h));
  const SceneFile sf = loadSceneOrGltf(l.file.path.empty() ? l.file.gltfPath : l.file.path, set);
  RenderSettings s = sf.settings;
  r["samples_per_pixel"] = spp(s);
  const std::string label = sceneName + " " + c.name + " " + std::to_string(w) + "x" +
                            std::to_string(h) + (factor > 1 ? " x" + std::to_string(factor) : "");

  // GPU: a warm-up frame (pipelines, targets, first-touch of memory), then the measured frames.
  // The previous configuration's targets go first, so memory figures are this one's.
  gpu.releaseCachedTargets();
  resetPeakRss();
  try {
    gpu.render(l.scene, s);
  } catch (const InputError& e) {
    r["status"] = "skipped";
    r["reason"] = e.what();
    r["gpu"] = nullptr;
    r["cpu"] = nullptr;
    for (int i = 0; i < g_opt.frames + (cpu ? g_opt.cpuFrames : 0); ++i) progress.step(label);
    return r;
  }
  gpu.takePassTimes();
  resetGpuMemoryPeak();
  std::vector<double> frame, wall;
  std::map<std::string, std::vector<double>> passes;
  for (int i = 0; i < g_opt.frames; ++i) {
    // Frames of one sequence: render.post.method = taa resolves against a valid history (its
    // frame 0 is the warm-up); the other configurations ignore the index.
    s.frameIndex = i + 1;
    const auto t0 = Clock::now();
    gpu.render(l.scene, s);
    wall.push_back(msSince(t0));
    double total = 0.0;
    for (const GpuPassTime& p : gpu.takePassTimes()) {
      passes[p.pass].push_back(p.ms);
      if (p.pass == "submission") total += p.ms;
    }
    frame.push_back(total);
    progress.step(label);
  }
  // GpuRenderer keeps uploaded textures and their mip chains across renders, so the measured
  // frames build none (the warm-up frame did): their mip generation is 0, reported as such so
  // every row has the pass. `--mips` measures the generation itself.
  if (!passes.empty() && !passes.count("mip generation"))
    passes["mip generation"] = std::vector<double>(frame.size(), 0.0);
  json g;
  g["frames"] = g_opt.frames;
  g["frame_ms"] = stats(frame);  // GPU time: the timestamp span of every submission of a frame
  g["wall_ms"] = stats(wall);    // render() on the host: recording, submit, wait, readback, post
  json pj = json::object();
  json bound = json::object();
  for (const auto& [name, v] : passes) {
    pj[name] = {{"median_ms", median(v)}, {"min_ms", minimum(v)}};
    const int samples = s.aa.method == AaMethod::Fsaa ? s.aa.samples : s.aa.rasterSamples();
    const int k = s.aa.method == AaMethod::Fsaa ? s.aa.fsaaFactor : 1;
    // The resolve of an FSAA frame runs on the k-times image.
    const int pw = name == "resolve" ? w * k : w, ph = name == "resolve" ? h * k : h;
    if (const auto bytes = passBytes(name, pw, ph, samples); bytes && bandwidth > 0.0) {
      const double boundMs = *bytes / (bandwidth * 1e9) * 1e3;
      bound[name] = {{"bytes", *bytes}, {"bound_ms", boundMs}, {"multiple", median(v) / boundMs}};
    }
  }
  g["passes"] = pj;
  g["bandwidth_bound"] = bound;
  g["latency_ms"] = g["wall_ms"];  // one frame with readback: what `moire render` waits for
  const GpuMemoryStats mem = gpuMemoryStats();
  g["device_memory_peak_bytes"] = mem.peakBytes;
  g["device_memory_current_bytes"] = mem.currentBytes;
  g["peak_rss_bytes"] = peakRssBytes();
  // After the memory figures: frames in flight hold a second frame slot (targets, post images),
  // which is not what one frame of the configuration needs.
  if (g_opt.throughputFrames > 0) g["throughput"] = throughput(gpu, l.scene, s);
  r["gpu"] = g;

  // CPU reference: the same frame.
  if (cpu) {
    resetPeakRss();
    std::vector<double> t;
    try {
      for (int i = 0; i < g_opt.cpuFrames; ++i) {
        const auto t0 = Clock::now();
        cpu->render(l.scene, s);
        t.push_back(msSince(t0));
        progress.step(label + " (cpu)");
      }
      r["cpu"] = {
          {"frames", g_opt.cpuFrames},
          {"threads", g_opt.threads > 0 ? g_opt.threads
                                        : static_cast<int>(std::thread::hardware_concurrency())},
          {"ms", stats(t)},
          {"peak_rss_bytes", peakRssBytes()}};
      r["cpu_over_gpu_wall"] = median(t) / std::max(1e-9, median(wall));
    } catch (const InputError& e) {
      r["cpu"] = {{"skipped", e.what()}};
    }
  } else {
    r["cpu"] = nullptr;
  }
  r["status"] = "ok";
  return r;
}

// CPU reference: 1 vs 2 threads, and the least-squares fit t = a + b * (pixels x samples) over
// four sizes (1/4, 1/2, 3/4, 1 of the bench size on each side).
json cpuScaling(const Loaded& l, const BenchConfig& c, int w, int h, Progress& progress) {
  const std::string path = l.file.path.empty() ? l.file.gltfPath : l.file.path;
  const auto settingsAt = [&](int ww, int hh) {
    std::vector<std::string> set = c.set;
    set.push_back("image.width=" + std::to_string(ww));
    set.push_back("image.height=" + std::to_string(hh));
    return loadSceneOrGltf(path, set).settings;
  };
  const auto timeIt = [&](Renderer& r, const RenderSettings& s) {
    std::vector<double> t;
    for (int i = 0; i < std::max(1, g_opt.cpuFrames); ++i) {
      const auto t0 = Clock::now();
      r.render(l.scene, s);
      t.push_back(msSince(t0));
    }
    progress.step("cpu scaling");
    return minimum(t);
  };
  json out;
  out["config"] = c.name;
  const RenderSettings full = settingsAt(w, h);
  json th = json::array();
  double t1 = 0, t2 = 0;
  for (int n : {1, 2}) {
    auto r = makeCpuRenderer(CpuOptions{n});
    const double t = timeIt(*r, full);
    (n == 1 ? t1 : t2) = t;
    th.push_back({{"threads", n}, {"ms", t}});
  }
  out["width"] = w;
  out["height"] = h;
  out["threads"] = th;
  out["speedup_2_over_1"] = t1 / std::max(1e-9, t2);

  auto r = makeCpuRenderer(CpuOptions{g_opt.threads});
  std::vector<double> xs, ys;
  json pts = json::array();
  for (int q = 1; q <= 4; ++q) {
    const int ww = std::max(1, w * q / 4), hh = std::max(1, h * q / 4);
    const RenderSettings s = settingsAt(ww, hh);
    const double x = static_cast<double>(ww) * hh * spp(s);
    const double t = timeIt(*r, s);
    xs.push_back(x);
    ys.push_back(t);
    pts.push_back({{"width", ww}, {"height", hh}, {"pixels_x_samples", x}, {"ms", t}});
  }
  // Ordinary least squares: b = cov(x, y) / var(x), a = mean(y) - b mean(x); R^2 = 1 - SSres/SStot.
  const double n = static_cast<double>(xs.size());
  double mx = 0, my = 0;
  for (size_t i = 0; i < xs.size(); ++i) mx += xs[i] / n, my += ys[i] / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    sxy += (xs[i] - mx) * (ys[i] - my);
    sxx += (xs[i] - mx) * (xs[i] - mx);
    syy += (ys[i] - my) * (ys[i] - my);
  }
  const double b = sxx > 0 ? sxy / sxx : 0.0, a = my - b * mx;
  double ssRes = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    const double e = ys[i] - (a + b * xs[i]);
    ssRes += e * e;
    pts[i]["fit_ms"] = a + b * xs[i];
  }
  out["fit"] = {{"points", pts},
                {"intercept_ms", a},
                {"ns_per_pixel_sample", b * 1e6},
                {"r2", syy > 0 ? 1.0 - ssRes / syy : 1.0}};
  return out;
}

// ---------------------------------------------------------------------------------------------
// Child `moire` processes, for start-up and the peak RSS of a whole render.
struct ChildRun {
  double wallMs = 0;
  uint64_t maxRssBytes = 0;
  std::map<std::string, double> phases;  // "moire: timing: PHASE MS" lines (MOIRE_TIMING=1)
};

ChildRun runChild(const std::vector<std::string>& args, const std::vector<std::string>& env,
                  const fs::path& logFile) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw DeviceError("moire bench: cannot find its own executable (/proc/self/exe)");
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) {
    const std::string v(*e);
    bool overridden = false;
    for (const std::string& o : env)
      if (v.compare(0, o.find('=') + 1, o, 0, o.find('=') + 1) == 0) overridden = true;
    if (!overridden) envs.push_back(v);
  }
  envs.insert(envs.end(), env.begin(), env.end());
  std::vector<char*> argv{const_cast<char*>(exe.c_str())};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The child times its phases from this instant (MOIRE_TIMING_T0, CLOCK_MONOTONIC ns, which is
  // steady_clock's clock on Linux), so its marks and the wall time share one origin: the fork.
  const auto t0 = Clock::now();
  envs.push_back(
      "MOIRE_TIMING_T0=" +
      std::to_string(
          std::chrono::duration_cast<std::chrono::nanoseconds>(t0.time_since_epoch()).count()));
  std::vector<char*> envp;
  for (std::string& e : envs) envp.push_back(e.data());
  envp.push_back(nullptr);

  const pid_t pid = fork();
  if (pid < 0) throw DeviceError("moire bench: fork failed");
  if (pid == 0) {
    const int fd = ::open(logFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  if (wait4(pid, &status, 0, &ru) < 0) throw DeviceError("moire bench: wait4 failed");
  ChildRun out;
  out.wallMs = msSince(t0);
  out.maxRssBytes = static_cast<uint64_t>(ru.ru_maxrss) * 1024;  // KiB on Linux (getrusage(2))
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(logFile);
    std::stringstream ss;
    ss << in.rdbuf();
    throw DeviceError("moire bench: child `moire " + args.front() + "` failed: " + ss.str());
  }
  std::ifstream log(logFile);
  std::string line;
  const std::string tag = "moire: timing: ";
  while (std::getline(log, line))
    if (line.rfind(tag, 0) == 0) {
      std::istringstream f(line.substr(tag.size()));
      std::string phase;
      double v = 0;
      if (f >> phase >> v) out.phases[phase] = v;
    }
  return out;
}

fs::path makeTempDir() {
  std::string tmpl = (fs::temp_directory_path() / "moire-bench-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw DeviceError("moire bench: cannot create a temporary folder");
  return tmpl;
}

// Start-up: the same tiny `moire render` (64x64: the drawing itself is a few milliseconds, so the
// wall time is the start-up) as whole child processes. Each repetition runs once with empty
// caches (cold), then --startup-warm-runs times with the caches that run left (warm: what a user
// or a CI job sees from the second render on), then once with only the SPIR-V cache (pipeline
// cache deleted). XDG_CACHE_HOME also holds Mesa's own shader cache (mesa_shader_cache).
// Each run reports its phases (MOIRE_TIMING=1, ms since the fork): main (the dynamic loader and
// the static initialisers of the linked libraries), scene_loaded (scene file, glTF, textures
// decoded), renderer_ready (instance, device, shader modules: the SPIR-V cache), image_rendered
// (pipelines: the pipeline caches; the frame), image_written (the PNG); the rest of the wall
// time is the exit (device and instance destroyed). The target: warm median <= 250 ms
// (docs/PERFORMANCE.md, "Start-up").
constexpr double kStartupTargetMs = 250.0;

json startupBench(const std::string& scenePath, Progress& progress) {
  const fs::path tmp = makeTempDir();
  struct Series {
    std::vector<double> wall;
    std::map<std::string, std::vector<double>> phases;
    void add(const ChildRun& c) {
      wall.push_back(c.wallMs);
      for (const auto& [k, v] : c.phases) phases[k].push_back(v);
      if (c.phases.count("main") && c.phases.count("image_rendered"))
        phases["main_to_image"].push_back(c.phases.at("image_rendered") - c.phases.at("main"));
      if (c.phases.count("image_written"))
        phases["exit"].push_back(c.wallMs - c.phases.at("image_written"));
    }
    json toJson() const {
      json p = json::object();
      for (const auto& [k, v] : phases) p[k] = stats(v);
      return {{"wall_ms", stats(wall)}, {"phases_ms", p}};
    }
  } cold, warm, spirvOnly;
  bool pipelineFile = false;
  for (int rep = 0; rep < g_opt.startupRuns; ++rep) {
    const fs::path cache = tmp / ("cache" + std::to_string(rep));
    const std::vector<std::string> env{"XDG_CACHE_HOME=" + cache.string(), "MOIRE_TIMING=1",
                                       "MOIRE_VALIDATION=0"};
    const std::vector<std::string> args{"render", scenePath, "--size",
                                        "64x64",  "-o",      (tmp / "startup.png").string()};
    cold.add(runChild(args, env, tmp / "child.log"));
    progress.step("start-up");
    for (int w = 0; w < g_opt.startupWarmRuns; ++w) {
      warm.add(runChild(args, env, tmp / "child.log"));
      progress.step("start-up");
    }
    std::error_code ec;
    const fs::path pc = cache / "moire" / "spirv" / "pipeline_cache.bin";
    pipelineFile = pipelineFile || fs::exists(pc, ec);
    fs::remove(pc, ec);
    spirvOnly.add(runChild(args, env, tmp / "child.log"));
    progress.step("start-up");
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);
  const auto ratio = [&](const char* phase) {
    const auto& c = cold.phases[phase];
    const auto& w = warm.phases[phase];
    return c.empty() || w.empty() ? 0.0 : median(c) / std::max(1e-9, median(w));
  };
  return {{"scene", scenePath},
          {"size", "64x64"},
          {"runs", g_opt.startupRuns},
          {"warm_runs", g_opt.startupRuns * g_opt.startupWarmRuns},
          {"cold", cold.toJson()},
          {"warm", warm.toJson()},
          {"spirv_cache_only", spirvOnly.toJson()},
          {"cold_ms", stats(cold.wall)},
          {"warm_ms", stats(warm.wall)},
          {"spirv_cache_only_ms", stats(spirvOnly.wall)},
          {"target_warm_ms", kStartupTargetMs},
          {"warm_meets_target", median(warm.wall) <= kStartupTargetMs},
          {"pipeline_cache_written", pipelineFile},
          {"cold_over_warm", median(cold.wall) / std::max(1e-9, median(warm.wall))},
          {"cold_over_warm_main_to_image", ratio("main_to_image")}};
}

// Peak RSS of a whole `moire render` at the given size with MSAA 4x, on each backend.
json rssBench(const std::string& scenePath, Progress& progress) {
  const fs::path tmp = makeTempDir();
  json out;
  out["scene"] = scenePath;
  out["size"] = g_opt.rssSize;
  out["set"] = {"render.aa.samples=4"};
  for (const char* backend : {"gpu", "cpu"}) {
    const ChildRun c =
        runChild({"render", scenePath, "--size", g_opt.rssSize, "--set", "render.aa.samples=4",
                  "--backend", backend, "-o", (tmp / "rss.png").string()},
                 {}, tmp / "child.log");
    out[backend] = {{"peak_rss_bytes", c.maxRssBytes}, {"wall_ms", c.wallMs}};
    progress.step("peak rss");
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return out;
}

// Mip generation of an NxN RGBA8 texture on the GPU path, blit chain and compute box, from the
// "mip generation" timestamps (upload and readback excluded).
json mipBench(GpuRenderer& gpu, Progress& progress) {
  Image img;
  img.name = "bench mip texture";
  img.width = img.height = g_opt.mipSize;
  img.data.resize(static_cast<size_t>(g_opt.mipSize) * g_opt.mipSize * 4);
  uint32_t x = 12345u;  // xorshift: a noisy texture, nothing a filter could shortcut
  for (uint8_t& v : img.data) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    v = static_cast<uint8_t>(x);
  }
  json out;
  out["size"] = g_opt.mipSize;
  out["format"] = "R8G8B8A8_UNORM";
  for (const auto& [name, spec] :
       {std::pair<const char*, MipSpec>{"blit", {MipGeneration::Blit, MipFilter::Box}},
        std::pair<const char*, MipSpec>{"compute_box", {MipGeneration::Compute, MipFilter::Box}}}) {
    gpu.textureMipChain(img, false, spec);  // warm-up
    gpu.takePassTimes();
    std::vector<double> t;
    for (int i = 0; i < std::max(3, g_opt.frames); ++i) {
      gpu.textureMipChain(img, false, spec);
      for (const GpuPassTime& p : gpu.takePassTimes())
        if (p.pass == "mip generation") t.push_back(p.ms);
    }
    out[name] = {{"ms", stats(t)}};
    progress.step("mip generation");
  }
  return out;
}

// Environment conversion: a lat-long map (2S x S) to a cube of S/2 faces on the GPU.
json envmapBench(Progress& progress) {
  GpuOptions o;
  o.deviceIndex = g_opt.device;
  GpuEnvmapConverter conv(o);
  conv.setProfiling(true);
  EnvMap in;
  in.type = EnvMapType::LatLong;
  ImageF img(2 * g_opt.envSize, g_opt.envSize);
  for (int y = 0; y < img.height; ++y)
    for (int xx = 0; xx < img.width; ++xx)
      img.set(xx, y,
              glm::vec4(static_cast<float>(xx % 17) / 16.0f, static_cast<float>(y % 13) / 12.0f,
                        0.5f, 1.0f));
  in.faces.push_back(std::move(img));
  const int face = std::max(1, g_opt.envSize / 2);
  conv.convert(in, EnvMapType::Cube, face);  // warm-up
  conv.takePassTimes();
  std::vector<double> t;
  for (int i = 0; i < std::max(3, g_opt.frames); ++i) {
    conv.convert(in, EnvMapType::Cube, face);
    for (const GpuPassTime& p : conv.takePassTimes())
      if (p.pass == "envmap conversion") t.push_back(p.ms);
  }
  progress.step("envmap");
  return {{"from",
           "latlong " + std::to_string(2 * g_opt.envSize) + "x" + std::to_string(g_opt.envSize)},
          {"to", "cube " + std::to_string(face)},
          {"ms", stats(t)}};
}

// render.environment.lighting's bake (docs/techniques/image-based-lighting.md) per face size S
// (source, specular S, irradiance S/4, the default sample counts) from the same 2S x S lat-long
// map: GPU pass times (median of the runs) and the CPU reference's wall time on `threads` threads.
json iblBench(Progress& progress, int threads) {
  GpuOptions o;
  o.deviceIndex = g_opt.device;
  GpuIblBaker gpu(o);
  gpu.setProfiling(true);
  json out = json::array();
  for (int size : g_opt.iblSizes) {
    EnvMap in;
    in.type = EnvMapType::LatLong;
    ImageF img(2 * size, size);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        img.set(x, y, glm::vec4(float(x % 17) / 4.0f, float(y % 13) / 12.0f, 0.5f, 1.0f));
    in.faces.push_back(std::move(img));
    IblSettings s;
    s.sourceSize = s.specularSize = size;
    s.irradianceSize = std::max(1, size / 4);
    gpu.bake(in, s);  // warm-up: pipelines, Mesa's shader cache
    gpu.takePassTimes();
    std::map<std::string, std::vector<double>> passes;
    for (int i = 0; i < 3; ++i) {
      gpu.bake(in, s);
      for (const GpuPassTime& p : gpu.takePassTimes()) passes[p.pass].push_back(p.ms);
    }
    json g = json::object();
    double total = 0.0;
    for (const auto& [name, t] : passes) {
      if (name.rfind("ibl ", 0) != 0) continue;
      g[name] = stats(t);
      total += g[name]["median"].get<double>();
    }
    const auto t0 = std::chrono::steady_clock::now();
    ref::bakeIbl(in, s, threads);
    const double cpuMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.push_back({{"size", size},
                   {"specular_samples", s.specularSamples},
                   {"gpu_ms", g},
                   {"gpu_total_ms", total},
                   {"cpu_ms", cpuMs},
                   {"cpu_threads", threads}});
    progress.step("ibl " + std::to_string(size));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
std::string fmt(double v, int prec = 1) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}
std::string mb(uint64_t bytes) {
  return fmt(static_cast<double>(bytes) / (1024.0 * 1024.0), 0);
}

// The start-up section: medians, and the warm runs' time split into phases.
void printStartup(const json& s) {
  std::cout << "\nstart-up (moire render " << s["scene"].get<std::string>() << " at 64x64; "
            << s["runs"] << " cold, " << s["warm_runs"] << " warm runs; medians): cold caches "
            << fmt(s["cold_ms"]["median"]) << " ms, warm " << fmt(s["warm_ms"]["median"])
            << " ms (min " << fmt(s["warm_ms"]["min"]) << "; target " << fmt(s["target_warm_ms"])
            << " ms: " << (s["warm_meets_target"].get<bool>() ? "met" : "not met")
            << "), SPIR-V cache only " << fmt(s["spirv_cache_only_ms"]["median"]) << " ms\n";
  const json& p = s["warm"]["phases_ms"];
  const auto at = [&](const char* k) { return p.contains(k) ? p[k]["median"].get<double>() : 0.0; };
  if (p.contains("image_written"))
    std::cout << "  warm, by phase: before main() " << fmt(at("main")) << " ms, scene + textures "
              << fmt(at("scene_loaded") - at("main")) << ", instance + device + shader modules "
              << fmt(at("renderer_ready") - at("scene_loaded")) << ", pipelines + frame "
              << fmt(at("image_rendered") - at("renderer_ready")) << ", PNG written "
              << fmt(at("image_written") - at("image_rendered")) << ", exit " << fmt(at("exit"))
              << " (medians of each phase)\n";
  for (const char* k : {"cold", "warm", "spirv_cache_only"}) {
    std::cout << "  " << k << ":";
    for (const auto& [phase, v] : s[k]["phases_ms"].items())
      std::cout << " " << phase << " " << fmt(v["median"]);
    std::cout << "\n";
  }
  std::cout << "  main -> image, cold / warm: " << fmt(s["cold_over_warm_main_to_image"], 2)
            << "x\n";
}

void printTable(const json& j) {
  std::cout << "moire bench: " << j["device"]["name"].get<std::string>() << " ("
            << j["device"]["driver"].get<std::string>() << "), "
            << j["machine"].value("cpu", std::string("?")) << ", load "
            << j["machine"]["load_average"].dump() << "\n"
            << "memcpy bandwidth " << fmt(j["bandwidth"]["gb_per_s"].get<double>())
            << " GB/s (read + write; 1 thread " << fmt(j["bandwidth"]["gb_per_s_1_thread"]) << ", "
            << j["bandwidth"]["threads"] << " threads "
            << fmt(j["bandwidth"]["gb_per_s_all_threads"]) << ")\n"
            << "GPU: median (min) of " << j["frames"]
            << " frames after 1 warm-up; frame = GPU timestamps of the frame's submissions, wall "
               "= latency of render() incl. submit + wait + readback; fps = throughput of "
            << g_opt.throughputFrames
            << " frames, 2 in flight, no readback; CPU: reference, same frame\n\n";
  if (!j["results"].empty())  // --sections-only: no frame table
    std::cout << std::left << std::setw(14) << "scene" << std::setw(17) << "config" << std::setw(11)
              << "size" << std::right << std::setw(8) << "tris" << std::setw(16) << "GPU frame ms"
              << std::setw(9) << "wall" << std::setw(8) << "fps" << std::setw(9) << "geom"
              << std::setw(9) << "resolve" << std::setw(9) << "fxaa" << std::setw(9) << "mips"
              << std::setw(10) << "CPU ms" << std::setw(8) << "CPU/GPU" << std::setw(9) << "devMB"
              << std::setw(8) << "rssMB"
              << "\n";
  for (const json& r : j["results"]) {
    std::cout << std::left << std::setw(14) << r["scene"].get<std::string>().substr(0, 13)
              << std::setw(17) << r["config"].get<std::string>() << std::setw(11)
              << (std::to_string(r["width"].get<int>()) + "x" +
                  std::to_string(r["height"].get<int>()))
              << std::right << std::setw(8) << r["triangles"].get<size_t>();
    if (r["status"] != "ok") {
      std::cout << "  skipped: " << r["reason"].get<std::string>() << "\n";
      continue;
    }
    const json& g = r["gpu"];
    const auto pass = [&](const char* n) {
      return g["passes"].contains(n) ? fmt(g["passes"][n]["median_ms"].get<double>())
                                     : std::string("-");
    };
    std::cout << std::setw(16)
              << (fmt(g["frame_ms"]["median"]) + " (" + fmt(g["frame_ms"]["min"]) + ")")
              << std::setw(9) << fmt(g["wall_ms"]["median"]) << std::setw(8)
              << (g.contains("throughput") ? fmt(g["throughput"]["frames_per_s"], 2)
                                           : std::string("-"))
              << std::setw(9) << pass("geometry") << std::setw(9) << pass("resolve") << std::setw(9)
              << pass("fxaa") << std::setw(9) << pass("mip generation");
    if (r["cpu"].is_object() && r["cpu"].contains("ms"))
      std::cout << std::setw(10) << fmt(r["cpu"]["ms"]["median"]) << std::setw(8)
                << fmt(r["cpu_over_gpu_wall"], 2);
    else
      std::cout << std::setw(10) << "-" << std::setw(8) << "-";
    std::cout << std::setw(9) << mb(g["device_memory_peak_bytes"]) << std::setw(8)
              << mb(g["peak_rss_bytes"]) << "\n";
    for (const auto& [name, b] : g["bandwidth_bound"].items())
      std::cout << "    " << name << ": " << fmt(b["multiple"], 2) << "x the bandwidth bound ("
                << fmt(b["bound_ms"], 2) << " ms for " << mb(b["bytes"]) << " MB)\n";
  }
  if (j.contains("cpu_scaling")) {
    const json& c = j["cpu_scaling"];
    std::cout << "\nCPU reference (" << c["config"].get<std::string>() << ", " << c["width"] << "x"
              << c["height"] << "): 1 thread " << fmt(c["threads"][0]["ms"]) << " ms, 2 threads "
              << fmt(c["threads"][1]["ms"]) << " ms, speed-up " << fmt(c["speedup_2_over_1"], 2)
              << "x\n  fit t = " << fmt(c["fit"]["intercept_ms"], 2) << " ms + "
              << fmt(c["fit"]["ns_per_pixel_sample"], 2)
              << " ns x pixels x samples, R^2 = " << fmt(c["fit"]["r2"], 4) << "\n";
    for (const json& p : c["fit"]["points"])
      std::cout << "    " << p["width"] << "x" << p["height"] << ": " << fmt(p["ms"]) << " ms (fit "
                << fmt(p["fit_ms"]) << ")\n";
  }
  if (j.contains("startup")) printStartup(j["startup"]);
  if (j.contains("render_rss")) {
    const json& s = j["render_rss"];
    std::cout << "\npeak RSS of moire render " << s["size"].get<std::string>() << " MSAA 4x: gpu "
              << mb(s["gpu"]["peak_rss_bytes"]) << " MB, cpu " << mb(s["cpu"]["peak_rss_bytes"])
              << " MB\n";
  }
  if (j.contains("mip_generation")) {
    const json& m = j["mip_generation"];
    std::cout << "\nmip generation " << m["size"] << "^2 RGBA8: blit "
              << fmt(m["blit"]["ms"]["median"]) << " ms, compute box "
              << fmt(m["compute_box"]["ms"]["median"]) << " ms\n";
  }
  if (j.contains("ibl")) {
    std::cout << "\nibl bake (source = specular S, irradiance S/4, "
              << j["ibl"][0]["specular_samples"] << " specular samples):\n";
    for (const json& r : j["ibl"])
      std::cout << "  S " << r["size"] << ": GPU " << fmt(r["gpu_total_ms"], 1) << " ms, CPU "
                << fmt(r["cpu_ms"], 0) << " ms (" << r["cpu_threads"] << " threads)\n";
  }
  if (j.contains("envmap")) {
    const json& e = j["envmap"];
    std::cout << "\nenvmap conversion " << e["from"].get<std::string>() << " -> "
              << e["to"].get<std::string>() << ": " << fmt(e["ms"]["median"], 2) << " ms\n";
  }
}

}  // namespace

CLI::App* addBenchCommand(CLI::App& app) {
  g_cmd = app.add_subcommand("bench", "Measure frame times, passes, memory and start-up");
  g_cmd->add_option("scenes", g_opt.scenes, "Scene files or glTFs (default scenes/default.json)");
  std::string names;
  for (const BenchConfig& c : benchConfigs())
    names += std::string(names.empty() ? "" : ", ") + c.name;
  g_cmd->add_option(
      "--config", g_opt.configs,
      "Configuration (repeatable; 'all' for every one; default: the issue's list): " + names);
  g_cmd->add_option("--frames", g_opt.frames, "Measured GPU frames after one warm-up")
      ->check(CLI::Range(1, 10000));
  g_cmd
      ->add_option("--throughput-frames", g_opt.throughputFrames,
                   "Frames submitted back to back, 2 in flight, no readback (0: skip)")
      ->check(CLI::Range(0, 100000));
  g_cmd->add_option("--cpu-frames", g_opt.cpuFrames, "Measured CPU reference frames")
      ->check(CLI::Range(1, 1000));
  g_cmd->add_option("--size", g_opt.sizes,
                    "Image size WIDTHxHEIGHT (repeatable; default 1920x1080)");
  g_cmd
      ->add_option("--triangles", g_opt.triangles,
                   "Triangle multiplier: each triangle split into N (repeatable; default 1)")
      ->check(CLI::Range(1, 1000));
  g_cmd->add_option("--threads", g_opt.threads, "CPU reference threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  g_cmd->add_flag("--no-cpu", g_opt.noCpu, "Skip the CPU reference");
  g_cmd
      ->add_option("--band-budget", g_opt.bandBudgetMb,
                   "GPU render targets per band in MiB (0: the default, 96); a large value "
                   "renders every frame whole, to measure each method's own memory")
      ->check(CLI::Range(uint64_t{0}, uint64_t{1} << 20));
  g_cmd->add_flag("--json", g_opt.json, "Print JSON instead of a table");
  g_cmd->add_flag("--scaling", g_opt.scaling,
                  "CPU reference: 1 vs 2 threads, cost vs pixels x samples at four sizes");
  g_cmd->add_flag("--startup", g_opt.startup, "Start-up of moire render, cold vs warm caches");
  g_cmd->add_option("--startup-runs", g_opt.startupRuns, "Repetitions of the start-up runs")
      ->check(CLI::Range(1, 100));
  g_cmd
      ->add_option("--startup-warm-runs", g_opt.startupWarmRuns,
                   "Warm runs after each cold start-up run (default 5)")
      ->check(CLI::Range(1, 100));
  g_cmd->add_flag("--sections-only", g_opt.sectionsOnly,
                  "Only the sections asked for (--startup, --rss, ...): no frame configurations");
  g_cmd->add_flag("--rss", g_opt.rss, "Peak RSS of moire render with MSAA 4x (--rss-size)");
  g_cmd->add_option("--rss-size", g_opt.rssSize, "Size for --rss (default 1920x1080)");
  g_cmd->add_flag("--mips", g_opt.mips, "Mip generation of an NxN RGBA8 texture (--mip-size)");
  g_cmd->add_option("--mip-size", g_opt.mipSize, "Texture size for --mips (default 2048)")
      ->check(CLI::Range(1, 16384));
  g_cmd->add_flag("--envmap", g_opt.envmap, "Envmap conversion lat-long 2SxS -> cube S/2");
  g_cmd->add_option("--envmap-size", g_opt.envSize, "S for --envmap (default 512)")
      ->check(CLI::Range(2, 8192));
  g_cmd->add_flag("--ibl", g_opt.ibl,
                  "render.environment.lighting's bake on both paths per face size (--ibl-sizes)");
  g_cmd->add_option("--ibl-sizes", g_opt.iblSizes, "Face sizes for --ibl (default 32,64,128)")
      ->delimiter(',')
      ->check(CLI::Range(4, 2048));
  g_cmd->add_flag("--all", g_opt.all,
                  "Every section: --scaling --startup --rss --mips --envmap --ibl");
  g_cmd->add_option("--device", g_opt.device, "Vulkan device index (see `moire info`)");
  return g_cmd;
}

int runBenchCommand() {
  if (!*g_cmd) return -1;
  Options& o = g_opt;
  if (o.all) o.scaling = o.startup = o.rss = o.mips = o.envmap = o.ibl = true;
  if (o.scenes.empty()) o.scenes = {"scenes/default.json"};
  if (o.sizes.empty()) o.sizes = {"1920x1080"};
  if (o.triangles.empty()) o.triangles = {1};
  parseSize(o.rssSize);
  std::vector<std::pair<int, int>> sizes;
  for (const std::string& s : o.sizes) sizes.push_back(parseSize(s));

  std::vector<const BenchConfig*> configs;
  for (const std::string& name : o.configs) {
    if (name == "all") {
      for (const BenchConfig& c : benchConfigs()) configs.push_back(&c);
      continue;
    }
    const auto it = std::find_if(benchConfigs().begin(), benchConfigs().end(),
                                 [&](const BenchConfig& c) { return name == c.name; });
    if (it == benchConfigs().end()) {
      std::string names;
      for (const BenchConfig& c : benchConfigs())
        names += std::string(names.empty() ? "" : ", ") + c.name;
      throw InputError("", "--config", "unknown configuration '" + name + "' (" + names + ", all)");
    }
    configs.push_back(&*it);
  }
  if (configs.empty())
    for (const BenchConfig& c : benchConfigs())
      if (c.inDefault) configs.push_back(&c);

  // Load every scene first: a bad file fails before any measurement.
  std::vector<Loaded> scenes;
  for (const std::string& p : o.scenes) {
    Loaded l;
    l.file = loadSceneOrGltf(p);
    l.scene = loadSceneGltf(l.file);
    scenes.push_back(std::move(l));
  }

  json j;
  j["moire_bench"] = 1;
  j["machine"] = machineJson();
  j["bandwidth"] = measureBandwidth();
  const double bw = j["bandwidth"]["gb_per_s"];

  GpuOptions go;
  go.deviceIndex = o.device;
  GpuRenderer gpu(go);
  gpu.setProfiling(true);
  gpu.setFrameBandBudget(o.bandBudgetMb << 20);
  const DeviceCaps& caps = gpu.caps();
  j["device"] = {{"name", caps.name},
                 {"driver", caps.driver},
                 {"api_version", caps.apiVersion},
                 {"timestamps", gpu.timestampsSupported()},
                 {"timestamp_valid_bits", gpu.timestampValidBits()},
                 {"timestamp_period_ns", gpu.timestampPeriodNs()},
                 {"color_sample_counts", caps.colorSampleCounts}};
  std::unique_ptr<Renderer> cpu;
  if (!o.noCpu) cpu = makeCpuRenderer(CpuOptions{o.threads});

  const int perRun = o.frames + (cpu ? o.cpuFrames : 0);
  const int steps = static_cast<int>((o.sectionsOnly ? 0 : scenes.size()) * sizes.size() *
                                     o.triangles.size() * configs.size()) *
                        perRun +
                    (o.scaling ? 6 : 0) +
                    (o.startup ? (2 + o.startupWarmRuns) * o.startupRuns : 0) + (o.rss ? 2 : 0) +
                    (o.mips ? 2 : 0) + (o.envmap ? 1 : 0) +
                    (o.ibl ? static_cast<int>(o.iblSizes.size()) : 0);
  Progress progress(steps, true);  // shown on a terminal only (stderr), after 1 s

  j["frames"] = o.frames;
  j["band_budget_mib"] = o.bandBudgetMb == 0 ? 96 : o.bandBudgetMb;
  j["warmup_frames"] = 1;
  j["results"] = json::array();
  for (size_t si = 0; si < (o.sectionsOnly ? 0 : scenes.size()); ++si)
    for (int factor : o.triangles) {
      Loaded l;
      l.file = scenes[si].file;
      l.scene = multiplyTriangles(scenes[si].scene, factor);
      const std::string name = fs::path(o.scenes[si]).stem().string();
      for (const auto& [w, h] : sizes)
        for (const BenchConfig* c : configs)
          j["results"].push_back(benchOne(gpu, cpu.get(), l, name, *c, w, h, factor, bw, progress));
    }
  if (o.scaling)
    j["cpu_scaling"] =
        cpuScaling(scenes[0], *configs[0], sizes[0].first, sizes[0].second, progress);
  if (o.startup) j["startup"] = startupBench(o.scenes[0], progress);
  if (o.rss) j["render_rss"] = rssBench(o.scenes[0], progress);
  if (o.mips) j["mip_generation"] = mipBench(gpu, progress);
  if (o.envmap) j["envmap"] = envmapBench(progress);
  if (o.ibl)
    j["ibl"] =
        iblBench(progress,
                 o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()));
  j["machine"]["load_average_end"] = machineJson()["load_average"];
  progress.finish();

  if (o.json)
    std::cout << j.dump(2) << "\n";
  else
    printTable(j);
  return 0;
}

}  // namespace moire

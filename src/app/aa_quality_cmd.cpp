#include "app/aa_quality_cmd.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/aa_metrics.hpp"
#include "core/error.hpp"
#include "core/sample_patterns.hpp"
#include "gpu/gpu_renderer.hpp"
#include "io/flip.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "ref/cpu_renderer.hpp"

namespace moire {
namespace {

CLI::App* g_quality = nullptr;
CLI::App* g_patterns = nullptr;
bool g_geometry = false;
bool g_json = false;
int g_truthK = 32;
double g_truthMargin = 10.0;
int g_runs = 3;
std::vector<std::string> g_ownScenes;  // only when aa-quality is created here
std::string g_patternsOut;

struct Method {
  std::string name;
  AaSettings aa;
  bool cpuOnly = false;  // csaa: the GPU path refuses it, its GPU columns are empty
};

AaSettings emulatedAa(SamplePattern p, int n) {
  AaSettings a;
  a.samples = n;
  a.pattern = p;
  a.sampleLocations = SampleLocationsMode::Emulated;
  return a;
}

// The list: no AA, hardware MSAA 4x, FSAA 2/3/4, the emulation with the standard 4x
// pattern (equal to the hardware) and with ordered grid / RGSS / N-rooks at 4 samples.
std::vector<Method> methods() {
  std::vector<Method> m;
  AaSettings none;
  none.method = AaMethod::None;
  m.push_back({"none", none});
  AaSettings msaa;
  msaa.samples = 4;
  m.push_back({"msaa 4 (hardware, standard)", msaa});
  for (int k : {2, 3, 4}) {
    AaSettings f;
    f.method = AaMethod::Fsaa;
    f.fsaaFactor = k;
    m.push_back({"fsaa " + std::to_string(k), f});
  }
  m.push_back({"emulated standard 4", emulatedAa(SamplePattern::Standard, 4)});
  m.push_back({"emulated ordered_grid 4", emulatedAa(SamplePattern::OrderedGrid, 4)});
  m.push_back({"emulated rgss 4", emulatedAa(SamplePattern::Rgss, 4)});
  m.push_back({"emulated n_rooks 4", emulatedAa(SamplePattern::NRooks, 4)});
  // CSAA / EQAA (CPU reference only): 16 coverage samples on the standard 16 positions with 4
  // and 2 stored colours, against MSAA 16 on the same positions.
  AaSettings msaa16;
  msaa16.samples = 16;
  m.push_back({"msaa 16 (cpu)", msaa16, true});
  for (int colours : {4, 2}) {
    AaSettings c;
    c.method = AaMethod::Csaa;
    c.samples = 16;
    c.colorSamples = colours;
    m.push_back({"csaa 16/" + std::to_string(colours) + " (cpu)", c, true});
  }
  return m;
}

// Alpha-tested geometry (scenes with a MASK material): MSAA 4 with alpha to coverage and with
// sample-rate shading, against MSAA alone (which tests alpha once per pixel) and FSAA above.
std::vector<Method> maskMethods() {
  AaSettings a2c;
  a2c.samples = 4;
  a2c.alphaToCoverage = true;
  AaSettings perSample;
  perSample.samples = 4;
  perSample.sampleShading = true;
  return {{"msaa 4 + alpha to coverage", a2c}, {"msaa 4 + sample shading", perSample}};
}

bool hasMask(const Scene& scene) {
  return std::any_of(scene.materials.begin(), scene.materials.end(),
                     [](const Material& m) { return m.alphaMode == AlphaMode::Mask; });
}

int samplesPerPixel(const AaSettings& a) {
  return a.method == AaMethod::Fsaa ? a.fsaaFactor * a.fsaaFactor : a.rasterSamples();
}

// Median wall-clock milliseconds of `runs` calls (after the caller's warm-up).
double medianMs(int runs, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// "PSNR 72.0 dB, max 0.6 steps, 11.5 dB below the best method", or the two truths' identity.
std::string truthErrorText(const nlohmann::json& js) {
  const double own = js["truth_error_psnr_db"].get<double>();
  if (own >= 999.0) return "none, the two are identical";
  char b[160];
  std::snprintf(b, sizeof b, "PSNR %.1f dB, max %.1f steps, %.1f dB below the best method", own,
                js["truth_error_max_steps"].get<double>(), js["truth_margin_db"].get<double>());
  return b;
}

std::string fmtDb(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

double maxSteps(const ImageF& a, const ImageF& b) {
  double m = 0.0;
  for (size_t i = 0; i < a.pixels.size(); i += 4)
    for (size_t c = 0; c < 3; ++c)
      m = std::max(m, static_cast<double>(std::abs(a.pixels[i + c] - b.pixels[i + c])));
  return m * 255.0;
}

// One method's renders of one scene, kept so the truth can be raised after they are made.
struct Cell {
  ImageF cpu;
  std::optional<ImageF> gpu;
  nlohmann::json row;
};

// The PSNR and FLIP columns of every cell against `truth`.
void score(std::vector<Cell>& cells, const ImageF& truth, bool haveFlip) {
  for (Cell& c : cells) {
    c.row["psnr_cpu_db"] = psnrRgb(c.cpu, truth);
    c.row["flip_cpu"] = haveFlip ? nlohmann::json(flipCompare(truth, c.cpu).mean) : nullptr;
    if (!c.gpu) continue;
    c.row["psnr_gpu_db"] = psnrRgb(*c.gpu, truth);
    c.row["flip_gpu"] = haveFlip ? nlohmann::json(flipCompare(truth, *c.gpu).mean) : nullptr;
  }
}

double bestPsnr(const std::vector<Cell>& cells) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Cell& c : cells)
    for (const char* k : {"psnr_cpu_db", "psnr_gpu_db"})
      if (c.row[k].is_number()) best = std::max(best, c.row[k].get<double>());
  return best;
}

std::vector<Cell> renderCells(const Scene& scene, const RenderSettings& base, GpuRenderer& gpu,
                              Renderer& cpu) {
  std::vector<Method> list = methods();
  if (hasMask(scene))
    for (Method& m : maskMethods()) list.push_back(std::move(m));
  std::vector<Cell> cells;
  for (const Method& m : list) {
    RenderSettings s = base;
    s.aa = m.aa;
    Cell c;
    c.cpu = cpu.render(scene, s);  // also the warm-up of the timing
    nlohmann::json& r = c.row;
    r["method"] = m.name;
    r["samples_per_pixel"] = samplesPerPixel(m.aa);
    r["edge_grey_levels_cpu"] = edgeGreyLevels(c.cpu);
    r["cpu_ms"] = medianMs(g_runs, [&] { cpu.render(scene, s); });
    r["psnr_gpu_db"] = r["flip_gpu"] = r["edge_grey_levels_gpu"] = r["parity_max_steps"] =
        r["gpu_ms"] = nullptr;
    if (!m.cpuOnly) {  // csaa: the GPU path refuses it, its GPU columns stay empty
      c.gpu = gpu.render(scene, s);
      r["edge_grey_levels_gpu"] = edgeGreyLevels(*c.gpu);
      r["parity_max_steps"] = maxSteps(*c.gpu, c.cpu);
      r["gpu_ms"] = medianMs(g_runs, [&] { gpu.render(scene, s); });
    }
    cells.push_back(std::move(c));
  }
  return cells;
}

// The truth's own error (docs/techniques/ground-truth.md): a regular k x k grid's coverage error
// at an edge falls as 1/k, err(k) ~ err(k/2) / 2, so |T_k - T_k/2| >= err(k/2) - err(k) ~ err(k):
// the k/2 truth's distance to the k truth estimates the latter's error. While that error is
// within g_truthMargin dB of the best method's, the methods cannot be ranked against it: k
// doubles, up to 128 and kMaxTruthPixels supersampled pixels (2.1 GB of RGBA32F).
constexpr double kMaxTruthPixels = 134217728.0;

void scoreWithConvergedTruth(const Scene& scene, const RenderSettings& base,
                             std::vector<Cell>& cells, bool haveFlip, nlohmann::json& js) {
  int k = g_truthK;
  ImageF truth = renderAaGroundTruth(scene, base, k);
  ImageF half = renderAaGroundTruth(scene, base, std::max(1, k / 2));
  const double pixels = static_cast<double>(base.width) * base.height;
  for (;;) {
    score(cells, truth, haveFlip);
    const double own = psnrRgb(half, truth);
    js["truth_samples"] = k;
    js["truth_error_psnr_db"] = std::isinf(own) ? 999.0 : own;
    js["truth_error_max_steps"] = maxSteps(half, truth);
    js["truth_edge_grey_levels"] = edgeGreyLevels(truth, 1);  // every level: a dense ramp
    js["truth_margin_db"] = std::isinf(own) ? 999.0 : own - bestPsnr(cells);
    if (js["truth_margin_db"].get<double>() >= g_truthMargin || k >= 128) break;
    if (pixels * 4.0 * k * k > kMaxTruthPixels) {
      std::cerr << "moire: note: " << js["scene"].get<std::string>() << ": the " << k << "x" << k
                << " ground truth's own error is within " << g_truthMargin
                << " dB of the best method's; " << 2 * k << "x" << 2 * k
                << " would be over 2 GB: the best methods are not ranked\n";
      break;
    }
    k *= 2;
    half = std::move(truth);
    truth = renderAaGroundTruth(scene, base, k);
  }
}

int runQuality(const std::vector<std::string>& scenes) {
  if (scenes.empty()) throw InputError("", "scenes", "give at least one scene file");
  GpuRenderer gpu;
  auto cpu = makeCpuRenderer();
  nlohmann::json out;
  out["device"] = gpu.caps().name;
  out["ground_truth"] = "CPU reference, regular k x k supersampling from " +
                        std::to_string(g_truthK) + "x" + std::to_string(g_truthK) +
                        ", raised until its own error is " + fmtDb(g_truthMargin) +
                        " dB below the best method's, box filter";
  out["runs"] = g_runs;
  // NVIDIA FLIP (io/flip, LDR on the sRGB-encoded images): tools/dev installs it; without it the
  // FLIP columns are empty and say so.
  const bool haveFlip = findFlip().has_value();
  if (!haveFlip)
    std::cerr << "moire: note: NVIDIA FLIP not found (tools/dev setup installs it into .venv/, "
                 "or set MOIRE_FLIP): FLIP columns left empty\n";
  for (const std::string& path : scenes) {
    const SceneFile sf = loadSceneOrGltf(path, {});
    const Scene scene = loadSceneGltf(sf);
    RenderSettings base = sf.settings;
    base.post = PostSettings{};
    nlohmann::json js;
    js["scene"] = path;
    js["width"] = base.width;
    js["height"] = base.height;
    std::vector<Cell> cells = renderCells(scene, base, gpu, *cpu);
    scoreWithConvergedTruth(scene, base, cells, haveFlip, js);
    for (Cell& c : cells) js["methods"].push_back(std::move(c.row));
    out["scenes"].push_back(js);
  }
  if (g_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("device: %s; ground truth: %s; times: median of %d runs (wall clock)\n",
              out["device"].get<std::string>().c_str(),
              out["ground_truth"].get<std::string>().c_str(), g_runs);
  for (const auto& js : out["scenes"]) {
    std::printf(
        "\n## %s (%dx%d; ground truth %dx%d: %d edge grey levels; its error, from the k/2 "
        "truth: %s)\n\n"
        "| method | samples/px | PSNR GPU (dB) | PSNR CPU (dB) | FLIP GPU | FLIP CPU | edge greys "
        "GPU "
        "| edge greys CPU | GPU vs CPU max (steps) | GPU ms | CPU ms |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n",
        js["scene"].get<std::string>().c_str(), js["width"].get<int>(), js["height"].get<int>(),
        js["truth_samples"].get<int>(), js["truth_samples"].get<int>(),
        js["truth_edge_grey_levels"].get<int>(), truthErrorText(js).c_str());
    for (const auto& r : js["methods"]) {
      auto db = [](const nlohmann::json& v) {
        return v.is_number() ? v.get<double>() : std::numeric_limits<double>::infinity();
      };
      auto flip = [](const nlohmann::json& v) {
        char b[32];
        if (v.is_null()) return std::string("-");
        std::snprintf(b, sizeof b, "%.4f", v.get<double>());
        return std::string(b);
      };
      if (r["gpu_ms"].is_null()) {  // CPU-only method
        std::printf("| %s | %d | - | %.2f | - | %s | - | %d | - | - | %.1f |\n",
                    r["method"].get<std::string>().c_str(), r["samples_per_pixel"].get<int>(),
                    db(r["psnr_cpu_db"]), flip(r["flip_cpu"]).c_str(),
                    r["edge_grey_levels_cpu"].get<int>(), r["cpu_ms"].get<double>());
        continue;
      }
      std::printf("| %s | %d | %.2f | %.2f | %s | %s | %d | %d | %.2f | %.1f | %.1f |\n",
                  r["method"].get<std::string>().c_str(), r["samples_per_pixel"].get<int>(),
                  db(r["psnr_gpu_db"]), db(r["psnr_cpu_db"]), flip(r["flip_gpu"]).c_str(),
                  flip(r["flip_cpu"]).c_str(), r["edge_grey_levels_gpu"].get<int>(),
                  r["edge_grey_levels_cpu"].get<int>(), r["parity_max_steps"].get<double>(),
                  r["gpu_ms"].get<double>(), r["cpu_ms"].get<double>());
    }
  }
  return 0;
}

// Each pattern's positions inside one pixel, drawn as a 128 x 128 cell with a 1/8 px grid and a
// disc per sample, left to right in the order of docs/techniques/msaa-and-sample-patterns.md.
int runPatterns(const std::string& output) {
  struct P {
    SamplePattern p;
    int n;
  };
  const std::vector<P> list = {{SamplePattern::Standard, 4},  {SamplePattern::Standard, 8},
                               {SamplePattern::Standard, 16}, {SamplePattern::OrderedGrid, 4},
                               {SamplePattern::Rgss, 4},      {SamplePattern::Rgss, 16},
                               {SamplePattern::NRooks, 8},    {SamplePattern::Queens8, 8},
                               {SamplePattern::Jittered, 16}, {SamplePattern::Poisson, 16}};
  constexpr int kCell = 128, kGap = 8;
  const int cols = 5, rows = static_cast<int>((list.size() + cols - 1) / cols);
  ImageF img(kGap + cols * (kCell + kGap), kGap + rows * (kCell + kGap),
             glm::vec4(0.02f, 0.02f, 0.02f, 1.0f));
  for (size_t i = 0; i < list.size(); ++i) {
    const int ox = kGap + static_cast<int>(i % cols) * (kCell + kGap);
    const int oy = kGap + static_cast<int>(i / cols) * (kCell + kGap);
    AaSettings a;
    a.samples = list[i].n;
    a.pattern = list[i].p;
    const std::vector<glm::vec2> pos = samplePattern(a);
    for (int y = 0; y < kCell; ++y)
      for (int x = 0; x < kCell; ++x) {
        const bool line = x % (kCell / 8) == 0 || y % (kCell / 8) == 0;
        const bool centre = std::abs(x - kCell / 2) <= 1 && std::abs(y - kCell / 2) <= 1;
        glm::vec4 c =
            line ? glm::vec4(0.12f, 0.12f, 0.14f, 1.0f) : glm::vec4(0.3f, 0.3f, 0.32f, 1.0f);
        if (centre) c = glm::vec4(0.9f, 0.1f, 0.1f, 1.0f);  // the pixel centre
        for (const glm::vec2 p : pos) {
          const float dx = (static_cast<float>(x) + 0.5f) - p.x * kCell;
          const float dy = (static_cast<float>(y) + 0.5f) - p.y * kCell;
          if (dx * dx + dy * dy <= 16.0f) c = glm::vec4(1.0f);
        }
        img.set(ox + x, oy + y, c);
      }
  }
  writeImage(img, output);
  return 0;
}

}  // namespace

void addGeometryAaCommands(CLI::App& app) {
  // Extend the post-processing AA command (src/app/post_cmd.cpp) when it exists; otherwise
  // create `aa-quality` here with its positional scene list.
  try {
    g_quality = app.get_subcommand("aa-quality");
  } catch (const CLI::OptionNotFound&) {
    g_quality = app.add_subcommand("aa-quality", "Measure anti-aliasing against a ground truth");
    g_quality->add_option("scenes", g_ownScenes, "Scene files (e.g. scenes/aa_wheel.json)")
        ->required();
  }
  g_quality->add_flag("--geometry", g_geometry,
                      "Geometry AA table: none, MSAA, FSAA, emulated sample patterns vs a "
                      "1024-sample CPU ground truth (PSNR, edge grey levels, parity, time)");
  g_quality->add_flag("--json", g_json, "With --geometry: print JSON instead of the table");
  g_quality
      ->add_option("--truth-samples", g_truthK,
                   "With --geometry: the ground truth's first k x k samples per pixel (default "
                   "32; doubled while --truth-margin is not met, up to 128)")
      ->check(CLI::Range(4, 128));
  g_quality
      ->add_option("--truth-margin", g_truthMargin,
                   "With --geometry: how far (dB) the truth's own error must be below the best "
                   "method's error (default 10; 0: keep the first k)")
      ->check(CLI::Range(0.0, 60.0));
  g_quality->add_option("--geometry-runs", g_runs, "With --geometry: timed runs per cell")
      ->check(CLI::Range(1, 100));
  g_patterns = app.add_subcommand("patterns", "Draw each render.aa.pattern's sample positions");
  g_patterns->add_option("-o,--output", g_patternsOut, "Output image (.png or .exr)")->required();
}

int runGeometryAaCommands() {
  if (g_patterns && *g_patterns) return runPatterns(g_patternsOut);
  if (g_quality && *g_quality && (g_geometry || g_json)) {
    std::vector<std::string> scenes = g_ownScenes;
    if (scenes.empty()) scenes = g_quality->get_option("scenes")->as<std::vector<std::string>>();
    return runQuality(scenes);
  }
  if (g_quality && *g_quality && !g_ownScenes.empty())
    throw InputError("", "aa-quality", "give --geometry (the geometry AA table)");
  return -1;
}

}  // namespace moire

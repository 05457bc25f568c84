// moire: command-line entry point. Subcommands: render, compare, info.
// Exit codes: 0 success; 1 `compare` found the images outside the thresholds; 2 any error
// (bad input, device failure, bad flags). Errors print one line, "moire: error: ...".
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app/aa_quality_cmd.hpp"
#include "app/bake_cmd.hpp"
#include "app/batch_render.hpp"
#include "app/bench_cmd.hpp"
#include "app/check_cmd.hpp"
#include "app/envmap_cmd.hpp"
#include "app/param_cmd.hpp"
#include "app/post_cmd.hpp"
#include "app/procedural_quality_cmd.hpp"
#include "app/reliability_cmd.hpp"
#include "app/render_scene.hpp"
#include "app/taa_quality_cmd.hpp"
#include "app/texture_quality_cmd.hpp"
#include "app/view_cmd.hpp"
#include "core/error.hpp"
#include "core/limits.hpp"
#include "gpu/gpu_renderer.hpp"
#include "io/compare.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "ref/cpu_renderer.hpp"

namespace fs = std::filesystem;
using namespace moire;

namespace {

constexpr int kExitMismatch = 1;
constexpr int kExitError = 2;

// Checks the output path before any work, so a typo fails at once and nothing is written.
void checkOutputPath(const std::string& out, const std::string& flag) {
  const fs::path p(out);
  const std::string ext = p.extension().string();
  if (ext != ".png" && ext != ".exr")
    throw InputError(out, flag, "unsupported output format '" + ext + "' (use .png or .exr)");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(dir))
    throw InputError(out, flag, "output folder '" + dir.string() + "' does not exist");
}

// MOIRE_TIMING=1 (used by `moire bench --startup`): milliseconds since the process started,
// printed to stderr at each phase of `moire render` as "moire: timing: PHASE MS". The start is
// MOIRE_TIMING_T0 (CLOCK_MONOTONIC nanoseconds, set by the bench just before its fork) when
// given, else /proc/self/stat's starttime (clock ticks since boot, 10 ms steps on Linux) against
// CLOCK_BOOTTIME.
double msSinceStart() {
  if (const char* t0 = std::getenv("MOIRE_TIMING_T0"); t0 && *t0) {
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double nowNs = static_cast<double>(now.tv_sec) * 1e9 + static_cast<double>(now.tv_nsec);
    return (nowNs - std::stod(t0)) / 1e6;
  }
  std::ifstream in("/proc/self/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Field 22 (starttime) counts from the field after the command name's closing parenthesis.
  std::istringstream rest(stat.substr(stat.rfind(')') + 2));
  std::string f;
  for (int i = 3; i <= 22 && rest >> f; ++i) {
  }
  timespec now{};
  clock_gettime(CLOCK_BOOTTIME, &now);
  const double startMs = std::stod(f) * 1000.0 / static_cast<double>(sysconf(_SC_CLK_TCK));
  return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) / 1e6 - startMs;
}

void timingMark(const char* phase) {
  static const bool on = [] {
    const char* v = std::getenv("MOIRE_TIMING");
    return v && std::string(v) == "1";
  }();
  if (on) std::cerr << "moire: timing: " << phase << " " << msSinceStart() << "\n";
}

// render --truth-error: where the per-pixel standard error of a ground-truth render goes.
std::string g_truthError;

void checkTruthErrorPath() {
  if (g_truthError.empty()) return;
  checkOutputPath(g_truthError, "--truth-error");
  if (!g_truthError.ends_with(".exr"))
    throw InputError("", "--truth-error", "'" + g_truthError + "' is not an .exr path");
}

// filter = ground_truth on the CPU: the estimate's error on stderr, and with --truth-error per
// pixel as an EXR (grey; -1 where no ground-truth fragment wrote).
void reportTruthError(const Renderer& renderer) {
  const auto t = groundTruthError(renderer);
  if (!t) {
    if (!g_truthError.empty())
      throw InputError("", "--truth-error",
                       "the render has no ground-truth pixels (render.texture.filter = "
                       "ground_truth, --backend cpu)");
    return;
  }
  std::cerr << "moire: ground truth: standard error worst " << t->worst << ", mean " << t->mean
            << " (linear) over " << t->pixels << " pixels, "
            << static_cast<double>(t->samples) / t->pixels << " lookups per pixel\n";
  if (g_truthError.empty()) return;
  ImageF se(t->width, t->height);
  for (size_t i = 0; i < t->perPixel.size(); ++i)
    for (int c = 0; c < 3; ++c) se.pixels[i * 4 + static_cast<size_t>(c)] = t->perPixel[i];
  for (size_t i = 0; i < t->perPixel.size(); ++i) se.pixels[i * 4 + 3] = 1.0f;
  writeImage(se, g_truthError);
}

// moire render --frames N: the frame sequence on one renderer (its TAA history,
// render.camera_path); with --all-frames, -o is a folder and every frame is written as
// FOLDER/frame_NNNN.<format>.
struct FrameOptions {
  int frames = 1;
  bool all = false;
  std::string format = "png";
};
FrameOptions g_frames;

std::string framePath(const std::string& folder, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.", frame);
  return (fs::path(folder) / (name + g_frames.format)).string();
}

void checkFramesFolder(const std::string& output) {
  if (output.empty() || output.back() != '/')
    throw InputError(output, "-o",
                     "with --all-frames, a folder ending in / (FOLDER/frame_NNNN.png)");
  if (!fs::is_directory(output))
    throw InputError(output, "-o", "output folder '" + output + "' does not exist");
}

int cmdRender(const std::string& input, const std::string& output, const std::string& backend,
              const std::string& size, std::optional<int> device,
              std::vector<std::string> overrides, int threads) {
  if (g_frames.all)
    checkFramesFolder(output);
  else
    checkOutputPath(output, "-o");
  checkTruthErrorPath();
  if (!size.empty()) {
    const auto s = sizeOverrides(size);
    overrides.insert(overrides.end(), s.begin(), s.end());
  }
  timingMark("main");
  const LoadedScene loaded = loadSceneForRender(input, overrides);
  timingMark("scene_loaded");
  auto renderer = makeRenderer(backend, device, threads);
  timingMark("renderer_ready");                         // device, shader modules (the SPIR-V cache)
  ImageF image = renderLoadedScene(*renderer, loaded);  // pipelines, the frame
  for (int k = 1; k < g_frames.frames; ++k) {
    if (g_frames.all) writeImage(image, framePath(output, k - 1));
    image = renderLoadedFrame(*renderer, loaded, k);
  }
  timingMark("image_rendered");
  if (!g_truthError.empty() && !groundTruthError(*renderer))
    reportTruthError(*renderer);  // throws before any output is written
  const std::string last = g_frames.all ? framePath(output, g_frames.frames - 1) : output;
  writeImage(image, last);
  timingMark("image_written");
  std::cout << last << "\n";
  reportTruthError(*renderer);  // docs/techniques/ground-truth.md
  return 0;
}

// One scene to one file, as always; several scenes (or -o FOLDER/) as a batch on one renderer.
int cmdRenderAny(const std::vector<std::string>& inputs, const std::string& output,
                 const std::string& format, const std::string& backend, const std::string& size,
                 std::optional<int> device, std::vector<std::string> overrides, int threads) {
  if (g_frames.all || g_frames.frames > 1) {
    if (inputs.size() > 1)
      throw InputError(inputs[1], g_frames.all ? "--all-frames" : "--frames",
                       "renders one scene's frame sequence, not a batch");
    if (!g_frames.all && !format.empty())
      throw InputError(output, "--format", "only for a batch or --all-frames");
    if (!format.empty()) g_frames.format = format;
    return cmdRender(inputs.front(), output, backend, size, device, overrides, threads);
  }
  if (!isBatchRender(inputs.size(), output)) {
    if (!format.empty())
      throw InputError(output, "--format",
                       "only for a batch (-o FOLDER/); here the extension decides");
    return cmdRender(inputs.front(), output, backend, size, device, overrides, threads);
  }
  if (!g_truthError.empty())
    throw InputError(output, "--truth-error", "only for one scene to one file, not a batch");
  if (!size.empty()) {
    const auto s = sizeOverrides(size);
    overrides.insert(overrides.end(), s.begin(), s.end());
  }
  return runBatchRender(
      {inputs, output, format.empty() ? "png" : format, backend, overrides, device, threads});
}

int cmdCompare(const std::string& a, const std::string& b, const std::string& heatmap,
               double heatmapScale, bool json, double maxAbs, double maxFailPercent) {
  if (!heatmap.empty()) checkOutputPath(heatmap, "--heatmap");
  const ImageF ia = readImageLinear(a), ib = readImageLinear(b);
  const CompareMetrics m = compareImages(ia, ib, maxAbs, a, b);
  if (!heatmap.empty()) writeImage(differenceHeatmap(ia, ib, heatmapScale), heatmap);
  // failCount counts pixels beyond --max-abs, so this is "at most P % of pixels beyond X".
  const bool pass = m.failPercent <= maxFailPercent;
  if (json) {
    auto j = nlohmann::json::parse(m.toJson());
    j["a"] = a;
    j["b"] = b;
    j["max_fail_percent"] = maxFailPercent;
    j["pass"] = pass;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "A " << a << "\nB " << b << "\n"
              << m.toText() << (pass ? "PASS" : "FAIL") << " (max abs <= " << maxAbs
              << " or at most " << maxFailPercent << " % of pixels over it)\n";
  }
  return pass ? 0 : kExitMismatch;
}

nlohmann::json capsJson(const DeviceCaps& c, int index) {
  return {
      {"index", index},
      {"name", c.name},
      {"driver", c.driver},
      {"api_version", c.apiVersion},
      {"device_type", c.deviceType},
      {"color_sample_counts", c.colorSampleCounts},
      {"depth_sample_counts", c.depthSampleCounts},
      {"sample_locations", c.sampleLocations},
      {"sample_location_limits",
       c.sampleLocations
           ? nlohmann::json{{"sample_counts", c.sampleLocationLimits.sampleCounts},
                            {"max_grid_size",
                             {c.sampleLocationLimits.maxGridWidth,
                              c.sampleLocationLimits.maxGridHeight}},
                            {"coordinate_range",
                             {c.sampleLocationLimits.rangeMin, c.sampleLocationLimits.rangeMax}},
                            {"sub_pixel_bits", c.sampleLocationLimits.subPixelBits},
                            {"variable", c.sampleLocationLimits.variable}}
           : nlohmann::json(nullptr)},
      {"sampler_anisotropy", c.samplerAnisotropy},
      {"max_sampler_anisotropy", c.maxSamplerAnisotropy},
      {"sub_pixel_precision_bits", c.subPixelPrecisionBits},
      {"sub_texel_precision_bits", c.subTexelPrecisionBits},
      {"mipmap_precision_bits", c.mipmapPrecisionBits},
      {"max_image_dimension_2d", c.maxImageDimension2D}};
}

int cmdInfo(bool json) {
  const std::vector<DeviceCaps> devices = enumerateDevices();
  if (json) {
    nlohmann::json arr = nlohmann::json::array();
    for (size_t i = 0; i < devices.size(); ++i)
      arr.push_back(capsJson(devices[i], static_cast<int>(i)));
    std::cout << nlohmann::json{{"devices", arr}}.dump(2) << "\n";
    return 0;
  }
  for (size_t i = 0; i < devices.size(); ++i) {
    const DeviceCaps& c = devices[i];
    std::cout << "device " << i << ": " << c.name << " (" << c.deviceType << ")\n"
              << "  driver                      " << c.driver << "\n"
              << "  Vulkan API                  " << c.apiVersion << "\n"
              << "  MSAA sample counts, colour  " << joinInts(c.colorSampleCounts) << "\n"
              << "  MSAA sample counts, depth   " << joinInts(c.depthSampleCounts) << "\n"
              << "  VK_EXT_sample_locations     "
              << (c.sampleLocations
                      ? "yes, counts " + joinInts(c.sampleLocationLimits.sampleCounts) + ", 1/" +
                            std::to_string(1 << c.sampleLocationLimits.subPixelBits) + " px"
                      : std::string("no"))
              << "\n"
              << "  sampler anisotropy          "
              << (c.samplerAnisotropy
                      ? "yes, max " + std::to_string(static_cast<int>(c.maxSamplerAnisotropy))
                      : std::string("no"))
              << "\n"
              << "  subPixelPrecisionBits       " << c.subPixelPrecisionBits << "\n"
              << "  subTexelPrecisionBits       " << c.subTexelPrecisionBits << "\n"
              << "  mipmapPrecisionBits         " << c.mipmapPrecisionBits << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"moire: a Vulkan reference renderer for texture mapping and anti-aliasing"};
  app.require_subcommand(1);

  std::vector<std::string> inputs;
  std::string output, backend = "gpu", size, format;
  std::vector<std::string> overrides;
  std::optional<int> device;
  int threads = 0;
  auto* render = app.add_subcommand("render", "Render a scene file or a glTF to PNG or EXR");
  render
      ->add_option("input", inputs,
                   "Scene files (.json) or glTFs (.gltf, .glb); several: a batch on one device")
      ->required();
  render
      ->add_option("-o,--output", output,
                   "Output image (.png: 8-bit sRGB, .exr: linear float), or a folder (ending in "
                   "/) for a batch: FOLDER/<scene name>.png")
      ->required();
  render->add_option("--format", format, "A batch's output format (default png)")
      ->check(CLI::IsMember({"png", "exr"}));
  render->add_option("--backend", backend, "gpu (Vulkan) or cpu (the reference)")
      ->check(CLI::IsMember({"gpu", "cpu"}));
  render->add_option("--size", size, "Image size WIDTHxHEIGHT (overrides image.width/height)");
  render->add_option("--device", device, "Vulkan device index (see `moire info`)");
  render->add_option("--set", overrides, "Override a scene-file field: key=value (repeatable)");
  render->add_option("--threads", threads, "CPU reference threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  render
      ->add_option("--frames", g_frames.frames,
                   "Render a sequence of N frames on one renderer (render.camera_path, "
                   "render.post.method = taa's history); -o gets the last")
      ->check(CLI::Range(1, 100000));
  render->add_flag("--all-frames", g_frames.all,
                   "With --frames: -o is a folder (ending in /) receiving every frame as "
                   "frame_NNNN.png (or --format)");
  render->add_option("--truth-error", g_truthError,
                     "With filter = ground_truth on the CPU: write each pixel's standard error "
                     "(linear, grey; -1: not a ground-truth pixel) to this .exr");

  std::string a, b, heatmap;
  bool json = false;
  double maxAbs = 0.0, maxFailPercent = 0.0, heatmapScale = 0.0;
  auto* compare = app.add_subcommand(
      "compare", "Compare two images (exit 0 within thresholds, 1 not, 2 error)");
  compare->add_option("a", a, "First image")->required();
  compare->add_option("b", b, "Second image")->required();
  compare->add_option("--heatmap", heatmap, "Write a difference heat map (.png or .exr)");
  compare
      ->add_option("--heatmap-scale", heatmapScale,
                   "Difference shown as white in the heat map (default: the largest one)")
      ->check(CLI::NonNegativeNumber);
  compare->add_flag("--json", json, "Print the metrics as JSON");
  compare->add_option("--max-abs", maxAbs, "Per-channel difference a pixel may have (linear, 0..1)")
      ->check(CLI::NonNegativeNumber);
  compare
      ->add_option("--max-fail-percent", maxFailPercent,
                   "Percentage of pixels allowed beyond --max-abs")
      ->check(CLI::Range(0.0, 100.0));

  bool infoJson = false;
  auto* info = app.add_subcommand("info", "List Vulkan devices and what they support");
  info->add_flag("--json", infoJson, "Print as JSON");

  auto* envmap = addEnvmapCommand(app);
  addPostCommands(app);  // moire post, moire aa-quality
  auto* textureQuality = addTextureQualityCommand(app);
  auto* proceduralQuality = addProceduralQualityCommand(app);  // moire procedural-quality
  auto* taaQuality = addTaaQualityCommand(app);                // moire taa-quality

  addParamCommand(app);        // moire param stats|solve
  addBakeCommand(app);         // moire bake lightmap
  addGeometryAaCommands(app);  // aa-quality --geometry, patterns; after the others
  addBenchCommand(app);        // moire bench
  addReliabilityFlags(app);    // limits, --timeout
  addSoakCommand(app);         // hidden `moire soak`
  addViewCommand(app);         // moire view
  addCheckCommand(app);        // moire check MANIFEST

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // "A subcommand is required" for `moire paint x`: name the word that is not a command.
    if (app.get_subcommands().empty() && dynamic_cast<const CLI::RequiredError*>(&e)) {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands({}))
        if (!sub->get_group().empty()) names += (names.empty() ? "" : ", ") + sub->get_name();
      if (argc > 1 && argv[1][0] != '-')
        std::cerr << "moire: error: unknown command '" << argv[1] << "' (commands: " << names
                  << ")\n";
      else
        std::cerr << "moire: error: a command is required (commands: " << names << ")\n";
      return kExitError;
    }
    // CLI11's range checks print the upper bound of NonNegativeNumber/PositiveNumber as
    // DBL_MAX written out in full (300 digits); say what is meant instead.
    static const std::regex unbounded(R"(not in range (-?[0-9]+)(?:\.0+)? to 1797[0-9]+\.0+)");
    std::cerr << "moire: error: "
              << std::regex_replace(std::string(e.what()), unbounded,
                                    "is out of range: must be at least $1")
              << "\n";
    return kExitError;
  }

  try {
    applyReliabilityFlags();
    if (const int rc = runSoakCommand(); rc >= 0) return rc;
    if (*render)
      return cmdRenderAny(inputs, output, format, backend, size, device, overrides, threads);
    if (const int rc = runCheckCommand(); rc >= 0) return rc;
    if (*compare) return cmdCompare(a, b, heatmap, heatmapScale, json, maxAbs, maxFailPercent);
    if (*info) return cmdInfo(infoJson);
    if (*envmap) return runEnvmapCommand();
    if (const int rc = runGeometryAaCommands(); rc >= 0) return rc;
    if (const int rc = runPostCommands(); rc >= 0) return rc;
    if (*textureQuality) return runTextureQualityCommand();
    if (*proceduralQuality) return runProceduralQualityCommand();
    if (*taaQuality) return runTaaQualityCommand();
    if (const int rc = runBenchCommand(); rc >= 0) return rc;
    if (const int rc = runViewCommand(); rc >= 0) return rc;
    if (const int rc = runParamCommand(); rc >= 0) return rc;
    if (const int rc = runBakeCommand(); rc >= 0) return rc;
  } catch (const InputError& e) {
    std::cerr << "moire: error: " << e.what() << "\n";
    return kExitError;
  } catch (const DeviceError& e) {
    std::cerr << "moire: error: " << e.what() << "\n";
    return kExitError;
  } catch (const std::exception& e) {
    std::cerr << "moire: internal error: " << e.what() << "\n";
    return kExitError;
  }
  return kExitError;
}

#include "app/taa_quality_cmd.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/aa_metrics.hpp"
#include "core/camera_path.hpp"
#include "core/error.hpp"
#include "gpu/gpu_renderer.hpp"
#include "io/flip.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "ref/cpu_renderer.hpp"

namespace moire {
namespace {

using json = nlohmann::json;

struct Args {
  std::vector<std::string> scenes;
  int frames = 16;
  int truthK = 16;
  std::string size;
  std::string images;
  bool json = false;
};
Args g_args;

struct Method {
  std::string name;
  AaSettings aa;
  PostSettings post;
};

std::vector<Method> singleFrameMethods() {
  AaSettings none;
  none.method = AaMethod::None;
  AaSettings msaa;
  msaa.samples = 4;
  AaSettings fsaa;
  fsaa.method = AaMethod::Fsaa;
  fsaa.fsaaFactor = 2;
  PostSettings smaa;
  smaa.method = PostMethod::Smaa;
  return {{"none", none, {}},
          {"msaa 4x", msaa, {}},
          {"fsaa 2x", fsaa, {}},
          {"smaa (high)", none, smaa}};
}

RenderSettings taaOf(RenderSettings s) {
  s.aa = AaSettings{};
  s.aa.method = AaMethod::None;
  s.post.method = PostMethod::Taa;  // the scene's render.post.taa fields, or the defaults
  return s;
}

RenderSettings withLodBias(RenderSettings s) {
  s.texture.lodBias = s.texture.lodBias.value_or(0.0f) - 1.0f;
  return s;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Mean gradient magnitude (forward differences of the luminance, linear), a sharpness measure:
// a blurred image has less of it than the truth.
double gradientEnergy(const ImageF& img) {
  const auto lum = [&](int x, int y) {
    const glm::vec4 c = img.at(x, y);
    return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
  };
  double sum = 0.0;
  for (int y = 0; y + 1 < img.height; ++y)
    for (int x = 0; x + 1 < img.width; ++x)
      sum += std::hypot(lum(x + 1, y) - lum(x, y), lum(x, y + 1) - lum(x, y));
  return sum / std::max(1.0, static_cast<double>(img.width - 1) * (img.height - 1));
}

std::string stemOf(const std::string& p) {
  return std::filesystem::path(p).stem().string();
}

void save(const ImageF& img, const std::string& path, const std::string& what) {
  if (g_args.images.empty()) return;
  writeImage(img, g_args.images + "/" + stemOf(path) + "-" + what + ".png");
}

// Static camera: the methods of one frame, then TAA's frames 0..N-1 scored at powers of two.
json staticStudy(const std::string& path, const Scene& scene, const RenderSettings& base,
                 GpuRenderer& gpu, bool haveFlip) {
  const ImageF truth = renderAaGroundTruth(scene, base, g_args.truthK);
  save(truth, path, "truth");
  json rows = json::array();
  for (const Method& m : singleFrameMethods()) {
    RenderSettings s = base;
    s.aa = m.aa;
    s.post = m.post;
    (void)gpu.render(scene, s);  // warm-up: pipelines
    const auto t0 = std::chrono::steady_clock::now();
    const ImageF img = gpu.render(scene, s);
    json r{{"method", m.name}, {"ms_per_frame", msSince(t0)}, {"psnr_db", psnrRgb(img, truth)}};
    r["flip"] = haveFlip ? json(flipCompare(truth, img).mean) : json(nullptr);
    rows.push_back(r);
    save(img, path, m.name.substr(0, m.name.find(' ')));
  }
  const RenderSettings t = taaOf(base);
  (void)gpu.render(scene, t);  // warm-up
  double ms = 0.0;
  for (int k = 0; k < g_args.frames; ++k) {
    RenderSettings f = t;
    f.frameIndex = k;
    const auto t0 = std::chrono::steady_clock::now();
    const ImageF img = gpu.render(scene, f);
    ms += msSince(t0);
    const int n = k + 1;
    if ((n & (n - 1)) != 0 && n != g_args.frames) continue;
    json r{{"method", "taa, " + std::to_string(n) + " frame" + (n > 1 ? "s" : "")},
           {"frames", n},
           {"ms_per_frame", ms / n},
           {"psnr_db", psnrRgb(img, truth)}};
    r["flip"] = haveFlip ? json(flipCompare(truth, img).mean) : json(nullptr);
    rows.push_back(r);
    if (n == g_args.frames) save(img, path, "taa");
  }
  // The jitter averages texture samples over the pixel on top of the mip chain's own prefilter:
  // TAA with the texture LOD biased by -1 (as engines pair TAA with a negative mip bias).
  RenderSettings b = withLodBias(t);
  ImageF img;
  for (int k = 0; k < g_args.frames; ++k) {
    b.frameIndex = k;
    img = gpu.render(scene, b);
  }
  json r{{"method", "taa, " + std::to_string(g_args.frames) + " frames, lod bias -1"},
         {"frames", g_args.frames},
         {"ms_per_frame", nullptr},
         {"psnr_db", psnrRgb(img, truth)}};
  r["flip"] = haveFlip ? json(flipCompare(truth, img).mean) : json(nullptr);
  rows.push_back(r);
  return rows;
}

// Moving camera (render.camera_path): no AA, MSAA 4x and TAA over the same frames, each frame
// against its own truth; the last frame's FLIP and sharpness.
json movingStudy(const std::string& path, const Scene& scene, const RenderSettings& base,
                 GpuRenderer& gpu, bool haveFlip) {
  std::vector<Method> list = singleFrameMethods();
  list.resize(2);  // none, msaa 4x
  json out;
  // The methods, then TAA, then TAA with the LOD bias -1 (withLodBias).
  const size_t kinds = list.size() + 2;
  std::vector<std::vector<double>> psnr(kinds);
  std::vector<ImageF> last(kinds);
  // Each method's frames in order on the one renderer (TAA's history is the renderer's: two TAA
  // sequences must not interleave), against the truth of each frame.
  std::vector<ImageF> truths;
  for (int k = 0; k < g_args.frames; ++k)
    truths.push_back(renderAaGroundTruth(scene, settingsAtFrame(base, k), g_args.truthK));
  for (size_t m = 0; m < kinds; ++m)
    for (int k = 0; k < g_args.frames; ++k) {
      RenderSettings s = settingsAtFrame(base, k);
      if (m < list.size()) {
        s.aa = list[m].aa;
        s.post = list[m].post;
      } else {
        s = m == list.size() ? taaOf(s) : withLodBias(taaOf(s));
      }
      last[m] = gpu.render(scene, s);
      psnr[m].push_back(psnrRgb(last[m], truths[static_cast<size_t>(k)]));
    }
  const ImageF& truth = truths.back();
  save(truth, path, "moving-truth");
  const double truthEnergy = gradientEnergy(truth);
  for (size_t m = 0; m < kinds; ++m) {
    const std::string name = m < list.size()    ? list[m].name
                             : m == list.size() ? "taa"
                                                : "taa, lod bias -1";
    // After the history has filled (the second half of the frames): TAA's steady state.
    double mean = 0.0;
    const size_t from = psnr[m].size() / 2;
    for (size_t k = from; k < psnr[m].size(); ++k) mean += psnr[m][k];
    mean /= static_cast<double>(psnr[m].size() - from);
    json r{{"method", name},
           {"psnr_per_frame_db", psnr[m]},
           {"mean_psnr_second_half_db", mean},
           {"sharpness_last", gradientEnergy(last[m]) / std::max(truthEnergy, 1e-12)}};
    r["flip_last"] = haveFlip ? json(flipCompare(truth, last[m]).mean) : json(nullptr);
    out.push_back(r);
    save(last[m], path,
         "moving-" + (m > list.size() ? "taa_bias" : name.substr(0, name.find(' '))));
  }
  return out;
}

json runScene(const std::string& path, GpuRenderer& gpu, bool haveFlip) {
  const SceneFile sf = loadSceneOrGltf(path, {});
  const Scene scene = loadSceneGltf(sf);
  RenderSettings base = sf.settings;
  base.post.method = PostMethod::None;
  if (!g_args.size.empty()) {
    char tail = 0;
    if (std::sscanf(g_args.size.c_str(), "%dx%d%c", &base.width, &base.height, &tail) != 2 ||
        base.width < 8 || base.height < 8 || base.width > 4096 || base.height > 4096)
      throw InputError("", "--size", "'" + g_args.size + "' is not WIDTHxHEIGHT in [8, 4096]");
  }
  json js{{"scene", path}, {"width", base.width}, {"height", base.height}};
  RenderSettings still = base;
  still.cameraPath = CameraPath{};
  still.camera = cameraAtFrame(base, 0);
  js["static"] = staticStudy(path, scene, still, gpu, haveFlip);
  if (base.cameraPath.type != CameraPathType::None)
    js["moving"] = movingStudy(path, scene, base, gpu, haveFlip);
  return js;
}

std::string fmt(const json& v, const char* f) {
  if (v.is_null()) return "-";
  char b[32];
  std::snprintf(b, sizeof b, f, v.get<double>());
  return b;
}

void printTables(const json& out) {
  std::printf("device: %s; ground truth: %s; frames: %d\n",
              out["device"].get<std::string>().c_str(),
              out["ground_truth"].get<std::string>().c_str(), out["frames"].get<int>());
  for (const json& js : out["scenes"]) {
    std::printf(
        "\n## %s (%dx%d), static camera\n\n| method | PSNR (dB) | FLIP | ms / frame |\n"
        "|---|---|---|---|\n",
        js["scene"].get<std::string>().c_str(), js["width"].get<int>(), js["height"].get<int>());
    for (const json& r : js["static"])
      std::printf("| %s | %s | %s | %s |\n", r["method"].get<std::string>().c_str(),
                  fmt(r["psnr_db"], "%.2f").c_str(), fmt(r["flip"], "%.4f").c_str(),
                  fmt(r["ms_per_frame"], "%.1f").c_str());
    if (!js.contains("moving")) continue;
    std::printf(
        "\n## %s, moving camera (render.camera_path)\n\n| method | PSNR per frame (dB) | "
        "mean PSNR, 2nd half (dB) | FLIP, last frame | sharpness, last frame |\n"
        "|---|---|---|---|---|\n",
        js["scene"].get<std::string>().c_str());
    for (const json& r : js["moving"]) {
      std::string per;
      for (const json& v : r["psnr_per_frame_db"]) {
        if (!per.empty()) per += ' ';
        per += fmt(v, "%.1f");
      }
      std::printf("| %s | %s | %s | %s | %s |\n", r["method"].get<std::string>().c_str(),
                  per.c_str(), fmt(r["mean_psnr_second_half_db"], "%.2f").c_str(),
                  fmt(r["flip_last"], "%.4f").c_str(), fmt(r["sharpness_last"], "%.3f").c_str());
    }
  }
}

}  // namespace

CLI::App* addTaaQualityCommand(CLI::App& app) {
  CLI::App* c = app.add_subcommand(
      "taa-quality", "Temporal AA: convergence (static) and ghosting / blur (moving) vs the truth");
  c->add_option(
      "scenes", g_args.scenes,
      "Scene files (default: scenes/aa_wheel.json, aa_thin.json, aa_near_horizontal.json, "
      "taa_floor.json)");
  c->add_option("--frames", g_args.frames, "Frames of the TAA sequences (default 16)")
      ->check(CLI::Range(1, 256));
  c->add_option("--truth-samples", g_args.truthK,
                "The ground truth's k x k samples per pixel (default 16)")
      ->check(CLI::Range(2, 64));
  c->add_option("--size", g_args.size, "WIDTHxHEIGHT instead of the scene's image size");
  c->add_option("--images", g_args.images,
                "Folder for <scene>-<method>.png (GPU renders) and <scene>-truth.png");
  c->add_flag("--json", g_args.json, "Print JSON instead of the tables");
  return c;
}

int runTaaQualityCommand() {
  std::vector<std::string> scenes = g_args.scenes;
  if (scenes.empty())
    scenes = {"scenes/aa_wheel.json", "scenes/aa_thin.json", "scenes/aa_near_horizontal.json",
              "scenes/taa_floor.json", "scenes/taa_cube.json"};
  if (!g_args.images.empty()) std::filesystem::create_directories(g_args.images);
  GpuRenderer gpu;
  const bool haveFlip = findFlip().has_value();
  if (!haveFlip)
    std::cerr << "moire: note: NVIDIA FLIP not found (tools/dev setup installs it into .venv/, "
                 "or set MOIRE_FLIP): FLIP columns left empty\n";
  json out{{"device", gpu.caps().name},
           {"frames", g_args.frames},
           {"ground_truth", "CPU reference, " + std::to_string(g_args.truthK) + "x" +
                                std::to_string(g_args.truthK) +
                                " regular supersampling, box filter, unjittered camera"}};
  for (const std::string& path : scenes) out["scenes"].push_back(runScene(path, gpu, haveFlip));
  if (g_args.json)
    std::cout << out.dump(2) << "\n";
  else
    printTables(out);
  return 0;
}

}  // namespace moire

#include "app/procedural_quality_cmd.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/aa_metrics.hpp"
#include "core/edge_mask.hpp"
#include "core/error.hpp"
#include "gpu/gpu_renderer.hpp"
#include "io/flip.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "ref/cpu_renderer.hpp"

namespace moire {
namespace {

struct Args {
  std::vector<std::string> scenes;
  bool json = false;
  int truthK = 32;
  std::string images;
  std::string size;  // WxH instead of the scene's image size (tests, quick looks)
};
Args g_args;

struct Method {
  std::string name;
  AaSettings aa;
  PostSettings post;
  bool analytic = false;  // every procedural block's filter = analytic
};

AaSettings fsaa(int k) {
  AaSettings a;
  a.method = AaMethod::Fsaa;
  a.fsaaFactor = k;
  return a;
}

std::vector<Method> methods() {
  AaSettings none;
  none.method = AaMethod::None;
  AaSettings msaa;
  msaa.samples = 4;  // lavapipe offers 1 and 4
  AaSettings perSample = msaa;
  perSample.sampleShading = true;
  PostSettings fxaa;
  fxaa.method = PostMethod::Fxaa;
  PostSettings smaa;
  smaa.method = PostMethod::Smaa;
  smaa.smaa.preset = SmaaPreset::High;
  return {{"none", none, {}, false},
          {"msaa 4x", msaa, {}, false},
          {"msaa 4x + sample shading", perSample, {}, false},
          {"fsaa 2x", fsaa(2), {}, false},
          {"fsaa 3x", fsaa(3), {}, false},
          {"fxaa", none, fxaa, false},
          {"smaa high", none, smaa, false},
          {"analytic prefilter", none, {}, true},
          {"analytic prefilter + msaa 4x", msaa, {}, true}};
}

Scene withFilter(Scene scene, ProceduralFilter f) {
  for (Material& m : scene.materials) m.procedural.filter = f;
  return scene;
}

// The masks the error is split by: geometric edges (an ID render at 4x the size, one sample per
// pixel: pixels whose 4x4 block holds more than one primitive, dilated by one pixel), and the
// rest split by image row into the near interior (the bottom 40 %: the floor close to the
// camera, its pattern magnified or resolved) and the far interior (towards the horizon, where a
// pixel covers many cells).
struct Masks {
  std::vector<uint8_t> edge, nearInterior, farInterior;
};
Masks makeMasks(const Scene& scene, const RenderSettings& base, Renderer& cpu) {
  constexpr int kId = 4;
  RenderSettings id = base;
  id.width *= kId;
  id.height *= kId;
  id.aa = AaSettings{};
  id.aa.method = AaMethod::None;
  id.background = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  Masks m;
  m.edge = geometricEdgeMask(cpu.render(idScene(scene), id), kId, 1);
  m.nearInterior.assign(m.edge.size(), 0);
  m.farInterior.assign(m.edge.size(), 0);
  const int nearRow = base.height * 3 / 5;
  for (int y = 0; y < base.height; ++y)
    for (int x = 0; x < base.width; ++x) {
      const size_t i = static_cast<size_t>(y) * static_cast<size_t>(base.width) + x;
      if (m.edge[i]) continue;
      (y >= nearRow ? m.nearInterior : m.farInterior)[i] = 1;
    }
  return m;
}

size_t count(const std::vector<uint8_t>& m) {
  return static_cast<size_t>(std::count(m.begin(), m.end(), uint8_t{1}));
}

// Detail kept in the near interior: the summed absolute differences between horizontal and
// vertical neighbours (linear RGB) of `img` over those of the truth, on pixel pairs that both lie
// in the near interior. 1: as much local contrast as the truth; below 1: blurred; above 1: extra
// edges (aliasing).
double detailRatio(const ImageF& img, const ImageF& truth, const std::vector<uint8_t>& mask) {
  double a = 0.0, b = 0.0;
  const auto in = [&](int x, int y) {
    return mask[static_cast<size_t>(y) * static_cast<size_t>(img.width) + x] != 0;
  };
  for (int y = 0; y + 1 < img.height; ++y)
    for (int x = 0; x + 1 < img.width; ++x) {
      if (!in(x, y)) continue;
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        if (!in(x + dx, y + dy)) continue;
        const glm::vec4 gi = glm::abs(img.at(x + dx, y + dy) - img.at(x, y));
        const glm::vec4 gt = glm::abs(truth.at(x + dx, y + dy) - truth.at(x, y));
        a += gi.r + gi.g + gi.b;
        b += gt.r + gt.g + gt.b;
      }
    }
  return b > 0.0 ? a / b : 0.0;
}

nlohmann::json scoreRow(const ImageF& img, const ImageF& truth, const Masks& masks, bool haveFlip) {
  nlohmann::json r;
  r["psnr_db"] = psnrRgb(img, truth);
  r["flip"] = haveFlip ? nlohmann::json(flipCompare(truth, img).mean) : nullptr;
  r["edge_steps"] = maskedErrorSteps(img, truth, masks.edge);
  r["near_interior_steps"] = maskedErrorSteps(img, truth, masks.nearInterior);
  r["far_interior_steps"] = maskedErrorSteps(img, truth, masks.farInterior);
  r["near_detail_ratio"] = detailRatio(img, truth, masks.nearInterior);
  return r;
}

std::string stemOf(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

std::string fileName(const std::string& method) {
  std::string s = method;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

nlohmann::json runScene(const std::string& path, GpuRenderer& gpu, Renderer& cpu, bool haveFlip) {
  const SceneFile sf = loadSceneOrGltf(path, {});
  const Scene scene = withFilter(loadSceneGltf(sf), ProceduralFilter::None);
  const auto has = [&](bool (*f)(const Material&)) {
    return std::any_of(scene.materials.begin(), scene.materials.end(), f);
  };
  const bool procedural = has([](const Material& m) { return m.procedural.enabled(); });
  if (!procedural && !has([](const Material& m) { return m.relief.enabled(); }))
    throw InputError(path, "materials", "no material has a procedural or relief block");
  RenderSettings base = sf.settings;
  base.post = PostSettings{};
  if (!g_args.size.empty()) {
    char tail = 0;
    if (std::sscanf(g_args.size.c_str(), "%dx%d%c", &base.width, &base.height, &tail) != 2 ||
        base.width < 8 || base.height < 8 || base.width > 4096 || base.height > 4096)
      throw InputError("", "--size", "'" + g_args.size + "' is not WIDTHxHEIGHT in [8, 4096]");
  }
  const Scene analytic = withFilter(scene, ProceduralFilter::Analytic);
  // The truth: the point-sampled pattern box-filtered over each pixel by k x k supersampling on
  // the CPU; its own error estimated by the k/2 truth (docs/techniques/ground-truth.md).
  const int k = g_args.truthK;
  const ImageF truth = renderAaGroundTruth(scene, base, k);
  const ImageF half = renderAaGroundTruth(scene, base, std::max(1, k / 2));
  const Masks masks = makeMasks(scene, base, cpu);
  nlohmann::json js;
  js["scene"] = path;
  js["width"] = base.width;
  js["height"] = base.height;
  js["truth_samples"] = k;
  js["truth_error"] = scoreRow(half, truth, masks, false);
  js["edge_pixels"] = count(masks.edge);
  js["near_interior_pixels"] = count(masks.nearInterior);
  js["far_interior_pixels"] = count(masks.farInterior);
  if (!g_args.images.empty()) {
    std::filesystem::create_directories(g_args.images);
    writeImage(truth, g_args.images + "/" + stemOf(path) + "-truth.png");
  }
  for (const Method& m : methods()) {
    // The analytic prefilter is the procedural patterns'; a relief-only scene has none to switch.
    if (m.analytic && !procedural) continue;
    RenderSettings s = base;
    s.aa = m.aa;
    s.post = m.post;
    const Scene& sc = m.analytic ? analytic : scene;
    const ImageF g = gpu.render(sc, s);
    const ImageF c = cpu.render(sc, s);
    nlohmann::json r = scoreRow(g, truth, masks, haveFlip);
    r["method"] = m.name;
    r["cpu"] = scoreRow(c, truth, masks, false);
    r["psnr_cpu_db"] = r["cpu"]["psnr_db"];
    js["methods"].push_back(r);
    if (!g_args.images.empty())
      writeImage(g, g_args.images + "/" + stemOf(path) + "-" + fileName(m.name) + ".png");
  }
  return js;
}

void printTable(const nlohmann::json& out) {
  std::printf("device: %s; ground truth: %s; cost: moire bench (config procedural_analytic)\n",
              out["device"].get<std::string>().c_str(),
              out["ground_truth"].get<std::string>().c_str());
  const auto flip = [](const nlohmann::json& v) {
    char b[32];
    if (v.is_null()) return std::string("-");
    std::snprintf(b, sizeof b, "%.4f", v.get<double>());
    return std::string(b);
  };
  for (const auto& js : out["scenes"]) {
    const auto& te = js["truth_error"];
    std::printf(
        "\n## %s (%dx%d; truth %dx%d per pixel; its own error from the %dx%d truth: PSNR "
        "%.1f dB, edge %.2f, near %.2f, far %.2f steps; pixels: %d edge, %d near, %d far)\n\n"
        "| method | PSNR (dB) | FLIP | edge error (steps) | near interior (steps) | far "
        "interior (steps) | near detail (vs truth) | PSNR CPU (dB) |\n"
        "|---|---|---|---|---|---|---|---|\n",
        js["scene"].get<std::string>().c_str(), js["width"].get<int>(), js["height"].get<int>(),
        js["truth_samples"].get<int>(), js["truth_samples"].get<int>(),
        std::max(1, js["truth_samples"].get<int>() / 2),
        std::max(1, js["truth_samples"].get<int>() / 2), te["psnr_db"].get<double>(),
        te["edge_steps"].get<double>(), te["near_interior_steps"].get<double>(),
        te["far_interior_steps"].get<double>(), js["edge_pixels"].get<int>(),
        js["near_interior_pixels"].get<int>(), js["far_interior_pixels"].get<int>());
    for (const auto& r : js["methods"])
      std::printf("| %s | %.2f | %s | %.2f | %.2f | %.2f | %.3f | %.2f |\n",
                  r["method"].get<std::string>().c_str(), r["psnr_db"].get<double>(),
                  flip(r["flip"]).c_str(), r["edge_steps"].get<double>(),
                  r["near_interior_steps"].get<double>(), r["far_interior_steps"].get<double>(),
                  r["near_detail_ratio"].get<double>(), r["psnr_cpu_db"].get<double>());
    // The reference's own renders, scored the same way (the GPU's sample-rate shading row can
    // differ: docs/techniques/procedural-textures.md).
    std::printf(
        "\n| method, CPU reference | PSNR (dB) | edge error (steps) | near interior "
        "(steps) | far interior (steps) | near detail (vs truth) |\n|---|---|---|---|---|---|\n");
    for (const auto& r : js["methods"])
      std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.3f |\n",
                  r["method"].get<std::string>().c_str(), r["cpu"]["psnr_db"].get<double>(),
                  r["cpu"]["edge_steps"].get<double>(),
                  r["cpu"]["near_interior_steps"].get<double>(),
                  r["cpu"]["far_interior_steps"].get<double>(),
                  r["cpu"]["near_detail_ratio"].get<double>());
  }
}

}  // namespace

CLI::App* addProceduralQualityCommand(CLI::App& app) {
  CLI::App* c = app.add_subcommand(
      "procedural-quality",
      "Procedural textures and relief mapping: AA methods and the analytic prefilter vs a "
      "supersampled truth");
  c->add_option("scenes", g_args.scenes,
                "Scene files with a procedural or relief material (default: "
                "scenes/procedural_{checker,stripes,noise}.json)");
  c->add_flag("--json", g_args.json, "Print JSON instead of the table");
  c->add_option("--truth-samples", g_args.truthK,
                "The ground truth's k x k samples per pixel (default 32)")
      ->check(CLI::Range(2, 64));
  c->add_option("--size", g_args.size, "WIDTHxHEIGHT instead of the scene's image size");
  c->add_option("--images", g_args.images,
                "Folder for <scene>-truth.png and <scene>-<method>.png (GPU renders)");
  return c;
}

int runProceduralQualityCommand() {
  std::vector<std::string> scenes = g_args.scenes;
  if (scenes.empty())
    scenes = {"scenes/procedural_checker.json", "scenes/procedural_stripes.json",
              "scenes/procedural_noise.json"};
  GpuRenderer gpu;
  auto cpu = makeCpuRenderer();
  const bool haveFlip = findFlip().has_value();
  if (!haveFlip)
    std::cerr << "moire: note: NVIDIA FLIP not found (tools/dev setup installs it into .venv/, "
                 "or set MOIRE_FLIP): FLIP column left empty\n";
  nlohmann::json out;
  out["device"] = gpu.caps().name;
  out["ground_truth"] = "CPU reference, " + std::to_string(g_args.truthK) + "x" +
                        std::to_string(g_args.truthK) +
                        " regular supersampling of the point-sampled pattern, box filter";
  for (const std::string& path : scenes)
    out["scenes"].push_back(runScene(path, gpu, *cpu, haveFlip));
  if (g_args.json)
    std::cout << out.dump(2) << "\n";
  else
    printTable(out);
  return 0;
}

}  // namespace moire

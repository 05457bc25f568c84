#include "app/texture_quality_cmd.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "gpu/gpu_renderer.hpp"
#include "io/compare.hpp"
#include "io/flip.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "ref/cpu_renderer.hpp"

namespace fs = std::filesystem;

namespace moire {

namespace {

struct Options {
  std::string scene = "scenes/checker_floor.json";
  bool json = false;
  std::string size;
  std::string images;     // folder for <filter>-gpu.png / -cpu.png / ground_truth.png
  std::string mipImages;  // file for the mip-filter picture (docs/techniques/mip-generation.md)
  std::optional<int> device;
};
Options g_opt;
CLI::App* g_cmd = nullptr;

// One filter configuration: a name and the render.texture fields that select it.
struct FilterRun {
  const char* name;
  const char* what;
  std::vector<std::string> set;
};

const std::vector<FilterRun>& filterRuns() {
  static const std::vector<FilterRun> runs = {
      {"point",
       "hardware NEAREST, level 0 only",
       {"render.texture.mag_filter=nearest", "render.texture.min_filter=nearest"}},
      {"bilinear",
       "hardware LINEAR, level 0 only",
       {"render.texture.mag_filter=linear", "render.texture.min_filter=linear"}},
      {"trilinear",
       "hardware LINEAR_MIPMAP_LINEAR",
       {"render.texture.mag_filter=linear", "render.texture.min_filter=linear_mip_linear"}},
      // The mip filters (render.texture.mip_generation / mip_filter) under trilinear: the blit
      // chain above, then the compute shader's exact box and Lanczos-3.
      {"trilinear-compute-box",
       "hardware trilinear, mips by compute, box",
       {"render.texture.mag_filter=linear", "render.texture.min_filter=linear_mip_linear",
        "render.texture.mip_generation=compute", "render.texture.mip_filter=box"}},
      {"trilinear-compute-lanczos",
       "hardware trilinear, mips by compute, Lanczos-3",
       {"render.texture.mag_filter=linear", "render.texture.min_filter=linear_mip_linear",
        "render.texture.mip_generation=compute", "render.texture.mip_filter=lanczos"}},
      {"aniso16",
       "hardware trilinear + maxAnisotropy 16",
       {"render.texture.mag_filter=linear", "render.texture.min_filter=linear_mip_linear",
        "render.texture.max_anisotropy=16"}},
      {"shader-nearest",
       "shader: nearest texel of level 0",
       {"render.texture.filter_impl=shader", "render.texture.filter=nearest"}},
      {"shader-bilinear",
       "shader: bilinear on level 0 (course formulas)",
       {"render.texture.filter_impl=shader", "render.texture.filter=bilinear"}},
      {"shader-trilinear",
       "shader: trilinear",
       {"render.texture.filter_impl=shader", "render.texture.filter=trilinear"}},
      {"shader-aniso16",
       "shader: N = ceil(min(rho_max/rho_min, 16)) trilinear probes",
       {"render.texture.filter_impl=shader", "render.texture.filter=anisotropic",
        "render.texture.max_anisotropy=16"}},
      {"shader-aniso16-lanczos",
       "shader: N-probe anisotropic on compute Lanczos-3 mips",
       {"render.texture.filter_impl=shader", "render.texture.filter=anisotropic",
        "render.texture.max_anisotropy=16", "render.texture.mip_generation=compute",
        "render.texture.mip_filter=lanczos"}},
      {"shader-aniso16-lod",
       "shader: the same probes, each one textureLod through the trilinear sampler",
       {"render.texture.mag_filter=linear", "render.texture.min_filter=linear_mip_linear",
        "render.texture.filter_impl=shader", "render.texture.filter=anisotropic_lod",
        "render.texture.max_anisotropy=16"}},
      {"shader-ewa",
       "shader: Heckbert EWA, Gaussian, max anisotropy 16",
       {"render.texture.filter_impl=shader", "render.texture.filter=ewa",
        "render.texture.max_anisotropy=16"}},
  };
  return runs;
}

std::vector<std::string> baseOverrides() {
  std::vector<std::string> o;
  if (!g_opt.size.empty()) {
    const auto x = g_opt.size.find('x');
    if (x == std::string::npos || x == 0 || x + 1 >= g_opt.size.size() ||
        g_opt.size.find_first_not_of("0123456789x") != std::string::npos)
      throw InputError("", "--size", "'" + g_opt.size + "' is not WIDTHxHEIGHT");
    o.push_back("image.width=" + g_opt.size.substr(0, x));
    o.push_back("image.height=" + g_opt.size.substr(x + 1));
  }
  return o;
}

double seconds(const std::function<void()>& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string fmt(double v, int prec) {
  char buf[64];
  if (std::isinf(v)) return "inf";
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

// The mip-filter picture: rows blit / compute box / compute Lanczos-3, columns levels 1..4 of the
// GPU's chain (read back), each magnified by nearest-neighbour replication to level 1's size.
void writeMipPicture(GpuRenderer& gpu, const Scene& scene, const std::string& path) {
  if (scene.textures.empty() || scene.textures[0].image < 0)
    throw InputError(g_opt.scene, "textures", "the scene has no texture for --mip-picture");
  const Texture& tex = scene.textures[0];
  const Image& img = scene.images[static_cast<size_t>(tex.image)];
  const MipSpec specs[3] = {{MipGeneration::Blit, MipFilter::Box},
                            {MipGeneration::Compute, MipFilter::Box},
                            {MipGeneration::Compute, MipFilter::Lanczos}};
  constexpr int kLevels = 4, kGap = 4;
  const int cw = std::max(1, img.width / 2), ch = std::max(1, img.height / 2);
  ImageF out(kLevels * cw + (kLevels - 1) * kGap, 3 * ch + 2 * kGap,
             glm::vec4(0.2f, 0.2f, 0.2f, 1));
  for (int row = 0; row < 3; ++row) {
    const std::vector<Image> chain = gpu.textureMipChain(img, tex.srgb, specs[row]);
    for (int l = 1; l <= kLevels && l < static_cast<int>(chain.size()); ++l) {
      const Image& lv = chain[static_cast<size_t>(l)];
      const int scale = 1 << (l - 1);
      for (int y = 0; y < std::min(ch, lv.height * scale); ++y)
        for (int x = 0; x < std::min(cw, lv.width * scale); ++x) {
          const size_t i = (static_cast<size_t>(y / scale) * static_cast<size_t>(lv.width) +
                            static_cast<size_t>(x / scale)) *
                           4;
          // The stored bytes as they are (the PNG writer encodes linear to sRGB, so decode).
          const glm::vec4 v(srgbToLinear(lv.data[i] / 255.0f),
                            srgbToLinear(lv.data[i + 1] / 255.0f),
                            srgbToLinear(lv.data[i + 2] / 255.0f), 1.0f);
          out.set((l - 1) * (cw + kGap) + x, row * (ch + kGap) + y, v);
        }
    }
  }
  writeImage(out, path);
}

}  // namespace

CLI::App* addTextureQualityCommand(CLI::App& app) {
  g_cmd = app.add_subcommand(
      "texture-quality",
      "Render a scene with every texture filter on both paths; error vs the CPU ground truth, "
      "parity and time");
  g_cmd->add_option("scene", g_opt.scene, "Scene file (default scenes/checker_floor.json)");
  g_cmd->add_flag("--json", g_opt.json, "Print the table as JSON");
  g_cmd->add_option("--size", g_opt.size, "Image size WIDTHxHEIGHT");
  g_cmd->add_option("--images", g_opt.images, "Write every image as PNG into this folder");
  g_cmd->add_option("--device", g_opt.device, "Vulkan device index (see `moire info`)");
  g_cmd->add_option("--mip-picture", g_opt.mipImages,
                    "Write levels 1-4 of the scene's first texture as the GPU builds them (rows: "
                    "blit, compute box, compute Lanczos-3; each level magnified to level 1's "
                    "size) into this PNG");
  return g_cmd;
}

int runTextureQualityCommand() {
  if (!g_opt.images.empty() && !fs::is_directory(g_opt.images))
    throw InputError(g_opt.images, "--images", "folder does not exist");
  const std::vector<std::string> base = baseOverrides();
  const SceneFile sf = loadSceneOrGltf(g_opt.scene, base);
  const Scene scene = loadSceneGltf(sf);
  GpuOptions go;
  go.deviceIndex = g_opt.device;
  GpuRenderer gpu(go);
  std::unique_ptr<Renderer> cpu = makeCpuRenderer();
  if (!g_opt.mipImages.empty()) writeMipPicture(gpu, scene, g_opt.mipImages);

  auto withSet = [&](const std::vector<std::string>& set) {
    std::vector<std::string> o = base;
    o.insert(o.end(), set.begin(), set.end());
    return loadSceneOrGltf(g_opt.scene, o).settings;
  };
  ImageF truth;
  const double tTruth =
      seconds([&] { truth = cpu->render(scene, withSet({"render.texture.filter=ground_truth"})); });
  auto save = [&](const ImageF& img, const std::string& name) {
    if (!g_opt.images.empty()) writeImage(img, (fs::path(g_opt.images) / (name + ".png")).string());
  };
  save(truth, "ground_truth");
  const std::optional<TruthErrorReport> truthErr = groundTruthError(*cpu);
  if (!truthErr) throw std::logic_error("texture-quality: the ground truth reported no error");
  // NVIDIA FLIP (io/flip): optional, the columns stay empty without it.
  const bool haveFlip = findFlip().has_value();
  if (!haveFlip)
    std::cerr << "moire: note: NVIDIA FLIP not found (tools/dev setup installs it into .venv/, "
                 "or set MOIRE_FLIP): FLIP columns left empty\n";

  nlohmann::json rows = nlohmann::json::array();
  if (!g_opt.json) {
    std::cout << "scene " << g_opt.scene << " (" << sf.settings.width << "x" << sf.settings.height
              << "), GPU " << gpu.caps().name << " (" << gpu.caps().driver
              << "), ground truth: CPU stratified bilinear, " << fmt(tTruth, 2)
              << " s, standard error worst " << fmt(truthErr->worst, 5) << ", mean "
              << fmt(truthErr->mean, 6) << ", "
              << fmt(static_cast<double>(truthErr->samples) / truthErr->pixels, 0)
              << " lookups per pixel\n";
    std::printf("%-25s %8s %8s %8s %8s %8s %8s %10s %11s %7s %7s\n", "filter", "PSNR gpu",
                "FLIP gpu", "mean gpu", "PSNR cpu", "FLIP cpu", "mean cpu", "parity max",
                "parity mean", "t gpu s", "t cpu s");
  }
  for (const FilterRun& run : filterRuns()) {
    const RenderSettings s = withSet(run.set);
    ImageF g, c;
    gpu.render(scene, s);  // warm-up: shader compile and texture upload are not the filter
    const double tg = seconds([&] { g = gpu.render(scene, s); });
    const double tc = seconds([&] { c = cpu->render(scene, s); });
    const CompareMetrics eg = compareImages(g, truth, 0.0, "gpu", "truth");
    const CompareMetrics ec = compareImages(c, truth, 0.0, "cpu", "truth");
    const CompareMetrics par = compareImages(g, c, 0.0, "gpu", "cpu");
    std::optional<FlipStats> fg, fc;
    if (haveFlip) {
      fg = flipCompare(truth, g);
      fc = flipCompare(truth, c);
    }
    auto flipText = [](const std::optional<FlipStats>& f) {
      return f ? fmt(f->mean, 4) : std::string("-");
    };
    save(g, std::string(run.name) + "-gpu");
    save(c, std::string(run.name) + "-cpu");
    if (g_opt.json) {
      rows.push_back({{"filter", run.name},
                      {"description", run.what},
                      {"psnr_gpu", std::isinf(eg.psnr) ? 999.0 : eg.psnr},
                      {"mean_abs_gpu", eg.meanAbs},
                      {"psnr_cpu", std::isinf(ec.psnr) ? 999.0 : ec.psnr},
                      {"mean_abs_cpu", ec.meanAbs},
                      {"flip_mean_gpu", fg ? nlohmann::json(fg->mean) : nlohmann::json()},
                      {"flip_p95_gpu", fg ? nlohmann::json(fg->p95) : nlohmann::json()},
                      {"flip_mean_cpu", fc ? nlohmann::json(fc->mean) : nlohmann::json()},
                      {"flip_p95_cpu", fc ? nlohmann::json(fc->p95) : nlohmann::json()},
                      {"parity_max_abs", par.maxAbs},
                      {"parity_mean_abs", par.meanAbs},
                      {"time_gpu_s", tg},
                      {"time_cpu_s", tc}});
    } else {
      std::printf("%-25s %8s %8s %8s %8s %8s %8s %10s %11s %7s %7s\n", run.name,
                  fmt(eg.psnr, 2).c_str(), flipText(fg).c_str(), fmt(eg.meanAbs, 4).c_str(),
                  fmt(ec.psnr, 2).c_str(), flipText(fc).c_str(), fmt(ec.meanAbs, 4).c_str(),
                  fmt(par.maxAbs, 4).c_str(), fmt(par.meanAbs, 5).c_str(), fmt(tg, 3).c_str(),
                  fmt(tc, 3).c_str());
    }
  }
  if (g_opt.json) {
    nlohmann::json out = {{"scene", g_opt.scene},
                          {"width", sf.settings.width},
                          {"height", sf.settings.height},
                          {"device", gpu.caps().name},
                          {"driver", gpu.caps().driver},
                          {"ground_truth_time_cpu_s", tTruth},
                          {"ground_truth_std_error_worst", truthErr->worst},
                          {"ground_truth_std_error_mean", truthErr->mean},
                          {"ground_truth_lookups_per_pixel",
                           static_cast<double>(truthErr->samples) / truthErr->pixels},
                          {"filters", rows}};
    std::cout << out.dump(2) << "\n";
  }
  return 0;
}

}  // namespace moire

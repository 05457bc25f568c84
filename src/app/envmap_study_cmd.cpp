// `moire envmap error-study [SCENE] [--sizes R,R,...] [--size WxH] [--probe-size N] [--json]
//  [--images DIR]`: the error of the probe cube-map reflection against the ray-traced one for a
// mirror ball of growing radius (ref/reflection_study.hpp; docs/techniques/reflection-probes.md).
#include "app/envmap_study_cmd.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/flip.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "ref/reflection_study.hpp"

namespace moire {

namespace {

namespace fs = std::filesystem;

struct StudyArgs {
  std::string scene = "scenes/env_room.json";
  std::vector<float> sizes{0.1f, 0.25f, 0.5f, 1.0f, 1.5f};
  std::string size;  // WxH
  int probeSize = 0;
  int fsaa = 4;
  int supersample = 1;
  bool json = false;
  std::string images;
  std::string node = "mirror_ball";
};
StudyArgs g_args;
CLI::App* g_cmd = nullptr;

std::string fmt(double v, int digits) {
  if (std::isinf(v)) return "inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// FLIP over the object's pixels: both images with everything outside the mask set to black, the
// image mean rescaled to the masked pixels (the black surround contributes ~0 error; the rim
// pixels next to it see the mask edge in both images alike).
ImageF masked(const ImageF& img, const std::vector<uint8_t>& mask) {
  ImageF out(img.width, img.height, glm::vec4(0, 0, 0, 1));
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (mask[static_cast<size_t>(y) * static_cast<size_t>(img.width) + static_cast<size_t>(x)])
        out.set(x, y, img.at(x, y));
  return out;
}

}  // namespace

void addEnvmapErrorStudy(CLI::App* envmap) {
  auto* c = envmap->add_subcommand(
      "error-study",
      "Probe cube-map reflection vs ray-traced reflection of a mirror ball of growing radius");
  c->add_option("scene", g_args.scene,
                "Scene file with a reflective node (default scenes/env_room.json)");
  c->add_option("--sizes", g_args.sizes, "Ball radii (the node's scale), comma separated")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  c->add_option("--size", g_args.size, "Image size WIDTHxHEIGHT (default: the scene file's)");
  c->add_option("--probe-size", g_args.probeSize,
                "Probe cube face size (default: render.environment.probe_size)")
      ->check(CLI::PositiveNumber);
  c->add_option("--fsaa", g_args.fsaa,
                "Supersampling factor of both renders (render.aa.method = fsaa; 1: off), so the "
                "error measured is parallax rather than aliasing of the minified reflection")
      ->check(CLI::Range(1, 16));
  c->add_option("--supersample", g_args.supersample,
                "Both renders at M times the size, box-filtered down: (M K)^2 samples a pixel "
                "with --fsaa K; the truth's own error is then against M / 2 (default 1)")
      ->check(CLI::Range(1, 8));
  c->add_option("--node", g_args.node, "The reflective node to scale (default mirror_ball)");
  c->add_flag("--json", g_args.json, "Print the table as JSON");
  c->add_option("--images", g_args.images,
                "Write probe-<r>.png and raytraced-<r>.png for each radius into this folder");
  g_cmd = c;
}

bool envmapErrorStudySelected() {
  return g_cmd && *g_cmd;
}

int runEnvmapErrorStudy() {
  if (!g_args.images.empty() && !fs::is_directory(g_args.images))
    throw InputError(g_args.images, "--images", "folder does not exist");
  std::vector<std::string> overrides;
  if (!g_args.size.empty()) {
    const auto x = g_args.size.find('x');
    if (x == std::string::npos || x == 0 || x + 1 >= g_args.size.size() ||
        g_args.size.find_first_not_of("0123456789x") != std::string::npos)
      throw InputError("", "--size", "'" + g_args.size + "' is not WIDTHxHEIGHT");
    overrides.push_back("image.width=" + g_args.size.substr(0, x));
    overrides.push_back("image.height=" + g_args.size.substr(x + 1));
  }
  if (g_args.probeSize > 0)
    overrides.push_back("render.environment.probe_size=" + std::to_string(g_args.probeSize));
  if (g_args.fsaa > 1) {
    overrides.push_back("render.aa.method=fsaa");
    overrides.push_back("render.aa.fsaa_factor=" + std::to_string(g_args.fsaa));
  }
  const SceneFile sf = loadSceneOrGltf(g_args.scene, overrides);
  const Scene scene = loadGltf(sf.gltfPath);
  const std::vector<ref::ReflectionErrorRow> rows =
      ref::reflectionErrorStudy(scene, sf.settings, g_args.sizes, g_args.node, g_args.supersample);
  const bool haveFlip = findFlip().has_value();
  if (!haveFlip)
    std::cerr << "moire: note: NVIDIA FLIP not found (tools/dev setup installs it into .venv/, "
                 "or set MOIRE_FLIP): the FLIP column is left empty\n";
  nlohmann::json out = nlohmann::json::array();
  if (!g_args.json)
    std::printf("%8s %8s %10s %9s %11s %10s %11s\n", "radius", "pixels", "RMSE", "PSNR dB",
                "mean 8-bit", "FLIP mean", "truth RMSE");
  for (const ref::ReflectionErrorRow& r : rows) {
    std::optional<double> flip;
    if (haveFlip && r.pixels > 0) {
      const FlipStats f = flipCompare(masked(r.raytraced, r.mask), masked(r.probe, r.mask));
      flip = f.mean * static_cast<double>(r.probe.width) * static_cast<double>(r.probe.height) /
             static_cast<double>(r.pixels);
    }
    if (!g_args.images.empty()) {
      const std::string tag = fmt(r.radius, 2);
      writeImage(r.probe, (fs::path(g_args.images) / ("probe-" + tag + ".png")).string());
      writeImage(r.raytraced, (fs::path(g_args.images) / ("raytraced-" + tag + ".png")).string());
    }
    if (g_args.json) {
      out.push_back({{"radius", r.radius},
                     {"pixels", r.pixels},
                     {"rmse", r.rmse},
                     {"psnr_db", std::isinf(r.psnr) ? 999.0 : r.psnr},
                     {"mean_abs_8bit", r.meanAbs8},
                     {"flip_mean", flip ? nlohmann::json(*flip) : nlohmann::json()},
                     // The ray-traced truth's own error (FSAA k vs k/2), -1 without FSAA.
                     {"truth_rmse", r.truthRmse}});
    } else {
      std::printf("%8s %8lld %10s %9s %11s %10s %11s\n", fmt(r.radius, 2).c_str(), r.pixels,
                  fmt(r.rmse, 5).c_str(), fmt(r.psnr, 2).c_str(), fmt(r.meanAbs8, 2).c_str(),
                  flip ? fmt(*flip, 4).c_str() : "-",
                  r.truthRmse < 0.0 ? "-" : fmt(r.truthRmse, 5).c_str());
    }
  }
  if (g_args.json) {
    const nlohmann::json doc = {
        {"scene", g_args.scene},        {"width", sf.settings.width},
        {"height", sf.settings.height}, {"probe_size", sf.settings.probe.size},
        {"fsaa", g_args.fsaa},          {"rows", out}};
    std::cout << doc.dump(2) << "\n";
  }
  return 0;
}

}  // namespace moire

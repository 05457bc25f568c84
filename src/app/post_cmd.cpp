#include "app/post_cmd.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/edge_mask.hpp"
#include "core/error.hpp"
#include "core/post.hpp"
#include "gpu/gpu_renderer.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "ref/cpu_renderer.hpp"
#include "ref/post.hpp"
#include "ref/supersample.hpp"

namespace fs = std::filesystem;

namespace moire {
namespace {

struct PostArgs {
  std::string input, output, backend = "gpu", depth;
  std::vector<std::string> overrides;
} g_post;

struct QualityArgs {
  std::vector<std::string> scenes;
  std::vector<std::string> sizes{"480x270", "960x540", "1920x1080"};
  // 8: 256 samples a pixel. At 4 (64) the truth's own error, its distance to the 2x-size
  // truth, was 0.63 steps against FSAA 2x's 0.66: it could not rank FSAA 2x (ground-truth.md).
  int supersample = 8;
  int runs = 3;
} g_quality;

CLI::App* g_postCmd = nullptr;
CLI::App* g_qualityCmd = nullptr;

// Only render.post.* may be set for `moire post`: there is no scene to render.
PostSettings postSettingsFrom(const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides)
    if (o.rfind("render.post.", 0) != 0)
      throw InputError("", o.substr(0, o.find('=')),
                       "moire post takes only render.post.* settings (from --set " + o + ")");
  return sceneFileForGltf("(no scene)", overrides).settings.post;
}

int runPost(const PostArgs& a) {
  const fs::path out(a.output);
  const std::string ext = out.extension().string();
  if (ext != ".png" && ext != ".exr")
    throw InputError(a.output, "-o", "unsupported output format '" + ext + "' (use .png or .exr)");
  const PostSettings s = postSettingsFrom(a.overrides);
  if (s.method == PostMethod::Taa)
    throw InputError("", "render.post.method",
                     "taa resolves a frame sequence against its history and depth: use "
                     "moire render SCENE --frames N (docs/techniques/taa.md)");
  const ImageF in = readImageLinear(a.input);
  // SMAA depth edges: the depth image's red channel (an .exr keeps it as written).
  const bool needDepth = s.method == PostMethod::Smaa && s.smaa.edgeMode == SmaaEdgeMode::Depth;
  if (needDepth && a.depth.empty())
    throw InputError("", "render.post.smaa.edge_detection",
                     "depth needs --depth FILE (an image whose red channel is the depth)");
  ImageF depth;
  if (!a.depth.empty()) {
    depth = readImageLinear(a.depth);
    if (depth.width != in.width || depth.height != in.height)
      throw InputError(a.depth, "--depth",
                       std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                           " is not the input's size " + std::to_string(in.width) + "x" +
                           std::to_string(in.height));
  }
  const ImageF* d = a.depth.empty() ? nullptr : &depth;
  ImageF result;
  if (a.backend == "cpu") {
    result = ref::postProcess(in, s, d);
  } else {
    GpuRenderer gpu;
    result = gpu.postProcess(in, s, d);
  }
  writeImage(result, a.output);
  std::cout << a.output << "\n";
  return 0;
}

double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// Median wall time of `runs` calls of f, in milliseconds.
template <class F>
double medianMs(int runs, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(1000.0 * seconds(std::chrono::steady_clock::now() - t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Mean |a - b| over RGB in 8-bit steps of the sRGB-encoded values (what a viewer sees), inside
// the rectangle [x0, x1) x [y0, y1).
double meanErrorSteps(const ImageF& a, const ImageF& b, int x0, int y0, int x1, int y1) {
  double sum = 0.0;
  long n = 0;
  for (int y = std::max(0, y0); y < std::min(a.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(a.width, x1); ++x) {
      const glm::vec4 p = a.at(x, y), q = b.at(x, y);
      for (int c = 0; c < 3; ++c) sum += 255.0 * std::abs(linearToSrgb(p[c]) - linearToSrgb(q[c]));
      n += 3;
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The screen bounding box of world points (for the measurement regions).
Rect project(const Scene& scene, const RenderSettings& s, const std::vector<glm::vec3>& pts) {
  const ViewSetup v = resolveView(scene, s);
  Rect r{1 << 30, 1 << 30, -(1 << 30), -(1 << 30)};
  for (const glm::vec3& p : pts) {
    const glm::vec4 c = v.proj * v.view * glm::vec4(p, 1.0f);
    const float x = (c.x / c.w * 0.5f + 0.5f) * static_cast<float>(s.width);
    const float y = (c.y / c.w * 0.5f + 0.5f) * static_cast<float>(s.height);
    r.x0 = std::min(r.x0, static_cast<int>(std::floor(x)));
    r.y0 = std::min(r.y0, static_cast<int>(std::floor(y)));
    r.x1 = std::max(r.x1, static_cast<int>(std::ceil(x)));
    r.y1 = std::max(r.y1, static_cast<int>(std::ceil(y)));
  }
  return r;
}

std::pair<int, int> parseSize(const std::string& t) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(t.c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 1 || h < 1)
    throw InputError("", "--sizes", "'" + t + "' is not WIDTHxHEIGHT");
  return {w, h};
}

struct Method {
  std::string name;
  int samples = 1;
  PostSettings post;
  bool fsaa2 = false;  // render.aa.method = fsaa, factor 2
};

PostSettings smaaPost(SmaaPreset p, SmaaEdgeMode m = SmaaEdgeMode::Luma) {
  PostSettings s;
  s.method = PostMethod::Smaa;
  s.smaa.preset = p;
  s.smaa.edgeMode = m;
  return s;
}

std::vector<Method> methods() {
  std::vector<Method> m;
  m.push_back({"none", 1, {}});
  for (int preset : {12, 39}) {
    Method f{"fxaa " + std::to_string(preset), 1, {}};
    f.post.method = PostMethod::Fxaa;
    f.post.fxaa.preset = preset;
    m.push_back(f);
  }
  m.push_back({"smaa low", 1, smaaPost(SmaaPreset::Low)});
  m.push_back({"smaa medium", 1, smaaPost(SmaaPreset::Medium)});
  m.push_back({"smaa high", 1, smaaPost(SmaaPreset::High)});
  m.push_back({"smaa ultra", 1, smaaPost(SmaaPreset::Ultra)});
  m.push_back({"smaa high, colour edges", 1, smaaPost(SmaaPreset::High, SmaaEdgeMode::Color)});
  m.push_back({"msaa 4x", 4, {}});
  Method mf{"msaa 4x + fxaa 12", 4, {}};
  mf.post.method = PostMethod::Fxaa;
  m.push_back(mf);
  m.push_back({"msaa 4x + smaa high", 4, smaaPost(SmaaPreset::High)});
  m.push_back({"fsaa 2x (4 samples)", 1, {}, true});
  return m;
}

double parityPercent(const ImageF& a, const ImageF& b, double* worst) {
  long beyond = 0;
  *worst = 0.0;
  for (size_t i = 0; i < a.pixels.size(); i += 4) {
    double d = 0.0;
    for (size_t c = 0; c < 4; ++c)
      d = std::max(d, double(std::abs(a.pixels[i + c] - b.pixels[i + c])));
    *worst = std::max(*worst, d * 255.0);
    beyond += d > 2.0 / 255.0 ? 1 : 0;
  }
  return 100.0 * static_cast<double>(beyond) / static_cast<double>(a.pixels.size() / 4);
}

int runQuality(const QualityArgs& a) {
  if (a.scenes.empty()) throw InputError("", "scenes", "give at least one scene file");
  GpuRenderer gpu;
  auto cpu = makeCpuRenderer();
  std::printf("device: %s; times are medians of %d runs (wall clock)\n", gpu.caps().name.c_str(),
              a.runs);
  for (const std::string& path : a.scenes) {
    const SceneFile sf = loadSceneOrGltf(path, {});
    const Scene scene = loadSceneGltf(sf);
    size_t tris = 0;
    for (const Mesh& m : scene.meshes)
      for (const Primitive& p : m.primitives) tris += p.indices.size() / 3;
    RenderSettings base = sf.settings;
    base.post = PostSettings{};

    // Quality at the scene's own size.
    std::printf(
        "\n## %s (%zu triangles), %dx%d, ground truth: CPU at %dx size with MSAA 4x "
        "(%d samples per pixel), box-filtered\n",
        path.c_str(), tris, base.width, base.height, a.supersample,
        4 * a.supersample * a.supersample);
    const ImageF truth = ref::renderSupersampled(*cpu, scene, base, a.supersample, 4);
    // The truth's own error (docs/techniques/ground-truth.md): its distance to the truth at half
    // the factor, which estimates it from above (a regular grid's edge error falls as 1/k).
    const ImageF half =
        ref::renderSupersampled(*cpu, scene, base, std::max(1, a.supersample / 2), 4);
    // Geometric edges (core/edge_mask.hpp): pixels whose supersampled ID render holds more than
    // one primitive (alpha-tested cut-outs included), dilated by one pixel.
    RenderSettings idSettings = base;
    idSettings.width *= a.supersample;
    idSettings.height *= a.supersample;
    idSettings.aa = AaSettings{};
    idSettings.aa.method = AaMethod::None;
    idSettings.background = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    const std::vector<uint8_t> edges =
        geometricEdgeMask(cpu->render(idScene(scene), idSettings), a.supersample, 1);
    size_t edgeCount = 0;
    for (uint8_t e : edges) edgeCount += e;
    std::printf("geometric-edge pixels: %zu of %d\n", edgeCount, base.width * base.height);
    std::printf(
        "ground truth's own error (its distance to the %dx-size truth): whole image %.3f, "
        "geometric edges %.3f steps\n",
        std::max(1, a.supersample / 2),
        meanErrorSteps(half, truth, 0, 0, truth.width, truth.height),
        maskedErrorSteps(half, truth, edges));
    // Regions of the post_aa scenes (core of the measurement; harmless elsewhere): the alpha-
    // tested fence quad and the inside of the cube's front face (magnified texture detail).
    const Rect fence = project(
        scene, base,
        {{-0.45f, 0.15f, 1.2f}, {0.45f, 0.15f, 1.2f}, {-0.45f, 0.75f, 1.2f}, {0.45f, 0.75f, 1.2f}});
    const float c30 = std::cos(0.5235988f), s30 = std::sin(0.5235988f);
    const glm::vec3 centre(-0.9f, 0.5f, 0.0f), n(s30, 0.0f, c30), u(c30, 0.0f, -s30);
    const glm::vec3 face = centre + 0.5f * n;
    const Rect cube = project(
        scene, base,
        {face - 0.25f * u + glm::vec3(0, 0.25f, 0), face + 0.25f * u + glm::vec3(0, 0.25f, 0),
         face - 0.25f * u - glm::vec3(0, 0.25f, 0), face + 0.25f * u - glm::vec3(0, 0.25f, 0)});
    std::printf(
        "| method | error, whole image | error, geometric edges | error, alpha-tested fence "
        "box | error, cube face texture | GPU vs CPU worst (steps) | GPU vs CPU beyond 2 "
        "steps |\n"
        "|---|---|---|---|---|---|---|\n");
    for (const Method& m : methods()) {
      RenderSettings s = base;
      s.aa.samples = m.samples;
      s.post = m.post;
      if (m.fsaa2) {
        s.aa.method = AaMethod::Fsaa;
        s.aa.fsaaFactor = 2;
      }
      const ImageF g = gpu.render(scene, s);
      const ImageF c = cpu->render(scene, s);
      // Parity of the post pass itself: both fed the same (CPU-rendered, pre-post) image.
      RenderSettings pre = s;
      pre.post = PostSettings{};
      const ImageF in = cpu->render(scene, pre);
      double worst = 0.0;
      const double beyond =
          parityPercent(gpu.postProcess(in, s.post), ref::postProcess(in, s.post), &worst);
      std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.1f | %.3f %% |\n", m.name.c_str(),
                  meanErrorSteps(c, truth, 0, 0, c.width, c.height),
                  maskedErrorSteps(c, truth, edges),
                  meanErrorSteps(c, truth, fence.x0, fence.y0, fence.x1, fence.y1),
                  meanErrorSteps(c, truth, cube.x0, cube.y0, cube.x1, cube.y1), worst, beyond);
      (void)g;
    }

    // Cost at each size: the post pass alone (same input on both paths) and whole renders.
    std::printf(
        "\n| size | pixels | GPU render, none (ms) | GPU render, fxaa 12 (ms) | GPU post "
        "pass alone (ms) | CPU render, none (ms) | CPU FXAA alone (ms) | GPU render, smaa high "
        "(ms) | GPU SMAA high alone (ms) | CPU SMAA high alone (ms) |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n");
    PostSettings fx;
    fx.method = PostMethod::Fxaa;
    const PostSettings sm = smaaPost(SmaaPreset::High);
    for (const std::string& size : a.sizes) {
      const auto [w, h] = parseSize(size);
      RenderSettings s = base;
      s.width = w;
      s.height = h;
      RenderSettings sf2 = s;
      sf2.post = fx;
      const ImageF in = cpu->render(scene, s);
      gpu.render(scene, sf2);  // warm up: pipelines, targets of this size
      const double gNone = medianMs(a.runs, [&] { gpu.render(scene, s); });
      const double gFx = medianMs(a.runs, [&] { gpu.render(scene, sf2); });
      const double gPost = medianMs(a.runs, [&] { gpu.postProcess(in, fx); });
      const double cNone = medianMs(a.runs, [&] { cpu->render(scene, s); });
      const double cPost = medianMs(a.runs, [&] { ref::postProcess(in, fx); });
      RenderSettings ss = s;
      ss.post = sm;
      gpu.render(scene, ss);  // warm up the SMAA pipelines and tables
      const double gSm = medianMs(a.runs, [&] { gpu.render(scene, ss); });
      const double gSmPost = medianMs(a.runs, [&] { gpu.postProcess(in, sm); });
      const double cSmPost = medianMs(a.runs, [&] { ref::postProcess(in, sm); });
      std::printf("| %dx%d | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", w, h,
                  w * h, gNone, gFx, gPost, cNone, cPost, gSm, gSmPost, cSmPost);
    }
  }
  return 0;
}

}  // namespace

void addPostCommands(CLI::App& app) {
  auto* p = app.add_subcommand(
      "post", "Run the post-processing pass (render.post: FXAA, SMAA, overlay) alone on an image");
  p->add_option("input", g_post.input, "Input image (.png, .exr; PNG is sRGB-decoded)")->required();
  p->add_option("-o,--output", g_post.output, "Output image (.png or .exr)")->required();
  p->add_option("--backend", g_post.backend, "gpu (default) or cpu")
      ->check(CLI::IsMember({"gpu", "cpu"}));
  p->add_option("--set", g_post.overrides, "render.post.KEY=VALUE (repeatable)");
  p->add_option("--depth", g_post.depth,
                "Depth image for render.post.smaa.edge_detection=depth (red channel; .exr)");
  g_postCmd = p;

  auto* q = app.add_subcommand("aa-quality",
                               "Measure post-processing AA: error against a supersampled ground "
                               "truth, GPU/CPU parity, and time at several sizes");
  q->add_option("scenes", g_quality.scenes, "Scene files (e.g. scenes/post_aa.json)")->required();
  q->add_option("--sizes", g_quality.sizes, "Image sizes for the timing table (WxH ...)");
  q->add_option("--supersample", g_quality.supersample,
                "Ground truth: k times the size, with MSAA 4x (default 8: 256 samples a pixel)")
      ->check(CLI::Range(1, 8));
  q->add_option("--runs", g_quality.runs, "Timed runs per cell (the median is printed)")
      ->check(CLI::Range(1, 100));
  g_qualityCmd = q;
}

int runPostCommands() {
  if (g_postCmd && *g_postCmd) return runPost(g_post);
  if (g_qualityCmd && *g_qualityCmd) return runQuality(g_quality);
  return -1;
}

}  // namespace moire

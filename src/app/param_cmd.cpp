#include "app/param_cmd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <filesystem>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/param_distortion.hpp"
#include "io/gltf_loader.hpp"
#include "io/gltf_writer.hpp"
#include "io/image_io.hpp"
#include "ref/param_solve.hpp"

namespace moire {

namespace fs = std::filesystem;

namespace {

struct Options {
  std::string model, output, method = "lscm", heatmap, metric = "angle";
  int texcoord = 0;
  std::optional<int> mesh, primitive;
  bool json = false;
  int heatmapSize = 512;
  int checker = 0;  // solve: checks per side of a checker texture written beside the output
};
Options g_opt;
CLI::App* g_param = nullptr;
CLI::App* g_stats = nullptr;
CLI::App* g_solve = nullptr;

std::string where(int m, int p) {
  return "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) + "]";
}

// The primitives the user selected with --mesh / --primitive (all when neither is given).
std::vector<std::pair<int, int>> selected(const Scene& scene) {
  const std::string& file = g_opt.model;
  if (g_opt.mesh && (*g_opt.mesh < 0 || *g_opt.mesh >= static_cast<int>(scene.meshes.size())))
    throw InputError(file, "--mesh",
                     "no mesh " + std::to_string(*g_opt.mesh) + " (the file has " +
                         std::to_string(scene.meshes.size()) + ")");
  std::vector<std::pair<int, int>> out;
  for (int m = 0; m < static_cast<int>(scene.meshes.size()); ++m) {
    if (g_opt.mesh && m != *g_opt.mesh) continue;
    const int np = static_cast<int>(scene.meshes[m].primitives.size());
    if (g_opt.primitive && (*g_opt.primitive < 0 || *g_opt.primitive >= np))
      throw InputError(file, "--primitive",
                       "mesh " + std::to_string(m) + " has no primitive " +
                           std::to_string(*g_opt.primitive) + " (it has " + std::to_string(np) +
                           ")");
    for (int p = 0; p < np; ++p)
      if (!g_opt.primitive || p == *g_opt.primitive) out.emplace_back(m, p);
  }
  if (out.empty()) throw InputError(file, "meshes", "no triangle primitives");
  return out;
}

std::vector<glm::dvec3> positionsOf(const Primitive& prim) {
  std::vector<glm::dvec3> out;
  out.reserve(prim.vertices.size());
  for (const auto& v : prim.vertices) out.emplace_back(v.position);
  return out;
}

std::vector<glm::dvec2> uvsOf(const Primitive& prim, int texcoord) {
  std::vector<glm::dvec2> out;
  out.reserve(prim.vertices.size());
  for (const auto& v : prim.vertices) out.emplace_back(texcoord == 0 ? v.uv0 : v.uv1);
  return out;
}

nlohmann::json toJson(const param::MeshDistortion& d) {
  return {{"triangles", d.triangles.size()},
          {"degenerate", d.degenerate},
          {"flipped", d.flipped},
          {"angle_mean", d.angleMean},
          {"angle_max", d.angleMax},
          {"area_min", d.areaMin},
          {"area_max", d.areaMax},
          {"area_log2_rms", d.areaLogRms},
          {"stretch_l2", d.stretchL2},
          {"stretch_linf", d.stretchLinf}};
}

void printDistortion(const std::string& label, const param::MeshDistortion& d) {
  std::printf(
      "  %-8s angle mean %.4f max %.4f | area min %.4f max %.4f log2-rms %.4f | "
      "stretch L2 %.4f Linf %.4f | flipped %zu degenerate %zu of %zu\n",
      label.c_str(), d.angleMean, d.angleMax, d.areaMin, d.areaMax, d.areaLogRms, d.stretchL2,
      d.stretchLinf, d.flipped, d.degenerate, d.triangles.size());
}

// Per-triangle value of the heat map metric, on a log2 scale so 0 = ideal.
double metricOf(const param::TriangleDistortion& t) {
  if (g_opt.metric == "area") return std::abs(std::log2(t.area));
  if (g_opt.metric == "l2") return std::log2(t.stretchL2);
  if (g_opt.metric == "linf") return std::log2(t.stretchLinf);
  return std::log2(t.angle);
}

// Blue (ideal) -> green -> yellow -> red (>= 2 doublings); flipped and degenerate triangles are
// magenta so they stand out.
glm::vec4 heatColour(double v) {
  const float x = static_cast<float>(std::clamp(v / 2.0, 0.0, 1.0));
  const glm::vec3 stops[4] = {
      {0.05f, 0.1f, 0.6f}, {0.1f, 0.7f, 0.2f}, {0.95f, 0.9f, 0.1f}, {0.85f, 0.05f, 0.05f}};
  const float s = x * 3.0f;
  const int i = std::min(2, static_cast<int>(s));
  const glm::vec3 c = glm::mix(stops[i], stops[i + 1], s - static_cast<float>(i));
  return glm::vec4(c, 1.0f);
}

// Paints every triangle of the selected primitives in texture space ([0,1]^2, v down as in glTF)
// with its distortion colour.
void paintHeatmap(ImageF& img, const std::vector<glm::dvec2>& uv, const std::vector<uint32_t>& idx,
                  const param::MeshDistortion& d) {
  const int w = img.width, h = img.height;
  for (std::size_t t = 0; t < d.triangles.size(); ++t) {
    const auto& td = d.triangles[t];
    const glm::vec4 colour = (td.degenerate || td.flipped) ? glm::vec4(1.0f, 0.0f, 1.0f, 1.0f)
                                                           : heatColour(metricOf(td));
    glm::dvec2 p[3];
    for (int k = 0; k < 3; ++k) p[k] = uv[idx[3 * t + k]] * glm::dvec2(w, h);
    const double area =
        (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
    if (area == 0.0) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].x, p[1].x, p[2].x}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max({p[0].x, p[1].x, p[2].x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].y, p[1].y, p[2].y}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max({p[0].y, p[1].y, p[2].y}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const glm::dvec2 c(x + 0.5, y + 0.5);
        double e[3];
        for (int k = 0; k < 3; ++k) {
          const glm::dvec2 a = p[(k + 1) % 3], b = p[(k + 2) % 3];
          e[k] = ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y)) / area;
        }
        if (e[0] >= 0.0 && e[1] >= 0.0 && e[2] >= 0.0) img.set(x, y, colour);
      }
  }
}

int runStats() {
  const Scene scene = loadGltf(g_opt.model);
  nlohmann::json out = nlohmann::json::array();
  ImageF heat;
  if (!g_opt.heatmap.empty())
    heat = ImageF(g_opt.heatmapSize, g_opt.heatmapSize, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  for (const auto& [m, p] : selected(scene)) {
    const Primitive& prim = scene.meshes[m].primitives[p];
    const auto uvs = uvsOf(prim, g_opt.texcoord);
    const param::MeshDistortion d = param::measure(positionsOf(prim), uvs, prim.indices);
    if (!heat.empty()) paintHeatmap(heat, uvs, prim.indices, d);
    if (g_opt.json) {
      nlohmann::json j = toJson(d);
      j["mesh"] = m;
      j["primitive"] = p;
      j["name"] = scene.meshes[m].name;
      out.push_back(j);
      continue;
    }
    std::printf("%s %s \"%s\" TEXCOORD_%d\n", g_opt.model.c_str(), where(m, p).c_str(),
                scene.meshes[m].name.c_str(), g_opt.texcoord);
    printDistortion("uv", d);
    if (d.degenerate == d.triangles.size())
      std::printf("  (every triangle is degenerate in texture space: no TEXCOORD_%d?)\n",
                  g_opt.texcoord);
  }
  if (g_opt.json) std::cout << out.dump(1) << "\n";
  if (!heat.empty()) writeImage(heat, g_opt.heatmap);
  return 0;
}

int runSolve() {
  param::Method method;
  if (!param::parseMethod(g_opt.method, method))
    throw InputError("", "--method", "unknown method \"" + g_opt.method + "\"");
  const Scene scene = loadGltf(g_opt.model);
  std::vector<GltfWritePrimitive> outPrims;
  nlohmann::json report = nlohmann::json::array();
  for (const auto& [m, p] : selected(scene)) {
    const Primitive& prim = scene.meshes[m].primitives[p];
    const auto positions = positionsOf(prim);
    const param::MeshDistortion before =
        param::measure(positions, uvsOf(prim, g_opt.texcoord), prim.indices);
    const param::WeldResult welded = param::weld(positions, prim.indices);
    const param::Topology topo = param::topology(welded.mesh);
    if (const std::string why = param::diskProblem(topo); !why.empty())
      throw InputError(g_opt.model, where(m, p),
                       why + " (after welding " + std::to_string(welded.merged) +
                           " vertices that share a position)");
    std::vector<glm::dvec2> uv;
    try {
      uv = param::solve(welded.mesh, method);
    } catch (const std::exception& e) {
      throw InputError(g_opt.model, where(m, p),
                       std::string(param::toString(method)) + ": " + e.what());
    }
    const param::MeshDistortion after =
        param::measure(welded.mesh.positions, uv, welded.mesh.indices);
    // Normals: the average of the input normals that were welded into each vertex.
    GltfWritePrimitive o;
    const std::size_t nv = welded.mesh.positions.size();
    std::vector<glm::dvec3> nsum(nv, glm::dvec3(0.0));
    for (std::size_t i = 0; i < prim.vertices.size(); ++i)
      if (welded.remap[i] != UINT32_MAX)
        nsum[welded.remap[i]] += glm::dvec3(prim.vertices[i].normal);
    for (std::size_t v = 0; v < nv; ++v) {
      const double len = glm::length(nsum[v]);
      o.positions.emplace_back(welded.mesh.positions[v]);
      o.normals.emplace_back(len > 0.0 ? nsum[v] / len : glm::dvec3(0.0, 0.0, 1.0));
      // The solvers keep the winding (counter-clockwise triangles stay counter-clockwise in
      // (u, v) with v up); glTF's v runs down the image (glTF 2.0 spec, 3.7.2.1: (0, 0) is the
      // upper left corner), so v -> 1 - v shows the texture unmirrored on front faces.
      o.uvs.emplace_back(uv[v].x, 1.0 - uv[v].y);
    }
    o.indices = welded.mesh.indices;
    outPrims.push_back(std::move(o));
    if (g_opt.json) {
      report.push_back({{"mesh", m},
                        {"primitive", p},
                        {"method", param::toString(method)},
                        {"welded_vertices", welded.merged},
                        {"vertices", nv},
                        {"before", toJson(before)},
                        {"after", toJson(after)}});
      continue;
    }
    std::printf(
        "%s %s \"%s\": %s, welded %zu vertices that share a position (UV seams) -> %zu "
        "vertices, %zu triangles\n",
        g_opt.model.c_str(), where(m, p).c_str(), scene.meshes[m].name.c_str(),
        param::toString(method), welded.merged, nv, welded.mesh.indices.size() / 3);
    printDistortion("before", before);
    printDistortion("after", after);
  }
  std::string image;
  if (g_opt.checker > 0) {
    // A checker shows the new parameterization when the output is rendered: squares stay squares
    // where the map is conformal, and keep their size where it preserves area.
    const fs::path out(g_opt.output);
    image = out.stem().string() + "_checker.png";
    constexpr int kSize = 512;
    ImageF tex(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const bool odd = ((x * g_opt.checker / kSize) + (y * g_opt.checker / kSize)) % 2;
        tex.set(x, y,
                odd ? glm::vec4(0.8f, 0.75f, 0.6f, 1.0f) : glm::vec4(0.05f, 0.1f, 0.3f, 1.0f));
      }
    writeImage(tex, (out.parent_path() / image).string());
  }
  try {
    writeGltf(g_opt.output, outPrims, "moire param solve " + std::string(param::toString(method)),
              image);
  } catch (...) {
    // No half-written output: the checker goes when its glTF could not be written.
    std::error_code ec;
    if (!image.empty()) fs::remove(fs::path(g_opt.output).parent_path() / image, ec);
    throw;
  }
  if (g_opt.json)
    std::cout << report.dump(1) << "\n";
  else
    std::printf("wrote %s\n", g_opt.output.c_str());
  return 0;
}

void addSelection(CLI::App* cmd) {
  cmd->add_option("model", g_opt.model, "glTF model (.gltf, .glb)")->required();
  cmd->add_option("--mesh", g_opt.mesh, "Only this mesh (index)");
  cmd->add_option("--primitive", g_opt.primitive, "Only this primitive of each selected mesh");
  cmd->add_option("--texcoord", g_opt.texcoord, "UV set to measure: 0 or 1")
      ->check(CLI::Range(0, 1));
  cmd->add_flag("--json", g_opt.json, "Print as JSON");
}

}  // namespace

void addParamCommand(CLI::App& app) {
  g_param = app.add_subcommand("param", "Texture parameterizations: distortion, new UVs");
  g_param->require_subcommand(1);
  g_stats = g_param->add_subcommand("stats", "Distortion of a UV set per primitive");
  addSelection(g_stats);
  g_stats->add_option("--heatmap", g_opt.heatmap,
                      "Paint the triangles in texture space by distortion (.png/.exr)");
  g_stats->add_option("--metric", g_opt.metric, "Heat map metric")
      ->check(CLI::IsMember({"angle", "area", "l2", "linf"}));
  g_stats->add_option("--heatmap-size", g_opt.heatmapSize, "Heat map size in pixels")
      ->check(CLI::Range(16, 8192));
  g_solve = g_param->add_subcommand("solve", "New TEXCOORD_0 for a disk-like mesh");
  addSelection(g_solve);
  g_solve->add_option("--method", g_opt.method, "tutte | harmonic | lscm")
      ->check(CLI::IsMember({"tutte", "harmonic", "lscm"}));
  g_solve->add_option("-o,--output", g_opt.output, "Output glTF (NAME.gltf + NAME.bin)")
      ->required();
  g_solve
      ->add_option("--checker", g_opt.checker,
                   "Give the output a checker texture of N x N squares (NAME_checker.png)")
      ->check(CLI::Range(1, 256));
}

int runParamCommand() {
  if (!g_param || !*g_param) return -1;
  if (*g_stats) return runStats();
  if (*g_solve) return runSolve();
  return -1;
}

}  // namespace moire

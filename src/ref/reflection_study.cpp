#include "ref/reflection_study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "core/camera.hpp"
#include "core/error.hpp"
#include "core/probe.hpp"
#include "ref/cpu_renderer.hpp"
#include "ref/ray_scene.hpp"
#include "ref/supersample.hpp"

namespace moire::ref {

namespace {

float encode(float linear) {
  return linearToSrgb(std::clamp(linear, 0.0f, 1.0f));
}

// 1 where the primary ray through the pixel centre first hits a draw of mesh `mesh`. The ray is
// the line through the points at clip depth 0 and 0.5 of the pixel centre (inverse view-
// projection; docs/RENDERING.md "Transform": framebuffer y down, the projection flips y).
std::vector<uint8_t> objectMask(const Scene& scene, const RenderSettings& s, int mesh) {
  const ViewSetup v = resolveView(scene, s);
  const glm::mat4 inv = glm::inverse(v.proj * v.view);
  const RayScene rays(scene, s);
  std::vector<uint8_t> mask(static_cast<size_t>(s.width) * static_cast<size_t>(s.height), 0);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const float nx = 2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(s.width) - 1.0f;
      const float ny = 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(s.height) - 1.0f;
      const glm::vec4 a = inv * glm::vec4(nx, ny, 0.0f, 1.0f);
      const glm::vec4 b = inv * glm::vec4(nx, ny, 0.5f, 1.0f);
      const glm::vec3 o = glm::vec3(a) / a.w;
      const glm::vec3 d = glm::vec3(b) / b.w - o;
      Hit h;
      if (rays.closestHit({o, d}, h) && rays.items()[static_cast<size_t>(h.draw)].mesh == mesh)
        mask[static_cast<size_t>(y) * static_cast<size_t>(s.width) + static_cast<size_t>(x)] = 1;
    }
  return mask;
}

struct ErrorSums {
  long long pixels = 0;
  double rmse = 0.0, meanAbs8 = 0.0;
};

// RMSE and mean |difference| of a and b over the mask's pixels, on sRGB-encoded RGB.
ErrorSums errorOver(const ImageF& a, const ImageF& b, const std::vector<uint8_t>& mask) {
  ErrorSums e;
  double sum2 = 0.0, sumAbs = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (!mask[static_cast<size_t>(y) * static_cast<size_t>(a.width) + static_cast<size_t>(x)])
        continue;
      ++e.pixels;
      const glm::vec4 p = a.at(x, y), q = b.at(x, y);
      for (int c = 0; c < 3; ++c) {
        const double d = static_cast<double>(encode(p[c])) - static_cast<double>(encode(q[c]));
        sum2 += d * d;
        sumAbs += std::abs(d);
      }
    }
  if (e.pixels == 0) return e;
  const double n3 = 3.0 * static_cast<double>(e.pixels);
  e.rmse = std::sqrt(sum2 / n3);
  e.meanAbs8 = 255.0 * sumAbs / n3;
  return e;
}

}  // namespace

std::vector<ReflectionErrorRow> reflectionErrorStudy(const Scene& scene,
                                                     const RenderSettings& settings,
                                                     const std::vector<float>& radii,
                                                     const std::string& node, int supersample) {
  int nodeIndex = -1;
  for (size_t i = 0; i < scene.nodes.size(); ++i)
    if (scene.nodes[i].name == node) nodeIndex = static_cast<int>(i);
  if (nodeIndex < 0 || scene.nodes[static_cast<size_t>(nodeIndex)].mesh < 0)
    throw InputError(scene.sourcePath, "nodes",
                     "no node named '" + node + "' with a mesh (the reflective object to scale)");
  const int mesh = scene.nodes[static_cast<size_t>(nodeIndex)].mesh;
  std::vector<ReflectionErrorRow> rows;
  auto cpu = makeCpuRenderer();
  // At m times the size, box-filtered down: (m k)^2 samples a pixel under FSAA k, past the
  // scene file's FSAA limit, for the small balls whose reflection is minified the most.
  auto render = [&](const Scene& sc, RenderSettings s, int m) {
    if (m <= 1) return cpu->render(sc, s);
    s.width *= m;
    s.height *= m;
    return boxDownsample(cpu->render(sc, s), m);
  };
  const int m = std::max(1, supersample);
  for (float radius : radii) {
    Scene sc = scene;
    Node& n = sc.nodes[static_cast<size_t>(nodeIndex)];
    n.local = n.local * glm::scale(glm::mat4(1.0f), glm::vec3(radius));
    ReflectionErrorRow row;
    row.radius = radius;
    RenderSettings probe = settings;
    probe.probe.source = EnvSource::Probe;
    probe.probe.reflection = ReflectionMethod::Lookup;
    probe.probe.resolved = false;
    RenderSettings traced = probe;
    traced.probe.reflection = ReflectionMethod::Raytrace;
    row.probe = render(sc, probe, m);
    row.raytraced = render(sc, traced, m);
    row.mask = objectMask(sc, settings, mesh);
    const ErrorSums e = errorOver(row.probe, row.raytraced, row.mask);
    row.pixels = e.pixels;
    if (row.pixels > 0) {
      row.rmse = e.rmse;
      row.meanAbs8 = e.meanAbs8;
      row.psnr = row.rmse > 0.0 ? 20.0 * std::log10(1.0 / row.rmse)
                                : std::numeric_limits<double>::infinity();
    }
    // A regular k x k supersampling's error falls at least as 1/k, so the k/2 render's distance
    // to the k render estimates the latter's error from above (as for the AA ground truth).
    // With m >= 2 the half render is the same FSAA at m / 2 times the size.
    if (m >= 2) {
      row.truthRmse = errorOver(render(sc, traced, m / 2), row.raytraced, row.mask).rmse;
    } else if (traced.aa.method == AaMethod::Fsaa && traced.aa.fsaaFactor >= 2) {
      RenderSettings half = traced;
      half.aa.fsaaFactor = traced.aa.fsaaFactor / 2;
      if (half.aa.fsaaFactor < 2) half.aa.method = AaMethod::None;
      row.truthRmse = errorOver(cpu->render(sc, half), row.raytraced, row.mask).rmse;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace moire::ref

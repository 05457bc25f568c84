#include "core/probe.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

#include "core/renderer.hpp"
#include "core/settings.hpp"

namespace moire {

bool ProbeSettings::hidden(int draw) const {
  return std::binary_search(hiddenDraws.begin(), hiddenDraws.end(), draw);
}

const EnvMap* ProbeSettings::cubeFor(int draw) const {
  for (const Capture& c : captures)
    if (std::find(c.draws.begin(), c.draws.end(), draw) != c.draws.end()) return c.cube.get();
  return nullptr;
}

std::vector<ProbeObject> probeObjects(const Scene& scene, const std::vector<DrawItem>& items) {
  std::vector<ProbeObject> out;
  std::vector<std::pair<int, glm::mat4>> keys;  // (mesh, world) of each object
  for (size_t d = 0; d < items.size(); ++d) {
    const DrawItem& it = items[d];
    const Primitive& prim = scene.meshes[it.mesh].primitives[it.primitive];
    if (!materialOf(scene, prim).reflection.reflective()) continue;
    size_t k = 0;
    while (k < keys.size() && !(keys[k].first == it.mesh && keys[k].second == it.world)) ++k;
    if (k == keys.size()) {
      keys.emplace_back(it.mesh, it.world);
      out.push_back({});
    }
    out[k].draws.push_back(static_cast<int>(d));
    out[k].bounds.extend(it.worldBounds);
  }
  return out;
}

glm::vec3 probeFaceForward(int face) {
  static const glm::vec3 kForward[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                        {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  return kForward[face];
}

glm::vec3 probeFaceUp(int face) {
  // Vulkan spec, "Cube Map Face Selection" table: tc is -ry for +-X and +-Z, +rz for +Y, -rz for
  // -Y; t grows down the image, so the image's up is the direction of -tc.
  static const glm::vec3 kUp[6] = {{0, 1, 0}, {0, 1, 0}, {0, 0, -1},
                                   {0, 0, 1}, {0, 1, 0}, {0, 1, 0}};
  return kUp[face];
}

ImageF mirrorColumns(const ImageF& img) {
  ImageF out(img.width, img.height);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) out.set(img.width - 1 - x, y, img.at(x, y));
  return out;
}

RenderSettings probeFaceSettings(const RenderSettings& base, glm::vec3 p, int face, int size,
                                 float znear) {
  RenderSettings s = base;
  s.width = s.height = size;
  s.camera = CameraSettings{};
  s.camera.position = p;
  s.camera.target = p + probeFaceForward(face);
  s.camera.up = probeFaceUp(face);
  s.camera.fovDegrees = 90.0f;  // a cube face spans 90 degrees (and aspect 1)
  s.camera.znear = znear;
  s.aa = AaSettings{};
  s.aa.method = AaMethod::None;
  s.post = PostSettings{};
  s.probe.source = EnvSource::File;
  s.probe.reflection = ReflectionMethod::Lookup;
  s.probe.captures.clear();
  s.probe.resolved = true;
  return s;
}

bool probesWanted(const RenderSettings& s) {
  return s.probe.source == EnvSource::Probe && s.probe.reflection == ReflectionMethod::Lookup &&
         !s.probe.resolved;
}

RenderSettings resolveProbes(Renderer& renderer, const Scene& scene, const RenderSettings& base) {
  RenderSettings out = base;
  out.probe.resolved = true;
  if (!probesWanted(base)) return out;
  const std::vector<DrawItem> items = flatten(scene);
  const Aabb world = worldBounds(scene);
  // Near plane: a small fraction of the scene's size, so geometry close to the probe point is
  // kept; D32 float depth keeps enough precision for the rest of a room-sized scene.
  const float diag = world.valid() ? glm::length(world.max - world.min) : 1.0f;
  const float znear = std::max(1e-4f, 1e-3f * diag);
  for (const ProbeObject& obj : probeObjects(scene, items)) {
    ProbeSettings::Capture cap;
    cap.draws = obj.draws;
    cap.point = base.probe.point.value_or(obj.bounds.center());
    auto cube = std::make_shared<EnvMap>();
    cube->type = EnvMapType::Cube;
    for (int face = 0; face < 6; ++face) {
      RenderSettings fs = probeFaceSettings(base, cap.point, face, base.probe.size, znear);
      fs.probe.hiddenDraws = obj.draws;
      std::sort(fs.probe.hiddenDraws.begin(), fs.probe.hiddenDraws.end());
      cube->faces.push_back(mirrorColumns(renderer.render(scene, fs)));
    }
    cap.cube = std::move(cube);
    out.probe.captures.push_back(std::move(cap));
  }
  return out;
}

}  // namespace moire

#include "core/scene.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <glm/gtc/matrix_inverse.hpp>

namespace moire {

void Aabb::extend(glm::vec3 p) {
  min = glm::min(min, p);
  max = glm::max(max, p);
}

void Aabb::extend(const Aabb& b) {
  if (!b.valid()) return;
  extend(b.min);
  extend(b.max);
}

Aabb Aabb::transformed(const glm::mat4& m) const {
  Aabb out;
  if (!valid()) return out;
  for (int i = 0; i < 8; ++i) {
    glm::vec3 c((i & 1) ? max.x : min.x, (i & 2) ? max.y : min.y, (i & 4) ? max.z : min.z);
    out.extend(glm::vec3(m * glm::vec4(c, 1.0f)));
  }
  return out;
}

glm::mat3 TextureTransform::matrix() const {
  // KHR_texture_transform: matrix = translation * rotation * scale. The rotation turns the UVs
  // "counter-clockwise", i.e. uv' = (u cos + v sin, -u sin + v cos). The README's GLSL snippet has
  // the opposite sign; its own JSON example (offset [0,1], rotation pi/2, scale 0.5 selects the
  // lower-left quadrant) only works with this one, and so does the TextureTransformTest model.
  const float c = std::cos(rotation), s = std::sin(rotation);
  glm::mat3 t(1.0f), r(1.0f), sc(1.0f);
  t[2] = glm::vec3(offset, 1.0f);
  r[0] = glm::vec3(c, -s, 0.0f);
  r[1] = glm::vec3(s, c, 0.0f);
  sc[0][0] = scale.x;
  sc[1][1] = scale.y;
  return t * r * sc;
}

const char* toString(AlphaMode m) {
  switch (m) {
    case AlphaMode::Opaque:
      return "OPAQUE";
    case AlphaMode::Mask:
      return "MASK";
    case AlphaMode::Blend:
      return "BLEND";
  }
  return "?";
}

std::vector<DrawItem> flatten(const Scene& scene) {
  std::vector<DrawItem> items;
  std::function<void(int, const glm::mat4&, int)> visit = [&](int n, const glm::mat4& parent,
                                                              int depth) {
    if (n < 0 || n >= static_cast<int>(scene.nodes.size()) || depth > 1024) return;
    const Node& node = scene.nodes[static_cast<size_t>(n)];
    const glm::mat4 world = parent * node.local;
    if (node.mesh >= 0 && node.mesh < static_cast<int>(scene.meshes.size())) {
      const Mesh& mesh = scene.meshes[static_cast<size_t>(node.mesh)];
      const glm::mat3 upper(world);
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        DrawItem it;
        it.mesh = node.mesh;
        it.primitive = static_cast<int>(p);
        it.world = world;
        it.normalMatrix = glm::inverseTranspose(upper);
        it.mirrored = glm::determinant(upper) < 0.0f;
        it.worldBounds = mesh.primitives[p].bounds.transformed(world);
        items.push_back(it);
      }
    }
    for (int c : node.children) visit(c, world, depth + 1);
  };
  for (int r : scene.roots) visit(r, glm::mat4(1.0f), 0);
  return items;
}

std::vector<CameraInstance> cameraInstances(const Scene& scene) {
  std::vector<CameraInstance> out;
  std::function<void(int, const glm::mat4&, int)> visit = [&](int n, const glm::mat4& parent,
                                                              int depth) {
    if (n < 0 || n >= static_cast<int>(scene.nodes.size()) || depth > 1024) return;
    const Node& node = scene.nodes[static_cast<size_t>(n)];
    const glm::mat4 world = parent * node.local;
    if (node.camera >= 0) out.push_back({node.camera, world});
    for (int c : node.children) visit(c, world, depth + 1);
  };
  for (int r : scene.roots) visit(r, glm::mat4(1.0f), 0);
  // glTF cameras are referenced by index; keep the order of the cameras array for "first camera".
  std::stable_sort(out.begin(), out.end(), [](const CameraInstance& a, const CameraInstance& b) {
    return a.camera < b.camera;
  });
  return out;
}

Aabb worldBounds(const Scene& scene) {
  Aabb b;
  for (const DrawItem& it : flatten(scene)) b.extend(it.worldBounds);
  return b;
}

const Material& materialOf(const Scene& scene, const Primitive& p) {
  static const Material kDefault{};
  if (p.material >= 0 && p.material < static_cast<int>(scene.materials.size()))
    return scene.materials[static_cast<size_t>(p.material)];
  return kDefault;
}

std::vector<int> drawOrder(const Scene& scene, const std::vector<DrawItem>& items,
                           const glm::mat4& view) {
  std::vector<int> opaque, blend;
  for (size_t i = 0; i < items.size(); ++i) {
    const Primitive& p = scene.meshes[static_cast<size_t>(items[i].mesh)]
                             .primitives[static_cast<size_t>(items[i].primitive)];
    (materialOf(scene, p).alphaMode == AlphaMode::Blend ? blend : opaque)
        .push_back(static_cast<int>(i));
  }
  auto depth = [&](int i) {
    // View space looks down -z: a larger -z is farther away.
    return -(view * glm::vec4(items[static_cast<size_t>(i)].worldBounds.center(), 1.0f)).z;
  };
  std::stable_sort(blend.begin(), blend.end(), [&](int a, int b) { return depth(a) > depth(b); });
  opaque.insert(opaque.end(), blend.begin(), blend.end());
  return opaque;
}

}  // namespace moire

#include "core/camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "core/error.hpp"

namespace moire {

glm::mat4 perspectiveVk(float yfov, float aspect, float znear, std::optional<float> zfar) {
  // glTF 2.0 spec 3.10.3 (projection matrices), rewritten for z_clip in [0, w] and y flipped.
  const float t = std::tan(0.5f * yfov);
  glm::mat4 m(0.0f);
  m[0][0] = 1.0f / (aspect * t);
  m[1][1] = -1.0f / t;
  m[2][3] = -1.0f;
  if (zfar) {
    const float f = *zfar, n = znear;
    m[2][2] = f / (n - f);
    m[3][2] = n * f / (n - f);
  } else {
    // Infinite far plane: z_clip / w_clip -> 1 as distance -> infinity.
    m[2][2] = -1.0f;
    m[3][2] = -znear;
  }
  return m;
}

glm::mat4 orthographicVk(float xmag, float ymag, float znear, float zfar) {
  glm::mat4 m(1.0f);
  m[0][0] = 1.0f / xmag;
  m[1][1] = -1.0f / ymag;
  m[2][2] = 1.0f / (znear - zfar);
  m[3][2] = znear / (znear - zfar);
  return m;
}

namespace {

ViewSetup resolveCentred(const Scene& scene, const RenderSettings& s) {
  ViewSetup v;
  const float aspect = static_cast<float>(s.width) / static_cast<float>(s.height);
  const CameraSettings& c = s.camera;
  const Aabb bounds = worldBounds(scene);
  const float radius =
      bounds.valid() ? std::max(0.5f * glm::length(bounds.max - bounds.min), 1e-3f) : 1.0f;

  auto lookAtCamera = [&](glm::vec3 eye, glm::vec3 target, glm::vec3 up, float nearDefault,
                          float farDefault) {
    v.eye = eye;
    v.view = glm::lookAtRH(eye, target, up);
    v.proj = perspectiveVk(glm::radians(c.fovDegrees), aspect, c.znear.value_or(nearDefault),
                           c.zfar ? c.zfar : std::optional<float>(farDefault));
  };

  if (c.position) {
    const float dist = glm::length(*c.position - (bounds.valid() ? bounds.center() : c.target));
    lookAtCamera(*c.position, c.target, c.up, std::max(1e-3f, 0.01f * std::min(dist, radius)),
                 std::max(dist + 4.0f * radius, 100.0f * radius));
    v.source = "settings";
    return v;
  }

  const std::vector<CameraInstance> cams = cameraInstances(scene);
  if (c.index) {
    const int idx = *c.index;
    if (idx < 0 || idx >= static_cast<int>(scene.cameras.size()))
      throw InputError("", "camera.index",
                       "camera " + std::to_string(idx) + " does not exist; the glTF has " +
                           std::to_string(scene.cameras.size()) + " camera(s)");
  }
  const CameraInstance* inst = nullptr;
  for (const CameraInstance& ci : cams)
    if (!c.index || ci.camera == *c.index) {
      inst = &ci;
      break;
    }
  if (c.index && !inst)
    throw InputError("", "camera.index",
                     "camera " + std::to_string(*c.index) + " is not placed by any node");

  if (inst) {
    const Camera& cam = scene.cameras[static_cast<size_t>(inst->camera)];
    // Camera nodes may carry scale; only rotation and translation define the view.
    glm::mat4 world = inst->world;
    for (int i = 0; i < 3; ++i) world[i] = glm::vec4(glm::normalize(glm::vec3(world[i])), 0.0f);
    v.view = glm::inverse(world);
    v.eye = glm::vec3(inst->world[3]);
    const float znear = c.znear.value_or(cam.znear);
    if (cam.type == Camera::Type::Perspective) {
      v.proj = perspectiveVk(cam.yfov, cam.aspectRatio.value_or(aspect), znear,
                             c.zfar ? c.zfar : cam.zfar);
    } else {
      v.orthographic = true;
      v.proj =
          orthographicVk(cam.xmag, cam.ymag, znear, c.zfar.value_or(cam.zfar.value_or(100.0f)));
    }
    v.source = "gltf";
    return v;
  }

  // Framing camera: look at the bounds' centre from the front and slightly above, far enough that
  // the bounding sphere fits the vertical and horizontal field of view.
  const float fov = glm::radians(c.fovDegrees);
  const float halfMin = 0.5f * std::min(fov, 2.0f * std::atan(std::tan(0.5f * fov) * aspect));
  const float dist = radius / std::sin(halfMin);
  const glm::vec3 centre = bounds.valid() ? bounds.center() : glm::vec3(0.0f);
  const glm::vec3 dir = glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f));
  lookAtCamera(centre + dir * dist, centre, glm::vec3(0, 1, 0),
               std::max(1e-4f, dist - 1.5f * radius) * 0.5f, dist + 2.0f * radius);
  v.source = "framing";
  return v;
}

}  // namespace

ViewSetup resolveView(const Scene& scene, const RenderSettings& s) {
  ViewSetup v = resolveCentred(scene, s);
  if (s.jitter == glm::vec2(0.0f)) return v;
  // render.post.method = taa's jitter: x_fb = (x_clip / w + 1) * W / 2, so adding -2 j / W times
  // w_clip to x_clip moves the scene by -j px and the pixel centre samples the scene at
  // centre + j (the emulated sample locations' offset, gpu/draw_data.cpp); likewise y (the
  // projection already points y down). Both paths transform by this one matrix.
  glm::mat4 offset(1.0f);
  offset[3][0] = -2.0f * s.jitter.x / static_cast<float>(s.width);
  offset[3][1] = -2.0f * s.jitter.y / static_cast<float>(s.height);
  v.proj = offset * v.proj;
  return v;
}

}  // namespace moire

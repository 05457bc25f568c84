#include "viewer/orbit_camera.hpp"

#include <algorithm>
#include <cmath>

namespace moire::viewer {

namespace {
constexpr float kPitchLimit = 1.55f;  // just under pi/2
}

OrbitCamera OrbitCamera::lookingAt(glm::vec3 eye, glm::vec3 target) {
  OrbitCamera c;
  c.target = target;
  const glm::vec3 d = eye - target;
  c.distance = std::max(glm::length(d), 1e-4f);
  c.pitch =
      std::clamp(std::asin(std::clamp(d.y / c.distance, -1.0f, 1.0f)), -kPitchLimit, kPitchLimit);
  c.yaw = std::atan2(d.x, d.z);
  return c;
}

glm::vec3 OrbitCamera::eye() const {
  const float cp = std::cos(pitch);
  return target + distance * glm::vec3(cp * std::sin(yaw), std::sin(pitch), cp * std::cos(yaw));
}

void OrbitCamera::orbit(float dx, float dy, float radiansPerPixel) {
  yaw -= dx * radiansPerPixel;
  pitch = std::clamp(pitch + dy * radiansPerPixel, -kPitchLimit, kPitchLimit);
}

void OrbitCamera::pan(float dx, float dy, float viewHeightPixels, float fovDegrees) {
  // World units per pixel at the target: the view's height there is 2 d tan(fov / 2).
  const float perPixel = 2.0f * distance * std::tan(glm::radians(fovDegrees) * 0.5f) /
                         std::max(viewHeightPixels, 1.0f);
  const glm::vec3 forward = glm::normalize(target - eye());
  const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0.0f, 1.0f, 0.0f)));
  const glm::vec3 up = glm::cross(right, forward);
  target += (-dx * right + dy * up) * perPixel;
}

void OrbitCamera::zoom(float steps) {
  distance = std::max(distance / std::pow(1.1f, steps), 1e-4f);
}

}  // namespace moire::viewer

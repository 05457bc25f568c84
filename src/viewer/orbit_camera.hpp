#pragma once
// The viewer's orbit / pan / zoom camera: a target, a distance and two angles. Pure math (no
// window, no Vulkan) so it is tested without a display; the viewer feeds it mouse deltas and
// writes its pose into RenderSettings::camera.
#include <glm/glm.hpp>

namespace moire::viewer {

struct OrbitCamera {
  glm::vec3 target{0.0f};
  float distance = 1.0f;
  float yaw = 0.0f;    // radians about +y; 0 looks down -z (the eye on +z of the target)
  float pitch = 0.0f;  // radians, clamped inside (-pi/2, pi/2) so `up` never lines up with it

  // The pose that looks from `eye` at `target`.
  static OrbitCamera lookingAt(glm::vec3 eye, glm::vec3 target);
  glm::vec3 eye() const;
  // Mouse drag in pixels: `radiansPerPixel` per pixel of yaw and pitch.
  void orbit(float dxPixels, float dyPixels, float radiansPerPixel = 0.01f);
  // Moves the target in the view plane; `viewHeightPixels` maps pixels to world units at the
  // target's distance for a vertical field of view `fovDegrees`, so the point under the cursor
  // stays under it.
  void pan(float dxPixels, float dyPixels, float viewHeightPixels, float fovDegrees);
  // Scroll steps: each step divides the distance by 1.1 (positive: closer).
  void zoom(float steps);
};

}  // namespace moire::viewer

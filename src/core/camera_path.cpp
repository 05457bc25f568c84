#include "core/camera_path.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/trigonometric.hpp>

namespace moire {

CameraSettings cameraAtFrame(const RenderSettings& s, int frame) {
  CameraSettings c = s.camera;
  const CameraPath& p = s.cameraPath;
  switch (p.type) {
    case CameraPathType::None:
      return c;
    case CameraPathType::Orbit: {
      const float a = glm::radians(p.startDegrees + static_cast<float>(frame) * p.degreesPerFrame);
      c.position = p.center + glm::vec3(p.radius * std::sin(a), p.height, p.radius * std::cos(a));
      c.target = p.center;
      return c;
    }
    case CameraPathType::Dolly: {
      const float t =
          p.frames > 1
              ? std::clamp(static_cast<float>(frame) / static_cast<float>(p.frames - 1), 0.0f, 1.0f)
              : 1.0f;
      c.position = glm::mix(p.from, p.to, t);
      c.target = p.target;
      return c;
    }
  }
  return c;
}

RenderSettings settingsAtFrame(const RenderSettings& s, int frame) {
  RenderSettings out = s;
  out.camera = cameraAtFrame(s, frame);
  out.frameIndex = frame;
  return out;
}

}  // namespace moire

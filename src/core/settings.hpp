#pragma once
// Render settings: everything a scene file says besides the glTF itself. The scene-file parser
// (src/io/scene_file) fills this from JSON with validation; renderers only read it. Later issues
// extend the `render` part (texture filtering, environment, anti-aliasing, post-processing).
#include <optional>
#include <string>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/caps.hpp"
#include "core/texture_settings.hpp"

namespace moire {

struct CameraSettings {
  // A glTF camera by index. Without it and without `position`: the glTF's first camera, else a
  // camera that frames the scene's bounds.
  std::optional<int> index;
  // A look-at camera (wins over `index` when given).
  std::optional<glm::vec3> position;
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovDegrees = 45.0f;    // vertical field of view of the look-at / framing camera
  std::optional<float> znear;  // overrides the camera's near plane
  std::optional<float> zfar;   // overrides the camera's far plane
};

struct LightSettings {
  bool enabled = true;
  glm::vec3 direction{-0.4f, -1.0f, -0.5f};  // direction the light travels, world space
  glm::vec3 color{1.0f};                     // linear, times intensity
  float intensity = 1.0f;
  float ambient = 0.25f;  // constant term so unlit sides are not black
};

struct AaSettings {
  int samples = 1;  // hardware MSAA sample count (the device must support it)
};


struct RenderSettings {
  int width = 800;
  int height = 600;
  glm::vec4 background{0.05f, 0.06f, 0.08f, 1.0f};  // linear RGBA
  CameraSettings camera;
  LightSettings light;
  AaSettings aa;            // scene file: render.aa
  TextureSettings texture;  // scene file: render.texture (absent: as the glTF says)
};

// Checks what depends on the device; throws InputError naming the field (and listing what is
// supported) when the device cannot do it. `file` is the scene file for the message.
void validateAgainstDevice(const RenderSettings& s, const DeviceCaps& caps,
                           const std::string& file);

}  // namespace moire

#pragma once
// The camera both renderers use: view and projection in Vulkan's conventions (clip-space depth
// in [0, 1], framebuffer y pointing down). Computed once here so that the two paths transform
// vertices identically; everything after the projection is each path's own.
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/scene.hpp"
#include "core/settings.hpp"

namespace moire {

struct ViewSetup {
  glm::mat4 view{1.0f};  // world -> camera (camera looks down -z, +y up: glTF's convention)
  glm::mat4 proj{1.0f};  // camera -> Vulkan clip space
  glm::vec3 eye{0.0f};
  bool orthographic = false;
  const char* source = "";  // "settings", "gltf", "framing": where the camera came from
};

// glTF camera -> Vulkan clip space. glTF gives OpenGL-style matrices (glTF 2.0 spec, 3.10.3);
// this maps depth to [0, 1] and flips y so that +y is up on screen in a y-down framebuffer.
glm::mat4 perspectiveVk(float yfov, float aspect, float znear, std::optional<float> zfar);
glm::mat4 orthographicVk(float xmag, float ymag, float znear, float zfar);

// Throws InputError("", "camera.index", ...) for an index the glTF does not have.
ViewSetup resolveView(const Scene& scene, const RenderSettings& settings);

}  // namespace moire

#pragma once
// Environment maps: the contract both paths read (which parameterization, its images, the sphere
// map's frame). The direction <-> texture coordinate math is written twice, in GLSL
// (shaders/include/envmap.glsl) and in C++ (src/ref/envmap.hpp), never shared.
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/image.hpp"

namespace moire {

// Axis convention (all map types): world directions, +y up, right-handed. The lat-long map's
// centre column looks along +z, its u = 1/4 column along +x (OpenEXR's ImfEnvmap convention, so a
// lat-long OpenEXR file needs no remapping). Cube faces follow the Vulkan spec exactly.
enum class EnvMapType { LatLong, Sphere, Cube, Paraboloid };

// The map type's name (core/enum_names.hpp holds the list).
const char* toString(EnvMapType t);

// Parses "latlong", "sphere", "cube" or "paraboloid"; false when `s` is none of them.
inline bool parseEnvMapType(const std::string& s, EnvMapType& out) {
  for (EnvMapType t :
       {EnvMapType::LatLong, EnvMapType::Sphere, EnvMapType::Cube, EnvMapType::Paraboloid})
    if (s == toString(t)) {
      out = t;
      return true;
    }
  return false;
}

// The sphere map's frame: the map's centre is the direction back towards the camera that
// photographed the mirror ball (`toViewer`); `up` is the image's up (made orthogonal to toViewer).
struct SphereFrame {
  glm::vec3 toViewer{0.0f, 0.0f, 1.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
};

// An environment map in memory. Linear float RGBA images, row 0 at the top.
//   LatLong, Sphere: faces[0], any size (lat-long is usually 2:1, sphere square).
//   Cube: faces[0..5] in Vulkan layer order +X, -X, +Y, -Y, +Z, -Z, square, equal sizes, each in
//         the orientation of the Vulkan spec's face table (texel (0,0) at s = t = 0).
//   Paraboloid: faces[0] front (directions with z >= 0), faces[1] back, square, equal sizes.
struct EnvMap {
  EnvMapType type = EnvMapType::LatLong;
  std::vector<ImageF> faces;
  SphereFrame sphere;  // only for Sphere
};

}  // namespace moire

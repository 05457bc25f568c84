#pragma once
// Projection mappings ("Global parameterizations"): a material's `mapping` block (glTF
// material extras `"moire": {"mapping": {...}}`, or a scene file's `materials.<name>.mapping`)
// and the ONE place that turns it and the primitive's bounding box into the proxy both renderers
// map with (resolveMapping). The per-fragment math -- atan2, acos, face selection, the projective
// divide -- is written twice, shaders/include/mapping.glsl and src/ref/mapping.cpp; only the
// proxy's affine frame is shared, like resolveView's matrices.
//
// The distortion heat map (`render.debug`) lives here too: which metric, and the per-triangle
// values both renderers paint (core/distortion_field.hpp).
#include <optional>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace moire {

struct Aabb;

// uv: the mesh's texture coordinates (as without a mapping). The others compute the coordinate
// per fragment from the object-space position (and normal for cube) on a proxy shape; projective
// from the world-space position through a projector's view and projection.
enum class MappingType { Uv, Planar, Cylinder, Sphere, Cube, Projective };

struct ProjectorSettings {
  glm::vec3 position{0.0f, 0.0f, 5.0f};  // world space
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovDegrees = 30.0f;  // vertical field of view
  float aspect = 1.0f;       // width / height of the projected image
  bool operator==(const ProjectorSettings&) const = default;
};

struct MappingSettings {
  MappingType type = MappingType::Uv;
  // planar: the projection direction (absent: +z); cylinder, sphere: the pole axis (absent: +y).
  // Unused by cube (the object's axes) and projective.
  std::optional<glm::vec3> axis;
  std::optional<glm::vec3> origin;  // proxy centre, object space (absent: the bounds' centre)
  // Proxy extents along (u direction, v direction, axis) for planar and cylinder, along the
  // object's (x, y, z) for cube; absent: the object bounding box's extents in that frame.
  std::optional<glm::vec3> size;
  glm::vec2 repeat{1.0f};  // the texture repeats this often across the proxy
  ProjectorSettings projector;
  bool operator==(const MappingSettings&) const = default;
};

// What both renderers map with. `toProxy` takes OBJECT-space positions to proxy space:
//   planar      p' = ((d.U)/size.x, (d.V)/size.y, d.A)          d = p - origin
//               uv = (0.5 + p'.x, 0.5 - p'.y) * repeat
//   cylinder    p' = (d.U, d.V, (d.A)/size.z)
//               uv = (atan2(p'.y, p'.x) / 2pi + 0.5, 0.5 - p'.z) * repeat
//   sphere      p' = (d.U, d.V, d.A)
//               uv = (atan2(p'.y, p'.x) / 2pi + 0.5, acos(p'.z / |p'|) / pi) * repeat
//   cube        p' = 2 d / size (object axes: the box is [-1, 1]^3); the major axis of the
//               object-space normal picks the face, (s, t) as the cube-map face table (Vulkan
//               spec 16.5.4 "Cube Map Face Selection") with p' projected along that axis,
//               uv = ((sc + 1) / 2, (tc + 1) / 2) * repeat: every face shows the whole texture
//   projective  p' = projector proj * view * world (clip space); in front of the projector and
//               inside its frustum uv = p'.xy / p'.w * 0.5 + 0.5, elsewhere black
// (U, V, A) is the right-handed frame built from the axis: A = normalize(axis), U the object
// axis least aligned with A (x before y before z on ties) made orthogonal to A, V = A x U.
struct ResolvedMapping {
  MappingType type = MappingType::Uv;
  glm::mat4 toProxy{1.0f};
  glm::vec2 repeat{1.0f};
  // The texture period of u across the seam (cylinder, sphere: repeat.x), 0 for the others:
  // the LOD's u derivative is taken modulo this so the seam does not blur
  // (docs/techniques/projection-mappings.md).
  float uPeriod = 0.0f;
};

// `bounds` is the primitive's object-space bounding box, `world` the draw item's transform
// (projective only).
ResolvedMapping resolveMapping(const MappingSettings& m, const Aabb& bounds,
                               const glm::mat4& world);

// The right-handed frame (U, V, A) of a proxy axis (see ResolvedMapping).
void proxyFrame(glm::vec3 axis, glm::vec3& u, glm::vec3& v, glm::vec3& a);

// render.debug: the distortion heat map replaces the shading (src/core/distortion_field.hpp).
enum class DebugView { None, DistortionAngle, DistortionArea, StretchL2, StretchLinf };

const char* toString(MappingType t);
const char* toString(DebugView v);

}  // namespace moire

#include "ref/mapping.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "core/distortion_field.hpp"

namespace moire::ref {

namespace {
constexpr float kInvTwoPi = 0.15915494309189535f;  // 1 / (2 pi)
constexpr float kInvPi = 0.3183098861837907f;      // 1 / pi
}  // namespace

namespace {
// (sc, tc) of the cube-map face table (Vulkan spec 16.5.4) for faces +x, -x, +y, -y, +z, -z.
glm::vec2 faceST(int face, glm::vec3 p) {
  switch (face) {
    case 0:
      return {-p.z, -p.y};
    case 1:
      return {p.z, -p.y};
    case 2:
      return {p.x, p.z};
    case 3:
      return {p.x, -p.z};
    case 4:
      return {p.x, -p.y};
    default:
      return {-p.x, -p.y};
  }
}
}  // namespace

glm::vec2 cubeDerivative(const ResolvedMapping& r, int face, glm::vec3 dp) {
  return 0.5f * faceST(face, dp) * r.repeat;
}

int cubeFace(glm::vec3 n) {
  const float ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
  if (ax >= ay && ax >= az) return n.x >= 0.0f ? 0 : 1;
  if (ay >= az) return n.y >= 0.0f ? 2 : 3;
  return n.z >= 0.0f ? 4 : 5;
}

MappedUv mapFromProxy(const ResolvedMapping& r, glm::vec4 p, glm::vec3 objNormal) {
  MappedUv m;
  switch (r.type) {
    case MappingType::Uv:
      break;
    case MappingType::Planar:
      // Orthographic projection along A onto the (U, V) plane; v runs down the texture as V
      // runs up the object, so the image is upright seen from +A.
      m.uv = glm::vec2(0.5f + p.x, 0.5f - p.y) * r.repeat;
      break;
    case MappingType::Cylinder:
      // u from the angle about A (the seam where U points away, angle +-pi), v from the height.
      m.uv = glm::vec2(std::atan2(p.y, p.x) * kInvTwoPi + 0.5f, 0.5f - p.z) * r.repeat;
      break;
    case MappingType::Sphere: {
      // u the longitude as the cylinder's, v the colatitude acos(z / |p|) / pi: 0 at +A.
      const float len = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      const float c = len > 0.0f ? std::clamp(p.z / len, -1.0f, 1.0f) : 1.0f;
      m.uv = glm::vec2(std::atan2(p.y, p.x) * kInvTwoPi + 0.5f, std::acos(c) * kInvPi) * r.repeat;
      break;
    }
    case MappingType::Cube: {
      // Vulkan spec 16.5.4 "Cube Map Face Selection" (table), with the position projected along
      // the face's axis instead of divided by the major coordinate: a box mapping.
      const glm::vec2 st = faceST(cubeFace(objNormal), glm::vec3(p));
      m.uv = glm::vec2(0.5f * (st.x + 1.0f), 0.5f * (st.y + 1.0f)) * r.repeat;
      break;
    }
    case MappingType::Projective:
      // Projective texture mapping (Segal et al., "Fast Shadows and Lighting Effects Using
      // Texture Mapping", SIGGRAPH 1992): the projector's clip coordinate, interpolated
      // perspective-correctly, divided per fragment.
      if (p.w > 0.0f) {
        const glm::vec2 ndc(p.x / p.w, p.y / p.w);
        m.inside = std::abs(ndc.x) <= 1.0f && std::abs(ndc.y) <= 1.0f;
        m.uv = ndc * 0.5f + 0.5f;
      } else {
        m.inside = false;  // behind the projector (or in its plane)
      }
      break;
  }
  return m;
}

MappedUv mapPoint(const ResolvedMapping& r, glm::vec3 objPos, glm::vec3 objNormal) {
  return mapFromProxy(r, r.toProxy * glm::vec4(objPos, 1.0f), objNormal);
}

glm::vec2 wrapDerivative(glm::vec2 d, float uPeriod) {
  if (uPeriod > 0.0f) d.x -= uPeriod * std::floor(d.x / uPeriod + 0.5f);
  return d;
}

glm::vec3 distortionColour(float value) {
  if (value < 0.0f) return {1.0f, 0.0f, 1.0f};  // kDistortionInvalid: degenerate or flipped
  const float x = std::clamp(value / kDistortionRampMax, 0.0f, 1.0f);
  const float s = x * 3.0f;
  const int i = std::min(2, static_cast<int>(s));
  const float f = s - static_cast<float>(i);
  glm::vec3 c;
  for (int k = 0; k < 3; ++k)
    c[k] = kDistortionRamp[i][k] + (kDistortionRamp[i + 1][k] - kDistortionRamp[i][k]) * f;
  return c;
}

}  // namespace moire::ref

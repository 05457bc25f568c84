#pragma once
// Projection mappings on the CPU reference (docs/techniques/projection-mappings.md): the texture
// coordinate of a fragment from its proxy-space position (core ResolvedMapping::toProxy times the
// object-space position) and its object-space normal, written from that page independently of
// shaders/include/mapping.glsl. Also the distortion heat map's colour ramp.
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/mapping.hpp"

namespace moire::ref {

struct MappedUv {
  glm::vec2 uv{0.0f};
  bool inside = true;  // projective: in front of the projector and inside its frustum
};

// The cube face the normal's major axis picks, in cube-map order +x, -x, +y, -y, +z, -z; ties go
// to x before y before z.
int cubeFace(glm::vec3 n);

// `proxy` = r.toProxy * vec4(objPos, 1); `objNormal` need not be normalised (cube only).
MappedUv mapFromProxy(const ResolvedMapping& r, glm::vec4 proxy, glm::vec3 objNormal);
// The same from the object-space position.
MappedUv mapPoint(const ResolvedMapping& r, glm::vec3 objPos, glm::vec3 objNormal);

// The cube mapping's texture-coordinate change for a proxy-space change dp on face `face`: the
// face's (linear) projection, so a quad across a face change gets the footprint of one face
// instead of the jump between two.
glm::vec2 cubeDerivative(const ResolvedMapping& r, int face, glm::vec3 dp);

// A coarse derivative difference with its u component taken modulo the u period (cylinder,
// sphere): d - P floor(d / P + 1/2), so a quad that straddles the seam gets the seam-free
// difference (period 0: unchanged).
glm::vec2 wrapDerivative(glm::vec2 d, float uPeriod);

// The heat map's colour for a core::distortionField value (ramp in core/distortion_field.hpp).
glm::vec3 distortionColour(float value);

}  // namespace moire::ref

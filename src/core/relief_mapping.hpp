#pragma once
// Relief mapping (docs/techniques/relief-mapping.md): a height map in tangent space, ray marched
// per fragment -- a linear search, then binary refinement (Policarpo, Oliveira, Comba 2005,
// "Real-Time Relief Mapping on Arbitrary Polygonal Surfaces") or, the cheaper variant, the
// linear search's last interval intersected by a line (parallax occlusion mapping, Tatarchuk
// 2006); optional self-shadowing toward the light, silhouettes (a ray that leaves the [0, 1]^2
// texture domain is discarded) and the hit's depth written, so that the depth test and MSAA see
// the relief. A material's `relief` block (glTF extras.moire.relief, or the scene file's
// materials.<name>.relief) fills this struct.
//
// The shared contract of the two renderers is this struct, Vertex::tangent (core/tangents.hpp)
// and reliefWorldPerUv; the march is written twice: shaders/include/relief.glsl and
// src/ref/relief_mapping.cpp.
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace moire {

struct Primitive;

// The order is mesh.frag's kReliefMethod (constant_id 21) + 1; None: no relief.
enum class ReliefMethod { None, Relief, Pom };

struct ReliefMapping {
  ReliefMethod method = ReliefMethod::None;
  // The height map: a scene texture (its UNORM twin after loading), red channel, 1 = the top
  // surface (the polygon), 0 = `scale` below it. Sampled at the base colour's texture
  // coordinate (after its KHR_texture_transform), so height and colour stay registered.
  int heightTexture = -1;
  // The relief's depth in units of that texture coordinate (the [0, 1] square is 1 wide).
  float scale = 0.05f;
  int linearSteps = 32;     // linear search steps over the depth [0, 1]
  int binarySteps = 6;      // relief only: bisections of the last linear interval
  bool shadow = false;      // self-shadowing: a second march toward the light
  bool silhouette = false;  // discard where the ray leaves [0, 1]^2

  bool enabled() const { return method != ReliefMethod::None; }
  bool operator==(const ReliefMapping&) const = default;
};

// World units per unit of the (transformed) texture coordinate of a primitive placed by
// `world`: sqrt(world area / texture area) over its triangles (1 when the texture area is 0).
// The march runs in texture units; this converts its depth into the world distance along the
// view ray for the written depth. Exact for a uniformly, isotropically mapped surface (a plane,
// a quad); for others it is the mean scale.
float reliefWorldPerUv(const Primitive& p, int texCoord, const glm::mat3& uvMatrix,
                       const glm::mat4& world);

using NameList = std::vector<std::string>;
const NameList& enumNames(ReliefMethod);
const char* toString(ReliefMethod m);

}  // namespace moire

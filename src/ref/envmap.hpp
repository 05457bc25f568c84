#pragma once
// The four environment-map parameterizations on the CPU (direction <-> texture coordinate), LOD-0
// lookups in each, and conversion between them. Written from the papers and the Vulkan spec,
// independently of the GLSL in shaders/include/envmap.glsl. Texture coordinates are Vulkan's:
// (0,0) is the top-left corner of texel (0,0), texel centres at (i + 0.5) / size.
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/envmap.hpp"

namespace moire::ref {

// Lat-long (Blinn & Newell 1976; the equirectangular panorama). Longitude phi = atan2(x, z), so the
// centre column u = 1/2 looks along +z and u = 1/4 along +x; latitude theta = asin(y), v = 0 the
// top row at +y. u = 1/2 - phi / 2pi, v = 1/2 - theta / pi (OpenEXR's ImfEnvmap LatLongMap, with
// texel-centre rather than pixel-corner spacing). Singular: the poles v = 0, 1 and the seam u = 0,
// 1 (the half-plane of -z).
glm::vec2 latlongUv(glm::vec3 dir);
glm::vec3 latlongDir(glm::vec2 uv);

// Sphere map as the course computes it (OpenGL's GL_SPHERE_MAP): with r in the map's frame
// (z towards the viewer), m = normalize(r + (0,0,1)), u = 1/2 + m.x / 2, v = 1/2 - m.y / 2 (row 0
// at the top, so the photographed mirror ball stays upright). Singular: r = -z, the blind spot
// behind the sphere, which is the whole rim of the disk. sphereDir of a uv outside the disk
// returns the blind-spot direction (the rim's limit), so lookups near the rim stay continuous.
glm::vec2 sphereUv(glm::vec3 dir, const SphereFrame& frame);
glm::vec3 sphereDir(glm::vec2 uv, const SphereFrame& frame);
// True when uv lies inside the sphere map's disk (|m.xy| <= 1).
bool sphereInDisk(glm::vec2 uv);

// Cube map (Vulkan spec, "Cube Map Face Selection and Transformations"): the major axis is the
// component of largest magnitude (ties: x before y before z), face = layer in the order
// +X, -X, +Y, -Y, +Z, -Z, and (sc, tc, ma) from the spec's table:
//   +X: -rz -ry rx   -X: +rz -ry rx   +Y: +rx +rz ry   -Y: +rx -rz ry   +Z: +rx -ry rz
//   -Z: -rx -ry rz;  s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2.
struct CubeCoord {
  int face = 0;
  glm::vec2 st{0.0f};
};
CubeCoord cubeCoord(glm::vec3 dir);
// The inverse (normalized); st outside [0,1] extrapolates on the face's plane.
glm::vec3 cubeDir(int face, glm::vec2 st);

// Dual paraboloid (Heidrich & Seidel 1998): front image for z >= 0 with p = (x, y) / (1 + z), back
// image for z < 0 with p = (x, y) / (1 - z); |p| <= 1 is the hemisphere. Each image is drawn as
// seen from the centre looking out along its axis (+y up): front u = 1/2 - p.x / 2, back u = 1/2 +
// p.x / 2, both v = 1/2 - p.y / 2. Singular: the rim |p| = 1 (z = 0), where the images meet.
// Outside the disk the inverse continues into the other hemisphere (still a unit vector).
struct ParaboloidCoord {
  int side = 0;  // 0 front (+z), 1 back (-z)
  glm::vec2 uv{0.0f};
};
ParaboloidCoord paraboloidCoord(glm::vec3 dir);
glm::vec3 paraboloidDir(int side, glm::vec2 uv);

// LOD-0 bilinear lookup of `env` in direction `dir` (need not be normalized), with the address
// modes the GPU path uses: lat-long REPEAT in u and CLAMP_TO_EDGE in v, sphere and paraboloid
// CLAMP_TO_EDGE, cube seamless (Vulkan spec, "Cube Map Edge Handling": a texel off one edge is
// taken from the adjacent face, a corner texel is the average of the three texels that meet there,
// as lavapipe does).
glm::vec4 sampleEnv(const EnvMap& env, glm::vec3 dir);

// Resamples `in` to map type `to`: every output texel centre's direction is looked up with
// sampleEnv (one bilinear LOD-0 tap per texel: minification aliases, so convert to a size with at
// least the input's angular resolution, or blur first). `size` is the face size (lat-long: height,
// width 2 * size). Sphere output keeps `frame`.
EnvMap convertEnv(const EnvMap& in, EnvMapType to, int size, const SphereFrame& frame = {});

// Mip-mapped lookups (roughness-blurred reflections, minifying conversions). The chain is built
// the way the GPU path builds it: each image of level i is a vkCmdBlitImage with VK_FILTER_LINEAR
// of the same image of level i - 1 (ref::blitLinear; spec "Image Copies with Scaling"), sizes
// max(1, floor(n / 2^i)) (spec "Image Miplevel Sizing"); cube faces are filtered each on its own
// (a blit does not cross faces), seamless filtering applies when sampling each level.
// chain[0] is `env` itself.
std::vector<EnvMap> envMipChain(const EnvMap& env);
// Trilinear lookup at an explicit LOD (spec "Texel Filtering", mipmapMode LINEAR): lambda clamped
// to [0, levels - 1], d_l = floor(lambda), d_h = min(d_l + 1, levels - 1), delta = frac(lambda),
// the bilinear lookups of the two levels (as sampleEnv) mixed by delta.
glm::vec4 sampleEnvLod(const std::vector<EnvMap>& chain, glm::vec3 dir, float lod);
// convertEnv reading the source at mip LOD `lod` (a blurred conversion). lod 0: convertEnv.
EnvMap convertEnvLod(const EnvMap& in, EnvMapType to, int size, float lod,
                     const SphereFrame& frame = {});

// Width and height of one image of a map of type `t` with face size `size`.
glm::ivec2 envFaceExtent(EnvMapType t, int size);
// Number of images of a map of type `t` (cube 6, paraboloid 2, else 1).
int envFaceCount(EnvMapType t);
// The direction of texel (x, y) of image `face` of a map of type `t` (its centre).
glm::vec3 envTexelDir(EnvMapType t, int face, int x, int y, glm::ivec2 extent,
                      const SphereFrame& frame);

}  // namespace moire::ref

#version 460
// Environment-map conversion on the GPU (`moire envmap convert --backend gpu`): one invocation per
// destination texel. Its centre's direction comes from the destination parameterization's inverse
// (shaders/include/envmap.glsl), the source is sampled in that direction with one bilinear LOD-0
// tap at an explicit LOD (a compute shader has no derivatives; spec 16.5.7 "Texel Filtering":
// LOD 0 by default, trilinear between the source's blitted mip levels for a blurred conversion),
// and the result is written with imageStore. The same rule as ref::convertEnv, written
// independently.
//   Source: a cube map through a VK_IMAGE_VIEW_TYPE_CUBE view (seamless filtering, spec 16.5.4
//   "Cube Map Edge Handling"), else a 2D array (lat-long and sphere one layer, paraboloid two: each
//   layer clamps at its own edge, as the CPU's per-image CLAMP_TO_EDGE does). The unused one of the
//   two bindings holds a 1x1 placeholder. On request a cube source is also read by the manual
//   lookup (envCubeCoord into a 2D-array view of its six faces) that shows the math.
//   Destination: a 2D array storage image, one layer per face (cube: Vulkan's layer order).
#extension GL_GOOGLE_include_directive : require

#include "envmap.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = 0, binding = 0) uniform sampler2DArray srcFlat;
layout(set = 0, binding = 1) uniform samplerCube srcCube;
layout(set = 0, binding = 2, rgba32f) uniform writeonly image2DArray dst;

layout(push_constant) uniform Push {
  ivec4 types;       // x: source map type, y: destination map type (MOIRE_ENV_*), zw: dst size
  vec4 srcToViewer;  // source sphere frame (xyz)
  vec4 srcUp;
  vec4 dstToViewer;  // destination sphere frame (xyz)
  vec4 dstUp;
  vec4 lod;  // x: the explicit source LOD (0: level 0 only); y: manual cube lookup
}
pc;

vec3 texelDir(int type, int face, vec2 uv) {
  if (type == MOIRE_ENV_LATLONG) return envLatlongDir(uv);
  if (type == MOIRE_ENV_SPHERE)
    return envSphereDir(uv, envSphereBasis(pc.dstToViewer.xyz, pc.dstUp.xyz));
  if (type == MOIRE_ENV_CUBE) return envCubeDir(face, uv);
  return envParaboloidDir(face, uv);
}

vec4 lookup(int type, vec3 d) {
  if (type == MOIRE_ENV_LATLONG) return textureLod(srcFlat, vec3(envLatlongUv(d), 0.0), pc.lod.x);
  if (type == MOIRE_ENV_SPHERE) {
    const vec2 uv = envSphereUv(d, envSphereBasis(pc.srcToViewer.xyz, pc.srcUp.xyz));
    return textureLod(srcFlat, vec3(uv, 0.0), pc.lod.x);
  }
  if (type == MOIRE_ENV_CUBE) {
    // The manual lookup (pc.lod.y != 0): face and (s, t) by the spec's table, then a 2D fetch
    // from that face's layer, clamped at the face's edges (no seamless filtering).
    if (pc.lod.y != 0.0) return textureLod(srcFlat, envCubeCoord(d), pc.lod.x);
    return textureLod(srcCube, d, pc.lod.x);
  }
  return textureLod(srcFlat, envParaboloidCoord(d), pc.lod.x);
}

void main() {
  const ivec3 p = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(p.xy, pc.types.zw))) return;
  const vec2 uv = (vec2(p.xy) + 0.5) / vec2(pc.types.zw);
  imageStore(dst, p, lookup(pc.types.x, texelDir(pc.types.y, p.z, uv)));
}

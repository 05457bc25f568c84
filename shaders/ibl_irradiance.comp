#version 460
// Image-based lighting, the irradiance cube (core/ibl.hpp; CPU twin ref::bakeIrradianceCube): one
// invocation per output texel, E(n) = the sum over every texel of the source's quadrature level
// of L max(0, n.w) times the texel's solid angle (an exact quadrature of the box-filtered level,
// no sampling).
#extension GL_GOOGLE_include_directive : require
#include "envmap.glsl"
#include "ibl.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0) uniform sampler2DArray source;  // the source cube's six faces
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2DArray dst;

layout(push_constant) uniform Push {
  ivec4 p;  // x: output face size, y: the quadrature level, z: its face size
}
pc;

void main() {
  const ivec3 id = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(id.xy, ivec2(pc.p.x)))) return;
  const vec3 n = envCubeDir(id.z, (vec2(id.xy) + 0.5) / float(pc.p.x));
  const int m = pc.p.z;
  vec3 e = vec3(0.0);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < m; ++y)
      for (int x = 0; x < m; ++x) {
        const vec3 w = envCubeDir(f, (vec2(x, y) + 0.5) / float(m));
        const float c = dot(n, w);
        if (c > 0.0)
          e += texelFetch(source, ivec3(x, y, f), pc.p.y).rgb *
               (c * iblTexelSolidAngle(ivec2(x, y), m));
      }
  imageStore(dst, id, vec4(e, 1.0));
}

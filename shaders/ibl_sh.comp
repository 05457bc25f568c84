#version 460
// Image-based lighting, the 9 SH coefficients of the radiance (core/ibl.hpp; CPU twin
// ref::projectSh9): L_lm = the sum over every texel of source level 0 of L Y_lm(w) times the
// texel's solid angle. One workgroup: each invocation sums a strided share of the texels, then a
// tree reduction in shared memory.
#extension GL_GOOGLE_include_directive : require
#include "envmap.glsl"
#include "ibl.glsl"

const uint kThreads = 64u;
layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;
layout(set = 0, binding = 0) uniform sampler2DArray source;
layout(std430, set = 0, binding = 1) writeonly buffer Sh {
  vec4 sh[9];
};
layout(push_constant) uniform Push {
  ivec4 p;  // x: face size of level 0
}
pc;

shared vec3 partial[kThreads][9];

void main() {
  const uint t = gl_LocalInvocationIndex;
  const int m = pc.p.x;
  const uint count = uint(6 * m * m);
  vec3 acc[9];
  for (int k = 0; k < 9; ++k) acc[k] = vec3(0.0);
  for (uint i = t; i < count; i += kThreads) {
    const int f = int(i) / (m * m), r = int(i) % (m * m);
    const ivec2 xy = ivec2(r % m, r / m);
    const vec3 w = envCubeDir(f, (vec2(xy) + 0.5) / float(m));
    const vec3 l = texelFetch(source, ivec3(xy, f), 0).rgb * iblTexelSolidAngle(xy, m);
    float y[9];
    iblSh9Basis(w, y);
    for (int k = 0; k < 9; ++k) acc[k] += l * y[k];
  }
  for (int k = 0; k < 9; ++k) partial[t][k] = acc[k];
  barrier();
  for (uint s = kThreads / 2u; s > 0u; s >>= 1u) {
    if (t < s)
      for (int k = 0; k < 9; ++k) partial[t][k] += partial[t + s][k];
    barrier();
  }
  if (t < 9u) sh[t] = vec4(partial[0][t], 0.0);
}

#version 460
// Image-based lighting, one GGX-prefiltered specular level (core/ibl.hpp; CPU twin
// ref::bakeSpecular): per output texel direction n, with N = V = R = n (Karis 2013), samples GGX
// half vectors (Hammersley), reflects n about each and reads the source cube trilinearly at
// lod = 1/2 log2(Os / Op) + 1 (Krivanek & Colbert 2008: Os = 1 / (K pdf), pdf = D / 4 when v = n,
// Op = 4 pi / (6 S^2)), weighted by n.l. Level 0 (pc.p.w = 1) is the mirror: one lookup at lod0.
#extension GL_GOOGLE_include_directive : require
#include "envmap.glsl"
#include "ibl.glsl"
#include "pbr.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0) uniform samplerCube source;  // seamless, trilinear, the blit chain
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2DArray dst;

layout(push_constant) uniform Push {
  ivec4 p;  // x: face size of this level, y: samples, z: source face size, w: 1 = mirror level
  vec4 f;   // x: alpha, y: the mirror level's source LOD
}
pc;

vec3 prefilter(vec3 n, float alpha) {
  const mat3 frame = iblFrame(n);
  const float texelOmega = 4.0 * kIblPi / (6.0 * float(pc.p.z) * float(pc.p.z));
  vec3 sum = vec3(0.0);
  float weight = 0.0;
  for (int i = 0; i < pc.p.y; ++i) {
    const vec3 hl = iblGgxHalf(iblHammersley(uint(i), uint(pc.p.y)), alpha);
    const vec3 h = normalize(frame * hl);
    const vec3 l = 2.0 * dot(n, h) * h - n;
    const float nl = dot(n, l);
    if (!(nl > 0.0)) continue;
    const float pdf = pbrD(alpha, hl.z) / 4.0;
    const float sampleOmega = 1.0 / (float(pc.p.y) * pdf);
    const float lod = max(0.0, 0.5 * log2(sampleOmega / texelOmega) + 1.0);
    sum += textureLod(source, l, lod).rgb * nl;
    weight += nl;
  }
  return weight > 0.0 ? sum / weight : vec3(0.0);
}

void main() {
  const ivec3 id = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(id.xy, ivec2(pc.p.x)))) return;
  const vec3 n = envCubeDir(id.z, (vec2(id.xy) + 0.5) / float(pc.p.x));
  const vec3 c = pc.p.w != 0 ? textureLod(source, n, pc.f.y).rgb : prefilter(n, pc.f.x);
  imageStore(dst, id, vec4(c, 1.0));
}

#version 460
// Image-based lighting, the split-sum BRDF table (core/ibl.hpp; CPU twin ref::bakeBrdfLut): per
// (n.v, roughness) texel, the GGX-sampled mean of F V 4 (n.l) (v.h) / (n.h) split into the F0
// scale A (weight 1 - Fc) and the bias B (weight Fc), Fc = (1 - v.h)^5, with moire's separable
// Smith V (pbr.glsl) and alpha = max(roughness^2, 1e-3) as pbr.glsl clamps it; b: the diffuse
// term's Fresnel weight.
#extension GL_GOOGLE_include_directive : require
#include "ibl.glsl"
#include "pbr.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0, rgba32f) uniform writeonly image2DArray dst;  // one layer

layout(push_constant) uniform Push {
  ivec4 p;  // x: size, y: samples
}
pc;

void main() {
  const ivec2 id = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(id, ivec2(pc.p.x)))) return;
  // Texel i holds i / (size - 1): both axes' ends are texel centres.
  const float nv = float(id.x) / float(pc.p.x - 1);
  const float r = float(id.y) / float(pc.p.x - 1);
  const float alpha = max(r * r, 1e-3);
  const vec3 v = vec3(sqrt(max(0.0, 1.0 - nv * nv)), 0.0, nv);
  float a = 0.0, b = 0.0, diffuse = 0.0;
  for (int i = 0; i < pc.p.y; ++i) {
    const vec2 xi = iblHammersley(uint(i), uint(pc.p.y));
    // The diffuse Fresnel weight: cosine-weighted l (pdf n.l / pi), 1 - F_dielectric(v.h).
    const float rc = sqrt(xi.x), phi = 2.0 * kIblPi * xi.y;
    const vec3 lc = vec3(rc * cos(phi), rc * sin(phi), sqrt(max(0.0, 1.0 - xi.x)));
    diffuse += 1.0 - (0.04 + 0.96 * pow(1.0 - abs(dot(v, normalize(lc + v))), 5.0));
    const vec3 h = iblGgxHalf(xi, alpha);
    const float vh = dot(v, h);
    const vec3 l = 2.0 * vh * h - v;
    if (!(l.z > 0.0) || !(h.z > 0.0)) continue;
    const float g = pbrV(alpha, l.z, nv, vh, vh) * 4.0 * l.z * vh / h.z;
    const float fc = pow(1.0 - abs(vh), 5.0);
    a += (1.0 - fc) * g;
    b += fc * g;
  }
  const float k = float(pc.p.y);
  imageStore(dst, ivec3(id, 0), vec4(a / k, b / k, diffuse / k, 1.0));
}

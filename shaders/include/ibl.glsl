// Image-based lighting (docs/techniques/image-based-lighting.md): the functions the bake's
// compute shaders (shaders/ibl_*.comp) and the mesh shading share. The CPU twin is src/ref/ibl.cpp,
// written separately from the same papers; core/ibl.hpp has the rules (sizes, levels, LODs).
#ifndef MOIRE_IBL_GLSL
#define MOIRE_IBL_GLSL

const float kIblPi = 3.14159265358979;

// Point i of the n-point Hammersley set: (i / n, the base-2 radical inverse of i).
vec2 iblHammersley(uint i, uint n) {
  return vec2(float(i) / float(n), float(bitfieldReverse(i)) * 2.3283064365386963e-10);
}

// A GGX half vector around +z (Walter et al. 2007, eq. 35-36; alpha = roughness^2).
vec3 iblGgxHalf(vec2 xi, float alpha) {
  const float a2 = alpha * alpha;
  const float cosT = sqrt((1.0 - xi.x) / (1.0 + (a2 - 1.0) * xi.x));
  const float sinT = sqrt(max(0.0, 1.0 - cosT * cosT));
  const float phi = 2.0 * kIblPi * xi.y;
  return vec3(sinT * cos(phi), sinT * sin(phi), cosT);
}

// The frame around n: tangent from cross(up, n), up = +z unless n is within 0.999 of +-z.
mat3 iblFrame(vec3 n) {
  const vec3 up = abs(n.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
  const vec3 t = normalize(cross(up, n));
  return mat3(t, cross(n, t), n);
}

// Solid angle of texel (x, y) of a cube face of `size`: the integral of du dv / (1 + u^2 +
// v^2)^(3/2) over the texel, from the corner function atan(u v / sqrt(1 + u^2 + v^2)).
float iblCornerAngle(float u, float v) {
  return atan(u * v, sqrt(u * u + v * v + 1.0));
}
float iblTexelSolidAngle(ivec2 p, int size) {
  const float s = 2.0 / float(size);
  const float u0 = -1.0 + float(p.x) * s, v0 = -1.0 + float(p.y) * s;
  const float u1 = u0 + s, v1 = v0 + s;
  return iblCornerAngle(u0, v0) - iblCornerAngle(u0, v1) - iblCornerAngle(u1, v0) +
         iblCornerAngle(u1, v1);
}

// The 9 real SH basis functions (Ramamoorthi & Hanrahan 2001, eq. 3), IblMaps::sh's order.
void iblSh9Basis(vec3 d, out float y[9]) {
  y[0] = 0.282095;
  y[1] = 0.488603 * d.y;
  y[2] = 0.488603 * d.z;
  y[3] = 0.488603 * d.x;
  y[4] = 1.092548 * d.x * d.y;
  y[5] = 1.092548 * d.y * d.z;
  y[6] = 0.315392 * (3.0 * d.z * d.z - 1.0);
  y[7] = 1.092548 * d.x * d.z;
  y[8] = 0.546274 * (d.x * d.x - d.y * d.y);
}

// Irradiance from the radiance's coefficients (Ramamoorthi & Hanrahan 2001, eq. 7-8): the
// clamped cosine's bands A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4.
vec3 iblShIrradiance(vec4 sh[9], vec3 n) {
  float y[9];
  iblSh9Basis(n, y);
  vec3 e = kIblPi * y[0] * sh[0].rgb;
  for (int k = 1; k < 4; ++k) e += (2.0 * kIblPi / 3.0) * y[k] * sh[k].rgb;
  for (int k = 4; k < 9; ++k) e += (kIblPi / 4.0) * y[k] * sh[k].rgb;
  return e;
}

#ifdef MOIRE_IBL_SHADING
// The environment's lighting of a metallic-roughness surface (core/ibl.hpp; CPU twin
// ref::iblAmbient): intensity x (c_diff E(n') / pi + S(r', lod) (F0 A + B)), n' and
// r' = reflect(-v, n) turned into the environment's frame (R_y(-theta)), E from the SH or the
// irradiance cube, S the specular chain at lod = roughness (levels - 1), (A, B) the table at
// (n.v, roughness), the diffuse part times the table's diffuse Fresnel weight. The caller
// multiplies by the occlusion.
vec3 iblIntoEnvironment(vec3 d) {
  const vec2 cs = frame.iblRotation.xy;
  return vec3(cs.x * d.x - cs.y * d.z, d.y, cs.y * d.x + cs.x * d.z);
}
vec3 iblAmbient(samplerCube irradiance, samplerCube specular, sampler2DArray lut, vec3 c,
                float metallic, float roughness, vec3 n, vec3 v) {
  const vec3 f0 = mix(vec3(0.04), c, metallic);
  const vec3 cDiff = mix(c, vec3(0.0), metallic);
  const vec3 ne = iblIntoEnvironment(n);
  const vec3 e = frame.iblParams.w != 0.0 ? iblShIrradiance(frame.iblSh, ne)
                                          : textureLod(irradiance, ne, 0.0).rgb;
  const float nv = clamp(dot(n, v), 0.0, 1.0);
  // The mirror direction bent towards n for rough lobes (Lagarde & de Rousiers 2014, 4.9.3).
  const vec3 mirror = 2.0 * dot(n, v) * n - v;
  const float a = roughness * roughness;
  const float k = (1.0 - a) * (sqrt(1.0 - a) + a);
  const vec3 r = iblIntoEnvironment(normalize(mix(n, mirror, k)));
  const vec3 spec = textureLod(specular, r, roughness * frame.iblParams.z).rgb;
  // Texel i of the table holds i / (size - 1) (ibl_lut.comp).
  const float size = float(textureSize(lut, 0).x);
  const vec2 st = (vec2(nv, roughness) * (size - 1.0) + 0.5) / size;
  const vec3 abd = textureLod(lut, vec3(st, 0.0), 0.0).rgb;
  return frame.iblParams.y * (cDiff * e * (abd.z / kIblPi) + spec * (f0 * abd.x + abd.y));
}
#endif

#endif  // MOIRE_IBL_GLSL

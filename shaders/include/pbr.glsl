// render.shading = pbr (docs/techniques/pbr-materials.md): the glTF 2.0 metallic-roughness BRDF,
// spec Appendix B ("B.3.5 Metal BRDF and Dielectric BRDF", the sample implementation's
// separable Smith visibility), for moire's one directional light and its constant ambient term.
// The CPU twin is src/ref/pbr.cpp, written separately from the same formulas.
#ifndef MOIRE_PBR_GLSL
#define MOIRE_PBR_GLSL

const float kPbrPi = 3.14159265358979;

// Trowbridge-Reitz / GGX normal distribution, Appendix B.3.2 (alpha = roughness^2).
float pbrD(float alpha, float nh) {
  if (nh <= 0.0) return 0.0;  // the spec's chi+(N.H)
  const float a2 = alpha * alpha;
  const float f = nh * nh * (a2 - 1.0) + 1.0;
  return a2 / (kPbrPi * f * f);
}

// Smith joint masking-shadowing as V = G / (4 |N.L| |N.V|), the separable form of Appendix
// B.3.2 (each factor 2 |N.X| / (|N.X| + sqrt(a2 + (1 - a2) (N.X)^2)), the chi+ terms on H.X).
float pbrV(float alpha, float nl, float nv, float hl, float hv) {
  if (hl <= 0.0 || hv <= 0.0) return 0.0;
  const float a2 = alpha * alpha;
  const float gl = nl + sqrt(a2 + (1.0 - a2) * nl * nl);
  const float gv = nv + sqrt(a2 + (1.0 - a2) * nv * nv);
  return 1.0 / (gl * gv);  // (2 nl / gl) (2 nv / gv) / (4 nl nv)
}

// The constant ambient term: a uniform white surrounding of `ambient` (light.ambient times the
// material's occlusion, glTF 2.0 3.9.6: occlusion darkens indirect light only), diffuse plus F0
// (no split sum; render.environment.lighting replaces it by ibl.glsl's iblAmbient).
vec3 pbrConstantAmbient(vec3 c, float metallic, float ambient) {
  return ambient * (mix(c, vec3(0.0), metallic) + mix(vec3(0.04), c, metallic));
}

// Outgoing radiance towards v for light l (the direction to the light) of colour `light`
// (intensity x colour), base colour c, metallic m, roughness r, normal n, plus the ambient term's
// radiance `ambientRgb` (pbrConstantAmbient or iblAmbient).
// Scaled by pi so that a rough dielectric's diffuse part is moire's Lambert term
// (base x intensity x n.l): moire's light intensity is the irradiance over pi.
vec3 pbrShade(vec3 c, float metallic, float roughness, vec3 n, vec3 l, vec3 v, vec3 light,
              vec3 ambientRgb) {
  // alpha = roughness^2 (Appendix B.3.2), kept above 1e-3: roughness 0 is a delta whose D is
  // 0 / 0 at N.H = 1 (the CPU twin clamps the same).
  const float alpha = max(roughness * roughness, 1e-3);
  const vec3 f0 = mix(vec3(0.04), c, metallic);  // Appendix B.3.5: dielectric F0 0.04 (IOR 1.5)
  const vec3 cDiff = mix(c, vec3(0.0), metallic);
  vec3 outRgb = ambientRgb;
  const float nl = dot(n, l);
  const float nv = dot(n, v);
  if (nl <= 0.0 || nv <= 0.0) return outRgb;
  const vec3 h = normalize(l + v);
  const float vh = dot(v, h);
  // Appendix B.3.5, material = mix(dielectric_brdf, metal_brdf, metallic) with Schlick's
  // Fresnel: the specular weights mix to F0 + (1 - F0) (1 - |V.H|)^5 (linear in F0); the
  // diffuse is the dielectric's, (1 - (0.04 + 0.96 (1 - |V.H|)^5)) x base / pi, times (1 - m).
  const float s = pow(1.0 - abs(vh), 5.0);
  const vec3 f = f0 + (vec3(1.0) - f0) * s;
  const vec3 specular = f * pbrD(alpha, dot(n, h)) * pbrV(alpha, nl, nv, dot(h, l), vh);
  const vec3 diffuse = (1.0 - (0.04 + 0.96 * s)) * cDiff / kPbrPi;
  return outRgb + kPbrPi * (diffuse + specular) * light * nl;
}

#endif  // MOIRE_PBR_GLSL

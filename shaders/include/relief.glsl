// Relief mapping (docs/techniques/relief-mapping.md; core/relief_mapping.hpp): the height map in
// tangent space ray marched per fragment. Linear search then binary refinement (Policarpo,
// Oliveira, Comba 2005, "Real-Time Relief Mapping on Arbitrary Polygonal Surfaces"), or parallax
// occlusion mapping (Tatarchuk 2006: the last interval intersected by a line); self-shadowing
// toward the light (Policarpo et al. 2005, 3.3). Every lookup is textureLod(.., 0.0): explicit
// LOD, so the loops need no uniform control flow and helper lanes stay valid. The CPU twin is
// src/ref/relief_mapping.cpp.
#ifndef MOIRE_RELIEF_GLSL
#define MOIRE_RELIEF_GLSL

// At exactly grazing rays xy / z has no bound: z is clamped (the C++ twin's kMinCos).
const float kRmMinCos = 1e-3;

// Depth below the surface, 0 at the top: 1 - height.
float rmDepth(sampler2D h, vec2 uv) { return 1.0 - textureLod(h, uv, 0.0).r; }

// The ray's depth t in [0, 1] at the hit: uv(t) = uv0 + delta t.
float rmMarch(sampler2D h, vec2 uv0, vec2 delta, uint linearSteps, uint binarySteps, bool pom) {
  float tPrev = 0.0, dPrev = rmDepth(h, uv0);
  if (dPrev <= 0.0) return 0.0;
  float t = 0.0, d = dPrev;
  for (uint i = 1u; i <= linearSteps; ++i) {
    t = float(i) / float(linearSteps);
    d = rmDepth(h, uv0 + delta * t);
    if (t >= d) break;
    tPrev = t;
    dPrev = d;
  }
  if (pom) {
    const float fPrev = tPrev - dPrev, fCur = t - d;  // fPrev < 0 <= fCur
    return tPrev + (t - tPrev) * (-fPrev) / max(fCur - fPrev, 1e-6);
  }
  float lo = tPrev, hi = t;
  for (uint j = 0u; j < binarySteps; ++j) {
    const float mid = 0.5 * (lo + hi);
    if (mid >= rmDepth(h, uv0 + delta * mid))
      hi = mid;
    else
      lo = mid;
  }
  return hi;
}

// 0 where the height field lies above the ray to the light by more than one linear step.
float rmShadow(sampler2D h, vec2 uvHit, float t, vec2 lshift, uint steps) {
  const float bias = 1.0 / float(steps);
  for (uint i = 1u; i < steps; ++i) {
    const float u = t * (1.0 - float(i) / float(steps));
    if (rmDepth(h, uvHit + lshift * (t - u)) < u - bias) return 0.0;
  }
  return 1.0;
}

struct ReliefHit {
  vec2 uv;        // where the ray meets the height field
  vec3 normal;    // the height field's normal there (world, unit)
  vec3 position;  // the hit (world)
  float shadow;   // 0: the light is blocked
  bool outside;   // outside [0, 1]^2
};

// mode: x linear steps, y binary steps, z scale (float bits), w world units per texture unit
// (float bits, core reliefWorldPerUv). tangent.w: the bitangent's sign.
ReliefHit rmApply(sampler2D h, vec2 uv, vec3 position, vec3 normalIn, vec4 tangent, vec3 toEye,
                  vec3 toLight, uvec4 mode, bool pom, bool shadow) {
  const float scale = uintBitsToFloat(mode.z), worldPerUv = uintBitsToFloat(mode.w);
  const vec3 n = normalize(normalIn);
  const vec3 t = normalize(tangent.xyz - n * dot(n, tangent.xyz));
  // glTF's bitangent w cross(n, t) points toward -v (core/tangents.hpp): +v is its negation.
  const vec3 b = cross(n, t) * (tangent.w < 0.0 ? 1.0 : -1.0);
  const vec3 v = vec3(dot(toEye, t), dot(toEye, b), dot(toEye, n));
  const float vz = max(v.z, kRmMinCos);
  const vec2 delta = -v.xy / vz * scale;
  const float th = rmMarch(h, uv, delta, mode.x, mode.y, pom);
  ReliefHit r;
  r.uv = uv + delta * th;
  r.outside = r.uv.x < 0.0 || r.uv.x > 1.0 || r.uv.y < 0.0 || r.uv.y > 1.0;
  r.position = position - toEye * (th * scale * worldPerUv / vz);
  // The normal of z = scale height(u, v), central differences one texel apart.
  const vec2 e = 1.0 / vec2(textureSize(h, 0));
  const float dhdu = (textureLod(h, r.uv + vec2(e.x, 0.0), 0.0).r -
                      textureLod(h, r.uv - vec2(e.x, 0.0), 0.0).r) / (2.0 * e.x);
  const float dhdv = (textureLod(h, r.uv + vec2(0.0, e.y), 0.0).r -
                      textureLod(h, r.uv - vec2(0.0, e.y), 0.0).r) / (2.0 * e.y);
  r.normal = normalize(t * (-scale * dhdu) + b * (-scale * dhdv) + n);
  r.shadow = 1.0;
  if (shadow) {
    const vec3 l = vec3(dot(toLight, t), dot(toLight, b), dot(toLight, n));
    r.shadow = l.z <= 0.0 ? 0.0 : rmShadow(h, r.uv, th, l.xy / max(l.z, kRmMinCos) * scale, mode.x);
  }
  return r;
}

#endif

// Normal mapping (glTF 2.0 3.9.3 normalTexture; docs/techniques/pbr-materials.md "Normal
// mapping"): the shading normal from a tangent-space normal map. The CPU reference's twin is
// src/ref/normal_map.cpp, written separately.
#ifndef MOIRE_NORMAL_MAP_GLSL
#define MOIRE_NORMAL_MAP_GLSL

// normalIn: the interpolated world normal; tangent: mesh.vert's vTangent (world tangent, w the
// bitangent's sign); texel: the normal map's linear RGB. glTF 2.0 3.9.3: the tangent-space
// normal is (2 rgb - 1) * (scale, scale, 1), normalized; +X along the tangent, +Y along the
// bitangent w cross(N, T) (3.7.2.1 TANGENT), +Z along N. The interpolated T is made orthogonal
// to N first (Gram-Schmidt), as MikkTSpace's per-pixel frame does (Mikkelsen 2008, 4.2). A
// tangent parallel to N (or zero) leaves N as it is rather than a NaN.
vec3 nmPerturb(vec3 normalIn, vec4 tangent, vec3 texel, float scale) {
  const vec3 n = normalize(normalIn);
  const vec3 tp = tangent.xyz - n * dot(n, tangent.xyz);
  const float len = length(tp);
  if (!(len > 1e-6)) return n;
  const vec3 t = tp / len;
  const vec3 b = cross(n, t) * (tangent.w < 0.0 ? -1.0 : 1.0);
  // (t, b, n) is orthonormal, so normalizing the world vector normalizes m too; a zero m (a
  // texel of 0.5 grey with scale 0) keeps N.
  const vec3 m = vec3((texel.xy * 2.0 - 1.0) * scale, texel.z * 2.0 - 1.0);
  const vec3 r = t * m.x + b * m.y + n * m.z;
  const float rl = length(r);
  return rl > 0.0 ? r / rl : n;
}

#endif  // MOIRE_NORMAL_MAP_GLSL

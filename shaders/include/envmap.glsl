// Environment-map parameterizations on the GPU: direction <-> texture coordinate for lat-long,
// sphere, cube and dual-paraboloid maps. Written from the papers and the Vulkan spec independently
// of the C++ in src/ref/envmap.cpp; the conventions (docs/techniques/environment-maps.md) are the
// contract both follow. World directions, +y up, right-handed; texture coordinates Vulkan's (0,0
// the top-left corner of texel 0,0).
#ifndef MOIRE_ENVMAP_GLSL
#define MOIRE_ENVMAP_GLSL

#define MOIRE_ENV_LATLONG 0
#define MOIRE_ENV_SPHERE 1
#define MOIRE_ENV_CUBE 2
#define MOIRE_ENV_PARABOLOID 3

const float kEnvPi = 3.14159265358979323846;

// Lat-long (Blinn & Newell 1976): longitude atan2(x, z), u = 1/2 - phi / 2pi (centre +z, u = 1/4
// +x); latitude theta from +y, v = 1/2 - theta / pi (row 0 at +y). OpenEXR's LatLongMap convention.
vec2 envLatlongUv(vec3 d) {
  float phi = (d.x == 0.0 && d.z == 0.0) ? 0.0 : atan(d.x, d.z);
  float theta = atan(d.y, length(d.xz));
  return vec2(0.5 - phi / (2.0 * kEnvPi), 0.5 - theta / kEnvPi);
}
vec3 envLatlongDir(vec2 uv) {
  float phi = (0.5 - uv.x) * 2.0 * kEnvPi;
  float theta = (0.5 - uv.y) * kEnvPi;
  return vec3(sin(phi) * cos(theta), sin(theta), cos(phi) * cos(theta));
}

// Sphere map (the course's formula, OpenGL's GL_SPHERE_MAP): r in the map's frame (z towards the
// viewer that photographed the ball), m = normalize(r + (0,0,1)), uv = (1/2 + m.x/2, 1/2 - m.y/2).
// The frame: z = toViewer, x = up x z, y = z x x.
mat3 envSphereBasis(vec3 toViewer, vec3 up) {
  vec3 z = normalize(toViewer);
  vec3 x = normalize(cross(up, z));
  return mat3(x, cross(z, x), z);  // columns: world = basis * local
}
vec2 envSphereUv(vec3 d, mat3 basis) {
  vec3 local = transpose(basis) * normalize(d);
  vec3 h = local + vec3(0.0, 0.0, 1.0);
  float len = length(h);
  if (len == 0.0) return vec2(0.5, 0.0);  // the blind spot: a point of the rim
  vec3 m = h / len;
  return vec2(0.5 + 0.5 * m.x, 0.5 - 0.5 * m.y);
}
// Outside the disk: the rim's limit, the blind-spot direction (-z of the frame).
vec3 envSphereDir(vec2 uv, mat3 basis) {
  vec2 mxy = vec2(2.0 * uv.x - 1.0, 1.0 - 2.0 * uv.y);
  float r2 = dot(mxy, mxy);
  float mz = 0.0;
  if (r2 > 1.0) {
    mxy *= inversesqrt(r2);
  } else {
    mz = sqrt(1.0 - r2);
  }
  // r = 2 (m.z) m - z: m is the half vector of r and the viewer direction.
  vec3 local = vec3(2.0 * mz * mxy, 2.0 * mz * mz - 1.0);
  return normalize(basis * local);
}

// Cube map (Vulkan spec, "Cube Map Face Selection and Transformations"): the returned vec3 is
// (s, t, layer), layers +X, -X, +Y, -Y, +Z, -Z; ties go x, then y, then z. The native samplerCube
// does this in hardware; this is the manual lookup into six 2D faces that shows the math.
vec3 envCubeCoord(vec3 r) {
  vec3 a = abs(r);
  float sc, tc, ma, face;
  if (a.x >= a.y && a.x >= a.z) {
    ma = a.x;
    if (r.x >= 0.0) {
      face = 0.0;
      sc = -r.z;
      tc = -r.y;
    } else {
      face = 1.0;
      sc = r.z;
      tc = -r.y;
    }
  } else if (a.y >= a.z) {
    ma = a.y;
    if (r.y >= 0.0) {
      face = 2.0;
      sc = r.x;
      tc = r.z;
    } else {
      face = 3.0;
      sc = r.x;
      tc = -r.z;
    }
  } else {
    ma = a.z;
    if (r.z >= 0.0) {
      face = 4.0;
      sc = r.x;
      tc = -r.y;
    } else {
      face = 5.0;
      sc = -r.x;
      tc = -r.y;
    }
  }
  if (ma == 0.0) return vec3(0.0);
  return vec3(0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0), face);
}
vec3 envCubeDir(int face, vec2 st) {
  float sc = 2.0 * st.x - 1.0, tc = 2.0 * st.y - 1.0;
  vec3 d;
  if (face == 0)
    d = vec3(1.0, -tc, -sc);
  else if (face == 1)
    d = vec3(-1.0, -tc, sc);
  else if (face == 2)
    d = vec3(sc, 1.0, tc);
  else if (face == 3)
    d = vec3(sc, -1.0, -tc);
  else if (face == 4)
    d = vec3(sc, -tc, 1.0);
  else
    d = vec3(-sc, -tc, -1.0);
  return normalize(d);
}

// Dual paraboloid (Heidrich & Seidel 1998): (u, v, side), side 0 front (z >= 0, p = xy / (1 + z)),
// 1 back (p = xy / (1 - z)); each image as seen from the centre along its axis, +y up:
// front u = 1/2 - p.x/2, back u = 1/2 + p.x/2, v = 1/2 - p.y/2.
vec3 envParaboloidCoord(vec3 dir) {
  vec3 d = normalize(dir);
  if (d.z >= 0.0) {
    vec2 p = d.xy / (1.0 + d.z);
    return vec3(0.5 - 0.5 * p.x, 0.5 - 0.5 * p.y, 0.0);
  }
  vec2 p = d.xy / (1.0 - d.z);
  return vec3(0.5 + 0.5 * p.x, 0.5 - 0.5 * p.y, 1.0);
}
// Continues past the rim into the other hemisphere (still unit length).
vec3 envParaboloidDir(int side, vec2 uv) {
  float px = side == 0 ? 1.0 - 2.0 * uv.x : 2.0 * uv.x - 1.0;
  float py = 1.0 - 2.0 * uv.y;
  float r2 = px * px + py * py;
  float z = (1.0 - r2) / (1.0 + r2);
  return vec3(2.0 * px / (1.0 + r2), 2.0 * py / (1.0 + r2), side == 0 ? z : -z);
}

#endif

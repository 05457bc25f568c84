// Projection mappings (docs/techniques/projection-mappings.md "Projection mappings"), written from
// that text independently of src/ref/mapping.cpp. mesh.vert hands over the proxy-space position
// (DrawData::mapMatrix times the object-space position: the proxy frame is affine, so
// interpolating it equals transforming the interpolated position, as with vUv's transform);
// everything non-linear -- atan, acos, the face choice, the projective divide -- is here, per
// fragment. Also the distortion heat map's colour ramp (render.debug).
#ifndef MOIRE_MAPPING_GLSL
#define MOIRE_MAPPING_GLSL

#include "shared.h"

const float kMapInvTwoPi = 0.15915494309189535;  // 1 / (2 pi)
const float kMapInvPi = 0.3183098861837907;      // 1 / pi

// Cube-map face order +x, -x, +y, -y, +z, -z from the major axis of n; ties go to x, then y.
uint mapCubeFace(vec3 n) {
  const vec3 a = abs(n);
  if (a.x >= a.y && a.x >= a.z) return n.x >= 0.0 ? 0u : 1u;
  if (a.y >= a.z) return n.y >= 0.0 ? 2u : 3u;
  return n.z >= 0.0 ? 4u : 5u;
}

// (sc, tc) of the cube-map face table for faces +x, -x, +y, -y, +z, -z; linear in p.
vec2 mapFaceST(uint face, vec3 p) {
  switch (face) {
    case 0u:
      return vec2(-p.z, -p.y);
    case 1u:
      return vec2(p.z, -p.y);
    case 2u:
      return vec2(p.x, p.z);
    case 3u:
      return vec2(p.x, -p.z);
    case 4u:
      return vec2(p.x, -p.y);
    default:
      return vec2(-p.x, -p.y);
  }
}

// The texture coordinate of proxy-space point p; `inside` is false where a projector does not
// reach (the caller paints black there).
vec2 mapUv(uint type, vec4 p, vec3 objNormal, vec2 repeat, out bool inside) {
  inside = true;
  if (type == MOIRE_MAP_PLANAR) return vec2(0.5 + p.x, 0.5 - p.y) * repeat;
  if (type == MOIRE_MAP_CYLINDER)
    return vec2(atan(p.y, p.x) * kMapInvTwoPi + 0.5, 0.5 - p.z) * repeat;
  if (type == MOIRE_MAP_SPHERE) {
    const float len = sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    const float c = len > 0.0 ? clamp(p.z / len, -1.0, 1.0) : 1.0;
    return vec2(atan(p.y, p.x) * kMapInvTwoPi + 0.5, acos(c) * kMapInvPi) * repeat;
  }
  if (type == MOIRE_MAP_CUBE) {
    // Vulkan spec 16.5.4 "Cube Map Face Selection" table, the position projected along the
    // face's axis (a box mapping): every face shows the whole texture.
    const vec2 st = mapFaceST(mapCubeFace(objNormal), p.xyz);
    return vec2(0.5 * (st.x + 1.0), 0.5 * (st.y + 1.0)) * repeat;
  }
  // MOIRE_MAP_PROJECTIVE: the projector's clip coordinate divided per fragment (Segal et al.
  // 1992); behind it (w <= 0) nothing is projected.
  if (p.w > 0.0) {
    const vec2 ndc = vec2(p.x / p.w, p.y / p.w);
    inside = abs(ndc.x) <= 1.0 && abs(ndc.y) <= 1.0;
    return ndc * 0.5 + 0.5;
  }
  inside = false;
  return vec2(0.0);
}

// A coarse derivative with u taken modulo the seam's period: a quad straddling the cylinder's
// or sphere's seam sees u jump by the period; the wrapped difference is the seam-free one.
vec2 mapWrapDerivative(vec2 d, float period) {
  if (period > 0.0) d.x -= period * floor(d.x / period + 0.5);
  return d;
}

// mesh.frag's hook: the mapped coordinate of this fragment and its derivatives, u wrapped across
// the cylinder's or sphere's seam. Coarse derivatives are asked for; lavapipe executes them as
// fine ones (ddx per row of the quad, ddy per column; docs/techniques/projection-mappings.md),
// which the reference models for this path.
// `mode` is mesh.vert's vMapFlat. Call in uniform control flow (the derivatives).
void mapApply(uvec4 mode, vec4 coord, vec3 objNormal, out vec2 uv, out vec2 ddx, out vec2 ddy,
              out bool inside) {
  const uint type = mode.x & 255u;
  const vec2 repeat = vec2(uintBitsToFloat(mode.y), uintBitsToFloat(mode.z));
  uv = mapUv(type, coord, objNormal, repeat, inside);
  const float period = type == MOIRE_MAP_CYLINDER || type == MOIRE_MAP_SPHERE ? repeat.x : 0.0;
  ddx = mapWrapDerivative(dFdxCoarse(uv), period);
  ddy = mapWrapDerivative(dFdyCoarse(uv), period);
  // The cube: the position's differences through this pixel's face, so a quad where the face
  // changes keeps one face's footprint instead of the jump between two. (Taken outside the
  // branch: derivatives need uniform control flow; the branch itself is per draw.)
  const vec3 dpx = dFdxCoarse(coord.xyz), dpy = dFdyCoarse(coord.xyz);
  if (type == MOIRE_MAP_CUBE) {  // the face projection
    const uint face = mapCubeFace(objNormal);
    ddx = 0.5 * mapFaceST(face, dpx) * repeat;
    ddy = 0.5 * mapFaceST(face, dpy) * repeat;
  }
}

// The heat map ramp of core/distortion_field.hpp (kDistortionRamp, range 0..2 doublings);
// negative = degenerate or flipped: magenta.
vec3 mapDistortionColour(float v) {
  if (v < 0.0) return vec3(1.0, 0.0, 1.0);
  const vec3 stops[4] = vec3[4](vec3(0.05, 0.1, 0.6), vec3(0.1, 0.7, 0.2), vec3(0.95, 0.9, 0.1),
                                vec3(0.85, 0.05, 0.05));
  const float s = clamp(v / 2.0, 0.0, 1.0) * 3.0;
  const int i = min(2, int(s));
  const float f = s - float(i);
  return stops[i] + (stops[i + 1] - stops[i]) * f;
}

#endif

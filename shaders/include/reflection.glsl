// Environment mapping in scene renders (docs/techniques/environment-maps.md): the environment
// lookup of a reflective material (mirror reflection along r = reflect(v, n), blurrier mip levels
// for rough ones) and of the background pass (shaders/env_background.frag). Written independently
// of src/ref/reflection.cpp; src/core/environment.hpp is the contract (settings, the roughness ->
// LOD rule, which the C++ side evaluates into DrawData::envReflect.y). The parameterizations are
// envmap.glsl's. Every fetch has an explicit LOD: no derivatives are involved, so the helper
// lanes and the quad's derivative rules (docs/RENDERING.md) do not matter here.
#ifndef MOIRE_REFLECTION_GLSL
#define MOIRE_REFLECTION_GLSL

#include "bindings.glsl"
#include "envmap.glsl"

// The environment of the draw: a cube map through a VK_IMAGE_VIEW_TYPE_CUBE view (seamless,
// spec "Cube Map Edge Handling"), and every map as a 2D array of its images (lat-long and sphere
// one layer, paraboloid front and back, a cube's six faces for the manual lookup). The binding a
// map type does not use holds a 1x1 placeholder.
layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_ENV) uniform samplerCube envCube;
layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_ENV_FLAT) uniform sampler2DArray envFlat;

// intensity * env(d) at an explicit LOD (trilinear between the blitted mip levels). d need not
// be unit length (every parameterization in envmap.glsl normalizes or is scale-invariant).
vec3 envLookup(vec3 d, float lod) {
  const int type = int(frame.envParams.x);
  vec4 c;
  if (type == MOIRE_ENV_LATLONG) {
    c = textureLod(envFlat, vec3(envLatlongUv(d), 0.0), lod);
  } else if (type == MOIRE_ENV_SPHERE) {
    const mat3 basis = envSphereBasis(frame.envSphereToViewer.xyz, frame.envSphereUp.xyz);
    c = textureLod(envFlat, vec3(envSphereUv(d, basis), 0.0), lod);
  } else if (type == MOIRE_ENV_CUBE) {
    // envParams.z: the manual lookup (the spec's face table in envCubeCoord, then a 2D fetch
    // clamped at the face's edges); else the native cube view.
    if (frame.envParams.z != 0.0)
      c = textureLod(envFlat, envCubeCoord(d), lod);
    else
      c = textureLod(envCube, d, lod);
  } else {
    c = textureLod(envFlat, envParaboloidCoord(d), lod);
  }
  return frame.envParams.y * c.rgb;
}

// A reflective material's colour: mix(rgb, env(r), factor), r = reflect(v, n) (GLSL 4.60 8.5:
// I - 2 dot(N, I) N), v from the eye to the surface point (perspective: eye.w = 1) or the view's
// forward axis (orthographic), n the unit shading normal, world space. reflect.x: factor,
// reflect.y: the LOD (core reflectionLod of the material's roughness).
vec3 envReflect(vec3 rgb, vec3 worldPos, vec3 n, vec4 reflectParams) {
  const vec3 v =
      frame.eye.w != 0.0 ? normalize(worldPos - frame.eye.xyz) : normalize(frame.viewForward.xyz);
  const vec3 r = reflect(v, n);
  // reflect.z != 0: the draw's environment is a probe cube captured from the scene
  // (core/probe.hpp) in this draw's set, whatever the file map's type; intensity 1 (it is scene
  // radiance), reflect.w != 0: the manual face lookup.
  if (reflectParams.z != 0.0) {
    const vec3 e = reflectParams.w != 0.0
                       ? textureLod(envFlat, envCubeCoord(r), reflectParams.y).rgb
                       : textureLod(envCube, r, reflectParams.y).rgb;
    return mix(rgb, e, reflectParams.x);
  }
  return mix(rgb, envLookup(r, reflectParams.y), reflectParams.x);
}

// The world direction through framebuffer position p (gl_FragCoord.xy): the difference of the
// unprojected points at clip depths 0.5 and 0 (finite with an infinite far plane as well; the
// projection already points y down, so NDC y = 2 p.y / h - 1).
vec3 envBackgroundDir(vec2 p, vec2 size) {
  const vec2 ndc = 2.0 * p / size - 1.0;
  const vec4 p0 = frame.invViewProj * vec4(ndc, 0.0, 1.0);
  const vec4 p1 = frame.invViewProj * vec4(ndc, 0.5, 1.0);
  return normalize(p1.xyz / p1.w - p0.xyz / p0.w);
}

#endif

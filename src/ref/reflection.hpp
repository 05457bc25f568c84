#pragma once
// Environment mapping in the CPU reference's fragment shading
// (docs/techniques/environment-maps.md): mirror and roughness-blurred reflections of an environment
// map, and the environment drawn as the background. Written independently of
// shaders/include/reflection.glsl; core/environment.hpp is the contract both follow (the settings,
// the roughness -> LOD rule).
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/environment.hpp"

namespace moire::ref {

// An environment ready for lookups: its mip chain (envMipChain: the GPU's blit chain), how a
// cube is read and the intensity. Built once per render (or per probe capture).
struct EnvironmentLookup {
  std::vector<EnvMap> chain;
  CubeLookup cubeLookup = CubeLookup::Native;
  float intensity = 1.0f;
  bool valid() const { return !chain.empty(); }
};

// From a map (a loaded file, a captured probe cube).
EnvironmentLookup makeEnvironmentLookup(const EnvMap& map, float intensity = 1.0f,
                                        CubeLookup cubeLookup = CubeLookup::Native);
// From render.environment; without a map: a constant 1x1 lat-long map of `background`'s rgb
// (what a reflective material reflects when the scene has no environment).
EnvironmentLookup makeEnvironmentLookup(const EnvironmentSettings& s, glm::vec4 background);

// intensity * env(dir) at an explicit LOD (trilinear between the chain's levels, spec "Texel
// Filtering" with lambda = lod): the native cube lookup is ref::sampleEnvLod (seamless); the
// manual one selects the face with ref::cubeCoord and filters bilinearly inside that face,
// CLAMP_TO_EDGE at its borders, as the GPU's 2D-array fetch does. `dir` need not be normalized.
glm::vec3 shadeReflection(const EnvironmentLookup& env, glm::vec3 dir, float lod);

// The reflected view direction r = reflect(v, n) = v - 2 (n . v) n (GLSL reflect), v the unit
// direction from the eye to the surface point (perspective: normalize(p - eye); orthographic:
// the view's forward axis), n the unit shading normal. World space.
glm::vec3 reflectView(glm::vec3 v, glm::vec3 n);

// The world direction seen through framebuffer position `pixel` (pixels from the top-left
// corner; a pixel centre is +0.5), from the inverse of proj * view: the difference of the points
// at clip depths 0.5 and 0 (finite for infinite perspective projections too, where depth 1 is
// at infinity; the same for orthographic views, whose direction is then constant).
glm::vec3 backgroundDir(const glm::mat4& invViewProj, glm::vec2 pixel, int width, int height);

// The material's reflection mixed into the shaded colour: mix(rgb, shadeReflection(env, r,
// lod), factor).
glm::vec3 applyReflection(glm::vec3 rgb, const EnvironmentLookup& env, const ReflectionMaterial& m,
                          float lod, glm::vec3 v, glm::vec3 n);

}  // namespace moire::ref

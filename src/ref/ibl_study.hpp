#pragma once
// `moire envmap ibl-study` (docs/techniques/image-based-lighting.md "Against the ground truth"):
// the precomputed lighting against a brute-force integral of the rendering equation over the
// environment, on a sphere seen head-on by an orthographic camera (every normal of the visible
// hemisphere once, n.v from 1 at the centre to 0 at the rim).
#include <string>
#include <vector>

#include "core/ibl.hpp"

namespace moire::ref {

// One material on the sphere.
struct IblStudyMaterial {
  std::string name;
  glm::vec3 baseColor{0.8f};
  float metallic = 0.0f;
};

struct IblStudyOptions {
  std::vector<float> roughness{0.25f, 0.5f, 0.75f, 1.0f};
  std::vector<IblStudyMaterial> materials{{"dielectric", glm::vec3(0.8f), 0.0f},
                                          {"gold", glm::vec3(1.0f, 0.78f, 0.34f), 1.0f}};
  int size = 32;                // the sphere image is size x size
  IblSettings bake;             // the estimate's bake (moire's defaults)
  int convergedSamples = 1024;  // the split sum with (nearly) no sampling error
  int threads = 2;
};

// Relative errors: RMS over the sphere's pixels of |estimate - truth| (rgb) over the mean truth.
struct IblStudyCell {
  std::string material;
  float roughness = 0.0f;
  double truthOwn = 0.0;         // the truth on source level 1 against level 0: its own error
  double ibl = 0.0;              // moire's bake (SH9 diffuse), as rendered
  double iblCube = 0.0;          // the same with the irradiance cube
  double converged = 0.0;        // the split sum with convergedSamples: its approximation alone
  double convergedRim = 0.0;     // the same over the pixels with n.v < 0.3 (grazing)
  double convergedCentre = 0.0;  // and with n.v >= 0.7
};

// The irradiance alone (diffuse): SH9 and the cube against the brute-force E(n), relative RMS
// over the sphere of directions (the 6 x 32^2 texel centres of a cube).
struct IblIrradianceRow {
  double sh9 = 0.0, cube = 0.0, sh9Max = 0.0, cubeMax = 0.0;
};

struct IblStudyResult {
  std::string map;
  IblIrradianceRow irradiance;
  std::vector<IblStudyCell> cells;
  double bakeSeconds = 0.0;  // the CPU bake of `bake`
};

IblStudyResult runIblStudy(const EnvMap& env, const std::string& name, const IblStudyOptions& o);

// The brute-force integral over every texel of `cube` (radiance L, solid angle w): the sum of
// f(l, v) (n.l)+ L w with f moire's metallic-roughness BRDF (ref/pbr.hpp).
glm::vec3 iblBruteForce(const EnvMap& cube, glm::vec3 baseColor, float metallic, float roughness,
                        glm::vec3 n, glm::vec3 v);

}  // namespace moire::ref

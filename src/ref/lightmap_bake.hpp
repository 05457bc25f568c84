#pragma once
// `moire bake lightmap` (docs/techniques/light-maps.md): precomputed lighting over a material's UV
// set, with the CPU ray caster (ref/bvh). Pure CPU.
//
// 1. Every triangle of the chosen material (every draw item that uses it, in world space) is
//    rasterized in UV space at size x size texels: texel (x, y) has its centre at
//    uv = ((x + 1/2) / size, (y + 1/2) / size) (Vulkan's convention, row 0 at v = 0). A texel
//    whose centre lies in a triangle takes the surface point there; a texel within `dilate`
//    texels of a triangle (conservative dilation, so bilinear lookups at chart borders never read
//    an empty texel: the seams) takes the triangle's point closest to its centre in UV space. The
//    nearest triangle wins (ties: the lower triangle); two triangles both strictly covering a
//    centre are overlapping UVs and an error, as are UVs outside [0, 1].
// 2. At each texel's point p with interpolated normal n, `samples` rays leave p (offset along
//    the geometric normal) in cosine-weighted directions (Malley's method: Shirley & Chiu 1997's
//    concentric disk lifted to the hemisphere; pbrt-v4 13.6.3), stratified on an nx x ny jittered
//    grid. With density cos(theta) / pi the estimator of (1/pi) * integral of f cos(theta) is the
//    plain mean of f over the rays:
//      ao:         f = 1 when the ray hits nothing within `maxDistance`, else 0 (ambient
//                  occlusion, the cosine-weighted visible fraction of the hemisphere);
//      irradiance: f = the environment's radiance in the ray's direction on a miss (the
//                  environment map when one is given, else the constant `sky`), 0 on a hit
//                  (direct light from the environment, no bounces). The texel stores E / pi, the
//                  factor that turns albedo into outgoing radiance for a Lambertian surface
//                  (L_o = albedo / pi * E), so `mode = multiply` gives the lit colour.
//    Every triangle of the scene occludes (both faces, materials' alpha ignored).
// 3. Texels are independent: each has its own random stream from (seed, texel index), so the
//    image is byte-identical for any thread count.
//
// The result: rgb the value, alpha 1 where a surface point was found, 0 elsewhere (rgb 0).
#include <cstdint>
#include <string>

#include <glm/vec3.hpp>

#include "core/envmap.hpp"
#include "core/image.hpp"
#include "core/scene.hpp"

namespace moire::ref {

enum class BakeMode { Ao, Irradiance };

struct BakeOptions {
  int size = 128;    // texels per side
  int samples = 64;  // rays per texel (rounded up to an nx x ny grid, nx = round(sqrt(samples)))
  BakeMode mode = BakeMode::Ao;
  int material = -1;            // index into Scene::materials (required)
  int texcoord = 1;             // 0: TEXCOORD_0, 1: TEXCOORD_1
  uint64_t seed = 1;            // random streams
  float maxDistance = 0.0f;     // ao: occluders beyond it do not count; <= 0: a quarter of the
                                // scene's bounding-box diagonal
  int dilate = 2;               // texels of conservative dilation around every triangle
  int threads = 0;              // 0: every core
  const EnvMap* env = nullptr;  // irradiance: radiance on a miss (null: sky)
  float envIntensity = 1.0f;    // multiplies env lookups (render.environment.intensity)
  glm::vec3 sky{1.0f};          // irradiance without env
  std::string file;             // for messages (the scene file)
};

struct BakeResult {
  ImageF image;
  int raysPerTexel = 0;      // nx * ny
  long long covered = 0;     // texels whose centre lies in a triangle
  long long dilated = 0;     // texels filled by the dilation
  int triangles = 0;         // triangles of the material that were rasterized
  float maxDistance = 0.0f;  // the distance used (ao)
};

// Throws InputError (naming opt.file and the material) for a material that does not exist or has
// no triangles, UVs outside [0, 1], overlapping UVs, or options out of range.
BakeResult bakeLightmap(const Scene& scene, const BakeOptions& opt);

// The cosine-weighted direction of the unit square point (u1, u2) in the frame whose z is the
// normal (Shirley & Chiu concentric map, then z = sqrt(1 - x^2 - y^2)). For the tests.
glm::vec3 cosineHemisphere(float u1, float u2);

}  // namespace moire::ref

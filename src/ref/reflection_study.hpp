#pragma once
// `moire envmap error-study` (docs/techniques/reflection-probes.md): how
// far the cube-map approximation of a reflection (a probe captured at the object's centre, looked
// up along r = reflect(v, n)) is from the correct reflection (r traced into the scene) as the
// reflective object grows against the scene around it. The environment map assumes everything
// it shows is infinitely far away, so the error is the parallax between the probe point and the
// actual reflection point: zero for a point-sized object, growing with its size relative to the
// distance to the surroundings. CPU reference only (the ray tracer is).
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/scene.hpp"
#include "core/settings.hpp"

namespace moire::ref {

struct ReflectionErrorRow {
  float radius = 0.0f;    // the object's scale (the ball's radius: the shipped ball is unit)
  long long pixels = 0;   // pixels of the object in the image
  double rmse = 0.0;      // over those pixels, sRGB-encoded values in [0, 1], RGB
  double psnr = 0.0;      // 20 log10(1 / rmse) dB (infinite for identical images)
  double meanAbs8 = 0.0;  // mean |difference| in 8-bit steps (sRGB)
  // The ray-traced truth's own error (docs/techniques/ground-truth.md): RMSE, same pixels and
  // metric, between it and the ray-traced render at half the FSAA factor; -1 without FSAA >= 2.
  double truthRmse = -1.0;
  ImageF probe, raytraced;    // the two renders
  std::vector<uint8_t> mask;  // 1 where the object is (primary ray hits one of its draws)
};

// For each radius: the node named `node` of `scene` is scaled by the radius about its own origin,
// then rendered twice with the CPU reference: render.environment.source = probe with reflection
// lookup, and reflection raytrace. The error is taken over the object's pixels (a primary ray
// through the pixel centre hits the node's draws first). `supersample` m > 1: both renders at m
// times the size, box-filtered down (the truth's own error is then against m / 2). Throws
// InputError when `node` is absent.
std::vector<ReflectionErrorRow> reflectionErrorStudy(const Scene& scene,
                                                     const RenderSettings& settings,
                                                     const std::vector<float>& radii,
                                                     const std::string& node = "mirror_ball",
                                                     int supersample = 1);

}  // namespace moire::ref

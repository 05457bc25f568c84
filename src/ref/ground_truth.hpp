#pragma once
// render.texture.filter = ground_truth: the box integral of a texture over one pixel's square,
// estimated by stratified jittered Monte Carlo with a computed standard error
// (docs/techniques/ground-truth.md). Per pixel: kx x ky strata of the pixel square, one uniformly
// jittered sample in each (per-pixel seed), as many strata along an axis as twice the texels the
// pixel spans along it (at least 16, at most kTruthMaxSamples in all), refined 4x while the
// standard error is over kTruthTargetError. The error comes from the collapsed-strata variance
// estimator (Cochran, "Sampling Techniques", 3rd ed., 5A.12; stratification as pbrt-v4 8.5):
// neighbouring strata are paired and V = sum over pairs (f_a - f_b)^2 / N^2, which is >= the
// estimator's variance in expectation (it adds the squared difference of the strata's means).
#include <cstdint>
#include <functional>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace moire::ref {

// Target standard error of one pixel's estimate (linear, the worst RGBA channel) and the cap on
// its samples (256 x 256); the refinement stops at whichever comes first.
inline constexpr double kTruthTargetError = 5e-4;
inline constexpr int kTruthMaxSamples = 65536;
inline constexpr int kTruthMinStrata = 16;  // per axis: 256 samples at least

struct TruthEstimate {
  glm::vec4 value{0.0f};
  double stdError = 0.0;  // the worst channel's, of `value`
  int samples = 0;        // lookups that counted (points with a defined texture coordinate)
};

// The integrand at a point of the pixel: (fx, fy) in [0, 1)^2 from the pixel's top-left corner.
// Returns false where the point has no texture coordinate (beyond a perspective horizon); such
// points are left out of the average.
using PixelIntegrand = std::function<bool(double fx, double fy, glm::vec4& value)>;

// `footprint`: the texels one pixel step spans along x and along y (level 0), which set the
// strata counts. `seed` picks the jitter (the same seed gives the same estimate).
TruthEstimate integratePixel(const PixelIntegrand& f, glm::vec2 footprint, uint64_t seed);

}  // namespace moire::ref

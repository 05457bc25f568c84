#include "ref/ground_truth.hpp"

#include <algorithm>
#include <cmath>

#include "core/splitmix.hpp"

namespace moire::ref {
namespace {

struct Strata {
  int kx = kTruthMinStrata, ky = kTruthMinStrata;
};

// Twice the texels spanned along each axis (so a stratum covers at most half a texel there, where
// the cap allows), at least kTruthMinStrata; kx even, for the pairs of the variance estimator.
Strata strataFor(glm::vec2 footprint) {
  auto axis = [](float texels) {
    const double want = std::ceil(2.0 * std::min<double>(std::abs(texels), 1e6));
    return std::max(kTruthMinStrata, static_cast<int>(want));
  };
  double kx = axis(footprint.x), ky = axis(footprint.y);
  if (kx * ky > kTruthMaxSamples) {
    // Over the cap: keep the ratio (the strata stay as wide in texels along both axes), but no
    // axis below 2.
    const double s = std::sqrt(kTruthMaxSamples / (kx * ky));
    kx = std::max(2.0, std::floor(kx * s));
    ky = std::max(1.0, std::floor(kTruthMaxSamples / kx));
  }
  Strata st{static_cast<int>(kx), static_cast<int>(ky)};
  st.kx += st.kx % 2;
  while (st.kx * st.ky > kTruthMaxSamples) --st.ky;
  return st;
}

// One stratified jittered pass: the estimate and its standard error.
TruthEstimate pass(const PixelIntegrand& f, Strata st, uint64_t seed) {
  SplitMix64 rng{seed};
  double sum[4] = {0, 0, 0, 0}, var[4] = {0, 0, 0, 0};
  int valid = 0, pairs = 0;
  const double ix = 1.0 / st.kx, iy = 1.0 / st.ky;
  // 53-bit uniforms: a jitter step of 2^-53 px, far below any texel (no fixed-point grid).
  auto uniform = [&rng] { return static_cast<double>(rng.next() >> 11) * 0x1.0p-53; };
  for (int j = 0; j < st.ky; ++j)
    for (int i = 0; i < st.kx; i += 2) {
      glm::vec4 v[2];
      bool ok[2];
      for (int h = 0; h < 2; ++h) {
        const double fx = (i + h + uniform()) * ix, fy = (j + uniform()) * iy;
        ok[h] = f(fx, fy, v[h]);
        if (!ok[h]) continue;
        ++valid;
        for (int c = 0; c < 4; ++c) sum[c] += v[h][c];
      }
      if (!ok[0] || !ok[1]) continue;
      ++pairs;
      for (int c = 0; c < 4; ++c) {
        const double d = static_cast<double>(v[0][c]) - v[1][c];
        var[c] += d * d;
      }
    }
  TruthEstimate e;
  e.samples = valid;
  if (valid == 0) return e;
  double worst = 0.0;
  for (int c = 0; c < 4; ++c) {
    e.value[c] = static_cast<float>(sum[c] / valid);
    // sum of (f_a - f_b)^2 over the pairs estimates sum of the strata's variances (two strata a
    // pair); over `valid` samples that is var / valid^2, the pairs scaled up to every sample.
    if (pairs > 0)
      worst = std::max(worst, var[c] * (valid / (2.0 * pairs)) / (double(valid) * valid));
  }
  e.stdError = pairs > 0 ? std::sqrt(worst) : 1.0;  // no pair: nothing known, report 1
  return e;
}

}  // namespace

TruthEstimate integratePixel(const PixelIntegrand& f, glm::vec2 footprint, uint64_t seed) {
  Strata st = strataFor(footprint);
  TruthEstimate e = pass(f, st, seed);
  // Refine 4x (2x per axis) while over the target and under the cap; each pass is a fresh,
  // independent stratification (the coarser one is dropped: the finer alone is better).
  for (uint64_t round = 1; e.stdError > kTruthTargetError; ++round) {
    if (4 * st.kx * st.ky > kTruthMaxSamples) break;
    st.kx *= 2;
    st.ky *= 2;
    e = pass(f, st, seed ^ (round * 0xD1B54A32D192ED03ull));
  }
  return e;
}

}  // namespace moire::ref

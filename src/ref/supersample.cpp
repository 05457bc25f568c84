#include "ref/supersample.hpp"

#include <stdexcept>
#include <string>

namespace moire::ref {

ImageF boxDownsample(const ImageF& big, int k) {
  if (k < 1 || big.width % k != 0 || big.height % k != 0)
    throw std::invalid_argument("boxDownsample: " + std::to_string(big.width) + "x" +
                                std::to_string(big.height) + " is not a multiple of " +
                                std::to_string(k));
  ImageF out(big.width / k, big.height / k);
  // Sum in double so a 64-sample average does not depend on the summation order's rounding.
  const double inv = 1.0 / (static_cast<double>(k) * k);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      double acc[4] = {0, 0, 0, 0};
      for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) {
          const glm::vec4 p = big.at(x * k + i, y * k + j);
          for (int c = 0; c < 4; ++c) acc[c] += p[c];
        }
      out.set(x, y,
              glm::vec4(static_cast<float>(acc[0] * inv), static_cast<float>(acc[1] * inv),
                        static_cast<float>(acc[2] * inv), static_cast<float>(acc[3] * inv)));
    }
  return out;
}

ImageF renderSupersampled(Renderer& renderer, const Scene& scene, RenderSettings settings, int k,
                          int samples) {
  // The same camera at k times the resolution: the projection depends only on the aspect ratio,
  // so every output pixel covers the same k x k block of the large image.
  settings.width *= k;
  settings.height *= k;
  settings.aa.samples = samples;
  settings.post = PostSettings{};
  return boxDownsample(renderer.render(scene, settings), k);
}

}  // namespace moire::ref

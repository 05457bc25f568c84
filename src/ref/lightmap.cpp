#include "ref/lightmap.hpp"

#include <algorithm>
#include <cmath>

namespace moire::ref {

glm::vec3 sampleLightmap(const ImageF& map, glm::vec2 uv) {
  if (map.empty() || !std::isfinite(uv.x) || !std::isfinite(uv.y)) return glm::vec3(0.0f);
  // Spec "Texel Coordinate Systems": u' = u * width - 0.5 for LINEAR filtering.
  const float x = uv.x * static_cast<float>(map.width) - 0.5f;
  const float y = uv.y * static_cast<float>(map.height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  auto clampi = [](float v, int n) {
    // Large coordinates (uv far outside [0, 1]) clamp before the int conversion.
    return static_cast<int>(std::clamp(v, 0.0f, static_cast<float>(n - 1)));
  };
  const int x0 = clampi(fx, map.width), x1 = clampi(fx + 1.0f, map.width);
  const int y0 = clampi(fy, map.height), y1 = clampi(fy + 1.0f, map.height);
  auto t = [&](int i, int j) { return glm::vec3(map.at(i, j)); };
  // Spec "Texel Filtering", LINEAR: (1-a)(1-b) t00 + a(1-b) t10 + (1-a) b t01 + a b t11.
  return (1.0f - ax) * (1.0f - ay) * t(x0, y0) + ax * (1.0f - ay) * t(x1, y0) +
         (1.0f - ax) * ay * t(x0, y1) + ax * ay * t(x1, y1);
}

glm::vec3 lightmapFactor(LightmapMode mode, glm::vec3 L, bool lit, float ambient,
                         glm::vec3 lambert) {
  switch (mode) {
    case LightmapMode::Multiply:
    case LightmapMode::Only:
      return L;
    case LightmapMode::Ambient:
      return lit ? ambient * L + lambert : glm::vec3(1.0f);
  }
  return L;
}

}  // namespace moire::ref

#include "io/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <glm/vec3.hpp>

#include "core/error.hpp"
#include "io/oiio_loader.hpp"

namespace moire {

namespace {

std::string fmt(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

CompareMetrics compareImages(const ImageF& a, const ImageF& b, double threshold,
                             const std::string& nameA, const std::string& nameB) {
  if (a.width != b.width || a.height != b.height)
    throw InputError(nameB, "size",
                     std::to_string(b.width) + "x" + std::to_string(b.height) + " differs from " +
                         nameA + "'s " + std::to_string(a.width) + "x" + std::to_string(a.height));
  CompareMetrics m;
  m.width = a.width;
  m.height = a.height;
  m.threshold = threshold;
  // ImageBufAlgo::compare, in the OpenImageIO module.
  oiio::CompareResult r;
  std::string error;
  if (!oiioModule(nameA, "comparing images")
           .compare(a.pixels.data(), b.pixels.data(), a.width, a.height,
                    static_cast<float>(threshold), &r, &error))
    throw InputError(nameA, "", "OpenImageIO compare failed: " + error);
  m.maxAbs = r.maxError;
  m.meanAbs = r.meanError;
  m.rms = r.rmsError;
  m.psnr = r.rmsError > 0 ? r.psnr : std::numeric_limits<double>::infinity();
  m.failCount = r.failCount;
  const double n = static_cast<double>(a.width) * a.height;
  m.failPercent = n > 0 ? 100.0 * static_cast<double>(m.failCount) / n : 0.0;
  m.worstX = r.maxX;
  m.worstY = r.maxY;
  m.worstChannel = r.maxC;
  return m;
}

std::string CompareMetrics::toJson() const {
  return std::string("{\"width\": ") + std::to_string(width) +
         ", \"height\": " + std::to_string(height) + ", \"max_abs\": " + fmt(maxAbs) +
         ", \"mean_abs\": " + fmt(meanAbs) + ", \"rms\": " + fmt(rms) +
         ", \"psnr\": " + (std::isinf(psnr) ? std::string("null") : fmt(psnr)) +
         ", \"threshold\": " + fmt(threshold) + ", \"fail_count\": " + std::to_string(failCount) +
         ", \"fail_percent\": " + fmt(failPercent) + ", \"worst_pixel\": [" +
         std::to_string(worstX) + ", " + std::to_string(worstY) +
         "], \"worst_channel\": " + std::to_string(worstChannel) + "}";
}

std::string CompareMetrics::toText() const {
  return "size " + std::to_string(width) + "x" + std::to_string(height) + "\nmax abs error  " +
         fmt(maxAbs) + " (" + fmt(maxAbs * 255.0) + " of 255) at (" + std::to_string(worstX) +
         ", " + std::to_string(worstY) + ") channel " + std::to_string(worstChannel) +
         "\nmean abs error " + fmt(meanAbs) + "\nrms error      " + fmt(rms) + "\npsnr           " +
         fmt(psnr) + " dB\nover " + fmt(threshold) + "    " + std::to_string(failCount) +
         " pixels (" + fmt(failPercent) + " %)\n";
}

ImageF differenceHeatmap(const ImageF& a, const ImageF& b, double fullScale) {
  const int w = std::min(a.width, b.width), h = std::min(a.height, b.height);
  std::vector<float> d(static_cast<size_t>(w) * static_cast<size_t>(h));
  float maxd = 0.0f;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec4 pa = a.at(x, y), pb = b.at(x, y);
      float m = 0.0f;
      for (int c = 0; c < 4; ++c) m = std::max(m, std::fabs(pa[c] - pb[c]));
      if (std::isnan(m)) m = std::numeric_limits<float>::infinity();
      d[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)] = m;
      if (std::isfinite(m)) maxd = std::max(maxd, m);
    }
  const float scale = fullScale > 0 ? static_cast<float>(fullScale) : (maxd > 0 ? maxd : 1.0f);
  ImageF out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float t = std::clamp(
          d[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)] / scale, 0.0f,
          1.0f);
      // Piecewise-linear ramp black -> blue -> red -> yellow -> white (in linear light).
      static const glm::vec3 stops[5] = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {1, 1, 0}, {1, 1, 1}};
      const float f = t * 4.0f;
      const int i = std::min(3, static_cast<int>(f));
      const glm::vec3 c = stops[i] + (stops[i + 1] - stops[i]) * (f - static_cast<float>(i));
      out.set(x, y, glm::vec4(c, 1.0f));
    }
  return out;
}

}  // namespace moire

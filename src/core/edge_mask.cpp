#include "core/edge_mask.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace moire {

Scene idScene(const Scene& scene) {
  Scene s = scene;
  s.materials.clear();
  int id = 0;
  for (Mesh& m : s.meshes)
    for (Primitive& p : m.primitives) {
      Material mat;
      const Material* src = p.material >= 0 && p.material < static_cast<int>(scene.materials.size())
                                ? &scene.materials[static_cast<size_t>(p.material)]
                                : nullptr;
      // Colours on a 6-level grid per channel, none of them 0: 215 distinct IDs before repeating.
      const int i = id++ % 215 + 1;
      mat.baseColorFactor =
          glm::vec4(static_cast<float>(i % 6) / 5.0f, static_cast<float>((i / 6) % 6) / 5.0f,
                    static_cast<float>((i / 36) % 6) / 5.0f, 1.0f);
      mat.unlit = true;
      mat.doubleSided = src ? src->doubleSided : false;
      if (src && src->alphaMode == AlphaMode::Mask) {
        mat.alphaMode = AlphaMode::Mask;
        mat.alphaCutoff = src->alphaCutoff;
        mat.baseColorFactor.a = src->baseColorFactor.a;
        mat.baseColorTexture = src->baseColorTexture;
      }
      p.material = static_cast<int>(s.materials.size());
      s.materials.push_back(mat);
    }
  // Texture colours forced to white (alpha kept): the ID colour is the factor alone.
  for (Image& img : s.images)
    if (img.format != PixelFormat::RGBA32_SFLOAT) {
      for (size_t i = 0; i + 3 < img.data.size(); i += 4)
        img.data[i] = img.data[i + 1] = img.data[i + 2] = 255;
    } else {
      const float one = 1.0f;
      for (size_t i = 0; i + 15 < img.data.size(); i += 16)
        for (size_t c = 0; c < 3; ++c) std::memcpy(&img.data[i + c * 4], &one, sizeof one);
    }
  return s;
}

std::vector<uint8_t> geometricEdgeMask(const ImageF& idHi, int k, int radius) {
  if (k < 1 || idHi.width % k != 0 || idHi.height % k != 0)
    throw std::invalid_argument("geometricEdgeMask: the ID image is not k times a size");
  const int w = idHi.width / k, h = idHi.height / k;
  std::vector<uint8_t> core(static_cast<size_t>(w) * static_cast<size_t>(h), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec4 first = idHi.at(x * k, y * k);
      bool mixed = false;
      for (int j = 0; j < k && !mixed; ++j)
        for (int i = 0; i < k && !mixed; ++i) mixed = idHi.at(x * k + i, y * k + j) != first;
      core[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)] = mixed;
    }
  std::vector<uint8_t> out(core.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool any = false;
      for (int dy = -radius; dy <= radius && !any; ++dy)
        for (int dx = -radius; dx <= radius && !any; ++dx) {
          const int xx = x + dx, yy = y + dy;
          any = xx >= 0 && yy >= 0 && xx < w && yy < h &&
                core[static_cast<size_t>(yy) * static_cast<size_t>(w) + static_cast<size_t>(xx)];
        }
      out[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)] = any;
    }
  return out;
}

double maskedErrorSteps(const ImageF& a, const ImageF& b, const std::vector<uint8_t>& mask) {
  if (a.width != b.width || a.height != b.height ||
      mask.size() != static_cast<size_t>(a.width) * static_cast<size_t>(a.height))
    throw std::invalid_argument("maskedErrorSteps: sizes differ");
  double sum = 0.0;
  size_t n = 0;
  for (size_t p = 0; p < mask.size(); ++p) {
    if (!mask[p]) continue;
    for (size_t c = 0; c < 3; ++c)
      sum +=
          255.0 * std::abs(linearToSrgb(a.pixels[p * 4 + c]) - linearToSrgb(b.pixels[p * 4 + c]));
    n += 3;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace moire

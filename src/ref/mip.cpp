#include "ref/mip.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include <glm/vec4.hpp>

#include "core/error.hpp"

namespace moire::ref {

namespace {

const std::array<float, 256>& srgbTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = srgbToLinear(static_cast<float>(i) / 255.0f);
    return t;
  }();
  return table;
}

uint8_t roundToByte(float v) {
  // Clamp first (the format's range), then round to nearest.
  if (std::isnan(v)) return 0;
  const float c = std::clamp(v, 0.0f, 1.0f);
  return static_cast<uint8_t>(std::floor(c * 255.0f + 0.5f));
}

glm::vec4 decodeTexel(const uint8_t* p, TexelEncoding enc) {
  switch (enc) {
    case TexelEncoding::Unorm8:
      // Spec "Conversion from Normalized Fixed-Point to Floating-Point": f = c / (2^b - 1).
      return glm::vec4(p[0], p[1], p[2], p[3]) / 255.0f;
    case TexelEncoding::Srgb8:
      // R, G, B are sRGB-encoded; A is linear (spec "Texel Input Operations").
      return {decodeSrgb8(p[0]), decodeSrgb8(p[1]), decodeSrgb8(p[2]),
              static_cast<float>(p[3]) / 255.0f};
    case TexelEncoding::Float32: {
      float f[4];
      std::memcpy(f, p, sizeof f);
      return {f[0], f[1], f[2], f[3]};
    }
  }
  return glm::vec4(0.0f);
}

void encodeTexel(const glm::vec4& v, TexelEncoding enc, uint8_t* out) {
  if (enc == TexelEncoding::Srgb8) {
    out[0] = encodeSrgb8(v.r);
    out[1] = encodeSrgb8(v.g);
    out[2] = encodeSrgb8(v.b);
    out[3] = encodeUnorm8(v.a);
  } else {
    for (int c = 0; c < 4; ++c) out[c] = encodeUnorm8(v[c]);
  }
}

}  // namespace

float decodeSrgb8(uint8_t v) {
  return srgbTable()[v];
}
uint8_t encodeSrgb8(float linear) {
  return roundToByte(linearToSrgb(linear));
}
uint8_t encodeUnorm8(float v) {
  return roundToByte(v);
}

int mipLevelCount(int width, int height) {
  int n = 1;
  for (int m = std::max(width, height); m > 1; m >>= 1) ++n;
  return n;
}

glm::ivec2 mipLevelSize(int width, int height, int level) {
  return {std::max(1, width >> level), std::max(1, height >> level)};
}

MipLevel makeLevel(int width, int height, const uint8_t* data, TexelEncoding enc) {
  MipLevel l;
  l.width = width;
  l.height = height;
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  const size_t bpp = enc == TexelEncoding::Float32 ? 16 : 4;
  l.texels.resize(n);
  for (size_t i = 0; i < n; ++i) l.texels[i] = decodeTexel(data + i * bpp, enc);
  if (enc != TexelEncoding::Float32) l.bytes.assign(data, data + n * 4);
  return l;
}

MipLevel makeLevelLinear(int width, int height, const std::vector<glm::vec4>& linear,
                         TexelEncoding enc) {
  if (enc == TexelEncoding::Float32) {
    MipLevel l;
    l.width = width;
    l.height = height;
    l.texels = linear;
    return l;
  }
  std::vector<uint8_t> bytes(linear.size() * 4);
  for (size_t i = 0; i < linear.size(); ++i) encodeTexel(linear[i], enc, &bytes[i * 4]);
  return makeLevel(width, height, bytes.data(), enc);
}

MipLevel blitLinear(const MipLevel& src, int dstW, int dstH, TexelEncoding enc) {
  // Spec "Image Copies with Scaling": for destination texel (x, y), u_base = x + 0.5 and
  // u_scaled = u_base * (srcW / dstW) (whole-image regions, so no offsets); the source is then
  // filtered as with unnormalized coordinates: LINEAR takes i0 = floor(u - 0.5), i1 = i0 + 1,
  // alpha = frac(u - 0.5), with CLAMP_TO_EDGE addressing. An exact 2:1 level thus averages a 2x2
  // box; odd sizes resample bilinearly.
  const float sx = static_cast<float>(src.width) / static_cast<float>(dstW);
  const float sy = static_cast<float>(src.height) / static_cast<float>(dstH);
  std::vector<glm::vec4> out(static_cast<size_t>(dstW) * static_cast<size_t>(dstH));
  for (int y = 0; y < dstH; ++y) {
    const float v = (static_cast<float>(y) + 0.5f) * sy - 0.5f;
    const float fy = std::floor(v);
    const float beta = v - fy;
    const int j0 = std::clamp(static_cast<int>(fy), 0, src.height - 1);
    const int j1 = std::clamp(static_cast<int>(fy) + 1, 0, src.height - 1);
    for (int x = 0; x < dstW; ++x) {
      const float u = (static_cast<float>(x) + 0.5f) * sx - 0.5f;
      const float fx = std::floor(u);
      const float alpha = u - fx;
      const int i0 = std::clamp(static_cast<int>(fx), 0, src.width - 1);
      const int i1 = std::clamp(static_cast<int>(fx) + 1, 0, src.width - 1);
      // Spec "Texel Filtering", LINEAR: the weighted sum of the four texels, in linear space
      // (the source texels are already decoded).
      out[static_cast<size_t>(y) * static_cast<size_t>(dstW) + static_cast<size_t>(x)] =
          (1.0f - alpha) * (1.0f - beta) * src.at(i0, j0) + alpha * (1.0f - beta) * src.at(i1, j0) +
          (1.0f - alpha) * beta * src.at(i0, j1) + alpha * beta * src.at(i1, j1);
    }
  }
  return makeLevelLinear(dstW, dstH, out, enc);
}

namespace {

// One destination texel's taps along one axis: source index (clamped) and weight.
struct Taps {
  int n = 0;
  std::array<int, 24> index{};
  std::array<double, 24> weight{};
};

Taps boxTaps(int x, int srcN, int dstN) {
  // Work in units of 1/dstN so the interval ends are integers: [x*srcN, (x+1)*srcN] against
  // [j*dstN, (j+1)*dstN]; the overlap divided by srcN is the weight (exact fractions k/srcN).
  Taps t;
  const long lo = static_cast<long>(x) * srcN, hi = static_cast<long>(x + 1) * srcN;
  for (long j = lo / dstN; j * dstN < hi; ++j) {
    const long overlap = std::min((j + 1) * dstN, hi) - std::max(j * dstN, lo);
    if (overlap <= 0) continue;
    t.index[static_cast<size_t>(t.n)] = static_cast<int>(j);
    t.weight[static_cast<size_t>(t.n)] = static_cast<double>(overlap) / srcN;
    ++t.n;
  }
  return t;
}

double lanczos3(double t) {
  constexpr double kPi = 3.14159265358979323846;
  if (std::abs(t) < 1e-9) return 1.0;
  if (std::abs(t) >= 3.0) return 0.0;
  const double a = kPi * t;
  return 3.0 * std::sin(a) * std::sin(a / 3.0) / (a * a);
}

Taps lanczosTaps(int x, int srcN, int dstN) {
  Taps t;
  const double s = static_cast<double>(srcN) / dstN;
  const double c = (x + 0.5) * s;  // the destination centre in source texel units
  double sum = 0.0;
  for (int j = static_cast<int>(std::floor(c - 3.0 * s));
       j <= static_cast<int>(std::ceil(c + 3.0 * s)); ++j) {
    const double w = lanczos3((j + 0.5 - c) / s);
    if (w == 0.0) continue;
    t.index[static_cast<size_t>(t.n)] = std::clamp(j, 0, srcN - 1);  // clamp to edge
    t.weight[static_cast<size_t>(t.n)] = w;
    sum += w;
    ++t.n;
  }
  for (int k = 0; k < t.n; ++k) t.weight[static_cast<size_t>(k)] /= sum;
  return t;
}

template <class TapsFn>
MipLevel separable(const MipLevel& src, int dstW, int dstH, TexelEncoding enc, TapsFn taps) {
  std::vector<glm::vec4> out(static_cast<size_t>(dstW) * static_cast<size_t>(dstH));
  for (int y = 0; y < dstH; ++y) {
    const Taps ty = taps(y, src.height, dstH);
    for (int x = 0; x < dstW; ++x) {
      const Taps tx = taps(x, src.width, dstW);
      glm::dvec4 acc(0.0);
      for (int b = 0; b < ty.n; ++b)
        for (int a = 0; a < tx.n; ++a)
          acc += tx.weight[static_cast<size_t>(a)] * ty.weight[static_cast<size_t>(b)] *
                 glm::dvec4(
                     src.at(tx.index[static_cast<size_t>(a)], ty.index[static_cast<size_t>(b)]));
      out[static_cast<size_t>(y) * static_cast<size_t>(dstW) + static_cast<size_t>(x)] =
          glm::vec4(acc);
    }
  }
  return makeLevelLinear(dstW, dstH, out, enc);
}

}  // namespace

MipLevel downsampleBox(const MipLevel& src, int dstW, int dstH, TexelEncoding enc) {
  return separable(src, dstW, dstH, enc, boxTaps);
}
MipLevel downsampleLanczos(const MipLevel& src, int dstW, int dstH, TexelEncoding enc) {
  return separable(src, dstW, dstH, enc, lanczosTaps);
}

MipLevel downsampleLevel(const MipLevel& src, int dstW, int dstH, TexelEncoding enc,
                         const MipSpec& mip) {
  if (mip.generation == MipGeneration::Blit) return blitLinear(src, dstW, dstH, enc);
  return mip.filter == MipFilter::Lanczos ? downsampleLanczos(src, dstW, dstH, enc)
                                          : downsampleBox(src, dstW, dstH, enc);
}

MipChain buildMipChain(const Image& image, bool srgb, const MipSpec& mip) {
  MipChain chain;
  if (image.format == PixelFormat::RGBA32_SFLOAT)
    chain.encoding = TexelEncoding::Float32;
  else
    // docs/RENDERING.md: 8-bit textures are R8G8B8A8_SRGB when Texture::srgb, else UNORM.
    chain.encoding = srgb ? TexelEncoding::Srgb8 : TexelEncoding::Unorm8;
  if (image.width <= 0 || image.height <= 0)
    throw InputError(image.name, "image", "texture image has no texels");
  const size_t need = static_cast<size_t>(image.width) * static_cast<size_t>(image.height) *
                      static_cast<size_t>(bytesPerPixel(image.format));
  if (image.data.size() < need)
    throw InputError(image.name, "image",
                     "texture data holds " + std::to_string(image.data.size()) + " bytes, " +
                         std::to_string(image.width) + "x" + std::to_string(image.height) + " " +
                         toString(image.format) + " needs " + std::to_string(need));
  chain.levels.push_back(makeLevel(image.width, image.height, image.data.data(), chain.encoding));
  const int n = mipLevelCount(image.width, image.height);
  for (int i = 1; i < n; ++i) {
    const glm::ivec2 s = mipLevelSize(image.width, image.height, i);
    chain.levels.push_back(downsampleLevel(chain.levels.back(), s.x, s.y, chain.encoding, mip));
  }
  return chain;
}

}  // namespace moire::ref

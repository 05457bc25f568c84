#include "ref/sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace moire::ref {

namespace {

// floor() of a texel coordinate as an int. Coordinates this far out have no fraction left in
// float anyway; the clamp only keeps the conversion defined (NaN reads as 0).
int floorToInt(float f) {
  if (std::isnan(f)) return 0;
  constexpr float kLimit = 1073741824.0f;  // 2^30
  return static_cast<int>(std::floor(std::clamp(f, -kLimit, kLimit)));
}

// Spec "Wrapping Operation": mirror(n) = n for n >= 0, -(1 + n) otherwise.
int mirror(int n) {
  return n >= 0 ? n : -(1 + n);
}

glm::vec4 fetch(const MipLevel& level, const SamplerDesc& desc, int i, int j) {
  const int wi = wrapTexel(desc.addressModeU, i, level.width);
  const int wj = wrapTexel(desc.addressModeV, j, level.height);
  // Spec "Texel Replacement": a texel outside the image under CLAMP_TO_BORDER is the border colour.
  if (wi < 0 || wj < 0) return borderColor(desc.borderColor);
  return level.at(wi, wj);
}

}  // namespace

int wrapTexel(AddressMode mode, int i, int size) {
  switch (mode) {
    case AddressMode::Repeat: {
      // "i mod size", mod being the non-negative remainder.
      const int m = i % size;
      return m < 0 ? m + size : m;
    }
    case AddressMode::MirroredRepeat: {
      // (size - 1) - mirror((i mod (2 size)) - size)
      int m = i % (2 * size);
      if (m < 0) m += 2 * size;
      return (size - 1) - mirror(m - size);
    }
    case AddressMode::ClampToEdge:
      return std::clamp(i, 0, size - 1);
    case AddressMode::ClampToBorder: {
      // clamp(i, -1, size); -1 and size are border texels.
      const int c = std::clamp(i, -1, size);
      return (c < 0 || c >= size) ? -1 : c;
    }
    case AddressMode::MirrorClampToEdge:
      return std::clamp(mirror(i), 0, size - 1);
  }
  return 0;
}

glm::vec4 borderColor(BorderColor b) {
  switch (b) {
    case BorderColor::TransparentBlack:
      return {0.0f, 0.0f, 0.0f, 0.0f};
    case BorderColor::OpaqueBlack:
      return {0.0f, 0.0f, 0.0f, 1.0f};
    case BorderColor::OpaqueWhite:
      return {1.0f, 1.0f, 1.0f, 1.0f};
  }
  return glm::vec4(0.0f);
}

glm::vec4 sampleLevel(const MipLevel& level, const SamplerDesc& desc, Filter filter, glm::vec2 uv) {
  // Spec "Texel Coordinate Systems": the unnormalized coordinate is u = s * width_level, v = t *
  // height_level.
  const float u = desc.unnormalizedCoordinates ? uv.x : uv.x * static_cast<float>(level.width);
  const float v = desc.unnormalizedCoordinates ? uv.y : uv.y * static_cast<float>(level.height);
  if (filter == Filter::Nearest) {
    // Spec "Texel Selection", NEAREST: i = floor(u), j = floor(v).
    return fetch(level, desc, floorToInt(u), floorToInt(v));
  }
  // LINEAR: i0 = floor(u - 1/2), i1 = i0 + 1, alpha = frac(u - 1/2); likewise j, beta.
  const float us = u - 0.5f, vs = v - 0.5f;
  const int i0 = floorToInt(us), j0 = floorToInt(vs);
  const float alpha = std::isfinite(us) ? us - std::floor(us) : 0.0f;
  const float beta = std::isfinite(vs) ? vs - std::floor(vs) : 0.0f;
  // Spec "Texel Filtering": tau = (1-a)(1-b) t_i0j0 + a(1-b) t_i1j0 + (1-a) b t_i0j1 + a b t_i1j1.
  return (1.0f - alpha) * (1.0f - beta) * fetch(level, desc, i0, j0) +
         alpha * (1.0f - beta) * fetch(level, desc, i0 + 1, j0) +
         (1.0f - alpha) * beta * fetch(level, desc, i0, j0 + 1) +
         alpha * beta * fetch(level, desc, i0 + 1, j0 + 1);
}

float finalLod(const SamplerDesc& desc, float lambdaBase) {
  // Spec "LOD Operation": lambda' = lambda_base + mipLodBias (no shader bias here);
  // lambda = maxLod if lambda' > maxLod, minLod if lambda' < minLod, else lambda'.
  float l = lambdaBase + desc.mipLodBias;
  if (std::isnan(l)) l = std::numeric_limits<float>::infinity();
  if (l > desc.maxLod) return desc.maxLod;
  if (l < desc.minLod) return desc.minLod;
  return l;
}

float lodFromDerivatives(const SamplerDesc& desc, glm::vec2 ddx, glm::vec2 ddy, int width,
                         int height) {
  // Spec "Scale Factor Operation": m_ux = w ds/dx, m_vx = h dt/dx, ...;
  // rho_x = sqrt(m_ux^2 + m_vx^2), rho_y = sqrt(m_uy^2 + m_vy^2); isotropic: rho = max.
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  const float mux = ddx.x * w, mvx = ddx.y * h, muy = ddy.x * w, mvy = ddy.y * h;
  const float rhoX = std::sqrt(mux * mux + mvx * mvx);
  const float rhoY = std::sqrt(muy * muy + mvy * mvy);
  const float rho = (std::isnan(rhoX) || std::isnan(rhoY)) ? std::numeric_limits<float>::quiet_NaN()
                                                           : std::max(rhoX, rhoY);
  // lambda_base = log2(rho); rho = 0 gives -infinity (magnification, clamped to minLod), NaN
  // becomes +infinity in finalLod.
  return finalLod(desc, std::log2(rho));
}

glm::vec4 sampleAtLod(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv, float lambda) {
  const MipLevel& base = chain.levels.front();
  // Spec "Unnormalized Texel Coordinate Operations": only level 0, no LOD.
  if (desc.unnormalizedCoordinates) return sampleLevel(base, desc, desc.magFilter, uv);
  if (std::isnan(lambda)) lambda = std::numeric_limits<float>::infinity();
  // Spec "Texel Filtering": lambda <= 0 magnifies (magFilter), lambda > 0 minifies (minFilter).
  const Filter filter = lambda <= 0.0f ? desc.magFilter : desc.minFilter;
  // Spec "Image Level(s) Selection": d' = level_base + clamp(lambda, 0, q), q = levels - 1.
  const int q = chain.levelCount() - 1;
  const float d = std::clamp(lambda, 0.0f, static_cast<float>(q));
  if (desc.mipmapMode == MipmapMode::Nearest) {
    // d = level_base if d' <= level_base + 1/2, else ceil(d' + 1/2) - 1 (rounds x.5 down).
    const int level = d <= 0.5f ? 0 : std::min(static_cast<int>(std::ceil(d + 0.5f)) - 1, q);
    return sampleLevel(chain.levels[level], desc, filter, uv);
  }
  // LINEAR: d_hi = floor(d'), d_lo = min(d_hi + 1, q), delta = frac(d');
  // tau = (1 - delta) tau_hi + delta tau_lo.
  const int hi = static_cast<int>(std::floor(d));
  const int lo = std::min(hi + 1, q);
  const float delta = d - static_cast<float>(hi);
  const glm::vec4 tHi = sampleLevel(chain.levels[hi], desc, filter, uv);
  if (delta == 0.0f) return tHi;
  const glm::vec4 tLo = sampleLevel(chain.levels[lo], desc, filter, uv);
  return (1.0f - delta) * tHi + delta * tLo;
}

glm::vec4 sampleExplicitLod(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv,
                            float lodBase) {
  return sampleAtLod(chain, desc, uv, finalLod(desc, lodBase));
}

glm::vec4 sampleGrad(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv, glm::vec2 ddx,
                     glm::vec2 ddy) {
  const MipLevel& base = chain.levels.front();
  return sampleAtLod(chain, desc, uv, lodFromDerivatives(desc, ddx, ddy, base.width, base.height));
}

}  // namespace moire::ref

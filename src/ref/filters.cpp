#include "ref/filters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/vec3.hpp>

#include "ref/sampler.hpp"

namespace moire::ref {

namespace {

int floorInt(float f) {
  if (!std::isfinite(f)) return 0;
  return static_cast<int>(std::floor(std::clamp(f, -1073741824.0f, 1073741824.0f)));
}

glm::vec4 texel(const MipLevel& l, const SamplerDesc& s, int i, int j) {
  const int wi = wrapTexel(s.addressModeU, i, l.width);
  const int wj = wrapTexel(s.addressModeV, j, l.height);
  if (wi < 0 || wj < 0) return borderColor(s.borderColor);  // spec "Texel Replacement"
  return l.at(wi, wj);
}

struct Footprint {
  float rhoX, rhoY;  // texels of level 0 per pixel step in x and in y
  glm::vec2 dx, dy;  // the derivatives in normalized units
};

Footprint footprint(glm::vec2 ddx, glm::vec2 ddy, int w, int h) {
  const float fw = static_cast<float>(w), fh = static_cast<float>(h);
  return {std::sqrt(ddx.x * fw * ddx.x * fw + ddx.y * fh * ddx.y * fh),
          std::sqrt(ddy.x * fw * ddy.x * fw + ddy.y * fh * ddy.y * fh), ddx, ddy};
}

// LOD bias and clamp (spec "LOD Operation"); NaN reads as the coarsest.
float biasAndClamp(const SamplerDesc& s, float lambdaBase) {
  float l = lambdaBase + s.mipLodBias;
  if (std::isnan(l)) l = std::numeric_limits<float>::infinity();
  return std::clamp(l, s.minLod, s.maxLod);
}

// eta = min(rho_max / rho_min, maxAniso) (spec "Texel Anisotropic Filtering"); 1 when degenerate.
float anisotropyRatio(const Footprint& f, float maxAniso) {
  const float mx = std::max(f.rhoX, f.rhoY), mn = std::min(f.rhoX, f.rhoY);
  if (!(mn > 0.0f)) return mx > 0.0f ? maxAniso : 1.0f;
  return std::min(mx / mn, maxAniso);
}

}  // namespace

glm::vec4 filterNearest(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv) {
  const MipLevel& l = chain.levels.front();
  return texel(l, s, floorInt(uv.x * static_cast<float>(l.width)),
               floorInt(uv.y * static_cast<float>(l.height)));
}

glm::vec4 filterBilinear(const MipLevel& l, const SamplerDesc& s, glm::vec2 uv) {
  const float u = uv.x * static_cast<float>(l.width) - 0.5f;
  const float v = uv.y * static_cast<float>(l.height) - 0.5f;
  const int i = floorInt(u), j = floorInt(v);
  const float a = std::isfinite(u) ? u - std::floor(u) : 0.0f;
  const float b = std::isfinite(v) ? v - std::floor(v) : 0.0f;
  const glm::vec4 top = texel(l, s, i, j) + a * (texel(l, s, i + 1, j) - texel(l, s, i, j));
  const glm::vec4 bot =
      texel(l, s, i, j + 1) + a * (texel(l, s, i + 1, j + 1) - texel(l, s, i, j + 1));
  return top + b * (bot - top);
}

float isotropicLod(const SamplerDesc& s, glm::vec2 ddx, glm::vec2 ddy, int w, int h) {
  const Footprint f = footprint(ddx, ddy, w, h);
  return biasAndClamp(s, std::log2(std::max(f.rhoX, f.rhoY)));
}

glm::vec4 filterTrilinearAt(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv,
                            float lambda) {
  const int q = chain.levelCount() - 1;
  if (!(lambda > 0.0f)) return filterBilinear(chain.levels.front(), s, uv);
  const float d = std::min(lambda, static_cast<float>(q));
  const int hi = static_cast<int>(std::floor(d));
  const int lo = std::min(hi + 1, q);
  const float delta = d - static_cast<float>(hi);
  const glm::vec4 a = filterBilinear(chain.levels[static_cast<size_t>(hi)], s, uv);
  const glm::vec4 b = filterBilinear(chain.levels[static_cast<size_t>(lo)], s, uv);
  return a + delta * (b - a);
}

glm::vec4 filterTrilinear(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv, glm::vec2 ddx,
                          glm::vec2 ddy) {
  const MipLevel& l0 = chain.levels.front();
  return filterTrilinearAt(chain, s, uv, isotropicLod(s, ddx, ddy, l0.width, l0.height));
}

namespace {

// The spec's example scheme ("Texel Anisotropic Filtering"): N = ceil(eta) probes along the major
// axis at lambda_base = log2(rho_max / eta), averaged; `probe(uv, lambdaBase)` is one lookup.
template <class Probe>
glm::vec4 probesAlongMajor(const MipChain& chain, glm::vec2 uv, glm::vec2 ddx, glm::vec2 ddy,
                           float maxAniso, const FilterChoice& c, Probe probe) {
  const MipLevel& l0 = chain.levels.front();
  const Footprint f = footprint(ddx, ddy, l0.width, l0.height);
  const float eta = anisotropyRatio(f, maxAniso);
  const int n = c.probes > 0 ? c.probes : std::max(1, static_cast<int>(std::ceil(eta)));
  const float lodBase = std::log2(std::max(f.rhoX, f.rhoY) / eta);
  const bool xMajor = c.major >= 0 ? c.major == 0 : f.rhoX >= f.rhoY;
  const glm::vec2 major = xMajor ? ddx : ddy;
  glm::vec4 sum(0.0f);
  for (int i = 0; i < n; ++i) {
    const float t = (static_cast<float>(i) + 0.5f) / static_cast<float>(n) - 0.5f;
    sum += probe(uv + t * major, lodBase);
  }
  return sum / static_cast<float>(n);
}

// Each probe the shader's trilinear (filterTrilinearAt) at the biased, clamped lambda.
glm::vec4 anisotropicWith(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv, glm::vec2 ddx,
                          glm::vec2 ddy, float maxAniso, const FilterChoice& c) {
  return probesAlongMajor(chain, uv, ddx, ddy, maxAniso, c, [&](glm::vec2 p, float lodBase) {
    return filterTrilinearAt(chain, s, p, biasAndClamp(s, lodBase));
  });
}

// The same probes through the reference sampler (ref/sampler, the hardware path's spec-accurate
// model): each is sampleExplicitLod at lambda_base = log2(rho_max / eta), so the sampler's bias,
// clamp, filters and mipmap mode apply as they do to the GPU's textureLod (spec "Level-of-Detail
// Operation": an explicit Lod operand is lambda_base).
glm::vec4 anisotropicLodWith(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv,
                             glm::vec2 ddx, glm::vec2 ddy, float maxAniso, const FilterChoice& c) {
  return probesAlongMajor(chain, uv, ddx, ddy, maxAniso, c, [&](glm::vec2 p, float lodBase) {
    return sampleExplicitLod(chain, s, p, lodBase);
  });
}

glm::vec4 ewaWith(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv, glm::vec2 ddx,
                  glm::vec2 ddy, float maxAniso, const FilterChoice& c) {
  const MipLevel& l0 = chain.levels.front();
  const Footprint f = footprint(ddx, ddy, l0.width, l0.height);
  const float eta = anisotropyRatio(f, maxAniso);
  const float lambda = biasAndClamp(s, std::log2(std::max(f.rhoX, f.rhoY) / eta));
  const int q = chain.levelCount() - 1;
  // The level nearest to lambda (spec "Image Level(s) Selection", NEAREST: x.5 rounds down).
  const int level =
      c.level >= 0
          ? std::min(c.level, q)
          : (lambda <= 0.5f ? 0 : std::min(static_cast<int>(std::ceil(lambda + 0.5f)) - 1, q));
  const MipLevel& l = chain.levels[static_cast<size_t>(level)];
  const float w = static_cast<float>(l.width), h = static_cast<float>(l.height);
  float ux = ddx.x * w, vx = ddx.y * h, uy = ddy.x * w, vy = ddy.y * h;
  // Past maxAniso, the minor axis is stretched so the ellipse's ratio is eta (the footprint the
  // level was chosen for): scale the shorter derivative up.
  const float rx = std::sqrt(ux * ux + vx * vx), ry = std::sqrt(uy * uy + vy * vy);
  if (rx < ry && rx > 0.0f && ry / rx > eta) {
    ux *= ry / (eta * rx);
    vx *= ry / (eta * rx);
  } else if (ry < rx && ry > 0.0f && rx / ry > eta) {
    uy *= rx / (eta * ry);
    vy *= rx / (eta * ry);
  }
  const float A = vx * vx + vy * vy + 1.0f;
  const float B = -2.0f * (ux * vx + uy * vy);
  const float C = ux * ux + uy * uy + 1.0f;
  const float F = A * C - 0.25f * B * B;
  // Bounding box of A x^2 + B x y + C y^2 = F: |x| <= sqrt(C), |y| <= sqrt(A).
  const float cu = uv.x * w - 0.5f, cv = uv.y * h - 0.5f;  // texel centres at integers
  if (!std::isfinite(cu) || !std::isfinite(cv) || !(F > 0.0f)) return texel(l, s, 0, 0);
  const float eu = std::min(std::sqrt(C), 64.0f), ev = std::min(std::sqrt(A), 64.0f);
  const int i0 = static_cast<int>(std::ceil(cu - eu)), i1 = static_cast<int>(std::floor(cu + eu));
  const int j0 = static_cast<int>(std::ceil(cv - ev)), j1 = static_cast<int>(std::floor(cv + ev));
  glm::vec4 sum(0.0f);
  float wsum = 0.0f;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const float du = static_cast<float>(i) - cu, dv = static_cast<float>(j) - cv;
      const float qv = A * du * du + B * du * dv + C * dv * dv;
      if (qv >= F) continue;
      const float wt = std::exp(-2.0f * qv / F);
      sum += wt * texel(l, s, i, j);
      wsum += wt;
    }
  return wsum > 0.0f ? sum / wsum : texel(l, s, floorInt(cu + 0.5f), floorInt(cv + 0.5f));
}

}  // namespace

glm::vec4 filterAnisotropic(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv,
                            glm::vec2 ddx, glm::vec2 ddy, float maxAniso) {
  return anisotropicWith(chain, s, uv, ddx, ddy, maxAniso, FilterChoice{});
}

glm::vec4 filterAnisotropicLod(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv,
                               glm::vec2 ddx, glm::vec2 ddy, float maxAniso) {
  return anisotropicLodWith(chain, s, uv, ddx, ddy, maxAniso, FilterChoice{});
}

glm::vec4 filterEwa(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv, glm::vec2 ddx,
                    glm::vec2 ddy, float maxAniso) {
  return ewaWith(chain, s, uv, ddx, ddy, maxAniso, FilterChoice{});
}

glm::vec4 shaderFilter(const MipChain& chain, const SamplerDesc& s, TextureFilter f, glm::vec2 uv,
                       glm::vec2 ddx, glm::vec2 ddy, float maxAniso) {
  switch (f) {
    case TextureFilter::Nearest:
      return filterNearest(chain, s, uv);
    case TextureFilter::Bilinear:
      return filterBilinear(chain.levels.front(), s, uv);
    case TextureFilter::Trilinear:
    case TextureFilter::GroundTruth:
      return filterTrilinear(chain, s, uv, ddx, ddy);
    case TextureFilter::Anisotropic:
      return filterAnisotropic(chain, s, uv, ddx, ddy, maxAniso);
    case TextureFilter::Ewa:
      return filterEwa(chain, s, uv, ddx, ddy, maxAniso);
    case TextureFilter::AnisotropicLod:
      return filterAnisotropicLod(chain, s, uv, ddx, ddy, maxAniso);
  }
  return glm::vec4(0.0f);
}

glm::vec4 shaderFilter(const MipChain& chain, const SamplerDesc& s, TextureFilter f, glm::vec2 uv,
                       glm::vec2 ddx, glm::vec2 ddy, float maxAniso, const FilterChoice& choice) {
  if (f == TextureFilter::Anisotropic)
    return anisotropicWith(chain, s, uv, ddx, ddy, maxAniso, choice);
  if (f == TextureFilter::Ewa) return ewaWith(chain, s, uv, ddx, ddy, maxAniso, choice);
  if (f == TextureFilter::AnisotropicLod)
    return anisotropicLodWith(chain, s, uv, ddx, ddy, maxAniso, choice);
  return shaderFilter(chain, s, f, uv, ddx, ddy, maxAniso);
}

std::vector<FilterChoice> nearbyChoices(const MipChain& chain, const SamplerDesc& s,
                                        TextureFilter f, glm::vec2 ddx, glm::vec2 ddy,
                                        float maxAniso, float tolerance) {
  std::vector<FilterChoice> out{FilterChoice{}};
  const bool nProbe = f == TextureFilter::Anisotropic || f == TextureFilter::AnisotropicLod;
  if (!nProbe && f != TextureFilter::Ewa) return out;
  const MipLevel& l0 = chain.levels.front();
  const Footprint fp = footprint(ddx, ddy, l0.width, l0.height);
  const float eta = anisotropyRatio(fp, maxAniso);
  std::vector<int> majors{-1}, probes{0}, levels{-1};
  // rho_x >= rho_y decides the major axis.
  if (std::abs(fp.rhoX - fp.rhoY) <= tolerance * std::max(fp.rhoX, fp.rhoY)) majors = {0, 1};
  if (nProbe) {
    // ceil(eta): near an integer k, k or k + 1 probes.
    const float k = std::round(eta);
    if (k >= 1.0f && std::abs(eta - k) <= tolerance * eta)
      probes = {static_cast<int>(k), static_cast<int>(k) + 1};
  } else {
    // lambda rounded to a level: near x.5, either neighbour.
    const float lambda = biasAndClamp(s, std::log2(std::max(fp.rhoX, fp.rhoY) / eta));
    const float r = std::floor(lambda) + 0.5f;
    if (lambda > 0.0f && std::abs(lambda - r) <= tolerance * std::max(1.0f, std::abs(lambda)))
      levels = {static_cast<int>(std::floor(lambda)), static_cast<int>(std::floor(lambda)) + 1};
  }
  for (int m : majors)
    for (int p : probes)
      for (int l : levels)
        if (m >= 0 || p > 0 || l >= 0) out.push_back({m, p, l});
  return out;
}

glm::vec4 debugPalette(int level) {
  static const glm::vec4 kColors[8] = {{0.9f, 0.1f, 0.1f, 1.0f}, {0.95f, 0.55f, 0.05f, 1.0f},
                                       {0.9f, 0.9f, 0.1f, 1.0f}, {0.1f, 0.8f, 0.1f, 1.0f},
                                       {0.1f, 0.8f, 0.8f, 1.0f}, {0.1f, 0.2f, 0.95f, 1.0f},
                                       {0.6f, 0.1f, 0.9f, 1.0f}, {0.95f, 0.95f, 0.95f, 1.0f}};
  return kColors[std::clamp(level, 0, 7)];
}

glm::vec4 heat(float t) {
  if (!(t >= 0.0f)) t = 0.0f;  // NaN too
  t = std::min(t, 1.0f) * 4.0f;
  static const glm::vec3 kStops[5] = {{0, 0, 1}, {0, 1, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
  const int i = std::min(static_cast<int>(t), 3);
  const float f = t - static_cast<float>(i);
  return glm::vec4(kStops[i] + f * (kStops[i + 1] - kStops[i]), 1.0f);
}

glm::vec4 debugColor(TextureDebug d, const SamplerDesc& s, glm::vec2 ddx, glm::vec2 ddy, int w,
                     int h) {
  const Footprint f = footprint(ddx, ddy, w, h);
  const float mx = std::max(f.rhoX, f.rhoY), mn = std::min(f.rhoX, f.rhoY);
  switch (d) {
    case TextureDebug::None:
      return glm::vec4(1.0f);
    case TextureDebug::MipLevel: {
      const float lambda = biasAndClamp(s, std::log2(mx));
      return debugPalette(lambda <= 0.5f ? 0 : static_cast<int>(std::ceil(lambda + 0.5f)) - 1);
    }
    case TextureDebug::Anisotropy:
      return heat(mn > 0.0f ? std::log2(mx / mn) / 4.0f : 1.0f);
    case TextureDebug::TexelDensity:
      return heat((std::log2(mx) + 4.0f) / 8.0f);
  }
  return glm::vec4(1.0f);
}

}  // namespace moire::ref

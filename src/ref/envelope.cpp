#include "ref/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "ref/sampler.hpp"

namespace moire::ref {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The 3 x 3 points of the coordinate-error box of one level, in normalized coordinates: the
// texel coordinate u = s * width may be off by e = 2^-subTexelPrecisionBits texel.
void coordinateBox(glm::vec2 uv, const MipLevel& level, const EnvelopeLimits& lim,
                   glm::vec2 out[9]) {
  const float e = std::ldexp(1.0f, -lim.subTexelPrecisionBits);
  const float ex = e / static_cast<float>(level.width), ey = e / static_cast<float>(level.height);
  int n = 0;
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i)
      out[n++] = uv + glm::vec2(static_cast<float>(i) * ex, static_cast<float>(j) * ey);
}

void levelPoints(const MipLevel& level, const SamplerDesc& desc, Filter filter, glm::vec2 uv,
                 const EnvelopeLimits& lim, glm::vec4 out[9]) {
  glm::vec2 box[9];
  coordinateBox(uv, level, lim, box);
  for (int i = 0; i < 9; ++i) out[i] = sampleLevel(level, desc, filter, box[i]);
}

// The interpolation error's offsets (shared by every level of one lookup): a grid over
// [-e, e] with at most `step` level-0 texels between points (half a texel lets NEAREST reach
// every texel the box touches), at most 2 maxHalf + 1 per axis; a single point when e is below
// 1/64 texel (the sub-texel box covers it).
std::vector<glm::vec2> offsetGrid(glm::vec2 e, const MipLevel& base, float step, int maxHalf) {
  const glm::vec2 texels = e * glm::vec2(base.width, base.height);
  auto count = [&](float t) {
    if (!(t > 1.0f / 64)) return 1;
    return 2 * std::min(maxHalf, static_cast<int>(std::ceil(t / step))) + 1;
  };
  const int nx = count(texels.x), ny = count(texels.y);
  std::vector<glm::vec2> out;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const float fx = nx == 1 ? 0.0f : -1.0f + 2.0f * static_cast<float>(i) / (nx - 1);
      const float fy = ny == 1 ? 0.0f : -1.0f + 2.0f * static_cast<float>(j) / (ny - 1);
      out.emplace_back(fx * e.x, fy * e.y);
    }
  return out;
}

// The allowed values at one (interpolated) coordinate, for lambda_base in `range`.
void allowedAt(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv, glm::vec2 range,
               const EnvelopeLimits& lim, std::vector<TexSegment>& out) {
  const MipLevel& base = chain.levels.front();
  // finalLod (bias, then clamp to [minLod, maxLod]) is monotonic: the interval maps to one.
  const float lMin = finalLod(desc, range.x), lMax = finalLod(desc, range.y);
  glm::vec4 p[9], q[9];
  if (lMin <= 0.0f) {  // spec "Texel Filtering": lambda <= 0 magnifies, level 0, magFilter
    levelPoints(base, desc, desc.magFilter, uv, lim, p);
    for (const glm::vec4& v : p) out.push_back({v, v});
  }
  if (!(lMax > 0.0f)) return;
  const int qMax = chain.levelCount() - 1;
  const float dA = std::clamp(std::max(lMin, 0.0f), 0.0f, static_cast<float>(qMax));
  const float dB = std::clamp(lMax, 0.0f, static_cast<float>(qMax));
  if (desc.mipmapMode == MipmapMode::Nearest) {
    // Spec "Image Level(s) Selection": d = ceil(d' + 1/2) - 1 rounds x.5 down; floor(d' + 1/2)
    // rounds it up. Either is allowed at the ends of the interval.
    const int first = std::clamp(static_cast<int>(std::ceil(dA + 0.5f)) - 1, 0, qMax);
    const int last = std::clamp(static_cast<int>(std::floor(dB + 0.5f)), 0, qMax);
    for (int l = first; l <= last; ++l) {
      levelPoints(chain.levels[static_cast<size_t>(l)], desc, desc.minFilter, uv, lim, p);
      for (const glm::vec4& v : p) out.push_back({v, v});
    }
    return;
  }
  // LINEAR: d_hi = floor(d'), d_lo = min(d_hi + 1, q), tau = (1 - delta) tau_hi + delta tau_lo;
  // over d' in [dA, dB] within one pair the value runs along a segment. Each level's
  // coordinate error is independent, so every pair of box points is a segment.
  for (int hiL = static_cast<int>(std::floor(dA)); hiL <= static_cast<int>(std::floor(dB)); ++hiL) {
    const int loL = std::min(hiL + 1, qMax);
    const float a = std::max(dA, static_cast<float>(hiL)) - static_cast<float>(hiL);
    const float b = std::min(dB, static_cast<float>(hiL + 1)) - static_cast<float>(hiL);
    levelPoints(chain.levels[static_cast<size_t>(hiL)], desc, desc.minFilter, uv, lim, p);
    if (loL == hiL) {
      for (const glm::vec4& v : p) out.push_back({v, v});
      continue;
    }
    levelPoints(chain.levels[static_cast<size_t>(loL)], desc, desc.minFilter, uv, lim, q);
    for (const glm::vec4& th : p)
      for (const glm::vec4& tl : q) out.push_back({th + a * (tl - th), th + b * (tl - th)});
  }
}

// The range of one level's lookups over the box uv +- (reach + the level's sub-texel error).
TexSegment levelRange(const MipLevel& level, const SamplerDesc& desc, Filter filter, glm::vec2 uv,
                      glm::vec2 reach, const EnvelopeLimits& lim) {
  const float e = std::ldexp(1.0f, -lim.subTexelPrecisionBits);
  const glm::vec2 box =
      reach + glm::vec2(e / static_cast<float>(level.width), e / static_cast<float>(level.height));
  if (filter == Filter::Nearest) return texelRange(level, desc, uv, box, false);
  return bilinearRange([&](glm::vec2 c) { return sampleLevel(level, desc, Filter::Linear, c); },
                       level, desc, uv, box);
}

// allowedAt when the interpolation error spans more than a sliver of a texel: per-channel
// ranges instead of points and segments (looser: the channels and the mip blend are bounded
// independently, which is exact for grey textures).
void allowedRanges(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv, glm::vec2 reach,
                   glm::vec2 range, const EnvelopeLimits& lim, std::vector<TexSegment>& out) {
  const float lMin = finalLod(desc, range.x), lMax = finalLod(desc, range.y);
  if (lMin <= 0.0f)
    out.push_back(levelRange(chain.levels.front(), desc, desc.magFilter, uv, reach, lim));
  if (!(lMax > 0.0f)) return;
  const int qMax = chain.levelCount() - 1;
  const float dA = std::clamp(std::max(lMin, 0.0f), 0.0f, static_cast<float>(qMax));
  const float dB = std::clamp(lMax, 0.0f, static_cast<float>(qMax));
  auto level = [&](int l) {
    return levelRange(chain.levels[static_cast<size_t>(l)], desc, desc.minFilter, uv, reach, lim);
  };
  if (desc.mipmapMode == MipmapMode::Nearest) {
    const int first = std::clamp(static_cast<int>(std::ceil(dA + 0.5f)) - 1, 0, qMax);
    const int last = std::clamp(static_cast<int>(std::floor(dB + 0.5f)), 0, qMax);
    for (int l = first; l <= last; ++l) out.push_back(level(l));
    return;
  }
  for (int hiL = static_cast<int>(std::floor(dA)); hiL <= static_cast<int>(std::floor(dB)); ++hiL) {
    const int loL = std::min(hiL + 1, qMax);
    const float a = std::max(dA, static_cast<float>(hiL)) - static_cast<float>(hiL);
    const float b = std::min(dB, static_cast<float>(hiL + 1)) - static_cast<float>(hiL);
    const TexSegment h = level(hiL);
    if (loL == hiL) {
      out.push_back(h);
      continue;
    }
    const TexSegment l = level(loL);
    // (1 - delta) tau_hi + delta tau_lo is increasing in both per channel: its range over the
    // two boxes and delta in [a, b] is spanned by the ends at delta = a and b.
    const glm::vec4 loA = h.a + a * (l.a - h.a), loB = h.a + b * (l.a - h.a);
    const glm::vec4 hiA = h.b + a * (l.b - h.b), hiB = h.b + b * (l.b - h.b);
    out.push_back({glm::min(loA, loB), glm::max(hiA, hiB), true});
  }
}

}  // namespace

EnvelopeLimits EnvelopeLimits::of(const DeviceCaps& caps, float threshold) {
  EnvelopeLimits l;
  l.subTexelPrecisionBits = caps.subTexelPrecisionBits;
  l.mipmapPrecisionBits = caps.mipmapPrecisionBits;
  l.subPixelPrecisionBits = caps.subPixelPrecisionBits;
  l.threshold = threshold;
  return l;
}

glm::vec2 lodRange(const glm::vec2 quadUv[4], int width, int height, const EnvelopeLimits& lim) {
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  // Coarse derivatives from either row (ddx) and either column (ddy) of the quad.
  const glm::vec2 dxs[2] = {quadUv[1] - quadUv[0], quadUv[3] - quadUv[2]};
  const glm::vec2 dys[2] = {quadUv[2] - quadUv[0], quadUv[3] - quadUv[1]};
  float lo = kInf, hi = -kInf;
  for (const glm::vec2 dx : dxs)
    for (const glm::vec2 dy : dys) {
      const float mux = std::abs(dx.x * w), mvx = std::abs(dx.y * h);
      const float muy = std::abs(dy.x * w), mvy = std::abs(dy.y * h);
      if (std::isnan(mux + mvx + muy + mvy)) return {kInf, kInf};
      // Spec "Scale Factor Operation": max(|m_ux|, |m_vx|) <= f_x <= sqrt(2) (|m_ux| + |m_vx|).
      const float fMin = std::max(std::max(mux, mvx), std::max(muy, mvy));
      const float fMax = std::sqrt(2.0f) * std::max(mux + mvx, muy + mvy);
      lo = std::min(lo, std::log2(fMin));
      hi = std::max(hi, std::log2(fMax));
    }
  const float err = std::ldexp(1.0f, -lim.mipmapPrecisionBits);
  return {lo - err, hi + err};
}

void allowedLookups(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv,
                    const glm::vec2 quadUv[4], const EnvelopeLimits& lim,
                    std::vector<TexSegment>& out) {
  const MipLevel& base = chain.levels.front();
  const glm::vec2 range = lodRange(quadUv, base.width, base.height, lim);
  const glm::vec2 reach = interpolationReach(quadUv, lim);
  // Below 1/64 texel of level 0 the sub-texel box already covers the interpolation error.
  if (reach.x * static_cast<float>(base.width) > 1.0f / 64 ||
      reach.y * static_cast<float>(base.height) > 1.0f / 64)
    allowedRanges(chain, desc, uv, reach, range, lim, out);
  else
    allowedAt(chain, desc, uv, range, lim, out);
}

std::vector<glm::vec2> interpolationOffsets(const glm::vec2 quadUv[4], const MipLevel& base,
                                            const EnvelopeLimits& lim, float step, int maxHalf) {
  return offsetGrid(interpolationReach(quadUv, lim), base, step, maxHalf);
}

glm::vec2 interpolationReach(const glm::vec2 quadUv[4], const EnvelopeLimits& lim) {
  // The largest |duv/dx| + |duv/dy| of the quad's derivative choices, scaled to the
  // interpolation precision.
  glm::vec2 reach(0.0f);
  for (const glm::vec2 dx : {quadUv[1] - quadUv[0], quadUv[3] - quadUv[2]})
    for (const glm::vec2 dy : {quadUv[2] - quadUv[0], quadUv[3] - quadUv[1]})
      reach = glm::max(reach, glm::abs(dx) + glm::abs(dy));
  reach *= std::ldexp(1.0f, -lim.subPixelPrecisionBits);
  if (!std::isfinite(reach.x + reach.y)) reach = glm::vec2(0.0f);
  return reach;
}

TexSegment texelRange(const MipLevel& level, const SamplerDesc& desc, glm::vec2 uv, glm::vec2 e,
                      bool linear) {
  const float w = static_cast<float>(level.width), h = static_cast<float>(level.height);
  // Texel coordinates of the box (spec "Texel Coordinate Systems"); LINEAR reads
  // floor(u - 1/2) .. floor(u - 1/2) + 1, NEAREST floor(u).
  const float sh = linear ? 0.5f : 0.0f;
  const double i0 = std::floor((uv.x - e.x) * w - sh),
               i1 = std::floor((uv.x + e.x) * w - sh) + (linear ? 1 : 0);
  const double j0 = std::floor((uv.y - e.y) * h - sh),
               j1 = std::floor((uv.y + e.y) * h - sh) + (linear ? 1 : 0);
  // A span at least two sizes wide reaches every texel (and, clamped, both edges' beyond).
  auto span = [](double a, double b, int n) {
    return std::make_pair(static_cast<int>(std::max(a, -2.0 * n)),
                          static_cast<int>(std::min(b, a + 2.0 * n + 2.0)));
  };
  const auto [x0, x1] = span(i0, i1, level.width);
  const auto [y0, y1] = span(j0, j1, level.height);
  glm::vec4 lo(kInf), hi(-kInf);
  for (int j = y0; j <= y1; ++j)
    for (int i = x0; i <= x1; ++i) {
      const int wi = wrapTexel(desc.addressModeU, i, level.width);
      const int wj = wrapTexel(desc.addressModeV, j, level.height);
      const glm::vec4 t = (wi < 0 || wj < 0) ? borderColor(desc.borderColor) : level.at(wi, wj);
      lo = glm::min(lo, t);
      hi = glm::max(hi, t);
    }
  return {lo, hi, true};
}

bool segmentWithin(glm::vec4 g, glm::vec4 a, glm::vec4 b, float threshold) {
  // Some t in [0, 1] with |g_c - (a_c + t d_c)| <= threshold in every channel: intersect each
  // channel's interval of t.
  float t0 = 0.0f, t1 = 1.0f;
  for (int c = 0; c < 4; ++c) {
    const float d = b[c] - a[c], r = g[c] - a[c];
    if (std::abs(d) < 1e-12f) {
      if (!(std::abs(r) <= threshold)) return false;
      continue;
    }
    float lo = (r - threshold) / d, hi = (r + threshold) / d;
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (!(t0 <= t1)) return false;
  }
  return true;
}

TexSegment bilinearRange(const std::function<glm::vec4(glm::vec2)>& f, const MipLevel& level,
                         const SamplerDesc& desc, glm::vec2 uv, glm::vec2 e) {
  auto cuts = [](float c, float r, int n, std::vector<float>& out) {
    // The box's ends and every texel-centre line (i + 1/2) / n strictly inside, normalized.
    const float a = c - r, b = c + r, fn = static_cast<float>(n);
    const double first = std::ceil(static_cast<double>(a) * n - 0.5);
    const double last = std::floor(static_cast<double>(b) * n - 0.5);
    if (last - first > 64) return false;
    out.push_back(a);
    for (double i = first; i <= last; ++i) out.push_back((static_cast<float>(i) + 0.5f) / fn);
    out.push_back(b);
    return true;
  };
  std::vector<float> xs, ys;
  if (!cuts(uv.x, e.x, level.width, xs) || !cuts(uv.y, e.y, level.height, ys))
    return texelRange(level, desc, uv, e, true);
  glm::vec4 lo(kInf), hi(-kInf);
  for (const float y : ys)
    for (const float x : xs) {
      const glm::vec4 v = f(glm::vec2(x, y));
      lo = glm::min(lo, v);
      hi = glm::max(hi, v);
    }
  return {lo, hi, true};
}

bool rangeWithin(glm::vec4 g, glm::vec4 a, glm::vec4 b, float threshold) {
  for (int c = 0; c < 4; ++c)
    if (!(g[c] >= std::min(a[c], b[c]) - threshold && g[c] <= std::max(a[c], b[c]) + threshold))
      return false;
  return true;
}

ImageF EnvelopeReport::invalidMask() const {
  ImageF m = reference;
  for (float& v : m.pixels) v *= 0.25f;
  for (const glm::ivec2 p : invalidPixels) m.set(p.x, p.y, glm::vec4(1.0f));
  return m;
}

std::string EnvelopeReport::toText() const {
  std::ostringstream s;
  s << invalid << " invalid of " << pixels << " px (" << quickFailed
    << " beyond the quick threshold";
  if (notJudged) s << ", " << notJudged << " of the invalid without an envelope";
  if (silhouette) s << ", " << silhouette << " of the invalid on a silhouette";
  s << ")";
  for (size_t i = 0; i < std::min<size_t>(invalidPixels.size(), 5); ++i) {
    const glm::ivec2 p = invalidPixels[i];
    const glm::vec4 r = reference.at(p.x, p.y);
    s << (i ? ", " : "; first at ") << "(" << p.x << ", " << p.y << ")";
    if (i < invalidValues.size()) {
      const glm::vec4 g = invalidValues[i];
      s << " judged " << g.r << " " << g.g << " " << g.b << " " << g.a << " vs " << r.r << " "
        << r.g << " " << r.b << " " << r.a;
    }
  }
  return s.str();
}

}  // namespace moire::ref

#include "core/sample_patterns.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <glm/common.hpp>

#include "core/splitmix.hpp"

namespace moire {

namespace {

using Rng = SplitMix64;  // core/splitmix.hpp

float snap(float v) {
  constexpr float kOne = 1 << kSamplePositionBits;
  // Round to nearest, and keep it inside the pixel: 1.0 would belong to the next pixel.
  const float s = std::round(v * kOne) / kOne;
  return std::min(s, (kOne - 1.0f) / kOne);
}

int squareRoot(int n) {
  const int r = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  return r * r == n ? r : 0;
}

std::string name(SamplePattern p) {
  return samplePatternNames()[static_cast<size_t>(p)];
}

}  // namespace

const std::vector<std::string>& samplePatternNames() {
  static const std::vector<std::string> k{"standard", "ordered_grid", "rgss",    "n_rooks",
                                          "queens8",  "jittered",     "poisson", "custom"};
  return k;
}

const std::vector<glm::vec2>& standardPattern(int samples) {
  // Vulkan 1.3, Rasterization > Multisampling, "Standard sample locations".
  static const std::vector<glm::vec2> k1{{0.5f, 0.5f}};
  static const std::vector<glm::vec2> k2{{0.75f, 0.75f}, {0.25f, 0.25f}};
  static const std::vector<glm::vec2> k4{
      {0.375f, 0.125f}, {0.875f, 0.375f}, {0.125f, 0.625f}, {0.625f, 0.875f}};
  static const std::vector<glm::vec2> k8{{0.5625f, 0.3125f}, {0.4375f, 0.6875f}, {0.8125f, 0.5625f},
                                         {0.3125f, 0.1875f}, {0.1875f, 0.8125f}, {0.0625f, 0.4375f},
                                         {0.6875f, 0.9375f}, {0.9375f, 0.0625f}};
  static const std::vector<glm::vec2> k16{
      {0.5625f, 0.5625f}, {0.4375f, 0.3125f}, {0.3125f, 0.625f},  {0.75f, 0.4375f},
      {0.1875f, 0.375f},  {0.625f, 0.8125f},  {0.8125f, 0.6875f}, {0.6875f, 0.1875f},
      {0.375f, 0.875f},   {0.5f, 0.0625f},    {0.25f, 0.125f},    {0.125f, 0.75f},
      {0.0f, 0.5f},       {0.9375f, 0.25f},   {0.875f, 0.9375f},  {0.0625f, 0.0f}};
  switch (samples) {
    case 1:
      return k1;
    case 2:
      return k2;
    case 4:
      return k4;
    case 8:
      return k8;
    case 16:
      return k16;
  }
  throw std::invalid_argument("the standard pattern has 1, 2, 4, 8 or 16 samples, not " +
                              std::to_string(samples));
}

std::vector<glm::vec2> samplePattern(SamplePattern p, int samples, uint32_t seed,
                                     const std::vector<glm::vec2>& custom) {
  if (samples < 1) throw std::invalid_argument("a pattern needs at least 1 sample");
  const int n = samples;
  std::vector<glm::vec2> out;
  Rng rng{0x6D6F697265ull ^ (uint64_t{seed} << 20)};
  switch (p) {
    case SamplePattern::Standard:
      out = standardPattern(n);
      break;
    case SamplePattern::OrderedGrid:
    case SamplePattern::Rgss: {
      const int g = squareRoot(n);
      if (!g)
        throw std::invalid_argument(name(p) + " needs a square sample count (1, 4, 16, 64), not " +
                                    std::to_string(n));
      for (int j = 0; j < g; ++j)
        for (int i = 0; i < g; ++i) {
          if (p == SamplePattern::OrderedGrid) {
            out.emplace_back((static_cast<float>(i) + 0.5f) / static_cast<float>(g),
                             (static_cast<float>(j) + 0.5f) / static_cast<float>(g));
          } else {
            // The g x g grid rotated by atan(1/g) (Akeley's RGSS for g = 2): each of the n
            // columns and n rows of the fine n x n grid holds exactly one sample.
            out.emplace_back(static_cast<float>(j * g + i) / static_cast<float>(n) + 0.5f / n,
                             static_cast<float>(i * g + (g - 1 - j)) / static_cast<float>(n) +
                                 0.5f / static_cast<float>(n));
          }
        }
      break;
    }
    case SamplePattern::NRooks: {
      // One sample per row and per column of an n x n grid (Shirley 1991), jittered inside its
      // cell; the columns are a seeded Fisher-Yates permutation.
      std::vector<int> perm(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) perm[static_cast<size_t>(i)] = i;
      for (int i = n - 1; i > 0; --i)
        std::swap(perm[static_cast<size_t>(i)],
                  perm[static_cast<size_t>(rng.next() % static_cast<uint64_t>(i + 1))]);
      for (int i = 0; i < n; ++i)
        out.emplace_back((static_cast<float>(perm[static_cast<size_t>(i)]) + rng.uniform()) / n,
                         (static_cast<float>(i) + rng.uniform()) / static_cast<float>(n));
      break;
    }
    case SamplePattern::Queens8: {
      if (n != 8) throw std::invalid_argument("queens8 has 8 samples, not " + std::to_string(n));
      // A solution of the eight queens puzzle: no two samples share a row, column or diagonal.
      constexpr int kCol[8] = {0, 4, 7, 5, 2, 6, 1, 3};
      for (int r = 0; r < 8; ++r)
        out.emplace_back((static_cast<float>(kCol[r]) + 0.5f) / 8.0f,
                         (static_cast<float>(r) + 0.5f) / 8.0f);
      break;
    }
    case SamplePattern::Jittered: {
      // Stratified: a gx x gy grid of cells (gx * gy = n, as square as n allows), one uniform
      // sample in each.
      int gx = 1;
      for (int d = 1; d * d <= n; ++d)
        if (n % d == 0) gx = d;
      const int gy = n / gx;
      for (int j = 0; j < gy; ++j)
        for (int i = 0; i < gx; ++i)
          out.emplace_back((static_cast<float>(i) + rng.uniform()) / static_cast<float>(gx),
                           (static_cast<float>(j) + rng.uniform()) / static_cast<float>(gy));
      break;
    }
    case SamplePattern::Poisson: {
      // Mitchell's best-candidate approximation of a Poisson-disk pattern (Mitchell 1991): each
      // new sample is the one of 16 * k uniform candidates farthest from those already placed,
      // distances measured on the torus so that neighbouring pixels' patterns tile.
      auto torus = [](glm::vec2 a, glm::vec2 b) {
        glm::vec2 d = glm::abs(a - b);
        d = glm::min(d, glm::vec2(1.0f) - d);
        return d.x * d.x + d.y * d.y;
      };
      for (int k = 0; k < n; ++k) {
        glm::vec2 best(rng.uniform(), rng.uniform());
        float bestD = -1.0f;
        for (int c = 0; k > 0 && c < 16 * k; ++c) {
          const glm::vec2 cand(rng.uniform(), rng.uniform());
          float d = 1e9f;
          for (const glm::vec2& q : out) d = std::min(d, torus(cand, q));
          if (d > bestD) bestD = d, best = cand;
        }
        out.push_back(best);
      }
      break;
    }
    case SamplePattern::Custom: {
      if (static_cast<int>(custom.size()) != n)
        throw std::invalid_argument("custom has " + std::to_string(custom.size()) +
                                    " positions for " + std::to_string(n) + " samples");
      for (const glm::vec2& q : custom)
        if (!(q.x >= 0.0f && q.x < 1.0f && q.y >= 0.0f && q.y < 1.0f))
          throw std::invalid_argument("custom positions must lie in [0, 1)");
      out = custom;
      break;
    }
  }
  for (glm::vec2& q : out) q = {snap(q.x), snap(q.y)};
  return out;
}

std::vector<glm::vec2> samplePattern(const AaSettings& aa) {
  return samplePattern(aa.pattern, aa.rasterSamples(), aa.seed, aa.positions);
}

int distinctRows(const std::vector<glm::vec2>& pos) {
  std::set<float> ys;
  for (const glm::vec2& q : pos) ys.insert(q.y);
  return static_cast<int>(ys.size());
}

}  // namespace moire

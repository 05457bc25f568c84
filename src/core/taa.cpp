#include "core/taa.hpp"

#include <cmath>

#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "core/sample_patterns.hpp"

namespace moire {

float radicalInverse(int base, int i) {
  // Digits of i in `base` mirrored about the radix point (Halton 1964; PBRT 3, 7.4.1).
  double inv = 1.0 / base, f = inv, r = 0.0;
  for (int n = i; n > 0; n /= base, f *= inv) r += f * (n % base);
  return static_cast<float>(r);
}

std::vector<glm::vec2> taaSequence(const TaaSettings& s) {
  if (s.sequence == TaaSequence::Pattern) return samplePattern(s.pattern, s.length, s.seed);
  // Point 0 of the sequence is (0, 0), a pixel corner: start at 1 as is usual for TAA.
  std::vector<glm::vec2> out;
  const float one = static_cast<float>(1 << kSamplePositionBits);
  for (int i = 1; i <= s.length; ++i) {
    glm::vec2 p(radicalInverse(2, i), radicalInverse(3, i));
    p = glm::floor(p * one + 0.5f) / one;
    out.push_back(glm::min(p, glm::vec2((one - 1.0f) / one)));
  }
  return out;
}

glm::vec2 taaJitter(const TaaSettings& s, int frameIndex) {
  const std::vector<glm::vec2> seq = taaSequence(s);
  const int n = static_cast<int>(seq.size());
  return seq[static_cast<size_t>(((frameIndex % n) + n) % n)] - glm::vec2(0.5f);
}

RenderSettings taaFrameSettings(const RenderSettings& s) {
  RenderSettings f = s;
  f.post = PostSettings{};
  f.jitter = taaJitter(s.post.taa, s.frameIndex);
  return f;
}

TaaParams TaaTracker::begin(const ViewSetup& view, const RenderSettings& s) const {
  TaaParams p;
  p.width = s.width;
  p.height = s.height;
  p.settings = s.post.taa;
  p.historyValid = valid_ && s.frameIndex > 0 && width_ == s.width && height_ == s.height;
  const glm::mat4 viewProj = view.proj * view.view;
  // In double: in float, M * inverse(M) is off the identity by 3e-5 in places, which would give
  // a static camera a motion of a fraction of a pixel and blur its history; an unchanged camera
  // reprojects by the identity exactly.
  const glm::mat4 prev = p.historyValid ? prevViewProj_ : viewProj;
  p.cameraMoved = prev != viewProj;
  p.reproject = prev == viewProj ? glm::mat4(1.0f)
                                 : glm::mat4(glm::dmat4(prev) * glm::inverse(glm::dmat4(viewProj)));
  p.prevInvProj = p.historyValid ? prevInvProj_ : glm::inverse(view.proj);
  return p;
}

void TaaTracker::end(const ViewSetup& view, const RenderSettings& s) {
  valid_ = true;
  width_ = s.width;
  height_ = s.height;
  prevViewProj_ = view.proj * view.view;
  prevInvProj_ = glm::inverse(view.proj);
}

}  // namespace moire

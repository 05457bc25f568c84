#include "ref/relief_mapping.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "ref/sampler.hpp"

namespace moire::ref {

namespace {

// The tangent-space z of the view direction is clamped here: at exactly grazing rays the uv
// shift per unit depth, xy / z, has no bound (docs/techniques/relief-mapping.md "Limits").
constexpr float kMinCos = 1e-3f;

struct Field {
  const MipChain& chain;
  const SamplerDesc& sampler;
  // Depth below the surface, 0 at the top: 1 - height (Policarpo et al. 2005 march depth maps).
  float depth(glm::vec2 uv) const { return 1.0f - sampleAtLod(chain, sampler, uv, 0.0f).r; }
  float height(glm::vec2 uv) const { return sampleAtLod(chain, sampler, uv, 0.0f).r; }
};

// The ray's depth t in [0, 1] where it meets the height field: uv(t) = uv0 + delta t. Linear
// search for the first step at or below the surface, then bisection of the last interval
// (relief) or the interval's line intersection (pom: t - depth(t) is linear between the steps).
float march(const Field& f, const ReliefMapping& r, glm::vec2 uv0, glm::vec2 delta) {
  float tPrev = 0.0f, dPrev = f.depth(uv0);
  if (dPrev <= 0.0f) return 0.0f;
  float t = 0.0f, d = dPrev;
  for (int i = 1; i <= r.linearSteps; ++i) {
    t = static_cast<float>(i) / static_cast<float>(r.linearSteps);
    d = f.depth(uv0 + delta * t);
    if (t >= d) break;
    tPrev = t;
    dPrev = d;
  }
  if (r.method == ReliefMethod::Pom) {
    const float fPrev = tPrev - dPrev, fCur = t - d;  // fPrev < 0 <= fCur
    return tPrev + (t - tPrev) * (-fPrev) / std::max(fCur - fPrev, 1e-6f);
  }
  float lo = tPrev, hi = t;
  for (int j = 0; j < r.binarySteps; ++j) {
    const float mid = 0.5f * (lo + hi);
    if (mid >= f.depth(uv0 + delta * mid))
      hi = mid;
    else
      lo = mid;
  }
  return hi;
}

// Self-shadowing (Policarpo et al. 2005, section 3.3): from the hit at depth t toward the light,
// up to the surface, in linear steps; blocked where the field lies above the ray by more than one
// linear step (the hit's own error is below that). lshift: uv shift per unit of depth climbed.
float shadowAt(const Field& f, const ReliefMapping& r, glm::vec2 uvHit, float t, glm::vec2 lshift) {
  const float bias = 1.0f / static_cast<float>(r.linearSteps);
  for (int i = 1; i < r.linearSteps; ++i) {
    const float u = t * (1.0f - static_cast<float>(i) / static_cast<float>(r.linearSteps));
    if (f.depth(uvHit + lshift * (t - u)) < u - bias) return 0.0f;
  }
  return 1.0f;
}

}  // namespace

ReliefHit marchRelief(const ReliefMapping& r, const MipChain& height, const SamplerDesc& sampler,
                      float worldPerUv, const ReliefInputs& in) {
  const Field f{height, sampler};
  // The frame: N, T orthogonalized against it (Gram-Schmidt); glTF's bitangent w cross(N, T)
  // (2.0 3.7.2.1 TANGENT) points up the image, toward -v (core/tangents.hpp), so the direction
  // of increasing v is b = -w cross(N, T).
  const glm::vec3 n = glm::normalize(in.normal);
  const glm::vec3 t = glm::normalize(in.tangent - n * glm::dot(n, in.tangent));
  const glm::vec3 b = glm::cross(n, t) * (in.sign < 0.0f ? 1.0f : -1.0f);
  const glm::vec3 v(glm::dot(in.toEye, t), glm::dot(in.toEye, b), glm::dot(in.toEye, n));
  const float vz = std::max(v.z, kMinCos);
  // Into the surface the ray moves against v: -v.xy / v.z texture units per unit of depth, times
  // the depth scale.
  const glm::vec2 delta = -glm::vec2(v.x, v.y) / vz * r.scale;
  const float th = march(f, r, in.uv, delta);
  ReliefHit h;
  h.uv = in.uv + delta * th;
  h.outside = h.uv.x < 0.0f || h.uv.x > 1.0f || h.uv.y < 0.0f || h.uv.y > 1.0f;
  // The depth th * scale texture units below the surface lies th * scale * worldPerUv / v.z
  // along the view ray.
  h.position = in.position - in.toEye * (th * r.scale * worldPerUv / vz);
  // The normal of the surface z = scale * height(u, v): (-scale dh/du, -scale dh/dv, 1), the
  // derivatives by central differences one texel apart.
  const MipLevel& l0 = height.levels.front();
  const glm::vec2 e(1.0f / static_cast<float>(l0.width), 1.0f / static_cast<float>(l0.height));
  const float dhdu =
      (f.height(h.uv + glm::vec2(e.x, 0.0f)) - f.height(h.uv - glm::vec2(e.x, 0.0f))) /
      (2.0f * e.x);
  const float dhdv =
      (f.height(h.uv + glm::vec2(0.0f, e.y)) - f.height(h.uv - glm::vec2(0.0f, e.y))) /
      (2.0f * e.y);
  h.normal = glm::normalize(t * (-r.scale * dhdu) + b * (-r.scale * dhdv) + n);
  if (r.shadow) {
    const glm::vec3 l(glm::dot(in.toLight, t), glm::dot(in.toLight, b), glm::dot(in.toLight, n));
    h.shadow = l.z <= 0.0f ? 0.0f
                           : shadowAt(f, r, h.uv, th,
                                      glm::vec2(l.x, l.y) / std::max(l.z, kMinCos) * r.scale);
  }
  return h;
}

}  // namespace moire::ref

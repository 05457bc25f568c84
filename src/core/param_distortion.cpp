#include "core/param_distortion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace moire::param {

MeshDistortion measure(const std::vector<glm::dvec3>& positions, const std::vector<glm::dvec2>& uvs,
                       const std::vector<uint32_t>& indices) {
  MeshDistortion m;
  const std::size_t n = indices.size() / 3;
  m.triangles.resize(n);
  // Per-triangle singular values before normalisation (surface units per texture unit).
  std::vector<double> big(n, 0.0), small(n, 0.0);
  double sum3d = 0.0, sumUvSigned = 0.0, sumUvAbs = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    TriangleDistortion& d = m.triangles[t];
    const uint32_t i0 = indices[3 * t], i1 = indices[3 * t + 1], i2 = indices[3 * t + 2];
    const glm::dvec3 q1 = positions[i0], q2 = positions[i1], q3 = positions[i2];
    const glm::dvec2 p1 = uvs[i0], p2 = uvs[i1], p3 = uvs[i2];
    d.area3d = 0.5 * glm::length(glm::cross(q2 - q1, q3 - q1));
    // Signed texture area, Sander 2001 section 3: A = ((s2-s1)(t3-t1) - (s3-s1)(t2-t1)) / 2.
    d.areaUv = 0.5 * ((p2.x - p1.x) * (p3.y - p1.y) - (p3.x - p1.x) * (p2.y - p1.y));
    // Degenerate: an area below 1e-6 of the longest edge squared, in 3D or in texture space.
    // glTF stores float32 (relative error 2^-24 per coordinate), so a thinner sliver's shape is
    // rounding noise (e.g. the collapsed pole triangles of a latitude-longitude sphere), and a
    // Jacobian computed from it would be meaningless.
    const double edge3d = std::max(
        {glm::dot(q2 - q1, q2 - q1), glm::dot(q3 - q2, q3 - q2), glm::dot(q1 - q3, q1 - q3)});
    const double edgeUv = std::max(
        {glm::dot(p2 - p1, p2 - p1), glm::dot(p3 - p2, p3 - p2), glm::dot(p1 - p3, p1 - p3)});
    if (d.area3d <= 1e-6 * edge3d || std::abs(d.areaUv) <= 1e-6 * edgeUv || edgeUv == 0.0) {
      d.degenerate = true;
      continue;
    }
    sum3d += d.area3d;
    sumUvSigned += d.areaUv;
    sumUvAbs += std::abs(d.areaUv);
    // Partial derivatives of the affine map (s,t) -> q, Sander 2001 section 3:
    //   S_s = (q1 (t2-t3) + q2 (t3-t1) + q3 (t1-t2)) / 2A
    //   S_t = (q1 (s3-s2) + q2 (s1-s3) + q3 (s2-s1)) / 2A
    const double twoA = 2.0 * d.areaUv;
    const glm::dvec3 ss = (q1 * (p2.y - p3.y) + q2 * (p3.y - p1.y) + q3 * (p1.y - p2.y)) / twoA;
    const glm::dvec3 st = (q1 * (p3.x - p2.x) + q2 * (p1.x - p3.x) + q3 * (p2.x - p1.x)) / twoA;
    const double a = glm::dot(ss, ss), b = glm::dot(ss, st), c = glm::dot(st, st);
    // Eigenvalues of the metric tensor [a b; b c] are Gamma^2 and gamma^2.
    const double root = std::sqrt((a - c) * (a - c) + 4.0 * b * b);
    big[t] = std::sqrt(0.5 * ((a + c) + root));
    small[t] = std::sqrt(std::max(0.0, 0.5 * ((a + c) - root)));
  }
  // Sander's normalisation: scale texture space by k with k^2 sum|A_uv| = sum A_3d; the Jacobian
  // (surface per texture unit) then scales by 1/k.
  const double k = (sumUvAbs > 0.0 && sum3d > 0.0) ? std::sqrt(sum3d / sumUvAbs) : 1.0;
  const double orientation = sumUvSigned >= 0.0 ? 1.0 : -1.0;

  double weight = 0.0, angleSum = 0.0, l2Sum = 0.0, logSqSum = 0.0;
  bool any = false;
  for (std::size_t t = 0; t < n; ++t) {
    TriangleDistortion& d = m.triangles[t];
    if (d.degenerate) {
      ++m.degenerate;
      continue;
    }
    d.flipped = d.areaUv * orientation < 0.0;
    if (d.flipped) ++m.flipped;
    const double gBig = big[t] / k, gSmall = small[t] / k;
    d.angle = gSmall > 0.0 ? gBig / gSmall : std::numeric_limits<double>::infinity();
    d.area = (std::abs(d.areaUv) / sumUvAbs) / (d.area3d / sum3d);
    d.stretchL2 = std::sqrt(0.5 * (gBig * gBig + gSmall * gSmall));
    d.stretchLinf = gBig;
    const double w = d.area3d;
    weight += w;
    angleSum += w * d.angle;
    // Sander 2001 eq. (L2 norm over the mesh): sqrt(sum L2(T)^2 A'(T) / sum A'(T)), A' = surface.
    l2Sum += w * d.stretchL2 * d.stretchL2;
    const double lg = std::log2(d.area);
    logSqSum += w * lg * lg;
    if (!any) {
      m.angleMax = d.angle;
      m.areaMin = m.areaMax = d.area;
      m.stretchLinf = d.stretchLinf;
      any = true;
    }
    m.angleMax = std::max(m.angleMax, d.angle);
    m.areaMin = std::min(m.areaMin, d.area);
    m.areaMax = std::max(m.areaMax, d.area);
    m.stretchLinf = std::max(m.stretchLinf, d.stretchLinf);
  }
  if (weight > 0.0) {
    m.angleMean = angleSum / weight;
    m.stretchL2 = std::sqrt(l2Sum / weight);
    m.areaLogRms = std::sqrt(logSqSum / weight);
  }
  return m;
}

}  // namespace moire::param

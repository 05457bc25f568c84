#include "core/smaa.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace moire {

SmaaPresetValues smaaPresetValues(SmaaPreset p) {
  // SMAA.hlsl presets: LOW 0.15 / 4, MEDIUM 0.1 / 8, HIGH 0.1 / 16 + 8 diagonal, ULTRA 0.05 / 32
  // + 16 diagonal.
  switch (p) {
    case SmaaPreset::Low:
      return {0.15f, 4, 0};
    case SmaaPreset::Medium:
      return {0.1f, 8, 0};
    case SmaaPreset::High:
      return {0.1f, 16, 8};
    case SmaaPreset::Ultra:
      return {0.05f, 32, 16};
  }
  return {0.1f, 16, 8};
}

SmaaPresetValues smaaEffective(const SmaaSettings& s) {
  SmaaPresetValues v = smaaPresetValues(s.preset);
  if (s.threshold >= 0.0f) v.threshold = s.threshold;
  if (s.searchSteps > 0) v.searchSteps = std::min(s.searchSteps, kSmaaMaxSearchSteps);
  if (s.diagSteps >= 0) v.diagSteps = std::min(s.diagSteps, kSmaaMaxDiagSteps);
  return v;
}

int smaaThresholdUnits(float threshold) {
  // delta >= t  <=>  delta_units >= t * 255 * 10000. The threshold is a decimal given as a float
  // (0.1f is 0.100000001): rounded to the nearest unit (1e-4 of a level), 0.1 is 255000 units,
  // so a difference of exactly 25.5 levels counts as an edge, as the decimal 0.1 says.
  return static_cast<int>(std::lround(static_cast<double>(threshold) * 255.0 * kSmaaUnitsPerLevel));
}

const std::vector<float>& smaaLevelThresholds() {
  static const std::vector<float> t = [] {
    std::vector<float> v(255);
    for (int k = 0; k < 255; ++k) {
      // The sRGB EOTF (IEC 61966-2-1) in double at the midpoint between levels k and k + 1.
      const double e = (k + 0.5) / 255.0;
      const double l = e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
      v[static_cast<size_t>(k)] = static_cast<float>(l);
    }
    return v;
  }();
  return t;
}

namespace {

// Area of the pixel [x0, x0 + 1] between y = 0 and the segment (s0, h0) - (s1, h1), restricted
// to the segment's extent, split by side: `neg` below zero (near side), `pos` above (far side).
// The integral of a linear function over an interval is the trapezoid rule exactly; where the
// segment crosses zero inside the interval it splits into two triangles.
void segmentArea(double s0, double h0, double s1, double h1, double x0, double& neg, double& pos) {
  const double a = std::max(x0, s0), b = std::min(x0 + 1.0, s1);
  if (!(b > a)) return;
  const auto h = [&](double s) { return h0 + (h1 - h0) * (s - s0) / (s1 - s0); };
  const double ha = h(a), hb = h(b);
  const auto add = [&](double len, double y0, double y1) {
    const double area = 0.5 * (y0 + y1) * len;  // y0, y1 of one sign here
    if (area < 0.0)
      neg -= area;
    else
      pos += area;
  };
  if ((ha < 0.0 && hb > 0.0) || (ha > 0.0 && hb < 0.0)) {
    const double z = a + (b - a) * ha / (ha - hb);  // the zero crossing
    add(z - a, ha, 0.0);
    add(b - z, 0.0, hb);
  } else {
    add(b - a, ha, hb);
  }
}

// Height of the silhouette at a line end with crossing e, in pixels across the line: the
// silhouette leaves the line through the middle of the crossing edge (MLAA's reconstruction).
// A crossing on both sides (a T or + junction) has no direction: the end is treated as having
// no step, like SMAA's reference, which does not blend such ends towards either side.
bool endHeight(int e, double& h) {
  if (e == kCrossFar) {
    h = 0.5;
    return true;
  }
  if (e == kCrossNear) {
    h = -0.5;
    return true;
  }
  return false;
}

}  // namespace

void smaaArea(int e1, int e2, int d1, int d2, float& nearArea, float& farArea) {
  // The line runs from s = 0 (start of pixel d1 - d1) to s = d = d1 + d2 + 1 (end of the last
  // pixel); the pixel of interest is [d1, d1 + 1].
  const double d = static_cast<double>(d1 + d2 + 1), x0 = static_cast<double>(d1);
  double h1 = 0.0, h2 = 0.0;
  const bool s1 = endHeight(e1, h1), s2 = endHeight(e2, h2);
  double neg = 0.0, pos = 0.0;
  if (s1 && s2 && h1 != h2) {
    // Z shape: one segment from one end's step to the other's, through the middle of the line.
    segmentArea(0.0, h1, d, h2, x0, neg, pos);
  } else {
    // L shapes (one end steps) and U shapes (both step to the same side): each stepping end's
    // silhouette meets the line at its middle (SMAA section 3, figure 4).
    if (s1) segmentArea(0.0, h1, 0.5 * d, 0.0, x0, neg, pos);
    if (s2) segmentArea(0.5 * d, 0.0, d, h2, x0, neg, pos);
  }
  nearArea = static_cast<float>(neg);
  farArea = static_cast<float>(pos);
}

namespace {

// Area of the unit square [x0, x0 + 1] x [y0, y0 + 1] below the line v = m u + c: the integral
// of clamp(m u + c - y0, 0, 1) over the square's width, piecewise linear between the points
// where the clamp starts or stops, so the trapezoid rule on each piece is exact.
double squareBelow(double m, double c, double x0, double y0) {
  std::vector<double> knots = {x0, x0 + 1.0};
  if (m != 0.0)
    for (double level : {0.0, 1.0}) {
      const double u = (y0 + level - c) / m;
      if (u > x0 && u < x0 + 1.0) knots.push_back(u);
    }
  std::sort(knots.begin(), knots.end());
  const auto f = [&](double u) { return std::clamp(m * u + c - y0, 0.0, 1.0); };
  double a = 0.0;
  for (size_t i = 0; i + 1 < knots.size(); ++i)
    a += 0.5 * (f(knots[i]) + f(knots[i + 1])) * (knots[i + 1] - knots[i]);
  return a;
}

}  // namespace

void smaaDiagArea(int e1, int e2, int d1, int d2, float& nearArea, float& farArea) {
  // Reference points (u, v) of the two ends, the run's cells spanning u = -d1 .. d2 + 1.
  const double us = -static_cast<double>(d1), ue = static_cast<double>(d2);
  double su = us - 1.0, sv = us - 0.5;  // open: on v = u + 0.5, one cell before the run
  if (e1 == kDiagFlat) sv = us;         // middle of the double tread at height us
  if (e1 == kDiagSteep) {
    su = us;  // middle of the double riser at u = us
    sv = us;
  }
  double eu = ue + 1.0, ev = ue + 1.5;  // open
  if (e2 == kDiagFlat) ev = ue + 1.0;   // middle of the double tread at height ue + 1
  if (e2 == kDiagSteep) ev = ue + 2.0;  // middle of the double riser at u = ue + 1
  const double m = (ev - sv) / (eu - su), c = sv - m * su;
  // The pixel [0, 1]^2 is below-right of the line: its part above it is on the far side; the
  // pixel above it, [0, 1] x [1, 2], is above-left: its part below the line is on the near side.
  nearArea = static_cast<float>(1.0 - squareBelow(m, c, 0.0, 0.0));
  farArea = static_cast<float>(squareBelow(m, c, 0.0, 1.0));
}

const SmaaTable& smaaAreaTable() {
  static const SmaaTable t = [] {
    SmaaTable a;
    a.width = 4 * kSmaaAreaSide + 4 * kSmaaDiagSide;
    a.height = 4 * kSmaaAreaSide;
    a.channels = 2;
    a.data.assign(static_cast<size_t>(a.width) * static_cast<size_t>(a.height) * 2, 0.0f);
    for (int e1 = 0; e1 < 4; ++e1)
      for (int e2 = 0; e2 < 4; ++e2)
        for (int d1 = 0; d1 < kSmaaAreaSide; ++d1)
          for (int d2 = 0; d2 < kSmaaAreaSide; ++d2) {
            const SmaaTexel p = smaaAreaTexel(e1, e2, d1, d2);
            const size_t i = (static_cast<size_t>(p.y) * static_cast<size_t>(a.width) +
                              static_cast<size_t>(p.x)) *
                             2;
            smaaArea(e1, e2, d1, d2, a.data[i], a.data[i + 1]);
          }
    for (int e1 = 0; e1 < 4; ++e1)
      for (int e2 = 0; e2 < 4; ++e2)
        for (int d1 = 0; d1 < kSmaaDiagSide; ++d1)
          for (int d2 = 0; d2 < kSmaaDiagSide; ++d2) {
            const SmaaTexel p = smaaDiagAreaTexel(e1, e2, d1, d2);
            const size_t i = (static_cast<size_t>(p.y) * static_cast<size_t>(a.width) +
                              static_cast<size_t>(p.x)) *
                             2;
            smaaDiagArea(e1, e2, d1, d2, a.data[i], a.data[i + 1]);
          }
    return a;
  }();
  return t;
}

const SmaaTable& smaaSearchTable() {
  static const SmaaTable t = [] {
    SmaaTable s;
    s.width = s.height = 16;
    s.channels = 4;
    s.data.assign(16 * 16 * 4, 0.0f);
    for (int along = 0; along < 16; ++along)
      for (int cross = 0; cross < 16; ++cross) {
        const auto bit = [](int v, int k) { return (v >> k) & 1; };
        // Bits: 0 a far, 1 b far, 2 a near, 3 b near (a nearer the line's start).
        const bool lineA = bit(along, 2), lineB = bit(along, 3);
        const bool crossA = bit(cross, 0) || bit(cross, 2);  // a crossing at the start of a
        const bool crossB = bit(cross, 1) || bit(cross, 3);  // ... at the start of b (a | b)
        // Towards the start, coming from b + 1 (already known to be on the line and not cut
        // from b): b is on the line if it has the edge; a too if it has the edge and no
        // crossing separates it from b. The search may go on past a if nothing cuts a off
        // from a - 1 either.
        int dStart = 0;
        if (lineB) dStart = 1;
        if (dStart == 1 && lineA && !crossB) dStart = 2;
        const bool goStart = dStart == 2 && !crossA;
        // Towards the end, coming from a - 1: a continues the line if it has the edge and no
        // crossing cuts it from a - 1; b likewise from a. The next block starts with its own
        // crossing check, so two pixels found means go on.
        int dEnd = 0;
        if (lineA && !crossA) dEnd = 1;
        if (dEnd == 1 && lineB && !crossB) dEnd = 2;
        const bool goEnd = dEnd == 2;
        float* v = &s.data[(static_cast<size_t>(cross) * 16 + static_cast<size_t>(along)) * 4];
        v[0] = static_cast<float>(dStart);
        v[1] = static_cast<float>(dEnd);
        v[2] = goStart ? 1.0f : 0.0f;
        v[3] = goEnd ? 1.0f : 0.0f;
      }
    return s;
  }();
  return t;
}

ImageF smaaFsaaDepth(const ImageF& big, int k) {
  ImageF out(big.width / k, big.height / k);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) out.set(x, y, big.at(x * k, y * k));
  return out;
}

}  // namespace moire

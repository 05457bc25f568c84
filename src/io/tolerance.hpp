#pragma once
// How far a render may be from its golden image (`moire check`, docs/TESTING.md "Golden
// images"): the metrics of `moire compare` (io/compare.hpp) and FLIP (io/flip.hpp). Every limit
// given must hold.
#include <optional>
#include <string>
#include <vector>

#include "io/compare.hpp"
#include "io/flip.hpp"

namespace moire {

struct Tolerance {
  // As `moire compare --max-abs X --max-fail-percent P`: at most P % of the pixels may have a
  // channel more than X (linear) from the golden.
  double maxAbs = 0.0;
  double maxFailPercent = 0.0;
  std::optional<double> hardMaxAbs;  // no channel of any pixel beyond this
  std::optional<double> minPsnr;     // dB, CompareMetrics::psnr
  std::optional<double> maxFlip;     // mean LDR-FLIP error (needs the `flip` command)
  std::string reason;                // why the limits are what they are
  bool exact() const {
    return maxAbs == 0.0 && maxFailPercent == 0.0 && !minPsnr && !maxFlip &&
           (!hardMaxAbs || *hardMaxAbs == 0.0);
  }
};

// The limits `m` (and `flip`, when the tolerance has maxFlip) break, one sentence each; empty:
// within the tolerance.
std::vector<std::string> toleranceFailures(const Tolerance& t, const CompareMetrics& m,
                                           const std::optional<FlipStats>& flip);

// The tolerance in one line ("max abs 0.0157 on at most 0.5 % of pixels, PSNR >= 40 dB").
std::string describeTolerance(const Tolerance& t);

}  // namespace moire

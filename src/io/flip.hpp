#pragma once
// NVIDIA FLIP (Andersson et al. 2020, "FLIP: A Difference Evaluator for Alternating Images",
// HPG 2020) as a perceptual image metric, through the `flip` command of the PyPI package
// `flip-evaluator` (tools/dev installs it into .venv/). Used by `moire texture-quality`, the
// hardware-anisotropy gate and any other table that wants a perceptual number.
//
// LDR-FLIP: both images are tone mapped (clamped to [0, 1]) and written as 8-bit sRGB PNGs,
// which is what LDR-FLIP expects; the default observer (67 pixels per degree).
#include <optional>
#include <string>

#include "core/image.hpp"

namespace moire {

struct FlipStats {
  double mean = 0.0;  // mean FLIP error, as `flip` prints it
  double p95 = 0.0;   // 95th percentile of the per-pixel error (from the 8-bit error map: +-1/510)
  double max = 0.0;   // largest per-pixel error, as `flip` prints it
};

// The `flip` executable: $MOIRE_FLIP, else the checkout's .venv/bin/flip (set at build time),
// else `flip` on PATH. nullopt when none exists.
std::optional<std::string> findFlip();

// FLIP of `test` against `reference` (same size). Runs `flip` without a shell on PNGs in a fresh
// temporary folder, which is removed afterwards. Throws InputError when `flip` is missing, fails
// or writes no result, or when the sizes differ.
FlipStats flipCompare(const ImageF& reference, const ImageF& test);

}  // namespace moire

#pragma once
// `moire procedural-quality [SCENE...] [--json] [--truth-samples K] [--images DIR]`: the study of
// docs/techniques/procedural-textures.md. Renders scenes whose materials carry a `procedural`
// block (default scenes/procedural_{checker,stripes,noise}.json) with no AA, MSAA 4x, MSAA 4x
// with sample-rate shading, FSAA 2x / 3x, FXAA, SMAA and the analytic prefilter (alone and with
// MSAA 4x) on the GPU path, and reports each against a supersampled CPU ground truth of the
// point-sampled pattern: PSNR, FLIP, and the mean error split by the geometric edge mask
// (core/edge_mask.hpp) into edge pixels and the interior, near and far.
#include <CLI/CLI.hpp>

namespace moire {

CLI::App* addProceduralQualityCommand(CLI::App& app);
int runProceduralQualityCommand();

}  // namespace moire

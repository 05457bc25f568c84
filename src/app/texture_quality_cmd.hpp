#pragma once
// `moire texture-quality [SCENE] [--json] [--size WxH] [--images DIR]`: renders a scene (default
// scenes/checker_floor.json, the grazing checkerboard) with every texture filter on both paths
// and reports, per filter, the error against the CPU's ground truth (render.texture.filter =
// ground_truth), the parity error between the paths and the render time on each.
#include <CLI/CLI.hpp>

namespace moire {

CLI::App* addTextureQualityCommand(CLI::App& app);
int runTextureQualityCommand();

}  // namespace moire

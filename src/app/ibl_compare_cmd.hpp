#pragma once
// `moire envmap ibl-compare`: moire's prefiltered specular chain and irradiance against another
// tool's, read from KTX2 cube maps (the Khronos glTF-IBL-Sampler's;
// docs/techniques/image-based-lighting.md "Against Khronos's glTF-IBL-Sampler").
#include <CLI/CLI.hpp>

namespace moire {

// Adds `ibl-compare` under the `envmap` subcommand.
void addEnvmapIblCompare(CLI::App* envmap);
bool envmapIblCompareSelected();
int runEnvmapIblCompare();

}  // namespace moire

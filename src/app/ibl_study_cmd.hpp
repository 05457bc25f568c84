#pragma once
// `moire envmap ibl-study`: the precomputed environment lighting against a brute-force integral
// (docs/techniques/image-based-lighting.md).
#include <CLI/CLI.hpp>

namespace moire {

// Adds `ibl-study` under the `envmap` subcommand.
void addEnvmapIblStudy(CLI::App* envmap);
bool envmapIblStudySelected();
int runEnvmapIblStudy();

}  // namespace moire

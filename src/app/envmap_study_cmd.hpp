#pragma once
// `moire envmap error-study`: probe cube-map reflection vs the ray-traced reflection
// (docs/techniques/reflection-probes.md).
#include <CLI/CLI.hpp>

namespace moire {

// Adds `error-study` under the `envmap` subcommand.
void addEnvmapErrorStudy(CLI::App* envmap);
// True when `envmap error-study` was parsed.
bool envmapErrorStudySelected();
int runEnvmapErrorStudy();

}  // namespace moire

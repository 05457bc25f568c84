#pragma once
// `moire bake lightmap SCENE -o OUT.exr` (docs/techniques/light-maps.md): precomputed lighting into
// a light map with the CPU ray caster (src/ref/lightmap_bake). Kept out of main.cpp.
#include <CLI/CLI.hpp>

namespace moire {

// Adds the `bake` subcommand (with `lightmap`) to `app`.
void addBakeCommand(CLI::App& app);
// Runs it when it was parsed; returns -1 when it was not. Throws InputError.
int runBakeCommand();

}  // namespace moire

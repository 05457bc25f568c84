#pragma once
// `moire post` (the post-processing pass alone on an image) and `moire aa-quality` (the
// post-processing AA measurements of docs/techniques/fxaa.md and smaa.md). Kept out of main.cpp.
#include <CLI/CLI.hpp>

namespace moire {

// Adds the `post` and `aa-quality` subcommands to `app`.
void addPostCommands(CLI::App& app);
// Runs whichever of them was parsed; returns -1 when neither was. Throws InputError / DeviceError.
int runPostCommands();

}  // namespace moire

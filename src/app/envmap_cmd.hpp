#pragma once
// `moire envmap ...`: environment-map tools (docs/techniques/environment-maps.md). Kept out of
// main.cpp.
#include <CLI/CLI.hpp>

namespace moire {

// Adds the `envmap` subcommand (with `convert`) to `app`; returns it.
CLI::App* addEnvmapCommand(CLI::App& app);
// Runs whichever envmap subcommand was parsed. Throws InputError / DeviceError like the others.
int runEnvmapCommand();

}  // namespace moire

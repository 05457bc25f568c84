#pragma once
// `moire view` (docs/techniques/viewer.md): the interactive viewer, src/viewer. Kept out of
// main.cpp.
#include <CLI/CLI.hpp>

namespace moire {

// Adds the `view` subcommand to `app`.
CLI::App* addViewCommand(CLI::App& app);
// Runs it when it was parsed; returns -1 otherwise. Throws InputError / DeviceError.
int runViewCommand();

}  // namespace moire

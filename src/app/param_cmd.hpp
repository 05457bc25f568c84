#pragma once
// `moire param stats` and `moire param solve` (docs/techniques/parameterizations.md): distortion of
// a UV set and new low-distortion texture coordinates for a disk-like mesh. Kept out of main.cpp.
#include <CLI/CLI.hpp>

namespace moire {

// Adds the `param` subcommand (with `stats` and `solve`) to `app`.
void addParamCommand(CLI::App& app);
// Runs it when it was parsed; returns -1 when it was not. Throws InputError.
int runParamCommand();

}  // namespace moire

#pragma once
// Geometry AA measurements (docs/techniques/msaa-and-sample-patterns.md): `moire aa-quality
// --geometry SCENE... [--json]` (extends the post-processing AA command of src/app/post_cmd.cpp
// with the geometry table when it is there) and `moire patterns -o patterns.png`. Kept out of
// main.cpp.
#include <CLI/CLI.hpp>

namespace moire {

// Adds --geometry / --json to the `aa-quality` subcommand (creating it when absent) and the
// `patterns` subcommand. Call after every other command is added.
void addGeometryAaCommands(CLI::App& app);
// Runs whichever of them was parsed; -1 when neither was. Throws InputError / DeviceError.
int runGeometryAaCommands();

}  // namespace moire

#pragma once
// Reliability (docs/TESTING.md): the load-limit and time-out flags every command takes, and the
// hidden `moire soak` command that renders one scene many times in one process and reports resident
// and device memory growth and whether every output was byte-identical (docs/TESTING.md).
#include <CLI/CLI.hpp>

namespace moire {

// --max-image-size, --max-buffer-bytes, --max-asset-memory, --allow-external-uris, --timeout on
// `app`, accepted before or after the subcommand.
void addReliabilityFlags(CLI::App& app);
// Stores the parsed flags into loadLimits() and the fence time-out; call after parsing.
void applyReliabilityFlags();

CLI::App* addSoakCommand(CLI::App& app);
int runSoakCommand();

}  // namespace moire

#pragma once
// `moire check MANIFEST -o DIR [--update]`: golden-image checks. Renders every manifest entry
// (io/check_manifest.hpp) on each of its backends in one process (one renderer per backend,
// kept across entries), compares it with its golden image, and writes DIR/junit.xml, a
// self-contained DIR/report.html and the images under DIR/images/. `--update` first writes each
// golden from the entry's golden_from backend. Exit 0 when every case passes, 1 when any is
// outside its tolerance, 2 when any could not be checked (or the manifest is bad).
#include <CLI/CLI.hpp>

namespace moire {

CLI::App* addCheckCommand(CLI::App& app);
// -1 when `moire check` was not the command given.
int runCheckCommand();

}  // namespace moire

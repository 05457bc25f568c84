#pragma once
// Runs the `moire` binary for the CLI tests: one way to start it, capture its output and read its
// exit status, shared by every CLI test file.
#include <filesystem>
#include <string>

namespace moire::test {

struct MoireRun {
  int code = -1;           // exit status; -1 when it did not exit normally
  bool signalled = false;  // killed by a signal (a crash)
  std::string out, err;
};

// `moire ARGS` in `dir` with MOIRE_VALIDATION=1, extra environment assignments `env`
// ("VAR=value ..."), no standard input. Its stdout/stderr capture files are removed again, so
// tests that check which files a command leaves see only what moire wrote.
MoireRun runMoire(const std::filesystem::path& dir, const std::string& args,
                  const std::string& env = "");

// build/test-output/<current test>/work, emptied and created: where a test runs moire.
std::filesystem::path freshWorkDir();

}  // namespace moire::test

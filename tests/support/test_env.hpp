#pragma once
// Test environment: shipped third-party assets (../shared/assets beside the checkout), the folder
// failing tests write their images to, and the CI rule that missing assets fail rather than skip.
#include <string>

#include <gtest/gtest.h>

namespace moire::test {

// ../shared/assets next to the checkout, or $MOIRE_ASSETS. Empty when neither exists.
std::string assetsDir();
// assetsDir() + "/" + rel, or "" when the file does not exist.
std::string assetPath(const std::string& rel);
// True when the CI environment variable is set (then a missing asset is a failure).
bool inCi();
// build/test-output/<name>/, created.
std::string testOutputDir(const std::string& name);
// The current gtest's "Suite.Name", with '/' replaced, for output folders.
std::string currentTestName();
// The source tree and build tree.
std::string sourceDir();
std::string binaryDir();

}  // namespace moire::test

// Resolves an asset into `var`; a missing asset fails under CI and skips elsewhere.
#define MOIRE_REQUIRE_ASSET(var, rel)                                                       \
  std::string var = ::moire::test::assetPath(rel);                                          \
  if (var.empty()) {                                                                        \
    if (::moire::test::inCi()) FAIL() << "asset missing under CI: " << (rel);               \
    GTEST_SKIP() << "asset not found: " << (rel) << " (set MOIRE_ASSETS or add ../shared)"; \
  }

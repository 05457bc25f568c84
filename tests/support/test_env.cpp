#include "support/test_env.hpp"

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace moire::test {

std::string sourceDir() {
  return MOIRE_SOURCE_DIR;
}
std::string binaryDir() {
  return MOIRE_BINARY_DIR;
}

std::string assetsDir() {
  if (const char* env = std::getenv("MOIRE_ASSETS"); env && *env && fs::is_directory(env))
    return env;
  const fs::path p = fs::path(MOIRE_SOURCE_DIR).parent_path() / "shared" / "assets";
  return fs::is_directory(p) ? p.string() : std::string();
}

std::string assetPath(const std::string& rel) {
  const std::string dir = assetsDir();
  if (dir.empty()) return {};
  const fs::path p = fs::path(dir) / rel;
  return fs::exists(p) ? p.string() : std::string();
}

bool inCi() {
  const char* ci = std::getenv("CI");
  return ci && *ci && std::string(ci) != "0" && std::string(ci) != "false";
}

std::string currentTestName() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (!info) return "unknown";
  std::string n = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : n)
    if (c == '/') c = '_';
  return n;
}

std::string testOutputDir(const std::string& name) {
  const fs::path p = fs::path(MOIRE_BINARY_DIR) / "test-output" / name;
  fs::create_directories(p);
  return p.string();
}

}  // namespace moire::test

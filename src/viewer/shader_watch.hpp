#pragma once
// Shader and scene hot reload support (no window, no Vulkan): a polling watcher over files and
// folders, and the "does every shader of this folder compile" check that decides whether new
// pipelines may replace the running ones.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace moire::viewer {

// Polls modification times and sizes. inotify would be immediate, but a poll every ~100 ms is
// well inside the one-second budget, portable, and sees editors that replace files by rename.
class FileWatch {
 public:
  // Watches every regular file below each folder (recursively) and each file given.
  void setPaths(std::vector<std::filesystem::path> paths);
  // True when a file appeared, vanished or changed since the last call (the first call after
  // setPaths() records the state and returns false).
  bool changed();

 private:
  std::map<std::string, std::pair<std::filesystem::file_time_type, uintmax_t>> scan() const;
  std::vector<std::filesystem::path> paths_;
  std::map<std::string, std::pair<std::filesystem::file_time_type, uintmax_t>> last_;
  bool primed_ = false;
};

// Compiles every *.vert, *.frag and *.comp directly in `shaderDir` (includes from
// shaderDir/include) with the SPIR-V cache. Returns "" when all compile, else the first error as
// glslang reports it: "<file>:<line>: error: ...".
std::string compileAllShaders(const std::string& shaderDir, const std::string& cacheDir);

}  // namespace moire::viewer

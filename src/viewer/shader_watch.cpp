#include "viewer/shader_watch.hpp"

#include <algorithm>

#include "gpu/shader_compiler.hpp"

namespace fs = std::filesystem;

namespace moire::viewer {

void FileWatch::setPaths(std::vector<fs::path> paths) {
  paths_ = std::move(paths);
  primed_ = false;
}

std::map<std::string, std::pair<fs::file_time_type, uintmax_t>> FileWatch::scan() const {
  std::map<std::string, std::pair<fs::file_time_type, uintmax_t>> out;
  std::error_code ec;
  auto add = [&](const fs::path& p) {
    std::error_code e;
    const auto t = fs::last_write_time(p, e);
    const auto n = fs::file_size(p, e);
    if (!e) out[p.string()] = {t, n};
  };
  for (const fs::path& p : paths_) {
    if (fs::is_directory(p, ec)) {
      for (auto it = fs::recursive_directory_iterator(p, ec); !ec && it != fs::end(it);
           it.increment(ec))
        if (it->is_regular_file(ec)) add(it->path());
    } else if (fs::is_regular_file(p, ec)) {
      add(p);
    }
  }
  return out;
}

bool FileWatch::changed() {
  auto now = scan();
  const bool diff = primed_ && now != last_;
  last_ = std::move(now);
  primed_ = true;
  return diff;
}

std::string compileAllShaders(const std::string& shaderDir, const std::string& cacheDir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(shaderDir, ec))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  gpu::ShaderCompileOptions o;
  o.includeDirs = {(fs::path(shaderDir) / "include").string()};
  o.cacheDir = cacheDir;
  for (const fs::path& f : files) {
    const std::string ext = f.extension().string();
    gpu::ShaderStage stage;
    if (ext == ".vert")
      stage = gpu::ShaderStage::Vertex;
    else if (ext == ".frag")
      stage = gpu::ShaderStage::Fragment;
    else if (ext == ".comp")
      stage = gpu::ShaderStage::Compute;
    else
      continue;
    try {
      (void)gpu::compileShaderFile(f.string(), stage, o);
    } catch (const std::exception& e) {
      return e.what();
    }
  }
  return "";
}

}  // namespace moire::viewer

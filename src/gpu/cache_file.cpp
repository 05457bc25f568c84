#include "gpu/cache_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace moire::gpu {

uint64_t fnv1a(const void* data, size_t n, uint64_t h) {
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

bool writeCacheFile(const std::string& file, const void* head, size_t headBytes, const void* body,
                    size_t bodyBytes) {
  namespace fs = std::filesystem;
  try {
    std::error_code ec;
    const fs::path path(file);
    if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
    const fs::path tmp = file + ".tmp." + std::to_string(::getpid());
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      out.write(static_cast<const char*>(head), static_cast<std::streamsize>(headBytes));
      out.write(static_cast<const char*>(body), static_cast<std::streamsize>(bodyBytes));
      if (!out) {
        out.close();
        fs::remove(tmp, ec);
        return false;
      }
    }
    fs::rename(tmp, path, ec);
    if (!ec) return true;
    fs::remove(tmp, ec);
  } catch (...) {
  }
  return false;
}

}  // namespace moire::gpu

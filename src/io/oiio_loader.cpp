// Finding and opening libmoire_oiio.so with dlopen (POSIX dlopen/dlsym; glibc's dlerror text).
#include "io/oiio_loader.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include "core/error.hpp"

namespace moire {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModuleName = "libmoire_oiio.so";

std::vector<std::string> candidates() {
  if (const char* env = std::getenv("MOIRE_OIIO_MODULE"); env && *env) return {env};
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    out.push_back((exe.parent_path() / kModuleName).string());
    out.push_back((exe.parent_path().parent_path() / "lib" / "moire" / kModuleName).string());
  }
#ifdef MOIRE_OIIO_MODULE_DEFAULT
  out.push_back(MOIRE_OIIO_MODULE_DEFAULT);
#endif
  return out;
}

}  // namespace

const oiio::Api* tryLoadOiioModule(const std::string& path, std::string* error) {
  // RTLD_LOCAL: OIIO's symbols stay out of the global scope; the module is never closed (OIIO
  // keeps threads and plugin state until exit).
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    *error = e ? e : (path + ": cannot be opened");
    return nullptr;
  }
  using Entry = const oiio::Api* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(handle, "moire_oiio_api"));
  if (!entry) {
    *error = path + ": not moire's OpenImageIO module (no moire_oiio_api)";
    return nullptr;
  }
  const oiio::Api* api = entry();
  if (!api || api->abiVersion != oiio::kAbiVersion) {
    *error = path + ": a module of another moire build (interface version " +
             std::to_string(api ? api->abiVersion : 0) + ", this moire needs " +
             std::to_string(oiio::kAbiVersion) + ")";
    return nullptr;
  }
  return api;
}

const oiio::Api& oiioModule(const std::string& forFile, const std::string& need) {
  static std::mutex mutex;
  static const oiio::Api* loaded = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (loaded) return *loaded;
  std::string why;
  for (const std::string& path : candidates()) {
    std::string error;
    if ((loaded = tryLoadOiioModule(path, &error))) return *loaded;
    why += (why.empty() ? "" : "; ") + error;
  }
  throw InputError(forFile, "",
                   need + " needs moire's OpenImageIO module (" + kModuleName +
                       "), which cannot be loaded: " + (why.empty() ? "no place to look" : why));
}

}  // namespace moire

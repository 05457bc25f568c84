#pragma once
// Run-time GLSL -> SPIR-V compilation with glslang, `#include` resolved from include folders
// (GL_GOOGLE_include_directive), and an on-disk SPIR-V cache keyed by the preprocessed source.
// No Vulkan objects here: tests compile shaders without a device.
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace moire::gpu {

enum class ShaderStage { Vertex, Fragment, Compute };
const char* toString(ShaderStage s);

// A GLSL compile error. what() is "<file>:<line>: error: <glslang message>" then the offending
// source line (for every error glslang reported, first one first); file()/line() are the first.
class ShaderError : public DeviceError {
 public:
  ShaderError(const std::string& message, std::string file, int line)
      : DeviceError(message), file_(std::move(file)), line_(line) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_ = 0;
};

struct ShaderCompileOptions {
  // Searched for `#include "x"` after the including file's own folder, in order.
  std::vector<std::string> includeDirs;
  // SPIR-V cache folder; empty: no cache.
  std::string cacheDir;
  std::string entryPoint = "main";
  // Text placed before the first line of the source (after #version), e.g. "#define X 1\n";
  // glslang's preamble, so line numbers in messages stay those of the file.
  std::string preamble;
};

struct CompiledShader {
  std::vector<uint32_t> spirv;
  bool cacheHit = false;       // loaded from the cache without compiling
  bool manifestHit = false;    // ... found through the manifest, without preprocessing
  bool cacheRejected = false;  // a cache file existed but was corrupt (then rewritten)
  std::string cacheFile;       // the cache file used or written ("" without a cache)
};

// Compiles the GLSL file at `path` for `stage`. Throws ShaderError for GLSL errors, DeviceError
// when the file cannot be read. Cache problems (unwritable folder, corrupt file) never throw.
CompiledShader compileShaderFile(const std::string& path, ShaderStage stage,
                                 const ShaderCompileOptions& options);

// Process-wide counters, for tests and for `--verbose` style reporting.
struct ShaderCacheStats {
  int hits = 0;
  int misses = 0;    // compiled because there was no usable cache file
  int rejected = 0;  // corrupt cache files ignored
  int writes = 0;    // cache files written
};
ShaderCacheStats shaderCacheStats();
void resetShaderCacheStats();

// The SPIR-V cache folder (the pipeline cache and the mip chains live there too): `option`, else
// "" when $MOIRE_CACHE is 0 (no disk cache), else $XDG_CACHE_HOME/moire/spirv, else
// $HOME/.cache/moire/spirv; "" when none of them can be formed.
std::string resolveCacheDir(const std::string& option);

// The persisted VkPipelineCache beside the SPIR-V cache: <cacheDir>/pipeline_cache.bin, "" when
// cacheDir is "" (no caches at all).
std::string pipelineCachePath(const std::string& cacheDir);

// The shaders/ folder (the one holding mesh.vert): `option`, else $MOIRE_SHADER_DIR, else
// <exe dir>/../../shaders, <exe dir>/shaders, the nearest ancestor of the exe dir holding
// shaders/mesh.vert, <exe dir>/../share/moire/shaders. Throws DeviceError naming every place tried.
std::string resolveShaderDir(const std::string& option);

}  // namespace moire::gpu

#include "gpu/shader_compiler.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <sstream>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <glslang/build_info.h>

namespace fs = std::filesystem;

namespace moire::gpu {

namespace {

std::atomic<int> gHits{0}, gMisses{0}, gRejected{0}, gWrites{0};

std::string readText(const fs::path& p, bool* ok) {
  std::ifstream in(p, std::ios::binary);
  *ok = static_cast<bool>(in);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

EShLanguage toGlslang(ShaderStage s) {
  switch (s) {
    case ShaderStage::Vertex:
      return EShLangVertex;
    case ShaderStage::Fragment:
      return EShLangFragment;
    case ShaderStage::Compute:
      return EShLangCompute;
  }
  return EShLangVertex;
}

// glslang keeps process-wide tables; InitializeProcess must run before the first TShader.
void initGlslang() {
  static std::once_flag once;
  std::call_once(once, [] { glslang::InitializeProcess(); });
}

// Resolves `#include "x"` against the including file's folder, then the include folders, and
// keeps every text it handed out so that error messages can quote the offending line.
class Includer : public glslang::TShader::Includer {
 public:
  Includer(std::vector<std::string> dirs, std::map<std::string, std::string>* sources)
      : dirs_(std::move(dirs)), sources_(sources) {}

  IncludeResult* includeLocal(const char* header, const char* includer, size_t) override {
    std::vector<fs::path> tries;
    if (includer && *includer) tries.push_back(fs::path(includer).parent_path() / header);
    for (const auto& d : dirs_) tries.push_back(fs::path(d) / header);
    return open(header, tries);
  }
  IncludeResult* includeSystem(const char* header, const char*, size_t) override {
    std::vector<fs::path> tries;
    for (const auto& d : dirs_) tries.push_back(fs::path(d) / header);
    return open(header, tries);
  }
  void releaseInclude(IncludeResult* r) override {
    // glslang releases an include when the preprocessor has finished reading it, so the names
    // still open form the chain of includes being expanded right now.
    if (r && !r->headerName.empty()) {
      const auto it = std::find(open_.rbegin(), open_.rend(), r->headerName);
      if (it != open_.rend()) open_.erase(std::next(it).base());
    }
    delete r;
  }

 private:
  // An IncludeResult with an empty name is glslang's way to fail an #include with a message
  // (ShaderLang.h, TShader::Includer::IncludeResult).
  IncludeResult* failure(const std::string& message) {
    errors_.push_back(message);
    return new IncludeResult("", errors_.back().data(), errors_.back().size(), nullptr);
  }

  IncludeResult* open(const char* header, const std::vector<fs::path>& tries) {
    // Include guards are not required, so an include cycle would expand forever: refuse a file
    // that is already being expanded, and any chain deeper than glslang's own limit would be.
    constexpr size_t kMaxDepth = 32;
    if (open_.size() >= kMaxDepth)
      return failure("includes nested deeper than " + std::to_string(kMaxDepth));
    for (const fs::path& p : tries) {
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) continue;
      bool ok = false;
      const std::string name = p.lexically_normal().string();
      if (std::find(open_.begin(), open_.end(), name) != open_.end()) {
        std::string chain;
        for (const std::string& o : open_) chain += fs::path(o).filename().string() + " -> ";
        return failure("include cycle: " + chain + fs::path(name).filename().string() + " (" +
                       name + ")");
      }
      std::string text = readText(p, &ok);
      if (!ok) continue;
      // std::map nodes are stable, so the pointer handed to glslang stays valid; a file included
      // twice keeps its first text, which an earlier IncludeResult may still point at.
      auto [it, inserted] = sources_->try_emplace(name, std::move(text));
      open_.push_back(name);
      return new IncludeResult(name, it->second.data(), it->second.size(), nullptr);
    }
    // The #include's line is in glslang's message; say what was looked for and where.
    std::string where;
    for (const fs::path& p : tries) where += (where.empty() ? "" : ", ") + p.string();
    return failure(std::string("\"") + header + "\" not found (tried " + where + ")");
  }

  std::vector<std::string> dirs_;
  std::vector<std::string> open_;  // the include chain being expanded
  std::list<std::string> errors_;  // messages handed to glslang (stable addresses)
  std::map<std::string, std::string>* sources_;
};

std::string sourceLine(const std::map<std::string, std::string>& sources, const std::string& file,
                       int line) {
  auto it = sources.find(file);
  if (it == sources.end() || line < 1) return {};
  std::istringstream in(it->second);
  std::string l;
  for (int i = 1; std::getline(in, l); ++i)
    if (i == line) {
      if (!l.empty() && l.back() == '\r') l.pop_back();
      return l;
    }
  return {};
}

// Turns glslang's "ERROR: file:line: message" log into "file:line: error: message" + the line.
[[noreturn]] void throwShaderError(const std::string& log, const std::string& mainFile,
                                   const std::map<std::string, std::string>& sources) {
  static const std::regex located(R"(^ERROR: (.+?):(\d+): (.*)$)");
  std::istringstream in(log);
  std::string line, message, firstFile;
  int firstLine = 0;
  while (std::getline(in, line)) {
    if (line.rfind("ERROR: ", 0) != 0) continue;
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
    std::smatch m;
    if (std::regex_match(line, m, located)) {
      const std::string file = m[1].str();
      const int ln = std::stoi(m[2].str());
      if (firstFile.empty()) {
        firstFile = file;
        firstLine = ln;
      }
      message += file + ":" + std::to_string(ln) + ": error: " + m[3].str() + "\n";
      const std::string src = sourceLine(sources, file, ln);
      if (!src.empty()) message += "    " + src + "\n";
    } else if (line.find("compilation errors") == std::string::npos &&
               line.find("compilation terminated") == std::string::npos) {
      message += mainFile + ": error: " + line.substr(7) + "\n";
    }
  }
  if (message.empty()) message = mainFile + ": error: " + log;
  if (!message.empty() && message.back() == '\n') message.pop_back();
  throw ShaderError(message, firstFile.empty() ? mainFile : firstFile, firstLine);
}

// FNV-1a, 64 bit, with a caller-chosen basis; two bases give a 128-bit cache key.
uint64_t fnv1a(const void* data, size_t n, uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

constexpr char kMagic[4] = {'M', 'S', 'P', 'V'};
constexpr uint32_t kFormatVersion = 1;
constexpr uint32_t kSpirvMagic = 0x07230203u;

struct CacheHeader {
  char magic[4];
  uint32_t version;
  uint64_t keyLo, keyHi;
  uint64_t payloadHash;
  uint32_t wordCount;
  uint32_t reserved;
};
static_assert(sizeof(CacheHeader) == 40);

// Reads a cache file; false when it is missing (`*exists` false) or corrupt (`*exists` true).
bool readCache(const fs::path& p, uint64_t lo, uint64_t hi, std::vector<uint32_t>* out,
               bool* exists) {
  bool ok = false;
  const std::string bytes = readText(p, &ok);
  *exists = ok;
  if (!ok) return false;
  CacheHeader h{};
  if (bytes.size() < sizeof h) return false;
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, 4) != 0 || h.version != kFormatVersion || h.keyLo != lo ||
      h.keyHi != hi || h.wordCount == 0 ||
      bytes.size() != sizeof h + static_cast<size_t>(h.wordCount) * 4)
    return false;
  out->resize(h.wordCount);
  std::memcpy(out->data(), bytes.data() + sizeof h, static_cast<size_t>(h.wordCount) * 4);
  if ((*out)[0] != kSpirvMagic || fnv1a(out->data(), out->size() * 4, lo) != h.payloadHash) {
    out->clear();
    return false;
  }
  return true;
}

// Temp file + rename: readers see either the old file or the complete new one (rename(2) is
// atomic within a file system), so parallel processes never read a half-written cache entry.
bool writeCache(const fs::path& p, uint64_t lo, uint64_t hi, const std::vector<uint32_t>& words) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  const fs::path tmp = p.string() + ".tmp." + std::to_string(::getpid()) + "." +
                       std::to_string(counter.fetch_add(1));
  CacheHeader h{};
  std::memcpy(h.magic, kMagic, 4);
  h.version = kFormatVersion;
  h.keyLo = lo;
  h.keyHi = hi;
  h.payloadHash = fnv1a(words.data(), words.size() * 4, lo);
  h.wordCount = static_cast<uint32_t>(words.size());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return false;
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    out.write(reinterpret_cast<const char*>(words.data()),
              static_cast<std::streamsize>(words.size() * 4));
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      return false;
    }
  }
  fs::rename(tmp, p, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}

void setupShader(glslang::TShader& sh, EShLanguage lang, const char* const* text, const int* len,
                 const char* const* name, const std::string& entry, const std::string& preamble) {
  sh.setStringsWithLengthsAndNames(text, len, name, 1);
  if (!preamble.empty()) sh.setPreamble(preamble.c_str());
  sh.setEntryPoint(entry.c_str());
  sh.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientVulkan, 100);
  sh.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
  sh.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);
}

// The manifest (ccache's "direct mode"): glslang builds its built-in symbol tables even to
// preprocess, which costs ~80 ms a stage on this machine class, so a warm start that preprocesses
// only to compute the key saves little (docs/PERFORMANCE.md, start-up). The manifest is keyed by
// the main file's path and text and the options; it names the preprocessed key's cache file and
// every file the preprocessor read, with a hash of its text. When every listed file still hashes
// the same, the preprocessed text is the same, so the SPIR-V is found without glslang. Any change
// (or a listed file gone) is a manifest miss and the key is computed as before. Not covered: a
// new file that would shadow an included one earlier in the include folders (ccache has the same
// limit); deleting the cache folder recovers.
struct Manifest {
  std::string spvFile;  // the preprocessed key's cache file name (no folder)
  uint64_t lo = 0, hi = 0;
  std::vector<std::pair<std::string, uint64_t>> files;  // read by the preprocessor, text hash
};

std::string manifestText(const Manifest& m) {
  std::ostringstream o;
  o << "moire-spirv-manifest 1\n" << m.spvFile << ' ' << m.lo << ' ' << m.hi << '\n';
  for (const auto& [f, h] : m.files) o << h << ' ' << f << '\n';
  return o.str();
}

bool parseManifest(const std::string& text, Manifest* m) {
  std::istringstream in(text);
  std::string magic, version;
  if (!std::getline(in, magic) || magic != "moire-spirv-manifest 1") return false;
  if (!(in >> m->spvFile >> m->lo >> m->hi)) return false;
  in.ignore(1);
  std::string line;
  while (std::getline(in, line)) {
    const auto sp = line.find(' ');
    if (sp == std::string::npos || sp == 0) return false;
    try {
      m->files.emplace_back(line.substr(sp + 1), std::stoull(line.substr(0, sp)));
    } catch (const std::exception&) {
      return false;
    }
  }
  return !m->spvFile.empty() && m->spvFile.find('/') == std::string::npos;
}

// Temp file + rename, as writeCache.
void writeTextAtomic(const fs::path& p, const std::string& text) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  const fs::path tmp = p.string() + ".tmp." + std::to_string(::getpid()) + "." +
                       std::to_string(counter.fetch_add(1));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return;
    out << text;
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, p, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace

const char* toString(ShaderStage s) {
  switch (s) {
    case ShaderStage::Vertex:
      return "vert";
    case ShaderStage::Fragment:
      return "frag";
    case ShaderStage::Compute:
      return "comp";
  }
  return "?";
}

CompiledShader compileShaderFile(const std::string& path, ShaderStage stage,
                                 const ShaderCompileOptions& options) {
  CompiledShader result;
  const std::string mainName = fs::path(path).lexically_normal().string();
  std::map<std::string, std::string> sources;
  bool ok = false;
  sources[mainName] = readText(path, &ok);
  if (!ok) throw DeviceError(path + ": cannot read shader source");
  const std::string& source = sources[mainName];
  // What, besides the files' texts, decides the output: also part of the preprocessed key.
  const std::string optionsKey =
      std::string(toString(stage)) + '\0' + std::to_string(GLSLANG_VERSION_MAJOR) + "." +
      std::to_string(GLSLANG_VERSION_MINOR) + "." + std::to_string(GLSLANG_VERSION_PATCH) +
      GLSLANG_VERSION_FLAVOR + '\0' + options.entryPoint + '\0' + "vulkan1.3/spv1.6" + '\0' +
      options.preamble;

  // 0. The manifest: the SPIR-V without glslang when no file the preprocessor read has changed.
  fs::path manifestFile;
  if (!options.cacheDir.empty()) {
    std::string dirs;
    for (const std::string& d : options.includeDirs) dirs += d + '\0';
    const std::string mkey = mainName + '\0' + source + '\0' + dirs + '\0' + optionsKey;
    char hex[40];
    std::snprintf(
        hex, sizeof hex, "%016llx%016llx",
        static_cast<unsigned long long>(fnv1a(mkey.data(), mkey.size(), 0x84222325cbf29ce4ull)),
        static_cast<unsigned long long>(fnv1a(mkey.data(), mkey.size(), 0xcbf29ce484222325ull)));
    manifestFile =
        fs::path(options.cacheDir) / (std::string(hex) + "." + toString(stage) + ".manifest");
    bool have = false;
    Manifest m;
    if (const std::string text = readText(manifestFile, &have); have && parseManifest(text, &m)) {
      bool same = true;
      for (const auto& [f, h] : m.files) {
        bool fileOk = false;
        const std::string t = readText(f, &fileOk);
        if (!fileOk || fnv1a(t.data(), t.size(), 0xcbf29ce484222325ull) != h) {
          same = false;
          break;
        }
      }
      bool exists = false;
      const fs::path spv = fs::path(options.cacheDir) / m.spvFile;
      if (same && readCache(spv, m.lo, m.hi, &result.spirv, &exists)) {
        result.cacheHit = true;
        result.manifestHit = true;
        result.cacheFile = spv.string();
        ++gHits;
        return result;
      }
      result.spirv.clear();
    }
  }
  // The manifest of this compile: every file the preprocessor read, once it has read them.
  const auto writeManifest = [&](const fs::path& spvFile, uint64_t klo, uint64_t khi) {
    if (manifestFile.empty()) return;
    Manifest m;
    m.spvFile = spvFile.filename().string();
    m.lo = klo;
    m.hi = khi;
    for (const auto& [f, t] : sources)
      if (f != mainName) m.files.emplace_back(f, fnv1a(t.data(), t.size(), 0xcbf29ce484222325ull));
    writeTextAtomic(manifestFile, manifestText(m));
  };

  initGlslang();

  const EShLanguage lang = toGlslang(stage);
  const char* text = source.c_str();
  const int len = static_cast<int>(source.size());
  const char* name = mainName.c_str();
  const auto messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
  const TBuiltInResource* limits = GetDefaultResources();
  Includer includer(options.includeDirs, &sources);

  // 1. Preprocess: the cache key is the text after #include and macro expansion, so an edit in
  //    an included file invalidates the entry while a comment-only edit does not.
  glslang::TShader pre(lang);
  setupShader(pre, lang, &text, &len, &name, options.entryPoint, options.preamble);
  std::string preprocessed;
  if (!pre.preprocess(limits, 460, ENoProfile, false, false, messages, &preprocessed, includer))
    throwShaderError(pre.getInfoLog(), mainName, sources);

  fs::path cacheFile;
  uint64_t lo = 0, hi = 0;
  if (!options.cacheDir.empty()) {
    const std::string key = preprocessed + '\0' + optionsKey;
    lo = fnv1a(key.data(), key.size(), 0xcbf29ce484222325ull);
    hi = fnv1a(key.data(), key.size(), 0x84222325cbf29ce4ull);
    char hex[40];
    std::snprintf(hex, sizeof hex, "%016llx%016llx", static_cast<unsigned long long>(hi),
                  static_cast<unsigned long long>(lo));
    cacheFile = fs::path(options.cacheDir) / (std::string(hex) + "." + toString(stage) + ".spv");
    result.cacheFile = cacheFile.string();
    bool exists = false;
    if (readCache(cacheFile, lo, hi, &result.spirv, &exists)) {
      result.cacheHit = true;
      ++gHits;
      writeManifest(cacheFile, lo, hi);
      return result;
    }
    if (exists) {
      result.cacheRejected = true;
      ++gRejected;
    }
  }
  ++gMisses;

  // 2. Compile and link (a single-stage program still needs linking for the entry point checks).
  glslang::TShader shader(lang);
  setupShader(shader, lang, &text, &len, &name, options.entryPoint, options.preamble);
  if (!shader.parse(limits, 460, false, messages, includer))
    throwShaderError(shader.getInfoLog(), mainName, sources);
  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages)) throwShaderError(program.getInfoLog(), mainName, sources);

  glslang::SpvOptions spvOptions;
  spvOptions.validate = false;
  spv::SpvBuildLogger logger;
  glslang::GlslangToSpv(*program.getIntermediate(lang), result.spirv, &logger, &spvOptions);
  if (result.spirv.empty())
    throw ShaderError(mainName + ": error: SPIR-V generation failed: " + logger.getAllMessages(),
                      mainName, 0);

  if (!cacheFile.empty() && writeCache(cacheFile, lo, hi, result.spirv)) {
    ++gWrites;
    writeManifest(cacheFile, lo, hi);
  }
  return result;
}

ShaderCacheStats shaderCacheStats() {
  return {gHits.load(), gMisses.load(), gRejected.load(), gWrites.load()};
}

void resetShaderCacheStats() {
  gHits = 0;
  gMisses = 0;
  gRejected = 0;
  gWrites = 0;
}

std::string resolveCacheDir(const std::string& option) {
  if (!option.empty()) return option;
  // MOIRE_CACHE=0: no disk cache at all (SPIR-V, pipeline cache, mip chains).
  if (const char* c = std::getenv("MOIRE_CACHE"); c && std::string(c) == "0") return {};
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    return (fs::path(x) / "moire" / "spirv").string();
  if (const char* h = std::getenv("HOME"); h && *h)
    return (fs::path(h) / ".cache" / "moire" / "spirv").string();
  return {};
}

std::string pipelineCachePath(const std::string& cacheDir) {
  if (cacheDir.empty()) return {};
  return (fs::path(cacheDir) / "pipeline_cache.bin").string();
}

std::string resolveShaderDir(const std::string& option) {
  auto holdsShaders = [](const fs::path& d) {
    std::error_code ec;
    return fs::is_regular_file(d / "mesh.vert", ec);
  };
  // An explicit choice that is wrong is an error, not a reason to look elsewhere.
  auto explicitDir = [&](const std::string& d, const char* what) {
    if (!holdsShaders(d))
      throw DeviceError(std::string(what) + " " + d + " does not contain mesh.vert");
    return fs::path(d).lexically_normal().string();
  };
  if (!option.empty()) return explicitDir(option, "shader directory");
  if (const char* env = std::getenv("MOIRE_SHADER_DIR"); env && *env)
    return explicitDir(env, "MOIRE_SHADER_DIR");

  std::vector<fs::path> tried;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path dir = exe.parent_path();
    // The build copies shaders/ to <build>/shaders; binaries sit in <build>/src/app and
    // <build>/tests/<module>.
    tried.push_back(dir / ".." / ".." / "shaders");
    tried.push_back(dir / "shaders");
    for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
      tried.push_back(p / "shaders");
      if (p == p.root_path()) break;
    }
    tried.push_back(dir / ".." / "share" / "moire" / "shaders");
  }
  std::vector<std::string> unique;
  for (const fs::path& p : tried) {
    if (holdsShaders(p)) return p.lexically_normal().string();
    const std::string n = p.lexically_normal().string();
    if (std::find(unique.begin(), unique.end(), n) == unique.end()) unique.push_back(n);
  }
  std::string list;
  for (const std::string& n : unique) list += (list.empty() ? "" : ", ") + n;
  throw DeviceError("cannot find the shaders folder (mesh.vert); set MOIRE_SHADER_DIR. Tried: " +
                    (list.empty() ? std::string("(no executable path)") : list));
}

}  // namespace moire::gpu

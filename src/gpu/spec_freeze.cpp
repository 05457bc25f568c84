#include "gpu/spec_freeze.hpp"

#include <spirv-tools/libspirv.h>
#include <spirv-tools/optimizer.hpp>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unordered_map>

#include "core/error.hpp"
#include "gpu/cache_file.hpp"

namespace moire::gpu {
namespace {

namespace fs = std::filesystem;

// The cache file: "MOIRESPZ", the key, the word count, an FNV-1a of the words, the words.
constexpr char kMagic[8] = {'M', 'O', 'I', 'R', 'E', 'S', 'P', 'Z'};
struct FileHeader {
  char magic[8];
  uint64_t key, words, checksum;
};
constexpr uint32_t kSpirvMagic = 0x07230203u;  // SPIR-V spec 2.3 "Physical Layout"

bool readCached(const std::string& file, uint64_t key, std::vector<uint32_t>* out) {
  std::ifstream in(file, std::ios::binary);
  FileHeader h{};
  if (!in || !in.read(reinterpret_cast<char*>(&h), sizeof h)) return false;
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0 || h.key != key || h.words < 5 ||
      h.words > (64u << 20))
    return false;
  std::vector<uint32_t> w(static_cast<size_t>(h.words));
  if (!in.read(reinterpret_cast<char*>(w.data()), static_cast<std::streamsize>(w.size() * 4)) ||
      in.peek() != std::char_traits<char>::eof() || w[0] != kSpirvMagic ||
      fnv1a(w.data(), w.size() * 4) != h.checksum)
    return false;
  *out = std::move(w);
  return true;
}

void writeCached(const std::string& file, uint64_t key, const std::vector<uint32_t>& w) {
  FileHeader h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.key = key;
  h.words = w.size();
  h.checksum = fnv1a(w.data(), w.size() * 4);
  writeCacheFile(file, &h, sizeof h, w.data(), w.size() * 4);
}

std::vector<uint32_t> freeze(const std::vector<uint32_t>& spirv,
                             const std::vector<std::pair<uint32_t, uint32_t>>& values) {
  std::unordered_map<uint32_t, std::vector<uint32_t>> map;
  for (const auto& [id, v] : values) map[id] = {v};
  spvtools::Optimizer opt(SPV_ENV_VULKAN_1_3);
  std::string messages;
  opt.SetMessageConsumer([&](spv_message_level_t, const char*, const spv_position_t&,
                             const char* m) { messages += std::string(m) + "; "; });
  opt.RegisterPass(spvtools::CreateSetSpecConstantDefaultValuePass(map))
      .RegisterPass(spvtools::CreateFreezeSpecConstantValuePass())
      .RegisterPass(spvtools::CreateFoldSpecConstantOpAndCompositePass())
      .RegisterPass(spvtools::CreateDeadBranchElimPass())
      .RegisterPass(spvtools::CreateEliminateDeadFunctionsPass())
      .RegisterPass(spvtools::CreateAggressiveDCEPass())
      .RegisterPass(spvtools::CreateEliminateDeadConstantPass());
  std::vector<uint32_t> out;
  if (!opt.Run(spirv.data(), spirv.size(), &out))
    throw DeviceError("SPIRV-Tools could not specialise a shader: " + messages);
  return out;
}

}  // namespace

std::vector<uint32_t> freezeSpecialization(const std::vector<uint32_t>& spirv,
                                           const std::vector<std::pair<uint32_t, uint32_t>>& values,
                                           const std::string& cacheDir) {
  if (cacheDir.empty()) return freeze(spirv, values);
  // Keyed by the module, the values and the SPIRV-Tools release that folds them.
  uint64_t key = fnv1a(spirv.data(), spirv.size() * 4);
  for (const auto& [id, v] : values) {
    key = fnv1a(&id, sizeof id, key);
    key = fnv1a(&v, sizeof v, key);
  }
  const char* tools = spvSoftwareVersionDetailsString();
  key = fnv1a(tools, std::strlen(tools), key);
  char name[40];
  std::snprintf(name, sizeof name, "%016llx.frozen.spv", static_cast<unsigned long long>(key));
  const std::string file = (fs::path(cacheDir) / name).string();
  std::vector<uint32_t> out;
  if (readCached(file, key, &out)) return out;
  out = freeze(spirv, values);
  writeCached(file, key, out);  // one that cannot be stored is made again next time
  return out;
}

}  // namespace moire::gpu

#include "gpu/shader_module.hpp"

#include <filesystem>

#include "gpu/vk_check.hpp"

namespace moire::gpu {

std::vector<uint32_t> loadShaderSpirv(const std::string& shaderDir, const std::string& cacheDir,
                                      const std::string& file, ShaderStage stage,
                                      const std::string& preamble) {
  namespace fs = std::filesystem;
  ShaderCompileOptions o;
  o.preamble = preamble;
  o.includeDirs = {(fs::path(shaderDir) / "include").string()};
  o.cacheDir = cacheDir;
  return compileShaderFile((fs::path(shaderDir) / file).string(), stage, o).spirv;
}

OwnedShaderModule createShaderModule(VkContext& ctx, const std::vector<uint32_t>& spirv,
                                     const std::string& name) {
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = spirv.size() * sizeof(uint32_t);
  ci.pCode = spirv.data();
  VkShaderModule raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateShaderModule(ctx.device(), &ci, nullptr, &raw));
  ctx.name(VK_OBJECT_TYPE_SHADER_MODULE, raw, name);
  return OwnedShaderModule(ctx.device(), raw);
}

OwnedShaderModule loadShaderModule(VkContext& ctx, const std::string& shaderDir,
                                   const std::string& cacheDir, const std::string& file,
                                   ShaderStage stage, const std::string& preamble) {
  return createShaderModule(ctx, loadShaderSpirv(shaderDir, cacheDir, file, stage, preamble), file);
}

}  // namespace moire::gpu

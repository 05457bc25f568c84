#include "gpu/shader_module.hpp"

#include <filesystem>

#include "gpu/vk_check.hpp"

namespace moire::gpu {

OwnedShaderModule loadShaderModule(VkContext& ctx, const std::string& shaderDir,
                                   const std::string& cacheDir, const std::string& file,
                                   ShaderStage stage, const std::string& preamble) {
  namespace fs = std::filesystem;
  ShaderCompileOptions o;
  o.preamble = preamble;
  o.includeDirs = {(fs::path(shaderDir) / "include").string()};
  o.cacheDir = cacheDir;
  const CompiledShader c = compileShaderFile((fs::path(shaderDir) / file).string(), stage, o);
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = c.spirv.size() * sizeof(uint32_t);
  ci.pCode = c.spirv.data();
  VkShaderModule raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateShaderModule(ctx.device(), &ci, nullptr, &raw));
  ctx.name(VK_OBJECT_TYPE_SHADER_MODULE, raw, file);
  return OwnedShaderModule(ctx.device(), raw);
}

}  // namespace moire::gpu

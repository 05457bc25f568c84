#pragma once
// A shader file of the shaders folder compiled (or taken from the SPIR-V cache) into a
// VkShaderModule named after the file: the one loader of the renderer's passes, the post pass,
// the compute passes and the viewer's composite.
#include <cstdint>
#include <string>
#include <vector>

#include "gpu/shader_compiler.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

// `file` relative to `shaderDir`; `#include` is looked up in shaderDir/include. `preamble` is
// ShaderCompileOptions::preamble. Throws ShaderError (file and line) when it does not compile.
OwnedShaderModule loadShaderModule(VkContext& ctx, const std::string& shaderDir,
                                   const std::string& cacheDir, const std::string& file,
                                   ShaderStage stage, const std::string& preamble = "");
// The SPIR-V loadShaderModule makes a module of (the same compile, the same cache).
std::vector<uint32_t> loadShaderSpirv(const std::string& shaderDir, const std::string& cacheDir,
                                      const std::string& file, ShaderStage stage,
                                      const std::string& preamble = "");
// A module of `spirv`, named `name`.
OwnedShaderModule createShaderModule(VkContext& ctx, const std::vector<uint32_t>& spirv,
                                     const std::string& name);

}  // namespace moire::gpu

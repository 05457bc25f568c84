#pragma once
// A shader file of the shaders folder compiled (or taken from the SPIR-V cache) into a
// VkShaderModule named after the file: the one loader of the renderer's passes, the post pass,
// the compute passes and the viewer's composite.
#include <string>

#include "gpu/shader_compiler.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

// `file` relative to `shaderDir`; `#include` is looked up in shaderDir/include. `preamble` is
// ShaderCompileOptions::preamble. Throws ShaderError (file and line) when it does not compile.
OwnedShaderModule loadShaderModule(VkContext& ctx, const std::string& shaderDir,
                                   const std::string& cacheDir, const std::string& file,
                                   ShaderStage stage, const std::string& preamble = "");

}  // namespace moire::gpu

# moire_gpu: the Vulkan 1.3 path. The only library that sees Vulkan and glslang.
add_library(moire_gpu STATIC gpu_renderer.cpp)
moire_target_defaults(moire_gpu)
target_link_libraries(moire_gpu PUBLIC moire_core PRIVATE Vulkan::Vulkan glslang::glslang
  glslang::SPIRV glslang::glslang-default-resource-limits)

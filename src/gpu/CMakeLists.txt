# moire_gpu: the Vulkan 1.3 path. The only library that sees Vulkan and glslang.
add_library(moire_gpu STATIC gpu_renderer.cpp)
moire_target_defaults(moire_gpu)
target_link_libraries(moire_gpu PUBLIC moire_core PRIVATE Vulkan::Vulkan glslang::glslang
  glslang::SPIRV glslang::glslang-default-resource-limits)
target_sources(moire_gpu PRIVATE vk_check.cpp vk_context.cpp shader_compiler.cpp resources.cpp
  post_pass.cpp fullscreen_pipeline.cpp)
# shared.h (bindings and push constants) is included by both the C++ side and the shaders.
target_include_directories(moire_gpu PRIVATE ${PROJECT_SOURCE_DIR}/shaders/include)
target_sources(moire_gpu PRIVATE envmap_gpu.cpp)  # envmap convert --backend gpu
# Image-based lighting (docs/techniques/image-based-lighting.md): the bake on the device.
target_sources(moire_gpu PRIVATE compute_kernel.cpp ibl_bake.cpp ibl_gpu.cpp)
target_sources(moire_gpu PRIVATE mip_compute.cpp)  # render.texture.mip_generation = compute
target_sources(moire_gpu PRIVATE mixed_samples_vk.cpp)  # render.aa.method = csaa
# Environment images shared by the converter and the renderer (docs/techniques/environment-maps.md).
target_sources(moire_gpu PRIVATE env_images.cpp)
target_sources(moire_gpu PRIVATE lightmap_gpu.cpp)  # light maps (docs/techniques/light-maps.md)
# Special texture maps (docs/techniques/special-maps.md): the 1D and 3D images of the material block
# `special`.
target_sources(moire_gpu PRIVATE special_maps_gpu.cpp)
# The geometry pass in stages (docs/ARCHITECTURE.md "How a frame is made"): the shader loader,
# the pipeline cache, the targets and their readback, the frame's geometry, material sets, shader
# data, texture cache and the band's command recording.
target_sources(moire_gpu PRIVATE shader_module.cpp mesh_pipelines.cpp frame_targets.cpp
  frame_geometry.cpp material_sets.cpp draw_data.cpp texture_cache.cpp geometry_pass.cpp
  display_image.cpp)
# Start-up (docs/PERFORMANCE.md): blit mip chains kept on disk, mesh.frag's specialization
# constants frozen into its SPIR-V (SPIRV-Tools' optimizer, which glslang::SPIRV links), and the
# cache-file helpers both use.
target_sources(moire_gpu PRIVATE mip_disk_cache.cpp spec_freeze.cpp cache_file.cpp)
# Temporal AA's resolve (docs/techniques/taa.md): shaders/taa_motion.comp, taa_resolve.comp.
target_sources(moire_gpu PRIVATE taa_pass.cpp)

# GPU path tests: device/caps, rendering of hand-built scenes on lavapipe, shader compiler and
# SPIR-V cache, GPU mip generation, MSAA. Every test that makes a device fails on any validation
# message (MOIRE_VALIDATION=1 comes from moire_add_gtest; the fixtures also force it on).
moire_add_gtest(moire_gpu_tests
  gpu_device_test.cpp
  gpu_render_test.cpp
  gpu_texture_test.cpp
  gpu_shader_test.cpp
  gpu_msaa_test.cpp)
target_link_libraries(moire_gpu_tests PRIVATE moire_gpu)
# The renderer finds <build>/shaders beside the test binary: keep that copy current.
add_dependencies(moire_gpu_tests moire_shaders)
# Mip generation by the compute shader vs the CPU reference's chains
# (docs/techniques/mip-generation.md).
moire_add_gtest(moire_gpu_mip_tests gpu_mip_compute_test.cpp)
target_link_libraries(moire_gpu_mip_tests PRIVATE moire_gpu moire_ref moire_io)
add_dependencies(moire_gpu_mip_tests moire_shaders)
# moire bench support: pipeline cache, timestamps, memory accounting (docs/PERFORMANCE.md).
target_sources(moire_gpu_tests PRIVATE gpu_bench_support_test.cpp)
# csaa's mixed-sample pipeline structures, without a device
# (docs/techniques/msaa-and-sample-patterns.md).
target_sources(moire_gpu_tests PRIVATE gpu_mixed_samples_test.cpp)
# The texture cache across renders and frames rendered in bands (docs/PERFORMANCE.md).
target_sources(moire_gpu_tests PRIVATE gpu_frame_cache_test.cpp)
# The device-resident frame: the post pass on the device image, steady frames
# (docs/techniques/gpu-frame.md).
target_sources(moire_gpu_tests PRIVATE gpu_frame_flow_test.cpp)

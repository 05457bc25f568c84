moire_add_gtest(moire_parity_tests parity_test.cpp parity_harness.cpp procedural.cpp)
# Light maps (docs/techniques/light-maps.md): GPU vs CPU on a generated light map, every mode and UV
# set.
target_sources(moire_parity_tests PRIVATE lightmap_parity_test.cpp)
target_link_libraries(moire_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Texture mapping and filtering parity (docs/techniques/texture-filtering.md), its own executable.
moire_add_gtest(moire_texture_parity_tests texture_parity_test.cpp parity_harness.cpp
  procedural.cpp)
target_link_libraries(moire_texture_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Environment-map conversion parity, GPU compute vs CPU (docs/techniques/environment-maps.md), its
# own executable.
moire_add_gtest(moire_envmap_parity_tests envmap_parity_test.cpp)
target_link_libraries(moire_envmap_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Geometry anti-aliasing parity (docs/techniques/msaa-and-sample-patterns.md), its own executable.
moire_add_gtest(moire_aa_parity_tests aa_parity_test.cpp csaa_test.cpp parity_harness.cpp
  procedural.cpp)
target_link_libraries(moire_aa_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Post-processing AA parity, both paths fed the same image (docs/techniques/fxaa.md), its own
# executable.
moire_add_gtest(moire_post_parity_tests post_parity_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_post_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Alpha to coverage parity (alpha-tested geometry), its own executable.
moire_add_gtest(moire_a2c_parity_tests alpha_coverage_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_a2c_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# SMAA 1x parity per pass, both paths fed the same image (docs/techniques/smaa.md), its own
# executable.
moire_add_gtest(moire_smaa_parity_tests smaa_parity_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_smaa_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# SMAA depth edges in scene renders, both paths (docs/techniques/smaa.md, "Depth edges"), its own
# executable.
moire_add_gtest(moire_smaa_depth_tests smaa_depth_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_smaa_depth_tests PRIVATE moire_gpu moire_ref moire_io)
# Environment mapping in scene renders (reflective materials, background), GPU vs CPU
# (docs/techniques/environment-maps.md).
moire_add_gtest(moire_envmap_render_parity_tests envmap_render_parity_test.cpp parity_harness.cpp
  procedural.cpp)
target_link_libraries(moire_envmap_render_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Projection mappings and the distortion heat map (docs/techniques/projection-mappings.md), its own
# executable.
moire_add_gtest(moire_mapping_parity_tests mapping_parity_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_mapping_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Cube maps rendered from the scene (probe), GPU vs CPU (docs/techniques/reflection-probes.md), its
# own executable.
moire_add_gtest(moire_probe_parity_tests probe_parity_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_probe_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Special texture maps, GPU vs CPU (docs/techniques/special-maps.md), its own executable.
moire_add_gtest(moire_special_parity_tests special_maps_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_special_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Emissive materials and render.shading = pbr, GPU vs CPU, the BRDF's closed form and the Khronos
# emissive test assets (docs/techniques/pbr-materials.md), its own executable.
moire_add_gtest(moire_pbr_parity_tests emissive_test.cpp pbr_test.cpp normal_map_test.cpp
  parity_harness.cpp
  procedural.cpp)
target_link_libraries(moire_pbr_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Procedural textures, GPU vs CPU (docs/techniques/procedural-textures.md), its own executable.
moire_add_gtest(moire_procedural_parity_tests procedural_texture_test.cpp parity_harness.cpp
  procedural.cpp)
target_link_libraries(moire_procedural_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Image-based lighting's bake, GPU vs CPU (docs/techniques/image-based-lighting.md), its own
# executable.
moire_add_gtest(moire_ibl_parity_tests ibl_parity_test.cpp)
target_link_libraries(moire_ibl_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Temporal AA parity: the jitter, the reprojection and the resolve over short sequences, and the
# resolve alone on the same input (docs/techniques/taa.md), its own executable.
moire_add_gtest(moire_taa_parity_tests taa_parity_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_taa_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Relief mapping, GPU vs CPU (docs/techniques/relief-mapping.md), its own executable.
moire_add_gtest(moire_relief_parity_tests relief_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_relief_parity_tests PRIVATE moire_gpu moire_ref moire_io)

moire_add_gtest(moire_parity_tests parity_test.cpp parity_harness.cpp procedural.cpp)
# Light maps (issue 7): GPU vs CPU on a generated light map, every mode and UV set.
target_sources(moire_parity_tests PRIVATE lightmap_parity_test.cpp)
target_link_libraries(moire_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Texture mapping and filtering parity (issue 3), its own executable.
moire_add_gtest(moire_texture_parity_tests texture_parity_test.cpp parity_harness.cpp
  procedural.cpp)
target_link_libraries(moire_texture_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Environment-map conversion parity, GPU compute vs CPU (issue 4), its own executable.
moire_add_gtest(moire_envmap_parity_tests envmap_parity_test.cpp)
target_link_libraries(moire_envmap_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Geometry anti-aliasing parity (issue 5), its own executable.
moire_add_gtest(moire_aa_parity_tests aa_parity_test.cpp csaa_test.cpp parity_harness.cpp
  procedural.cpp)
target_link_libraries(moire_aa_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Post-processing AA parity, both paths fed the same image (issue 6), its own executable.
moire_add_gtest(moire_post_parity_tests post_parity_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_post_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Alpha to coverage parity (issue 5, alpha-tested geometry), its own executable.
moire_add_gtest(moire_a2c_parity_tests alpha_coverage_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_a2c_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# SMAA 1x parity per pass, both paths fed the same image (issue 6), its own executable.
moire_add_gtest(moire_smaa_parity_tests smaa_parity_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_smaa_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# SMAA depth edges in scene renders, both paths (issue 6 follow-up), its own executable.
moire_add_gtest(moire_smaa_depth_tests smaa_depth_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_smaa_depth_tests PRIVATE moire_gpu moire_ref moire_io)
# Environment mapping in scene renders (reflective materials, background), GPU vs CPU (issue 4).
moire_add_gtest(moire_envmap_render_parity_tests envmap_render_parity_test.cpp parity_harness.cpp
  procedural.cpp)
target_link_libraries(moire_envmap_render_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Cube maps rendered from the scene (probe), GPU vs CPU (issue 4), its own executable.
moire_add_gtest(moire_probe_parity_tests probe_parity_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_probe_parity_tests PRIVATE moire_gpu moire_ref moire_io)

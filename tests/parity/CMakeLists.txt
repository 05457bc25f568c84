moire_add_gtest(moire_parity_tests parity_test.cpp parity_harness.cpp procedural.cpp)
target_link_libraries(moire_parity_tests PRIVATE moire_gpu moire_ref moire_io)
# Texture mapping and filtering parity (issue 3), its own executable.
moire_add_gtest(moire_texture_parity_tests texture_parity_test.cpp parity_harness.cpp
  procedural.cpp)
target_link_libraries(moire_texture_parity_tests PRIVATE moire_gpu moire_ref moire_io)

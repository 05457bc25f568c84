moire_add_gtest(moire_core_tests core_test.cpp)
moire_add_gtest(moire_sample_patterns_tests sample_patterns_test.cpp)
target_sources(moire_core_tests PRIVATE tessellate_test.cpp)  # moire bench's triangle factor
target_sources(moire_core_tests PRIVATE mixed_samples_test.cpp)  # csaa on the GPU
target_sources(moire_core_tests PRIVATE taa_core_test.cpp)  # TAA's jitter, tracker, camera paths

moire_add_gtest(moire_core_tests core_test.cpp)

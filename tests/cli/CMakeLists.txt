moire_add_gtest(moire_cli_tests cli_test.cpp)
target_link_libraries(moire_cli_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(moire_cli_tests PRIVATE MOIRE_BIN="$<TARGET_FILE:moire>")
add_dependencies(moire_cli_tests moire)

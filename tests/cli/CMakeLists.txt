moire_add_gtest(moire_cli_tests cli_test.cpp)
target_link_libraries(moire_cli_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(moire_cli_tests PRIVATE MOIRE_BIN="$<TARGET_FILE:moire>")
add_dependencies(moire_cli_tests moire)
target_sources(moire_cli_tests PRIVATE envmap_cli_test.cpp)  # moire envmap (issue 4)
target_sources(moire_cli_tests PRIVATE texture_cli_test.cpp)  # render.texture (issue 3)
target_sources(moire_cli_tests PRIVATE aa_cli_test.cpp)  # aa-quality --geometry, patterns (issue 5)
target_sources(moire_cli_tests PRIVATE run_moire.cpp)  # the one way tests start moire
target_sources(moire_cli_tests PRIVATE bench_cli_test.cpp)  # moire bench (issue 9)

# moire view (docs/techniques/viewer.md): the viewer's pure parts (orbit camera, file watch, schema)
# and end-to-end
# runs of `moire view` under X (tools/dev test starts Xvfb when there is no DISPLAY).
moire_add_gtest(moire_viewer_tests orbit_camera_test.cpp viewer_test.cpp schema_panel_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/cli/run_moire.cpp)
target_include_directories(moire_viewer_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_link_libraries(moire_viewer_tests PRIVATE moire_viewer moire_io nlohmann_json::nlohmann_json
  PkgConfig::IMGUI)
target_compile_definitions(moire_viewer_tests PRIVATE MOIRE_BIN="$<TARGET_FILE:moire>")
add_dependencies(moire_viewer_tests moire moire_shaders)

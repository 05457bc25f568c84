# libFuzzer targets (docs/TESTING.md): configure with `cmake --preset fuzz` (clang), run through
# `tools/dev fuzz [seconds]`, which seeds them from ../shared/assets and tests/data/bad.
foreach(name scene_file gltf image)
  add_executable(moire_fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(moire_fuzz_${name} PRIVATE ${MOIRE_WARNINGS})
  target_link_libraries(moire_fuzz_${name} PRIVATE moire_io)
  target_link_options(moire_fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# The image target sets OpenImageIO's thread count.
target_link_libraries(moire_fuzz_image PRIVATE OpenImageIO::OpenImageIO)

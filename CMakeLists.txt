cmake_minimum_required(VERSION 3.25)
project(moire VERSION 0.1.0 LANGUAGES C CXX)

# moire: a Vulkan reference renderer for texture mapping and anti-aliasing.
# Layering (docs/ARCHITECTURE.md): core <- io, ref, gpu <- app. core, io and ref never see Vulkan.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MOIRE_BUILD_TESTS "Build the test suite" ON)
option(MOIRE_SANITIZE "Build with ASan + UBSan" OFF)

include(cmake/Deps.cmake)

# Warnings as errors on project code only (third-party headers are included as SYSTEM).
set(MOIRE_WARNINGS -Wall -Wextra -Werror -Wno-missing-field-initializers)
if(MOIRE_SANITIZE)
  # vptr checks need RTTI of every polymorphic class; Debian builds glslang with -fno-rtti, so its
  # typeinfo symbols do not exist and the vptr check cannot link against it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  # GCC 12's -Wmaybe-uninitialized misfires inside libstdc++'s <regex> and <functional> when the
  # sanitizers instrument them (GCC bug 105562 and friends); the Release build keeps the warning.
  list(APPEND MOIRE_WARNINGS -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

# libFuzzer targets (issue 10, docs/TESTING.md): clang only; every library is instrumented for
# coverage, ASan and UBSan, the fuzzers link libFuzzer's main. Preset "fuzz".
option(MOIRE_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(MOIRE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOIRE_FUZZ needs clang (cmake --preset fuzz)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

function(moire_target_defaults tgt)
  target_compile_options(${tgt} PRIVATE ${MOIRE_WARNINGS})
  target_include_directories(${tgt} PUBLIC ${PROJECT_SOURCE_DIR}/src)
endfunction()

add_subdirectory(src/core)
add_subdirectory(src/io)
add_subdirectory(src/ref)
add_subdirectory(src/gpu)
add_subdirectory(src/viewer)  # moire view (issue 8): the only GLFW / ImGui user
add_subdirectory(src/app)

# Shaders travel beside the binary so it finds them from any working directory.
add_custom_target(moire_shaders ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/shaders ${PROJECT_BINARY_DIR}/shaders
  COMMENT "Copying shaders beside the build")
install(TARGETS moire RUNTIME DESTINATION bin)
install(TARGETS moire_oiio LIBRARY DESTINATION lib/moire)  # found as ../lib/moire beside bin
install(DIRECTORY shaders/ DESTINATION share/moire/shaders)

if(MOIRE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(MOIRE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

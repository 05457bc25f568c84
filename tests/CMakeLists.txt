find_package(GTest REQUIRED)
include(GoogleTest)

# Shared helpers: where the assets and the test output live, validation checks, the parity harness.
add_library(moire_test_support STATIC support/test_env.cpp)
target_compile_options(moire_test_support PRIVATE ${MOIRE_WARNINGS})
target_include_directories(moire_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(moire_test_support PUBLIC moire_core GTest::gtest)
target_compile_definitions(moire_test_support PUBLIC
  MOIRE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MOIRE_BINARY_DIR="${PROJECT_BINARY_DIR}")

# One test executable per module; each folder owns its CMakeLists.txt.
function(moire_add_gtest name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${MOIRE_WARNINGS})
  target_link_libraries(${name} PRIVATE moire_test_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "MOIRE_VALIDATION=1")
endfunction()

foreach(sub core io ref gpu parity cli viewer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# The shipped scenes are generated: the committed files must be what tools/make_scenes.py writes.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Scenes.MatchTheirGenerator
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/make_scenes.py --check
          --out ${PROJECT_SOURCE_DIR}/scenes)

# The technique index (docs/techniques/README.md) names only files that exist and every shader,
# parity test and technique page; every relative link in the docs resolves. The self-test shows the
# checks catch stale input.
add_test(NAME Docs.TechniqueIndexMatchesTheTree
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_docs.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME Docs.TechniqueIndexCatchesStaleRows
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_docs.py --self-test
          --root ${PROJECT_SOURCE_DIR})

# Formatting blocks like a failing test: every C++ file of the project matches .clang-format.
find_program(CLANG_FORMAT clang-format REQUIRED)
add_test(NAME Format.ClangFormat
  COMMAND sh -c "git ls-files -z 'src/*.cpp' 'src/*.hpp' 'tests/*.cpp' 'tests/*.hpp' 'shaders/include/*.h' | xargs -0 '${CLANG_FORMAT}' --dry-run --Werror"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Reliability (issue 10): bad-input corpus, fault injection, determinism, soak.
add_subdirectory(reliability)

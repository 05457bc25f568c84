# Tests of the CPU reference renderer (src/ref). Expected values come from hand computation or the
# Vulkan spec's tables, never from the code under test.
moire_add_gtest(moire_ref_tests
  raster_test.cpp
  sampler_test.cpp
  mip_test.cpp
  renderer_test.cpp
  fxaa_test.cpp)
target_link_libraries(moire_ref_tests PRIVATE moire_ref)
target_sources(moire_ref_tests PRIVATE envmap_test.cpp)
target_sources(moire_ref_tests PRIVATE filters_test.cpp)  # texture filters

# Layering check: core, io and ref are pure CPU libraries and must not include Vulkan, GLFW or volk.
add_test(NAME RefIncludeCheck
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DDIRS=src/core,src/io,src/ref
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
# The check itself must catch a forbidden include: run it on a generated file that has one.
set(_fixture ${CMAKE_CURRENT_BINARY_DIR}/include_check_fixture)
file(WRITE ${_fixture}/src/bad/bad.hpp "#pragma once\n  #  include <vulkan/vulkan.h>\n")
add_test(NAME RefIncludeCheckCatchesVulkan
  COMMAND ${CMAKE_COMMAND} -DROOT=${_fixture} -DDIRS=src/bad
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
set_tests_properties(RefIncludeCheckCatchesVulkan PROPERTIES WILL_FAIL TRUE)
# The filtering envelope (docs/techniques/texture-filtering.md); procedural scenes from the parity
# suite (pure CPU).
target_sources(moire_ref_tests PRIVATE envelope_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../parity/procedural.cpp)
# SMAA tables and CPU reference, and its quality on a shipped scene (docs/techniques/smaa.md).
moire_add_gtest(moire_smaa_tests smaa_test.cpp)
target_link_libraries(moire_smaa_tests PRIVATE moire_ref moire_io)

# Parameterizations (docs/techniques/parameterizations.md): distortion metrics, disk check,
# Tutte/harmonic/LSCM, glTF output.
# Light maps (docs/techniques/light-maps.md): the bake (analytic AO, determinism, errors) and the
# lookup.
moire_add_gtest(moire_lightmap_tests lightmap_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../parity/procedural.cpp)
target_link_libraries(moire_lightmap_tests PRIVATE moire_ref)
moire_add_gtest(moire_param_tests param_test.cpp)
target_link_libraries(moire_param_tests PRIVATE moire_ref moire_io)
# The BVH and the ray view of a scene (docs/techniques/reflection-probes.md): analytic rays,
# brute-force comparison on a mesh.
moire_add_gtest(moire_ray_tests bvh_test.cpp probe_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../parity/procedural.cpp)
target_link_libraries(moire_ray_tests PRIVATE moire_ref moire_io)
# Image-based lighting's bake against closed forms (docs/techniques/image-based-lighting.md).
target_sources(moire_ref_tests PRIVATE ibl_test.cpp)
# Projection mappings and the distortion heat map's values (docs/techniques/projection-mappings.md).
target_sources(moire_ref_tests PRIVATE mapping_test.cpp)

# Special texture maps (docs/techniques/special-maps.md): baked 1D textures and wood volume, the
# reference's lookups.
target_sources(moire_ref_tests PRIVATE special_maps_test.cpp)
# filter = ground_truth against the closed-form box integral of a bilinear checker.
target_sources(moire_ref_tests PRIVATE ground_truth_test.cpp)
target_sources(moire_ref_tests PRIVATE procedural_texture_test.cpp)  # procedural textures
target_sources(moire_ref_tests PRIVATE taa_test.cpp)  # temporal AA's resolve (docs/techniques/taa.md)
target_sources(moire_ref_tests PRIVATE relief_mapping_test.cpp)  # relief mapping's march

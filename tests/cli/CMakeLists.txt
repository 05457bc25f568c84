moire_add_gtest(moire_cli_tests cli_test.cpp)
target_link_libraries(moire_cli_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(moire_cli_tests PRIVATE MOIRE_BIN="$<TARGET_FILE:moire>")
add_dependencies(moire_cli_tests moire)
target_sources(moire_cli_tests PRIVATE envmap_cli_test.cpp)  # moire envmap
target_sources(moire_cli_tests PRIVATE texture_cli_test.cpp)  # render.texture
target_sources(moire_cli_tests PRIVATE aa_cli_test.cpp)  # aa-quality --geometry, patterns
target_sources(moire_cli_tests PRIVATE run_moire.cpp)  # the one way tests start moire
target_link_libraries(moire_cli_tests PRIVATE moire_io)  # readImageLinear (texture-quality --mip-picture)
target_sources(moire_cli_tests PRIVATE smaa_cli_test.cpp)  # render.post.method = smaa
target_sources(moire_cli_tests PRIVATE bench_cli_test.cpp)  # moire bench (docs/PERFORMANCE.md)

# moire param stats|solve (docs/techniques/parameterizations.md).
target_sources(moire_cli_tests PRIVATE param_cli_test.cpp)
# The solver's output and the procedural inputs pass the Khronos glTF validator (npm, installed by
# tools/dev into tools/node/node_modules). Missing node or validator: skip locally, fail under CI.
set(_pv_dir ${CMAKE_CURRENT_BINARY_DIR}/param_validator)
add_test(NAME Param.GltfValidator
  COMMAND sh -c "if ! command -v node >/dev/null; then echo 'node is not installed (tools/dev setup)'; \
case \"$CI\" in ''|0|false) exit 77;; *) exit 1;; esac; fi; mkdir -p '${_pv_dir}' && \
for m in tutte harmonic lscm; do '$<TARGET_FILE:moire>' param solve scenes/param/hemisphere.gltf --method $m -o '${_pv_dir}'/$m.gltf >/dev/null || exit 1; done && \
'$<TARGET_FILE:moire>' param solve scenes/param/bumpy_patch.gltf --method lscm --checker 8 -o '${_pv_dir}'/bumpy_lscm.gltf >/dev/null && \
node tools/gltf_validate.mjs '${_pv_dir}'/tutte.gltf '${_pv_dir}'/harmonic.gltf '${_pv_dir}'/lscm.gltf '${_pv_dir}'/bumpy_lscm.gltf scenes/param/*.gltf"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Param.GltfValidator PROPERTIES SKIP_RETURN_CODE 77)
# The validator check must be able to fail: a POSITION accessor without min/max is an error.
file(WRITE ${_pv_dir}/bad.gltf "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":36,\
\"uri\":\"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA\"}],\
\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],\"accessors\":[{\"bufferView\":0,\
\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"}],\"meshes\":[{\"primitives\":[{\"attributes\":\
{\"POSITION\":0}}]}]}\n")
add_test(NAME Param.GltfValidatorCatchesErrors
  COMMAND node ${PROJECT_SOURCE_DIR}/tools/gltf_validate.mjs --expect-invalid ${_pv_dir}/bad.gltf)
set_tests_properties(Param.GltfValidatorCatchesErrors PROPERTIES SKIP_RETURN_CODE 77)
# The shipped procedural meshes are what tools/make_param_meshes.py writes.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Param.MeshesMatchTheirGenerator
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/make_param_meshes.py --check)
target_sources(moire_cli_tests PRIVATE lightmap_cli_test.cpp)  # moire bake lightmap
target_sources(moire_cli_tests PRIVATE envmap_study_cli_test.cpp)  # envmap error-study
target_sources(moire_cli_tests PRIVATE mapping_cli_test.cpp)  # projection mappings, heat map
# The special-texture-map scenes through moire render (docs/techniques/special-maps.md).
target_sources(moire_cli_tests PRIVATE special_cli_test.cpp)
# Batch rendering and moire check (the HTML report in a headless browser: check_browser_test).
target_sources(moire_cli_tests PRIVATE batch_cli_test.cpp check_cli_test.cpp check_browser_test.cpp)
# The project's golden images: tests/golden/manifest.json (goldens by the CPU reference; each scene
# checked on the CPU exactly and on the GPU at its parity tolerance). Its report lands in
# build/<preset>/test-output/golden/ (report.html, junit.xml).
add_test(NAME Golden.ProjectManifest
  COMMAND moire check ${PROJECT_SOURCE_DIR}/tests/golden/manifest.json
          -o ${PROJECT_BINARY_DIR}/test-output/golden)
set_tests_properties(Golden.ProjectManifest PROPERTIES ENVIRONMENT "MOIRE_VALIDATION=1")
# Procedural textures through moire render and moire procedural-quality
# (docs/techniques/procedural-textures.md).
target_sources(moire_cli_tests PRIVATE procedural_cli_test.cpp)
target_sources(moire_cli_tests PRIVATE taa_cli_test.cpp)  # render --frames, taa-quality
# Relief mapping through moire render (docs/techniques/relief-mapping.md).
target_sources(moire_cli_tests PRIVATE relief_cli_test.cpp)
target_sources(moire_cli_tests PRIVATE ibl_compare_cli_test.cpp)  # moire envmap ibl-compare

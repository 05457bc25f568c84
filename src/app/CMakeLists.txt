# The `moire` CLI: render, compare, info. Links every library; only code here talks to the user.
add_executable(moire main.cpp)
moire_target_defaults(moire)
target_link_libraries(moire PRIVATE moire_core moire_io moire_ref moire_gpu CLI11::CLI11
  nlohmann_json::nlohmann_json)
add_dependencies(moire moire_shaders)
# build/<preset>/moire, beside build/<preset>/shaders, as the README shows it.
set_target_properties(moire PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_sources(moire PRIVATE envmap_cmd.cpp)  # moire envmap ...
target_sources(moire PRIVATE aa_quality_cmd.cpp)  # aa-quality --geometry, patterns
target_sources(moire PRIVATE post_cmd.cpp)  # moire post, moire aa-quality (docs/techniques/fxaa.md)
target_sources(moire PRIVATE texture_quality_cmd.cpp)  # moire texture-quality
target_sources(moire PRIVATE procedural_quality_cmd.cpp)  # moire procedural-quality
target_sources(moire PRIVATE taa_quality_cmd.cpp)  # moire taa-quality (docs/techniques/taa.md)
target_sources(moire PRIVATE bench_cmd.cpp)  # moire bench (docs/PERFORMANCE.md)
target_sources(moire PRIVATE reliability_cmd.cpp)  # limits, --timeout, soak (docs/TESTING.md)
target_sources(moire PRIVATE view_cmd.cpp)  # moire view (docs/techniques/viewer.md)
target_link_libraries(moire PRIVATE moire_viewer)
target_sources(moire PRIVATE param_cmd.cpp)  # moire param stats|solve
target_sources(moire PRIVATE bake_cmd.cpp)  # moire bake lightmap (docs/techniques/light-maps.md)
target_sources(moire PRIVATE envmap_study_cmd.cpp)  # moire envmap error-study
target_sources(moire PRIVATE ibl_study_cmd.cpp)  # moire envmap ibl-study
target_sources(moire PRIVATE ibl_compare_cmd.cpp)  # moire envmap ibl-compare (KTX2 cubes)
target_sources(moire PRIVATE render_scene.cpp batch_render.cpp check_cmd.cpp)  # batches, moire check

# moire_io tests: the scene file, image files and the glTF loader. Inputs are built in temporary
# folders by the tests; the shipped glTF sample models come from ../shared/assets.
moire_add_gtest(moire_io_tests scene_file_test.cpp image_io_test.cpp gltf_loader_test.cpp
  gltf_bad_input_test.cpp gltf_synthetic_test.cpp gltf_spec_test.cpp)
target_link_libraries(moire_io_tests PRIVATE moire_io)
# stb_image decodes written PNGs independently of OpenImageIO.
target_include_directories(moire_io_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(moire_io_tests PRIVATE ${STB_LIBRARY})
# nlohmann::json builds the hand-made glTF documents.
target_link_libraries(moire_io_tests PRIVATE nlohmann_json::nlohmann_json)
# Environment-map files and CPU conversions (docs/techniques/environment-maps.md).
target_sources(moire_io_tests PRIVATE envmap_io_test.cpp)
target_link_libraries(moire_io_tests PRIVATE moire_ref)
# Texture settings and their per-material overrides (docs/techniques/texture-filtering.md).
target_sources(moire_io_tests PRIVATE texture_settings_test.cpp)
target_sources(moire_io_tests PRIVATE material_block_test.cpp)
# render.aa (docs/techniques/msaa-and-sample-patterns.md).
target_sources(moire_io_tests PRIVATE aa_settings_test.cpp)
# NVIDIA FLIP through its command (docs/techniques/quality-metrics.md), its own executable.
moire_add_gtest(moire_flip_tests flip_test.cpp)
target_link_libraries(moire_flip_tests PRIVATE moire_io)
# render.environment (environment mapping in scene renders).
target_sources(moire_io_tests PRIVATE environment_settings_test.cpp)
target_sources(moire_io_tests PRIVATE lightmap_block_test.cpp)  # light maps
# The material block `mapping` (docs/techniques/projection-mappings.md).
target_sources(moire_io_tests PRIVATE mapping_block_test.cpp)
# The material block `special` (docs/techniques/special-maps.md).
target_sources(moire_io_tests PRIVATE special_block_test.cpp)
# libpng / libjpeg decoding against OpenImageIO's readers (the module), and the module's loader.
target_sources(moire_io_tests PRIVATE image_codec_test.cpp)
target_link_libraries(moire_io_tests PRIVATE PNG::PNG JPEG::JPEG)
target_compile_definitions(moire_io_tests PRIVATE MOIRE_OIIO_MODULE_PATH="$<TARGET_FILE:moire_oiio>")
# Emissive materials (docs/techniques/pbr-materials.md).
target_sources(moire_io_tests PRIVATE gltf_emissive_test.cpp)
target_sources(moire_io_tests PRIVATE procedural_block_test.cpp)  # the material block `procedural`
target_sources(moire_io_tests PRIVATE gltf_tangent_test.cpp)  # tangent frames, the relief block
target_sources(moire_io_tests PRIVATE ktx2_reader_test.cpp)  # KTX2 cube maps

# moire_io: file formats (glTF via tinygltf, images via OpenImageIO, the JSON scene file).
# Pure CPU: no Vulkan, no GLFW.
add_library(moire_io STATIC gltf_loader.cpp image_io.cpp scene_file.cpp)
# The schema mechanism of the scene file and every material block.
target_sources(moire_io PRIVATE field_schema.cpp lightmap_block.cpp)
moire_target_defaults(moire_io)
target_include_directories(moire_io SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(moire_io PUBLIC moire_core PRIVATE TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO
  nlohmann_json::nlohmann_json ${STB_LIBRARY} JPEG::JPEG)
target_sources(moire_io PRIVATE compare.cpp)
target_sources(moire_io PRIVATE envmap_io.cpp)  # environment maps
# NVIDIA FLIP through the `flip` command (docs/techniques/quality-metrics.md); tools/dev installs it
# into .venv/.
target_sources(moire_io PRIVATE flip.cpp)
target_compile_definitions(moire_io PRIVATE MOIRE_FLIP_DEFAULT="${PROJECT_SOURCE_DIR}/.venv/bin/flip")
target_sources(moire_io PRIVATE gltf_writer.cpp)  # moire param solve output
target_sources(moire_io PRIVATE reflection_block.cpp)  # materials: the reflection block
target_sources(moire_io PRIVATE mapping_block.cpp)  # material block `mapping`
target_sources(moire_io PRIVATE special_block.cpp)  # the material block `special`

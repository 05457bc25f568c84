# moire_io: file formats (glTF via tinygltf, PNG via libpng, JPEG via libjpeg, the JSON scene
# file). Pure CPU: no Vulkan, no GLFW.
add_library(moire_io STATIC gltf_loader.cpp image_io.cpp scene_file.cpp base64.cpp
  atomic_file.cpp)
# The schema mechanism of the scene file and every material block.
target_sources(moire_io PRIVATE field_schema.cpp lightmap_block.cpp)
moire_target_defaults(moire_io)
target_include_directories(moire_io SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(moire_io PUBLIC moire_core PRIVATE TinyGLTF::TinyGLTF
  nlohmann_json::nlohmann_json ${STB_LIBRARY} JPEG::JPEG PNG::PNG ${CMAKE_DL_LIBS})
target_sources(moire_io PRIVATE decoded_pixels.cpp png_codec.cpp jpeg_codec.cpp oiio_loader.cpp)

# OpenImageIO (OpenEXR, Radiance HDR, WebP, image comparison) lives in a module that moire_io
# opens with dlopen on first use: linking it into `moire` cost ~260 shared libraries loaded and
# relocated before main() (docs/PERFORMANCE.md, "Start-up"). It sits beside the binaries of the
# build (build/<preset>/libmoire_oiio.so), and its build-tree path is compiled in so test
# executables in other folders find it too.
add_library(moire_oiio MODULE oiio_module.cpp)
moire_target_defaults(moire_oiio)
target_link_libraries(moire_oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(moire_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden)
target_compile_definitions(moire_io PRIVATE
  MOIRE_OIIO_MODULE_DEFAULT="$<TARGET_FILE:moire_oiio>")
add_dependencies(moire_io moire_oiio)
target_sources(moire_io PRIVATE compare.cpp)
target_sources(moire_io PRIVATE envmap_io.cpp)  # environment maps
# NVIDIA FLIP through the `flip` command (docs/techniques/quality-metrics.md); tools/dev installs it
# into .venv/.
target_sources(moire_io PRIVATE flip.cpp)
target_compile_definitions(moire_io PRIVATE MOIRE_FLIP_DEFAULT="${PROJECT_SOURCE_DIR}/.venv/bin/flip")
target_sources(moire_io PRIVATE gltf_writer.cpp)  # moire param solve output
target_sources(moire_io PRIVATE reflection_block.cpp)  # materials: the reflection block
target_sources(moire_io PRIVATE emissive_block.cpp)  # materials: the emissive block
target_sources(moire_io PRIVATE mapping_block.cpp)  # material block `mapping`
target_sources(moire_io PRIVATE special_block.cpp)  # the material block `special`
target_sources(moire_io PRIVATE procedural_block.cpp)  # the material block `procedural`
target_sources(moire_io PRIVATE relief_block.cpp)  # the material block `relief`
# moire check: the manifest, tolerances, the JUnit and HTML reports.
target_sources(moire_io PRIVATE check_manifest.cpp tolerance.cpp junit_report.cpp html_report.cpp)
target_sources(moire_io PRIVATE ktx2_reader.cpp)  # KTX2 cube maps (moire envmap ibl-compare)

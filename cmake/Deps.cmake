# Third-party dependencies, all from Debian 12 packages (tools/dev installs them).
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenImageIO REQUIRED)
# libjpeg(-turbo) and libpng decode JPEG and PNG, and libpng writes PNG, without OpenImageIO.
find_package(JPEG REQUIRED)
find_package(PNG REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glslang REQUIRED)
find_package(CLI11 QUIET)

# Packaging trap 1: Debian's OpenImageIO target lists /usr/include/opencv4, which is absent unless
# OpenCV's headers are installed; CMake then refuses the target. Filter it out.
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
  if(_dirs)
    list(FILTER _dirs EXCLUDE REGEX "opencv4")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_dirs}")
  endif()
endforeach()

# Packaging trap 2: tinygltf's header includes stb_image from libstb-dev (/usr/include/stb).
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)

# Sparse solvers for `moire param solve` (issue 7).
find_package(Eigen3 REQUIRED NO_MODULE)

# moire_viewer: `moire view` (docs/techniques/viewer.md). The only library that links GLFW and Dear
# ImGui; it renders
# through moire_gpu's GpuRenderer and presents with the same device.
find_package(glfw3 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's libimgui-dev ships the core and the backends (imgui_impl_glfw, imgui_impl_vulkan 1.86)
# in one static library.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)
add_library(moire_viewer STATIC viewer.cpp presenter.cpp schema_panel.cpp shader_watch.cpp cpu_worker.cpp
            material_panel.cpp
  orbit_camera.cpp)
moire_target_defaults(moire_viewer)
target_include_directories(moire_viewer SYSTEM PRIVATE /usr/include/imgui/backends)
target_link_libraries(moire_viewer PUBLIC moire_core PRIVATE moire_gpu moire_io moire_ref
  Vulkan::Vulkan glfw PkgConfig::IMGUI nlohmann_json::nlohmann_json Threads::Threads)

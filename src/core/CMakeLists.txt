# moire_core: scene, settings, images, camera and the Renderer interface. Pure CPU: no Vulkan,
# no GLFW, no file formats.
add_library(moire_core STATIC camera.cpp caps.cpp image.cpp sampler.cpp scene.cpp settings.cpp
            texture_settings.cpp
            post.cpp smaa.cpp edge_mask.cpp)
moire_target_defaults(moire_core)
target_link_libraries(moire_core PUBLIC glm::glm)
# render.aa.pattern positions (issue 5).
target_sources(moire_core PRIVATE sample_patterns.cpp aa_metrics.cpp)
# multiplyTriangles for moire bench's ten-times-the-triangles rows (issue 9).
target_sources(moire_core PRIVATE tessellate.cpp)
# Load limits (issue 10).
target_sources(moire_core PRIVATE limits.cpp)
# Cube maps captured from the scene, ray-traced reflection settings (issue 4).
target_sources(moire_core PRIVATE probe.cpp)

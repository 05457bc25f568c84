# moire_core: scene, settings, images, camera and the Renderer interface. Pure CPU: no Vulkan,
# no GLFW, no file formats.
add_library(moire_core STATIC camera.cpp caps.cpp image.cpp sampler.cpp scene.cpp settings.cpp
            texture_settings.cpp
            post.cpp smaa.cpp edge_mask.cpp)
# The one name list of every settings enum (scene file, toString, the viewer's panel).
target_sources(moire_core PRIVATE enum_names.cpp)
moire_target_defaults(moire_core)
target_link_libraries(moire_core PUBLIC glm::glm)
# render.aa.pattern positions (docs/techniques/msaa-and-sample-patterns.md).
target_sources(moire_core PRIVATE sample_patterns.cpp aa_metrics.cpp)
# multiplyTriangles for moire bench's ten-times-the-triangles rows (docs/PERFORMANCE.md).
target_sources(moire_core PRIVATE tessellate.cpp)
# Load limits (docs/TESTING.md).
target_sources(moire_core PRIVATE limits.cpp)
# render.aa.method = csaa on mixed-sample GPUs (docs/techniques/msaa-and-sample-patterns.md).
target_sources(moire_core PRIVATE mixed_samples.cpp)
# Parameterizations (docs/techniques/parameterizations.md): the distortion metrics (moved from
# src/ref: both renderers paint
# them, render.debug), the projection mappings' shared proxy (resolveMapping).
target_sources(moire_core PRIVATE param_distortion.cpp distortion_field.cpp mapping.cpp)
set_source_files_properties(param_distortion.cpp distortion_field.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off")
# Cube maps captured from the scene, ray-traced reflection settings
# (docs/techniques/reflection-probes.md).
target_sources(moire_core PRIVATE probe.cpp)
# Special texture maps (docs/techniques/special-maps.md): the block's parameters and the baked 1D /
# 3D texels.
target_sources(moire_core PRIVATE special_maps.cpp)
# What both renderers plan before a frame: FSAA's k-times frame, the bands of a large frame.
target_sources(moire_core PRIVATE frame_plan.cpp)
# Procedural textures (docs/techniques/procedural-textures.md): the material block's parameters.
target_sources(moire_core PRIVATE procedural_texture.cpp)
# Image-based lighting (docs/techniques/image-based-lighting.md): the bake's settings and level rules.
target_sources(moire_core PRIVATE ibl.cpp)
# Temporal AA's shared contract (jitter sequence, reprojection matrices) and the camera paths of
# frame sequences (docs/techniques/taa.md).
target_sources(moire_core PRIVATE taa.cpp camera_path.cpp)
# Tangent frames (docs/techniques/relief-mapping.md): generated when glTF gives no TANGENT.
target_sources(moire_core PRIVATE tangents.cpp)
# Relief mapping (docs/techniques/relief-mapping.md): the material block's parameters.
target_sources(moire_core PRIVATE relief_mapping.cpp)

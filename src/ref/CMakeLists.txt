# moire_ref: the CPU reference renderer. Pure CPU: no Vulkan, no GLFW (tests/CMakeLists.txt has a
# check that fails on a forbidden include). Strict IEEE arithmetic: no fast-math, no FMA
# contraction, so results do not depend on the optimiser.
add_library(moire_ref STATIC cpu_renderer.cpp ground_truth.cpp mip.cpp post.cpp raster.cpp sampler.cpp
                      supersample.cpp parallel.cpp)
moire_target_defaults(moire_ref)
# Environment maps (docs/techniques/environment-maps.md): parameterizations, lookups and
# conversions.
target_sources(moire_ref PRIVATE envmap.cpp)
target_compile_options(moire_ref PRIVATE -ffp-contract=off -fno-fast-math)
target_link_libraries(moire_ref PUBLIC moire_core Threads::Threads)
# Texture filters written by hand (docs/techniques/texture-filtering.md): filter_impl = shader, EWA,
# debug colours.
target_sources(moire_ref PRIVATE filters.cpp)
# The conformance tests' filtering envelope (docs/techniques/texture-filtering.md): what a parity
# test may accept per pixel.
target_sources(moire_ref PRIVATE envelope.cpp)
# SMAA 1x (docs/techniques/smaa.md): edges, blending weights, neighbourhood blending.
target_sources(moire_ref PRIVATE smaa.cpp)
# Parameterizations (docs/techniques/parameterizations.md): distortion metrics and the
# Tutte/harmonic/LSCM solvers (Eigen).
target_sources(moire_ref PRIVATE param_solve.cpp)
target_link_libraries(moire_ref PRIVATE Eigen3::Eigen)
# Rays on the CPU (docs/techniques/reflection-probes.md): BVH over world-space triangles, the
# scene's shading at a ray hit.
target_sources(moire_ref PRIVATE bvh.cpp ray_scene.cpp ray_reflection.cpp)
# moire envmap error-study: probe cube map vs ray-traced reflection
# (docs/techniques/reflection-probes.md).
target_sources(moire_ref PRIVATE reflection_study.cpp)
# Environment mapping in scene renders (docs/techniques/environment-maps.md): reflective materials,
# the background.
target_sources(moire_ref PRIVATE reflection.cpp)
# Light maps (docs/techniques/light-maps.md): the lookup, and the bake (with the BVH of ref/bvh).
target_sources(moire_ref PRIVATE lightmap.cpp lightmap_bake.cpp)
# Projection mappings and the distortion heat map's ramp (docs/techniques/projection-mappings.md).
target_sources(moire_ref PRIVATE mapping.cpp)
# Special texture maps (docs/techniques/special-maps.md): 1D coordinates and lookups, the 3D wood
# volume, classification.
target_sources(moire_ref PRIVATE special_maps.cpp)
# render.shading = pbr: the glTF metallic-roughness BRDF (docs/techniques/pbr-materials.md).
target_sources(moire_ref PRIVATE pbr.cpp)
# Image-based lighting (docs/techniques/image-based-lighting.md): source cube, irradiance (cube and
# SH9), GGX-prefiltered specular levels and the split-sum LUT.
target_sources(moire_ref PRIVATE ibl.cpp ibl_study.cpp)
# Procedural textures (docs/techniques/procedural-textures.md): checker, stripes, noise; point and
# analytically prefiltered.
target_sources(moire_ref PRIVATE procedural_texture.cpp)
# Temporal AA's resolve (docs/techniques/taa.md): motion, disocclusion, Catmull-Rom history,
# clamp / variance clip, blend.
target_sources(moire_ref PRIVATE taa.cpp)
# Relief mapping (docs/techniques/relief-mapping.md): the height-field march, binary or pom.
target_sources(moire_ref PRIVATE relief_mapping.cpp)
target_sources(moire_ref PRIVATE normal_map.cpp)

// The scene-file parser. Every field lives in one table (fieldTable() below): its dotted path,
// type, default, allowed values, documentation and the line that stores it into SceneFile.
// Validation, defaults, `--set` overrides and docs/SCENE_FORMAT.md's table are all driven by that
// table, so a new setting is one entry there (plus its member in core/settings.hpp).
#include "io/scene_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/sample_patterns.hpp"
#include "core/taa.hpp"
#include "io/envmap_io.hpp"
#include "io/field_schema.hpp"

namespace moire {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using namespace schema;  // the table below is written in the schema's vocabulary
// sceneFieldSchema() converts by value: the public enum lists the same names in the same order
// (the schema's Vec2, after them, is used by material blocks only).
static_assert(static_cast<int>(Type::Vec2List) == static_cast<int>(SceneFieldInfo::Type::Vec2List));

using Entry = schema::Field<SceneFile>;

glm::vec3 vec3(const json& v) {
  return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
}
glm::vec4 vec4(const json& v) {
  return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>(), v[3].get<float>()};
}

using S = SceneFile;
using J = const json&;

// The scene file's fields, in docs/SCENE_FORMAT.md's order: the image, the camera and the light.
std::vector<Entry> imageCameraLightFields() {
  return {
      {"gltf", Type::String, kRequired, any(),
       "The glTF 2.0 model (.gltf or .glb), relative to the scene file's folder.",
       [](S& f, J v) { f.gltfPath = v.get<std::string>(); }},
      {"image.width", Type::Int, dflt(800), closed(1, 16384), "Output width in pixels.",
       [](S& f, J v) { f.settings.width = v.get<int>(); }},
      {"image.height", Type::Int, dflt(600), closed(1, 16384), "Output height in pixels.",
       [](S& f, J v) { f.settings.height = v.get<int>(); }},
      {"background", Type::Vec4, dflt({0.05, 0.06, 0.08, 1.0}), nonNegative(),
       "Clear colour, linear RGBA (not sRGB-encoded).",
       [](S& f, J v) { f.settings.background = vec4(v); }},
      {"camera.index", Type::Int, kOptional, atLeast(0),
       "A glTF camera by index. Absent (and no position): the glTF's first camera, else a camera "
       "framing the scene.",
       [](S& f, J v) { f.settings.camera.index = v.get<int>(); }},
      {"camera.position", Type::Vec3, kOptional, any(),
       "Eye of a look-at camera, world space; wins over camera.index.",
       [](S& f, J v) { f.settings.camera.position = vec3(v); }},
      {"camera.target", Type::Vec3, dflt({0.0, 0.0, 0.0}), any(),
       "Point the look-at camera looks at, world space.",
       [](S& f, J v) { f.settings.camera.target = vec3(v); }},
      {"camera.up", Type::Vec3, dflt({0.0, 1.0, 0.0}), nonZero(),
       "Up direction of the look-at camera.", [](S& f, J v) { f.settings.camera.up = vec3(v); }},
      {"camera.fov", Type::Number, dflt(45.0), open(0, 180),
       "Vertical field of view in degrees of the look-at and framing cameras.",
       [](S& f, J v) { f.settings.camera.fovDegrees = v.get<float>(); }},
      {"camera.near", Type::Number, kOptional, above(0),
       "Overrides the near plane distance of whichever camera is used.",
       [](S& f, J v) { f.settings.camera.znear = v.get<float>(); }},
      {"camera.far", Type::Number, kOptional, above(0),
       "Overrides the far plane distance; must be greater than camera.near.",
       [](S& f, J v) { f.settings.camera.zfar = v.get<float>(); }},
      {"light.enabled", Type::Bool, dflt(true), any(),
       "Directional light on; off: base colour only (as unlit materials).",
       [](S& f, J v) { f.settings.light.enabled = v.get<bool>(); }},
      {"light.direction", Type::Vec3, dflt({-0.4, -1.0, -0.5}), nonZero(),
       "Direction the light travels, world space.",
       [](S& f, J v) { f.settings.light.direction = vec3(v); }},
      {"light.color", Type::Vec3, dflt({1.0, 1.0, 1.0}), nonNegative(), "Light colour, linear RGB.",
       [](S& f, J v) { f.settings.light.color = vec3(v); }},
      {"light.intensity", Type::Number, dflt(1.0), nonNegative(), "Multiplies light.color.",
       [](S& f, J v) { f.settings.light.intensity = v.get<float>(); }},
      {"light.ambient", Type::Number, dflt(0.25), closed(0, 1),
       "Constant term added to the Lambert term so unlit sides are not black.",
       [](S& f, J v) { f.settings.light.ambient = v.get<float>(); }},
  };
}

// The scene file's fields, in docs/SCENE_FORMAT.md's order: render.aa: geometry anti-aliasing.
std::vector<Entry> aaFields() {
  return {
      {"render.aa.samples", Type::Int, dflt(1), oneOf({1, 2, 4, 8, 16, 32, 64}),
       "MSAA samples per pixel (1: no MSAA). The renderer checks that the device supports it.",
       [](S& f, J v) { f.settings.aa.samples = v.get<int>(); }},
      {"render.aa.method", Type::String, dflt("msaa"), names<AaMethod>(),
       "Geometry AA: none (1 sample whatever render.aa.samples says), msaa (render.aa.samples per "
       "pixel), fsaa (render at render.aa.fsaa_factor times the size, box-filter down; "
       "render.aa.samples still applies to the large image), csaa (CSAA / EQAA: render.aa.samples "
       "coverage samples sharing render.aa.color_samples stored colours; the CPU reference, and "
       "the GPU only with VK_AMD_mixed_attachment_samples or VK_NV_framebuffer_mixed_samples).",
       [](S& f, J v) { f.settings.aa.method = enumOf<AaMethod>(v); }},
      {"render.aa.color_samples", Type::Int, dflt(4), closed(1, 15),
       "csaa: colour/depth entries stored per pixel, fewer than render.aa.samples; a pixel with "
       "more distinct surfaces than entries loses coverage (docs/RENDERING.md).",
       [](S& f, J v) { f.settings.aa.colorSamples = v.get<int>(); }},
      {"render.aa.fsaa_factor", Type::Int, dflt(2), closed(2, 16),
       "FSAA scale k: k x k rendered pixels per output pixel.",
       [](S& f, J v) { f.settings.aa.fsaaFactor = v.get<int>(); }},
      {"render.aa.sample_shading", Type::Bool, dflt(false), any(),
       "Sample-rate shading (sampleShadingEnable): the colour is computed per sample at the "
       "sample's position instead of once per pixel.",
       [](S& f, J v) { f.settings.aa.sampleShading = v.get<bool>(); }},
      {"render.aa.min_sample_shading", Type::Number, dflt(1.0), closed(0, 1),
       "minSampleShading: at least ceil(samples * value) shading invocations per pixel (lavapipe "
       "and the CPU reference: every sample when that is > 1, else one).",
       [](S& f, J v) { f.settings.aa.minSampleShading = v.get<float>(); }},
      {"render.aa.centroid", Type::Bool, dflt(false), any(),
       "Centroid interpolation of every varying: a pixel whose centre is not covered is shaded "
       "at a covered sample (docs/techniques/msaa-and-sample-patterns.md says which).",
       [](S& f, J v) { f.settings.aa.centroid = v.get<bool>(); }},
      {"render.aa.alpha_to_coverage", Type::Bool, dflt(false), any(),
       "Alpha to coverage for MASK materials when more than 1 sample is taken: the alpha covers "
       "sample s iff alpha > s / samples (the lavapipe rule, docs/RENDERING.md) instead of the "
       "alpha_cutoff discard.",
       [](S& f, J v) { f.settings.aa.alphaToCoverage = v.get<bool>(); }},
      {"render.aa.sample_locations", Type::String, dflt("auto"), names<SampleLocationsMode>(),
       "How a non-standard pattern reaches the GPU: VK_EXT_sample_locations (extension), one "
       "pass per sample with a sub-pixel projection offset (emulated), or auto (the extension "
       "when the device has it and its sample location limits take the pattern exactly, else "
       "emulated). pattern standard with auto: plain MSAA.",
       [](S& f, J v) { f.settings.aa.sampleLocations = enumOf<SampleLocationsMode>(v); }},
      {"render.aa.pattern", Type::String, dflt("standard"), names<SamplePattern>(),
       "Sample positions: the spec's standard table, an ordered n x n grid, a rotated grid, "
       "N-rooks, 8-queens, jittered, Poisson disk, or render.aa.positions (custom).",
       [](S& f, J v) { f.settings.aa.pattern = enumOf<SamplePattern>(v); }},
      {"render.aa.positions", Type::Vec2List, kOptional, halfOpen(0, 1),
       "pattern custom: one [x, y] per sample, pixels from the pixel's top-left corner.",
       [](S& f, J v) {
         f.settings.aa.positions.clear();
         for (const json& e : v)
           f.settings.aa.positions.emplace_back(e[0].get<float>(), e[1].get<float>());
       }},
      {"render.aa.seed", Type::Int, dflt(1), atLeast(0),
       "Seed of the random patterns (n_rooks, jittered, poisson).",
       [](S& f, J v) { f.settings.aa.seed = static_cast<uint32_t>(v.get<int>()); }},
  };
}

// The scene file's fields, in docs/SCENE_FORMAT.md's order: render.post, and the environment's
// capture and reflection.
std::vector<Entry> postFields() {
  return {
      {"render.post.method", Type::String, dflt("none"), names<PostMethod>(),
       "Post-processing AA after rasterization: none, FXAA 3.11 (quality) on the sRGB-encoded "
       "image, or SMAA 1x (render.post.smaa.*).",
       [](S& f, J v) { f.settings.post.method = enumOf<PostMethod>(v); }},
      {"render.post.fxaa.preset", Type::Int, dflt(12),
       oneOf({10, 11, 12, 13, 14, 15, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 39}),
       "FXAA_QUALITY__PRESET: search steps along the edge (10: 3 steps ... 39: 12 steps).",
       [](S& f, J v) { f.settings.post.fxaa.preset = v.get<int>(); }},
      {"render.post.fxaa.edge_threshold", Type::Number, dflt(0.166), closed(0, 1),
       "Minimum local contrast, relative to the local luma maximum, that FXAA treats as an edge.",
       [](S& f, J v) { f.settings.post.fxaa.edgeThreshold = v.get<float>(); }},
      {"render.post.fxaa.edge_threshold_min", Type::Number, dflt(0.0833), closed(0, 1),
       "Absolute minimum local contrast FXAA treats as an edge (keeps dark areas untouched).",
       [](S& f, J v) { f.settings.post.fxaa.edgeThresholdMin = v.get<float>(); }},
      {"render.post.fxaa.subpix", Type::Number, dflt(0.75), closed(0, 1),
       "Amount of sub-pixel aliasing removal (0: off, 1: softest).",
       [](S& f, J v) { f.settings.post.fxaa.subpix = v.get<float>(); }},
      {"render.post.fxaa.luma", Type::String, dflt("alpha"), names<FxaaLuma>(),
       "Luma FXAA reads: alpha (Rec. 601 luma of the sRGB-encoded colour, computed in a first "
       "pass) or the green channel.",
       [](S& f, J v) { f.settings.post.fxaa.luma = enumOf<FxaaLuma>(v); }},
      {"render.post.fxaa.debug_edges", Type::Bool, dflt(false), any(),
       "Show the pixels FXAA treats as edges instead of the image: gold for horizontal edges, blue "
       "for vertical ones, the rest as dimmed grey luma.",
       [](S& f, J v) { f.settings.post.fxaa.debugEdges = v.get<bool>(); }},
      {"render.post.smaa.preset", Type::String, dflt("high"), names<SmaaPreset>(),
       "SMAA preset: low (threshold 0.15, 4 search steps), medium (0.1, 8), high (0.1, 16, "
       "diagonal patterns with 8 steps), ultra (0.05, 32, diagonal 16).",
       [](S& f, J v) { f.settings.post.smaa.preset = enumOf<SmaaPreset>(v); }},
      {"render.post.smaa.edge_detection", Type::String, dflt("luma"), names<SmaaEdgeMode>(),
       "SMAA edge detection: luma (Rec. 709 luma of the 8-bit sRGB levels), color (largest "
       "channel difference) or depth (a scene render's depth of sample 0 per pixel; `moire "
       "post` needs --depth).",
       [](S& f, J v) { f.settings.post.smaa.edgeMode = enumOf<SmaaEdgeMode>(v); }},
      {"render.post.smaa.threshold", Type::Number, kOptional, closed(0, 1),
       "SMAA_THRESHOLD override (absent: the preset's); depth edges use a tenth of it.",
       [](S& f, J v) { f.settings.post.smaa.threshold = v.get<float>(); }},
      {"render.post.smaa.max_search_steps", Type::Int, kOptional, closed(1, 32),
       "SMAA_MAX_SEARCH_STEPS override (absent: the preset's); each step covers two pixels.",
       [](S& f, J v) { f.settings.post.smaa.searchSteps = v.get<int>(); }},
      {"render.post.smaa.max_search_steps_diag", Type::Int, kOptional, closed(0, 16),
       "SMAA_MAX_SEARCH_STEPS_DIAG override (absent: the preset's, 0 for low and medium): "
       "staircase cells searched each way for diagonal lines; 0 turns diagonal patterns off.",
       [](S& f, J v) { f.settings.post.smaa.diagSteps = v.get<int>(); }},
      {"render.post.smaa.debug_edges", Type::Bool, dflt(false), any(),
       "Show the edges SMAA detects instead of the image: left edges red, top edges green, both "
       "yellow, the rest dimmed.",
       [](S& f, J v) { f.settings.post.smaa.debugEdges = v.get<bool>(); }},
      {"render.post.taa.sequence", Type::String, dflt("halton"), names<TaaSequence>(),
       "TAA jitter sequence: Halton(2, 3) points 1..length, or the positions of "
       "render.post.taa.pattern with length samples, one per frame (docs/techniques/taa.md).",
       [](S& f, J v) { f.settings.post.taa.sequence = enumOf<TaaSequence>(v); }},
      {"render.post.taa.length", Type::Int, dflt(8), closed(1, 256),
       "Frames before the jitter sequence repeats.",
       [](S& f, J v) { f.settings.post.taa.length = v.get<int>(); }},
      {"render.post.taa.pattern", Type::String, dflt("rgss"), names<SamplePattern>(),
       "sequence pattern: a render.aa.pattern (not custom) whose length positions are the jitter "
       "sequence.",
       [](S& f, J v) { f.settings.post.taa.pattern = enumOf<SamplePattern>(v); }},
      {"render.post.taa.seed", Type::Int, dflt(1), atLeast(0),
       "Seed of the random sequence patterns (n_rooks, jittered, poisson).",
       [](S& f, J v) { f.settings.post.taa.seed = static_cast<uint32_t>(v.get<int>()); }},
      {"render.post.taa.alpha", Type::Number, dflt(0.1), closed(0.01, 1),
       "Weight of the current frame in the exponential blend (out = mix(history, current, "
       "alpha)); the first frame and rejected pixels take the current frame.",
       [](S& f, J v) { f.settings.post.taa.alpha = v.get<float>(); }},
      {"render.post.taa.clip", Type::String, dflt("variance"), names<TaaClip>(),
       "How the history is held to the current 3x3 neighbourhood: clamp (per-channel min / max) "
       "or variance (clip towards the centre of mean +- gamma sigma).",
       [](S& f, J v) { f.settings.post.taa.clip = enumOf<TaaClip>(v); }},
      {"render.post.taa.color_space", Type::String, dflt("ycocg"), names<TaaSpace>(),
       "Colour space of the clamp / clip: rgb or ycocg.",
       [](S& f, J v) { f.settings.post.taa.space = enumOf<TaaSpace>(v); }},
      {"render.post.taa.gamma", Type::Number, dflt(1.0), above(0),
       "clip variance: the box is mean +- gamma standard deviations.",
       [](S& f, J v) { f.settings.post.taa.gamma = v.get<float>(); }},
      {"render.post.taa.depth_tolerance", Type::Number, dflt(0.05), closed(0, 1),
       "Disocclusion: the history is rejected when the reprojected depth lies outside the "
       "previous depths of its 2x2 footprint by more than this fraction.",
       [](S& f, J v) { f.settings.post.taa.depthTolerance = v.get<float>(); }},
      {"render.post.taa.debug", Type::String, dflt("none"), names<TaaDebug>(),
       "Show instead of the resolve: the reprojected history (history), the motion in pixels in "
       "red / green (motion), or the rejected pixels in red (rejected).",
       [](S& f, J v) { f.settings.post.taa.debug = enumOf<TaaDebug>(v); }},
      {"render.camera_path.type", Type::String, dflt("none"), names<CameraPathType>(),
       "How the look-at camera moves over the frames of `moire render --frames N`: none, orbit "
       "(around center) or dolly (from -> to, looking at target).",
       [](S& f, J v) { f.settings.cameraPath.type = enumOf<CameraPathType>(v); }},
      {"render.camera_path.center", Type::Vec3, dflt({0.0, 0.0, 0.0}), any(),
       "orbit: the point circled and looked at.",
       [](S& f, J v) { f.settings.cameraPath.center = vec3(v); }},
      {"render.camera_path.radius", Type::Number, dflt(3.0), above(0),
       "orbit: horizontal distance of the eye from center.",
       [](S& f, J v) { f.settings.cameraPath.radius = v.get<float>(); }},
      {"render.camera_path.height", Type::Number, dflt(1.0), any(),
       "orbit: eye height above center.",
       [](S& f, J v) { f.settings.cameraPath.height = v.get<float>(); }},
      {"render.camera_path.start_degrees", Type::Number, dflt(0.0), any(),
       "orbit: azimuth of frame 0 (0: the eye on +z of center).",
       [](S& f, J v) { f.settings.cameraPath.startDegrees = v.get<float>(); }},
      {"render.camera_path.degrees_per_frame", Type::Number, dflt(1.0), any(),
       "orbit: azimuth step per frame.",
       [](S& f, J v) { f.settings.cameraPath.degreesPerFrame = v.get<float>(); }},
      {"render.camera_path.from", Type::Vec3, dflt({0.0, 1.0, 4.0}), any(),
       "dolly: the eye at frame 0.", [](S& f, J v) { f.settings.cameraPath.from = vec3(v); }},
      {"render.camera_path.to", Type::Vec3, dflt({0.0, 1.0, 2.0}), any(),
       "dolly: the eye at frame frames - 1 and after.",
       [](S& f, J v) { f.settings.cameraPath.to = vec3(v); }},
      {"render.camera_path.target", Type::Vec3, dflt({0.0, 0.0, 0.0}), any(),
       "dolly: the point looked at.", [](S& f, J v) { f.settings.cameraPath.target = vec3(v); }},
      {"render.camera_path.frames", Type::Int, dflt(16), atLeast(1),
       "dolly: frames from `from` to `to`.",
       [](S& f, J v) { f.settings.cameraPath.frames = v.get<int>(); }},
      {"render.post.overlay", Type::Bool, dflt(false), any(),
       "A HUD label naming the post method, composited after the AA pass so it is not blurred.",
       [](S& f, J v) { f.settings.post.overlay = v.get<bool>(); }},
      // Environment probes and the ray-traced reflection reference (core/probe.hpp).
      {"render.environment.source", Type::String, dflt("file"), names<EnvSource>(),
       "What a reflective material reflects: file (render.environment.map, or the background "
       "colour) or probe (a cube map rendered from the scene at the object's probe point, "
       "without the object, every render).",
       [](S& f, J v) { f.settings.probe.source = enumOf<EnvSource>(v); }},
      {"render.environment.probe_point", Type::Vec3, kOptional, any(),
       "Where the probe cube is captured, world space (absent: each reflective object's world "
       "bounding-box centre).",
       [](S& f, J v) { f.settings.probe.point = vec3(v); }},
      {"render.environment.probe_size", Type::Int, dflt(128), closed(1, 4096),
       "Face size of the probe cube in texels.",
       [](S& f, J v) { f.settings.probe.size = v.get<int>(); }},
      {"render.environment.reflection", Type::String, dflt("lookup"), names<ReflectionMethod>(),
       "How the reflected ray r = reflect(v, n) finds its colour: lookup (the environment map "
       "in direction r) or raytrace (r traced into the scene through a BVH, the environment on a "
       "miss; CPU reference only: the GPU path refuses it).",
       [](S& f, J v) { f.settings.probe.reflection = enumOf<ReflectionMethod>(v); }},
  };
}

// The scene file's fields, in docs/SCENE_FORMAT.md's order: render.texture.
std::vector<Entry> textureFields() {
  return {
      {"render.texture.interpolation", Type::String, kOptional, names<TexInterpolation>(),
       "Texture coordinate interpolation: perspective-correct (absent) or affine in screen space "
       "(GLSL noperspective).",
       [](S& f, J v) { f.settings.texture.interpolation = enumOf<TexInterpolation>(v); }},
      {"render.texture.wrap_u", Type::String, kOptional, names<AddressMode>(),
       "Overrides the glTF sampler's wrapS (mirror_clamp_to_edge needs the device feature "
       "samplerMirrorClampToEdge).",
       [](S& f, J v) { f.settings.texture.wrapU = enumOf<AddressMode>(v); }},
      {"render.texture.wrap_v", Type::String, kOptional, names<AddressMode>(),
       "Overrides the glTF sampler's wrapT.",
       [](S& f, J v) { f.settings.texture.wrapV = enumOf<AddressMode>(v); }},
      {"render.texture.border_color", Type::String, kOptional, names<BorderColor>(),
       "Border colour of clamp_to_border (absent: transparent_black).",
       [](S& f, J v) { f.settings.texture.borderColor = enumOf<BorderColor>(v); }},
      {"render.texture.mag_filter", Type::String, kOptional, names<Filter>(),
       "Overrides the glTF sampler's magFilter.",
       [](S& f, J v) { f.settings.texture.magFilter = enumOf<Filter>(v); }},
      {"render.texture.min_filter", Type::String, kOptional, names<MinFilterMode>(),
       "Overrides the glTF sampler's minFilter (linear_mip_linear = trilinear; the non-mipmapped "
       "ones use level 0 only).",
       [](S& f, J v) { f.settings.texture.minFilter = enumOf<MinFilterMode>(v); }},
      {"render.texture.lod_bias", Type::Number, kOptional, closed(-16, 16),
       "mipLodBias, added to the computed LOD before the clamp.",
       [](S& f, J v) { f.settings.texture.lodBias = v.get<float>(); }},
      {"render.texture.min_lod", Type::Number, kOptional, closed(0, 1000),
       "minLod: the LOD is clamped to at least this.",
       [](S& f, J v) { f.settings.texture.minLod = v.get<float>(); }},
      {"render.texture.max_lod", Type::Number, kOptional, closed(0, 1000),
       "maxLod: the LOD is clamped to at most this (must be >= min_lod).",
       [](S& f, J v) { f.settings.texture.maxLod = v.get<float>(); }},
      {"render.texture.max_anisotropy", Type::Int, kOptional, closed(1, 16),
       "Hardware anisotropic filtering (1: off); clamped to the device's maxSamplerAnisotropy, "
       "with a note on stderr.",
       [](S& f, J v) { f.settings.texture.maxAnisotropy = v.get<int>(); }},
      {"render.texture.filter_impl", Type::String, kOptional, names<FilterImpl>(),
       "hardware (absent): the sampler filters; shader: render.texture.filter, written with "
       "texelFetch in the shader.",
       [](S& f, J v) { f.settings.texture.filterImpl = enumOf<FilterImpl>(v); }},
      {"render.texture.filter", Type::String, kOptional, names<TextureFilter>(),
       "The shader-side filter (filter_impl = shader; absent: trilinear). ground_truth: the box "
       "integral over the pixel by stratified jittered magnification lookups (256 to 65536, "
       "standard error target 5e-4, reported), CPU backend only, whatever filter_impl. "
       "anisotropic_lod: anisotropic's N = ceil(eta) probes at lambda = log2(rho_max / eta), "
       "each one textureLod through the material's sampler (its anisotropy off; bias and "
       "clamp from it), faster than anisotropic's texelFetch probes on lavapipe.",
       [](S& f, J v) { f.settings.texture.filter = enumOf<TextureFilter>(v); }},
      {"render.texture.debug", Type::String, kOptional, names<TextureDebug>(),
       "Visualise instead of shading: the mip level, the anisotropy ratio or texels per pixel.",
       [](S& f, J v) { f.settings.texture.debug = enumOf<TextureDebug>(v); }},
      {"render.texture.mip_generation", Type::String, kOptional, names<MipGeneration>(),
       "How the GPU builds mip chains: blit (absent; a vkCmdBlitImage chain) or compute "
       "(shaders/mip_downsample.comp with mip_filter). Scene-wide; the CPU builds the same chain.",
       [](S& f, J v) { f.settings.texture.mipGeneration = enumOf<MipGeneration>(v); }},
      {"render.texture.mip_filter", Type::String, kOptional, names<MipFilter>(),
       "The compute chain's filter (mip_generation = compute only): box (absent; exact area "
       "average, 3 taps on odd sizes) or lanczos (Lanczos-3 windowed sinc).",
       [](S& f, J v) { f.settings.texture.mipFilter = enumOf<MipFilter>(v); }},
      // render.environment (docs/techniques/environment-maps.md "Reflective materials and the
      // background").
  };
}

// The scene file's fields, in docs/SCENE_FORMAT.md's order: render.environment's map, render.debug,
// render.target_format.
std::vector<Entry> environmentFields() {
  return {
      {"render.environment.map", Type::String, kOptional, any(),
       "Environment map file, relative to the scene file's folder (.hdr, .exr, .png): lat-long "
       "2:1, sphere square, paraboloid 2:1 (front left, back right), cube as six files (a path "
       "with {face}: px nx py ny pz nz), a 4:3 horizontal cross or OpenEXR's N x 6N cube layout. "
       "Reflective materials (materials.<name>.reflection) reflect it; absent: they reflect the "
       "background colour.",
       [](S& f, J v) { f.settings.environment.file = v.get<std::string>(); }},
      {"render.environment.type", Type::String, kOptional, names<EnvMapType>(),
       "The map's parameterization; absent: the OpenEXR envmap attribute, else the image's shape "
       "(N x 6N or {face}: cube, 4:3: cross, 2:1: lat-long, square: sphere).",
       [](S& f, J v) { f.settings.environment.type = enumOf<EnvMapType>(v); }},
      {"render.environment.sphere_direction", Type::Vec3, dflt({0.0, 0.0, 1.0}), nonZero(),
       "Sphere maps: the direction from the mirror ball towards the camera that photographed it "
       "(the map's centre), world space.",
       [](S& f, J v) { f.settings.environment.sphere.toViewer = vec3(v); }},
      {"render.environment.sphere_up", Type::Vec3, dflt({0.0, 1.0, 0.0}), nonZero(),
       "Sphere maps: the image's up direction, world space (not parallel to sphere_direction).",
       [](S& f, J v) { f.settings.environment.sphere.up = vec3(v); }},
      {"render.environment.intensity", Type::Number, dflt(1.0), nonNegative(),
       "Multiplies every environment lookup (reflections and background), linear.",
       [](S& f, J v) { f.settings.environment.intensity = v.get<float>(); }},
      {"render.environment.background", Type::Bool, dflt(false), any(),
       "Draw the environment (LOD 0, along each pixel's view ray) instead of the clear colour; "
       "needs render.environment.map.",
       [](S& f, J v) { f.settings.environment.background = v.get<bool>(); }},
      {"render.environment.cube_lookup", Type::String, dflt("native"), names<CubeLookup>(),
       "Cube maps: native (a cube image view, seamless filtering across faces) or faces (the "
       "spec's face selection written out in the shader, then a 2D fetch clamped at each face's "
       "edges: shows the math, seams visible when blurred).",
       [](S& f, J v) { f.settings.environment.cubeLookup = enumOf<CubeLookup>(v); }},
      // render.environment.lighting (docs/techniques/image-based-lighting.md).
      {"render.environment.lighting.enabled", Type::Bool, dflt(false), any(),
       "Light render.shading = pbr materials with the environment: diffuse irradiance and "
       "GGX-prefiltered specular with the split-sum table, baked from render.environment.map on "
       "each path; replaces light.ambient's constant term (the directional light stays).",
       [](S& f, J v) { f.settings.environment.lighting.enabled = v.get<bool>(); }},
      {"render.environment.lighting.intensity", Type::Number, dflt(1.0), nonNegative(),
       "Multiplies the precomputed lighting (linear).",
       [](S& f, J v) { f.settings.environment.lighting.intensity = v.get<float>(); }},
      {"render.environment.lighting.rotation", Type::Number, dflt(0.0), any(),
       "Turns the environment about +y by this many degrees (right-handed) for the lighting.",
       [](S& f, J v) { f.settings.environment.lighting.rotationDeg = v.get<float>(); }},
      {"render.environment.lighting.irradiance", Type::String, dflt("sh9"), names<IrradianceMode>(),
       "The diffuse term's irradiance: sh9 (9 spherical-harmonic coefficients, Ramamoorthi & "
       "Hanrahan 2001) or cube (the irradiance cube map, an exact quadrature).",
       [](S& f, J v) { f.settings.environment.lighting.irradiance = enumOf<IrradianceMode>(v); }},
      {"render.environment.lighting.source_size", Type::Int, dflt(128), closed(1, 2048),
       "Face size of the source cube the map is resampled to (a power of two).",
       [](S& f, J v) { f.settings.environment.lighting.sourceSize = v.get<int>(); }},
      {"render.environment.lighting.irradiance_size", Type::Int, dflt(32), closed(1, 256),
       "Face size of the irradiance cube (a power of two).",
       [](S& f, J v) { f.settings.environment.lighting.irradianceSize = v.get<int>(); }},
      {"render.environment.lighting.specular_size", Type::Int, dflt(128), closed(4, 2048),
       "Face size of the specular chain's level 0 (a power of two); one roughness per level "
       "down to 4 x 4.",
       [](S& f, J v) { f.settings.environment.lighting.specularSize = v.get<int>(); }},
      {"render.environment.lighting.specular_samples", Type::Int, dflt(128), closed(1, 65536),
       "GGX importance samples per specular texel (filtered importance sampling).",
       [](S& f, J v) { f.settings.environment.lighting.specularSamples = v.get<int>(); }},
      {"render.environment.lighting.lut_size", Type::Int, dflt(64), closed(2, 1024),
       "The split-sum table is lut_size x lut_size (n.v by roughness).",
       [](S& f, J v) { f.settings.environment.lighting.lutSize = v.get<int>(); }},
      {"render.environment.lighting.lut_samples", Type::Int, dflt(512), closed(1, 65536),
       "GGX importance samples per table texel.",
       [](S& f, J v) { f.settings.environment.lighting.lutSamples = v.get<int>(); }},
      // The distortion heat map.
      {"render.debug", Type::String, dflt("none"), names<DebugView>(),
       "Paint every triangle by the distortion of its UV set (the base colour texture's "
       "TEXCOORD_n) instead of shading: angle distortion, area distortion, Sander's L2 or "
       "L-infinity stretch, through a fixed ramp (docs/techniques/projection-mappings.md, "
       "\"Distortion heat map\").",
       [](S& f, J v) { f.settings.debug = enumOf<DebugView>(v); }},
      {"render.target_format", Type::String, dflt("rgba32f"), names<TargetFormat>(),
       "The GPU path's colour target: rgba32f (where parity is judged) or rgba16f (half the "
       "bytes per pass for display and speed; values rounded to half precision, "
       "docs/techniques/gpu-frame.md). The CPU reference always uses 32-bit floats.",
       [](S& f, J v) { f.settings.targetFormat = enumOf<TargetFormat>(v); }},
      {"render.shading", Type::String, dflt("lambert"), names<ShadingModel>(),
       "How lit materials respond to the light: lambert (base colour x (ambient + n.l), "
       "docs/RENDERING.md) or pbr (the glTF 2.0 metallic-roughness BRDF of Appendix B, "
       "docs/techniques/pbr-materials.md). Emission and KHR_materials_unlit apply under both.",
       [](S& f, J v) { f.settings.shading = enumOf<ShadingModel>(v); }},
      {"render.normal_maps", Type::Bool, dflt(true), any(),
       "Shade lit materials with their glTF normalTexture (tangent-space normal mapping, glTF or "
       "generated tangents, under both shading models; docs/techniques/pbr-materials.md), or "
       "leave it out to see what it adds.",
       [](S& f, J v) { f.settings.normalMaps = v.get<bool>(); }},
  };
}

// THE table of the scene file's fields. One entry per field; the order is the order of
// docs/SCENE_FORMAT.md's table.
const std::vector<Entry>& fieldTable() {
  static const std::vector<Entry> kFields = [] {
    std::vector<Entry> all;
    for (auto part :
         {imageCameraLightFields, aaFields, postFields, textureFields, environmentFields}) {
      std::vector<Entry> p = part();
      all.insert(all.end(), std::make_move_iterator(p.begin()), std::make_move_iterator(p.end()));
    }
    return all;
  }();
  return kFields;
}

const Entry* findField(const std::string& path) {
  for (const Entry& f : fieldTable())
    if (path == f.path) return &f;
  return nullptr;
}

const std::vector<std::string>& scenePaths() {
  static const std::vector<std::string> paths = pathsOf(fieldTable());
  return paths;
}

std::string childrenOf(const std::string& prefix) {
  return schema::childrenOf(scenePaths(), prefix);
}

// The deepest group a dotted key lies in ("" = the top level): where an unknown key's siblings are.
std::string enclosingGroup(std::string key) {
  while (!key.empty() && !isGroup(scenePaths(), key)) {
    const size_t dot = key.rfind('.');
    key = dot == std::string::npos ? "" : key.substr(0, dot);
  }
  return key;
}

// Where a value came from, for messages: the file, or a `--set` override.
struct Context {
  std::string file;
  std::map<std::string, std::string> overrideOf;  // field path -> the override text

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    auto it = overrideOf.find(path);
    throw InputError(
        file, path,
        it == overrideOf.end() ? message : message + " (from --set " + it->second + ")");
  }
  Fail reporter() const {
    return [this](const std::string& path, const std::string& message) { fail(path, message); };
  }
};

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// An override value: JSON first; vectors also as "1,2,3"; otherwise the plain text (string fields
// always take the text, so `--set gltf=123.gltf` or `gltf=42` name files, not numbers).
json parseOverrideValue(const std::string& text, Type type) {
  json parsed;
  bool isJson = true;
  try {
    parsed = json::parse(text);
  } catch (const json::exception&) {
    isJson = false;
  }
  if (type == Type::String) return isJson && parsed.is_string() ? parsed : json(text);
  if (isJson) return parsed;
  if ((type == Type::Vec3 || type == Type::Vec4) && text.find(',') != std::string::npos) {
    json arr = json::array();
    for (const std::string& part : splitPath(text, ',')) {
      const std::string t = trim(part);
      char* end = nullptr;
      const double d = std::strtod(t.c_str(), &end);
      if (t.empty() || end != t.c_str() + t.size()) return json(text);
      arr.push_back(d);
    }
    return arr;
  }
  return json(text);
}

void applyOverride(json& doc, const std::string& text, Context& ctx) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(ctx.file, text, "malformed override \"" + text + "\"; expected key=value");
  const std::string key = trim(text.substr(0, eq));
  const Entry* f = findField(key);
  if (!f)
    throw InputError(ctx.file, key,
                     "unknown field (from --set " + text +
                         "); known fields here: " + childrenOf(enclosingGroup(key)));
  ctx.overrideOf[key] = text;
  json* cur = &doc;
  std::string path;
  const std::vector<std::string> parts = splitPath(key);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    path += (i ? "." : "") + parts[i];
    json& next = (*cur)[parts[i]];
    if (next.is_null()) next = json::object();
    if (!next.is_object())
      ctx.fail(path,
               "expected an object with fields " + childrenOf(path) + ", got " + fmtJson(next));
    cur = &next;
  }
  (*cur)[parts.back()] = parseOverrideValue(text.substr(eq + 1), f->type);
}

// render.environment: the map, read here so that every command (render, bench, the viewer)
// gets it and a bad file is reported under its field. Relative file-given paths are relative to
// the scene file's folder, override-given ones to the working directory (as "gltf").
void loadEnvironment(EnvironmentSettings& env, const fs::path& base, const Context& ctx) {
  const SphereFrame& sf = env.sphere;
  if (glm::length(glm::cross(glm::normalize(sf.up), glm::normalize(sf.toViewer))) < 1e-4f)
    ctx.fail("render.environment.sphere_up", "must not be parallel to sphere_direction");
  checkIblSettings(env.lighting, ctx.file);  // the power-of-two sizes, as one InputError
  if (env.file.empty()) {
    if (env.lighting.enabled)
      ctx.fail("render.environment.lighting.enabled", "needs render.environment.map");
    if (env.background) ctx.fail("render.environment.background", "needs render.environment.map");
    if (env.type) ctx.fail("render.environment.type", "needs render.environment.map");
    return;
  }
  const fs::path p(env.file);
  if (p.is_relative() && !base.empty() && !ctx.overrideOf.count("render.environment.map"))
    env.file = (base / p).string();
  try {
    auto map = std::make_shared<EnvMap>(readEnvMap(env.file, env.type));
    map->sphere = env.sphere;
    env.map = std::move(map);
  } catch (const InputError& e) {
    ctx.fail("render.environment.map", e.what());
  }
}

// --set materials.NAME.BLOCK.FIELD=value: the value as JSON, else plain text (the block's own
// parser checks it when the glTF is loaded).
void applyMaterialOverride(json& materials, const std::string& text, Context& ctx) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(ctx.file, text, "malformed override \"" + text + "\"; expected key=value");
  const std::string key = trim(text.substr(0, eq));
  const std::vector<std::string> parts = splitPath(key);
  if (parts.size() < 4)
    throw InputError(
        ctx.file, key,
        "a material override is materials.NAME.BLOCK.FIELD=value (from --set " + text + ")");
  ctx.overrideOf[key] = text;
  if (!materials.is_object()) ctx.fail("materials", "expected an object");
  json* cur = &materials;
  for (size_t i = 1; i + 1 < parts.size(); ++i) {
    json& next = (*cur)[parts[i]];
    if (next.is_null()) next = json::object();
    if (!next.is_object()) ctx.fail(key, "expected an object at " + parts[i]);
    cur = &next;
  }
  const std::string value = text.substr(eq + 1);
  json v = json::parse(value, nullptr, false);
  (*cur)[parts.back()] = v.is_discarded() ? json(value) : v;
}

// materials: {"<name>" | "*": {"<block>": {...}}}. The blocks' fields are checked by each
// block's parser at load, against the material they apply to.
void checkMaterials(const json& materials, const Context& ctx) {
  if (!materials.is_object())
    ctx.fail("materials",
             "expected an object keyed by material name (or \"*\"), got " + fmtJson(materials));
  for (const auto& [name, blocks] : materials.items()) {
    const std::string path = "materials." + name;
    if (name.empty()) ctx.fail(path, "a material name must not be empty");
    if (!blocks.is_object()) ctx.fail(path, "expected an object of blocks, got " + fmtJson(blocks));
    for (const auto& [block, value] : blocks.items()) {
      const std::vector<std::string>& known = materialBlockNames();
      if (std::find(known.begin(), known.end(), block) == known.end()) {
        ctx.fail(path + "." + block, unknownBlockMessage(known));
      }
      if (!value.is_object())
        ctx.fail(path + "." + block, "expected an object, got " + fmtJson(value));
    }
  }
}

// `gltfBase`: the folder a relative, file-given "gltf" is relative to. Override-given paths are
// command-line paths, relative to the working directory like every other argument.
// render.post.taa.sequence = pattern: the pattern must have `length` positions of its own.
void checkTaa(const TaaSettings& taa, const Context& ctx) {
  if (taa.sequence != TaaSequence::Pattern) return;
  if (taa.pattern == SamplePattern::Custom)
    ctx.fail("render.post.taa.pattern", "custom has no positions of its own for the sequence");
  try {
    (void)taaSequence(taa);
  } catch (const std::invalid_argument& e) {
    ctx.fail("render.post.taa.pattern", std::string(e.what()) + " (render.post.taa.length = " +
                                            std::to_string(taa.length) + ")");
  }
}

SceneFile parseDocument(json doc, const std::string& file, const fs::path& gltfBase,
                        const std::vector<std::string>& overrides) {
  Context ctx{file, {}};
  if (!doc.is_object())
    throw InputError(file, "",
                     "a scene file is a JSON object, got " + std::string(doc.type_name()));
  // The materials block is keyed by material names, which only the glTF knows: it is checked
  // for shape here and applied by the glTF loader (loadSceneGltf).
  json materials = json::object();
  if (auto it = doc.find("materials"); it != doc.end()) {
    materials = std::move(*it);
    doc.erase(it);
  }
  for (const std::string& o : overrides) {
    if (o.rfind("materials.", 0) == 0) {
      applyMaterialOverride(materials, o, ctx);
      continue;
    }
    applyOverride(doc, o, ctx);
  }
  checkMaterials(materials, ctx);

  SceneFile out;
  out.path = file;
  out.materials.file = file;
  // dump() throws type_error 316 on a string that is not UTF-8: a --set key or value can be any
  // bytes (found by the CI fuzz run of the scene-file target). glTF names are UTF-8 (glTF 2.0
  // 3.1: the JSON is UTF-8), so such a name could match no material anyway.
  if (!materials.empty()) {
    try {
      out.materials.json = materials.dump();
    } catch (const json::type_error&) {
      ctx.fail("materials", "a material name, block or value is not valid UTF-8");
    }
  }
  schema::read(fieldTable(), doc, out, ctx.reporter());

  const CameraSettings& cam = out.settings.camera;
  if (cam.znear && cam.zfar && !(*cam.zfar > *cam.znear))
    ctx.fail("camera.far", "value " + fmtNumber(*cam.zfar) + " must be greater than camera.near (" +
                               fmtNumber(*cam.znear) + ")");

  const TextureSettings& tex = out.settings.texture;
  if (tex.minLod && tex.maxLod && !(*tex.maxLod >= *tex.minLod))
    ctx.fail("render.texture.max_lod", "value " + fmtNumber(*tex.maxLod) +
                                           " must be >= render.texture.min_lod (" +
                                           fmtNumber(*tex.minLod) + ")");
  if (tex.mipFilter && tex.mipGeneration != MipGeneration::Compute)
    ctx.fail("render.texture.mip_filter",
             "is used only with render.texture.mip_generation compute");

  // render.aa.pattern must be able to have render.aa.samples samples.
  const AaSettings& aa = out.settings.aa;
  if (aa.method == AaMethod::Csaa) {
    if (aa.colorSamples >= aa.samples)
      ctx.fail("render.aa.color_samples",
               std::to_string(aa.colorSamples) + " must be fewer than render.aa.samples (" +
                   std::to_string(aa.samples) + ") for csaa; equal counts are msaa");
    if (aa.sampleShading)
      ctx.fail("render.aa.sample_shading",
               "csaa shades once per pixel; sample shading gives every sample its own colour");
  }
  if (aa.pattern == SamplePattern::Custom && aa.positions.empty())
    ctx.fail("render.aa.positions", "pattern custom needs render.aa.positions");
  if (aa.pattern != SamplePattern::Custom && !aa.positions.empty())
    ctx.fail("render.aa.positions", "is used only with render.aa.pattern custom");
  try {
    (void)samplePattern(aa);
  } catch (const std::invalid_argument& e) {
    ctx.fail(aa.pattern == SamplePattern::Custom ? "render.aa.positions" : "render.aa.pattern",
             std::string(e.what()) + " (render.aa.samples = " + std::to_string(aa.samples) + ")");
  }

  checkTaa(out.settings.post.taa, ctx);

  loadEnvironment(out.settings.environment, gltfBase, ctx);

  // Not lexically normalised: "a/../b" differs from "b" when a is a symlink.
  const fs::path gltf(out.gltfPath);
  if (gltf.is_relative() && !gltfBase.empty() && !ctx.overrideOf.count("gltf"))
    out.gltfPath = (gltfBase / gltf).string();
  return out;
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

const std::vector<std::string>& materialBlockNames() {
  // One entry per feature with a material block (docs/SCENE_FORMAT.md).
  static const std::vector<std::string> names = {
      "texture",     // render.texture fields (parseTextureOverrides)
      "lightmap",    // light maps (gltf_loader.cpp lightmapOf)
      "mapping",     // projection mappings (io/mapping_block.hpp)
      "reflection",  // environment mapping: factor, roughness (io/reflection_block.hpp)
      "special",     // special texture maps (io/special_block parseSpecialBlock)
      "emissive",    // emission: factor, strength (io/emissive_block.hpp)
      "procedural",  // procedural textures (io/procedural_block parseProceduralBlock)
      "relief",      // relief mapping (io/relief_block parseReliefBlock)
  };
  return names;
}

SceneFile parseSceneFile(const std::string& jsonText, const std::string& path,
                         const std::vector<std::string>& overrides) {
  json doc;
  try {
    doc = json::parse(jsonText);
  } catch (const json::parse_error& e) {
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line 3, column 5:
    // ..."; keep the part after the tag.
    std::string msg = e.what();
    const size_t tag = msg.find("] ");
    if (tag != std::string::npos) msg = msg.substr(tag + 2);
    // e.byte is nlohmann's 1-based position of the character it stopped at.
    throw InputError(
        path, "",
        "invalid JSON at byte " + std::to_string(e.byte == 0 ? 0 : e.byte - 1) + ": " + msg);
  } catch (const json::exception& e) {
    // Not a syntax error but still the parser's: a number out of double's range
    // (out_of_range.406, "number overflow parsing '1E400'"; found by the scene-file fuzzer).
    std::string msg = e.what();
    const size_t tag = msg.find("] ");
    if (tag != std::string::npos) msg = msg.substr(tag + 2);
    throw InputError(path, "", "invalid JSON: " + msg);
  }
  return parseDocument(std::move(doc), path, fs::path(path).parent_path(), overrides);
}

SceneFile loadSceneFile(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "file not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "not a regular file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(path, "", "cannot read the file");
  return parseSceneFile(text.str(), path, overrides);
}

SceneFile sceneFileForGltf(const std::string& gltfPath, const std::vector<std::string>& overrides) {
  // The glTF came from the command line: no scene file, no folder to resolve against.
  return parseDocument(json{{"gltf", gltfPath}}, "", fs::path(), overrides);
}

SceneFile loadSceneOrGltf(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string ext = lowerExtension(path);
  if (ext == ".json") return loadSceneFile(path, overrides);
  if (ext == ".gltf" || ext == ".glb") return sceneFileForGltf(path, overrides);
  throw InputError(path, "",
                   "unsupported input \"" + ext +
                       "\": expected a scene file (.json) or a glTF model (.gltf, .glb)");
}

std::string sceneFormatMarkdownTable() {
  return markdownTable(fieldTable(), false);
}

TextureSettings parseTextureOverrides(const std::string& jsonText, const std::string& file,
                                      const std::string& field) {
  json obj;
  try {
    obj = json::parse(jsonText);
  } catch (const json::exception&) {  // syntax, or a number out of range (out_of_range.406)
    throw InputError(file, field, "invalid JSON");
  }
  if (!obj.is_object())
    throw InputError(file, field, "expected an object with fields " + childrenOf("render.texture"));
  // The same table and checks as a scene file's render.texture, reported under `field`.
  try {
    const TextureSettings t =
        parseDocument(json{{"gltf", "-"}, {"render", {{"texture", obj}}}}, "", fs::path(), {})
            .settings.texture;
    // A texture's mip chain is shared by every material that uses its image.
    if (t.mipGeneration || t.mipFilter)
      // Reported as file + field + ".mip_*" by the catch below.
      throw InputError(
          "", t.mipGeneration ? "render.texture.mip_generation" : "render.texture.mip_filter",
          "is scene-wide: set it in render.texture");
    return t;
  } catch (const InputError& e) {
    const std::string prefix = "render.texture";
    std::string sub = e.field();
    sub = sub.rfind(prefix, 0) == 0 ? sub.substr(prefix.size()) : "." + sub;
    const std::string msg = std::string(e.what()).substr(e.field().size() + 2);
    throw InputError(file, field + sub, msg);
  }
}

std::vector<SceneFieldInfo> sceneFieldSchema() {
  std::vector<SceneFieldInfo> out;
  for (const Entry& f : fieldTable()) {
    SceneFieldInfo i;
    i.path = f.path;
    i.type = static_cast<SceneFieldInfo::Type>(f.type);
    if (f.def.kind == Default::Value) i.defaultJson = f.def.value.dump();
    i.required = f.def.kind == Default::Required;
    i.hasLo = f.check.lo.has_value();
    i.hasHi = f.check.hi.has_value();
    i.lo = f.check.lo.value_or(0.0);
    i.hi = f.check.hi.value_or(0.0);
    i.loOpen = f.check.loOpen;
    i.hiOpen = f.check.hiOpen;
    i.oneOf = f.check.oneOf;
    i.names = f.check.names;
    i.doc = f.doc;
    out.push_back(std::move(i));
  }
  return out;
}

std::vector<std::string> sceneFieldPaths() {
  std::vector<std::string> out;
  for (const Entry& f : fieldTable()) out.emplace_back(f.path);
  return out;
}

}  // namespace moire

// The scene-file parser. Every field lives in one table (schema() below): its dotted path, type,
// default, allowed values, documentation and the line that stores it into SceneFile. Validation,
// defaults, `--set` overrides and docs/SCENE_FORMAT.md's table are all driven by that table, so a
// new setting is one entry there (plus its member in core/settings.hpp).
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
#include "io/envmap_io.hpp"

namespace moire {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

enum class Type { Int, Number, Bool, String, Vec3, Vec4, Vec2List };
// sceneFieldSchema() converts by value: the public enum lists the same names in the same order.
static_assert(static_cast<int>(Type::Vec2List) == static_cast<int>(SceneFieldInfo::Type::Vec2List));

// Allowed values of a number, or of each component of a vector.
struct Check {
  std::optional<double> lo, hi;
  bool loOpen = false, hiOpen = false;  // exclusive bounds
  std::vector<int> oneOf;               // non-empty: the value must be one of these
  bool nonZero = false;                 // vectors: not all components zero
  std::vector<std::string> names;       // strings: non-empty: the value must be one of these
};

Check any() {
  return {};
}
Check atLeast(double lo) {
  return {lo, std::nullopt, false, false, {}, false};
}
Check above(double lo) {
  return {lo, std::nullopt, true, false, {}, false};
}
Check closed(double lo, double hi) {
  return {lo, hi, false, false, {}, false};
}
Check open(double lo, double hi) {
  return {lo, hi, true, true, {}, false};
}
Check oneOf(std::vector<int> v) {
  return {std::nullopt, std::nullopt, false, false, v, false};
}
Check nonZero() {
  return {std::nullopt, std::nullopt, false, false, {}, true};
}
Check nonNegative() {
  return atLeast(0.0);
}
Check halfOpen(double lo, double hi) {
  return {lo, hi, false, true, {}, false};
}
Check oneOfNames(std::vector<std::string> v) {
  Check c;
  c.names = std::move(v);
  return c;
}

// The position of a string field's value in its oneOfNames list (validated before apply).
int nameIndex(const Check& c, const json& v) {
  const auto it = std::find(c.names.begin(), c.names.end(), v.get<std::string>());
  return static_cast<int>(it - c.names.begin());
}

// What happens when a field is absent.
struct Default {
  enum Kind { Value, Optional, Required } kind;
  json value;
};
Default dflt(json v) {
  return {Default::Value, std::move(v)};
}
const Default kOptional{Default::Optional, json()};
const Default kRequired{Default::Required, json()};

using Apply = void (*)(SceneFile&, const json&);

struct Field {
  const char* path;
  Type type;
  Default def;
  Check check;
  const char* doc;
  Apply apply;
};

glm::vec3 vec3(const json& v) {
  return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
}
glm::vec4 vec4(const json& v) {
  return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>(), v[3].get<float>()};
}

using S = SceneFile;
using J = const json&;

// Name lists of the enum-valued strings, in enum order (PostMethod, FxaaLuma).
const Check& fxaaMethodCheck() {
  static const Check c = oneOfNames({"none", "fxaa", "smaa"});
  return c;
}
const Check& smaaPresetCheck() {  // SmaaPreset order
  static const Check c = oneOfNames({"low", "medium", "high", "ultra"});
  return c;
}
const Check& smaaEdgeCheck() {  // SmaaEdgeMode order
  static const Check c = oneOfNames({"luma", "color", "depth"});
  return c;
}
// render.environment.source and .reflection, in EnvSource / ReflectionMethod order.
const Check& envSourceCheck() {
  static const Check c = oneOfNames({"file", "probe"});
  return c;
}
const Check& reflectionMethodCheck() {
  static const Check c = oneOfNames({"lookup", "raytrace"});
  return c;
}
const Check& fxaaLumaCheck() {
  static const Check c = oneOfNames({"alpha", "green"});
  return c;
}

// render.aa: name lists in enum order (core/settings.hpp AaMethod, SampleLocationsMode,
// SamplePattern).
const Check& aaMethodCheck() {
  static const Check c = oneOfNames({"none", "msaa", "fsaa", "csaa"});
  return c;
}
const Check& aaLocationsCheck() {
  static const Check c = oneOfNames({"auto", "extension", "emulated"});
  return c;
}
const Check& aaPatternCheck() {
  static const Check c = oneOfNames(samplePatternNames());
  return c;
}
// render.texture: name lists in enum order (core/texture_settings.hpp, core/sampler.hpp).
const Check& texInterpolationCheck() {
  static const Check c = oneOfNames({"perspective", "affine"});
  return c;
}
const Check& texWrapCheck() {
  static const Check c = oneOfNames(
      {"repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border", "mirror_clamp_to_edge"});
  return c;
}
const Check& texBorderCheck() {
  static const Check c = oneOfNames({"transparent_black", "opaque_black", "opaque_white"});
  return c;
}
const Check& texMagCheck() {
  static const Check c = oneOfNames({"nearest", "linear"});
  return c;
}
const Check& texMinCheck() {
  static const Check c =
      oneOfNames({"nearest", "linear", "nearest_mip_nearest", "linear_mip_nearest",
                  "nearest_mip_linear", "linear_mip_linear"});
  return c;
}
const Check& texImplCheck() {
  static const Check c = oneOfNames({"hardware", "shader"});
  return c;
}
const Check& texFilterCheck() {
  static const Check c = oneOfNames({"nearest", "bilinear", "trilinear", "anisotropic", "ewa",
                                     "ground_truth", "anisotropic_lod"});
  return c;
}
const Check& texDebugCheck() {
  static const Check c = oneOfNames({"none", "mip_level", "anisotropy", "texel_density"});
  return c;
}
const Check& debugViewCheck() {  // DebugView order
  static const Check c =
      oneOfNames({"none", "distortion_angle", "distortion_area", "stretch_l2", "stretch_linf"});
  return c;
}
const Check& targetFormatCheck() {  // TargetFormat order
  static const Check c = oneOfNames({"rgba32f", "rgba16f"});
  return c;
}
const Check& mipGenerationCheck() {
  static const Check c = oneOfNames({"blit", "compute"});
  return c;
}
const Check& mipFilterCheck() {
  static const Check c = oneOfNames({"box", "lanczos"});
  return c;
}
// render.environment: in EnvMapType and CubeLookup order (core/envmap.hpp, core/environment.hpp).
const Check& envTypeCheck() {
  static const Check c = oneOfNames({"latlong", "sphere", "cube", "paraboloid"});
  return c;
}
const Check& cubeLookupCheck() {
  static const Check c = oneOfNames({"native", "faces"});
  return c;
}
template <class E>
E nameOf(const Check& c, J v) {
  return static_cast<E>(nameIndex(c, v));
}

// THE schema. One entry per field; the order is the order of docs/SCENE_FORMAT.md's table.
const std::vector<Field>& schema() {
  static const std::vector<Field> kFields = {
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
      {"render.aa.samples", Type::Int, dflt(1), oneOf({1, 2, 4, 8, 16, 32, 64}),
       "MSAA samples per pixel (1: no MSAA). The renderer checks that the device supports it.",
       [](S& f, J v) { f.settings.aa.samples = v.get<int>(); }},
      {"render.aa.method", Type::String, dflt("msaa"), aaMethodCheck(),
       "Geometry AA: none (1 sample whatever render.aa.samples says), msaa (render.aa.samples per "
       "pixel), fsaa (render at render.aa.fsaa_factor times the size, box-filter down; "
       "render.aa.samples still applies to the large image), csaa (CSAA / EQAA: render.aa.samples "
       "coverage samples sharing render.aa.color_samples stored colours; the CPU reference, and "
       "the GPU only with VK_AMD_mixed_attachment_samples or VK_NV_framebuffer_mixed_samples).",
       [](S& f, J v) { f.settings.aa.method = nameOf<AaMethod>(aaMethodCheck(), v); }},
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
      {"render.aa.sample_locations", Type::String, dflt("auto"), aaLocationsCheck(),
       "How a non-standard pattern reaches the GPU: VK_EXT_sample_locations (extension), one "
       "pass per sample with a sub-pixel projection offset (emulated), or auto (the extension "
       "when the device has it and its sample location limits take the pattern exactly, else "
       "emulated). pattern standard with auto: plain MSAA.",
       [](S& f, J v) {
         f.settings.aa.sampleLocations = nameOf<SampleLocationsMode>(aaLocationsCheck(), v);
       }},
      {"render.aa.pattern", Type::String, dflt("standard"), aaPatternCheck(),
       "Sample positions: the spec's standard table, an ordered n x n grid, a rotated grid, "
       "N-rooks, 8-queens, jittered, Poisson disk, or render.aa.positions (custom).",
       [](S& f, J v) { f.settings.aa.pattern = nameOf<SamplePattern>(aaPatternCheck(), v); }},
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
      {"render.post.method", Type::String, dflt("none"), fxaaMethodCheck(),
       "Post-processing AA after rasterization: none, FXAA 3.11 (quality) on the sRGB-encoded "
       "image, or SMAA 1x (render.post.smaa.*).",
       [](S& f, J v) {
         f.settings.post.method = static_cast<PostMethod>(nameIndex(fxaaMethodCheck(), v));
       }},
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
      {"render.post.fxaa.luma", Type::String, dflt("alpha"), fxaaLumaCheck(),
       "Luma FXAA reads: alpha (Rec. 601 luma of the sRGB-encoded colour, computed in a first "
       "pass) or the green channel.",
       [](S& f, J v) {
         f.settings.post.fxaa.luma = static_cast<FxaaLuma>(nameIndex(fxaaLumaCheck(), v));
       }},
      {"render.post.fxaa.debug_edges", Type::Bool, dflt(false), any(),
       "Show the pixels FXAA treats as edges instead of the image: gold for horizontal edges, blue "
       "for vertical ones, the rest as dimmed grey luma.",
       [](S& f, J v) { f.settings.post.fxaa.debugEdges = v.get<bool>(); }},
      {"render.post.smaa.preset", Type::String, dflt("high"), smaaPresetCheck(),
       "SMAA preset: low (threshold 0.15, 4 search steps), medium (0.1, 8), high (0.1, 16, "
       "diagonal patterns with 8 steps), ultra (0.05, 32, diagonal 16).",
       [](S& f, J v) {
         f.settings.post.smaa.preset = static_cast<SmaaPreset>(nameIndex(smaaPresetCheck(), v));
       }},
      {"render.post.smaa.edge_detection", Type::String, dflt("luma"), smaaEdgeCheck(),
       "SMAA edge detection: luma (Rec. 709 luma of the 8-bit sRGB levels), color (largest "
       "channel difference) or depth (a scene render's depth of sample 0 per pixel; `moire "
       "post` needs --depth).",
       [](S& f, J v) {
         f.settings.post.smaa.edgeMode = static_cast<SmaaEdgeMode>(nameIndex(smaaEdgeCheck(), v));
       }},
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
      {"render.post.overlay", Type::Bool, dflt(false), any(),
       "A HUD label naming the post method, composited after the AA pass so it is not blurred.",
       [](S& f, J v) { f.settings.post.overlay = v.get<bool>(); }},
      // Environment probes and the ray-traced reflection reference (issue 4, core/probe.hpp).
      {"render.environment.source", Type::String, dflt("file"), envSourceCheck(),
       "What a reflective material reflects: file (render.environment.map, or the background "
       "colour) or probe (a cube map rendered from the scene at the object's probe point, "
       "without the object, every render).",
       [](S& f, J v) {
         f.settings.probe.source = static_cast<EnvSource>(nameIndex(envSourceCheck(), v));
       }},
      {"render.environment.probe_point", Type::Vec3, kOptional, any(),
       "Where the probe cube is captured, world space (absent: each reflective object's world "
       "bounding-box centre).",
       [](S& f, J v) { f.settings.probe.point = vec3(v); }},
      {"render.environment.probe_size", Type::Int, dflt(128), closed(1, 4096),
       "Face size of the probe cube in texels.",
       [](S& f, J v) { f.settings.probe.size = v.get<int>(); }},
      {"render.environment.reflection", Type::String, dflt("lookup"), reflectionMethodCheck(),
       "How the reflected ray r = reflect(v, n) finds its colour: lookup (the environment map "
       "in direction r) or raytrace (r traced into the scene through a BVH, the environment on a "
       "miss; CPU reference only: the GPU path refuses it).",
       [](S& f, J v) {
         f.settings.probe.reflection =
             static_cast<ReflectionMethod>(nameIndex(reflectionMethodCheck(), v));
       }},
      {"render.texture.interpolation", Type::String, kOptional, texInterpolationCheck(),
       "Texture coordinate interpolation: perspective-correct (absent) or affine in screen space "
       "(GLSL noperspective).",
       [](S& f, J v) {
         f.settings.texture.interpolation = nameOf<TexInterpolation>(texInterpolationCheck(), v);
       }},
      {"render.texture.wrap_u", Type::String, kOptional, texWrapCheck(),
       "Overrides the glTF sampler's wrapS (mirror_clamp_to_edge needs the device feature "
       "samplerMirrorClampToEdge).",
       [](S& f, J v) { f.settings.texture.wrapU = nameOf<AddressMode>(texWrapCheck(), v); }},
      {"render.texture.wrap_v", Type::String, kOptional, texWrapCheck(),
       "Overrides the glTF sampler's wrapT.",
       [](S& f, J v) { f.settings.texture.wrapV = nameOf<AddressMode>(texWrapCheck(), v); }},
      {"render.texture.border_color", Type::String, kOptional, texBorderCheck(),
       "Border colour of clamp_to_border (absent: transparent_black).",
       [](S& f,
          J v) { f.settings.texture.borderColor = nameOf<BorderColor>(texBorderCheck(), v); }},
      {"render.texture.mag_filter", Type::String, kOptional, texMagCheck(),
       "Overrides the glTF sampler's magFilter.",
       [](S& f, J v) { f.settings.texture.magFilter = nameOf<Filter>(texMagCheck(), v); }},
      {"render.texture.min_filter", Type::String, kOptional, texMinCheck(),
       "Overrides the glTF sampler's minFilter (linear_mip_linear = trilinear; the non-mipmapped "
       "ones use level 0 only).",
       [](S& f, J v) { f.settings.texture.minFilter = nameOf<MinFilterMode>(texMinCheck(), v); }},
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
      {"render.texture.filter_impl", Type::String, kOptional, texImplCheck(),
       "hardware (absent): the sampler filters; shader: render.texture.filter, written with "
       "texelFetch in the shader.",
       [](S& f, J v) { f.settings.texture.filterImpl = nameOf<FilterImpl>(texImplCheck(), v); }},
      {"render.texture.filter", Type::String, kOptional, texFilterCheck(),
       "The shader-side filter (filter_impl = shader; absent: trilinear). ground_truth: the box "
       "integral over the pixel by stratified jittered magnification lookups (256 to 65536, "
       "standard error target 5e-4, reported), CPU backend only, whatever filter_impl. "
       "anisotropic_lod: anisotropic's N = ceil(eta) probes at lambda = log2(rho_max / eta), "
       "each one textureLod through the material's sampler (its anisotropy off; bias and "
       "clamp from it), faster than anisotropic's texelFetch probes on lavapipe.",
       [](S& f, J v) { f.settings.texture.filter = nameOf<TextureFilter>(texFilterCheck(), v); }},
      {"render.texture.debug", Type::String, kOptional, texDebugCheck(),
       "Visualise instead of shading: the mip level, the anisotropy ratio or texels per pixel.",
       [](S& f, J v) { f.settings.texture.debug = nameOf<TextureDebug>(texDebugCheck(), v); }},
      {"render.texture.mip_generation", Type::String, kOptional, mipGenerationCheck(),
       "How the GPU builds mip chains: blit (absent; a vkCmdBlitImage chain) or compute "
       "(shaders/mip_downsample.comp with mip_filter). Scene-wide; the CPU builds the same chain.",
       [](S& f, J v) {
         f.settings.texture.mipGeneration = nameOf<MipGeneration>(mipGenerationCheck(), v);
       }},
      {"render.texture.mip_filter", Type::String, kOptional, mipFilterCheck(),
       "The compute chain's filter (mip_generation = compute only): box (absent; exact area "
       "average, 3 taps on odd sizes) or lanczos (Lanczos-3 windowed sinc).",
       [](S& f, J v) { f.settings.texture.mipFilter = nameOf<MipFilter>(mipFilterCheck(), v); }},
      // render.environment (issue 4; docs/FEATURES.md "Environment mapping").
      {"render.environment.map", Type::String, kOptional, any(),
       "Environment map file, relative to the scene file's folder (.hdr, .exr, .png): lat-long "
       "2:1, sphere square, paraboloid 2:1 (front left, back right), cube as six files (a path "
       "with {face}: px nx py ny pz nz), a 4:3 horizontal cross or OpenEXR's N x 6N cube layout. "
       "Reflective materials (materials.<name>.reflection) reflect it; absent: they reflect the "
       "background colour.",
       [](S& f, J v) { f.settings.environment.file = v.get<std::string>(); }},
      {"render.environment.type", Type::String, kOptional, envTypeCheck(),
       "The map's parameterization; absent: the OpenEXR envmap attribute, else the image's shape "
       "(N x 6N or {face}: cube, 4:3: cross, 2:1: lat-long, square: sphere).",
       [](S& f, J v) { f.settings.environment.type = nameOf<EnvMapType>(envTypeCheck(), v); }},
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
      {"render.environment.cube_lookup", Type::String, dflt("native"), cubeLookupCheck(),
       "Cube maps: native (a cube image view, seamless filtering across faces) or faces (the "
       "spec's face selection written out in the shader, then a 2D fetch clamped at each face's "
       "edges: shows the math, seams visible when blurred).",
       [](S& f, J v) {
         f.settings.environment.cubeLookup = nameOf<CubeLookup>(cubeLookupCheck(), v);
       }},
      // The distortion heat map (issue 7).
      {"render.debug", Type::String, dflt("none"), debugViewCheck(),
       "Paint every triangle by the distortion of its UV set (the base colour texture's "
       "TEXCOORD_n) instead of shading: angle distortion, area distortion, Sander's L2 or "
       "L-infinity stretch, through a fixed ramp (docs/techniques/projection-mappings.md, "
       "\"Distortion heat map\").",
       [](S& f, J v) { f.settings.debug = nameOf<DebugView>(debugViewCheck(), v); }},
      {"render.target_format", Type::String, dflt("rgba32f"), targetFormatCheck(),
       "The GPU path's colour target: rgba32f (where parity is judged) or rgba16f (half the "
       "bytes per pass for display and speed; values rounded to half precision, "
       "docs/techniques/gpu-frame.md). The CPU reference always uses 32-bit floats.",
       [](S& f, J v) { f.settings.targetFormat = nameOf<TargetFormat>(targetFormatCheck(), v); }},
  };
  return kFields;
}

const Field* findField(const std::string& path) {
  for (const Field& f : schema())
    if (path == f.path) return &f;
  return nullptr;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

// A group is an object that holds fields ("camera", "render.aa").
bool isGroup(const std::string& path) {
  for (const Field& f : schema())
    if (startsWith(f.path, path + ".")) return true;
  return false;
}

// The names directly below `prefix` ("" = top level), in schema order.
std::string childrenOf(const std::string& prefix) {
  std::vector<std::string> names;
  for (const Field& f : schema()) {
    std::string p = f.path;
    if (!prefix.empty()) {
      if (!startsWith(p, prefix + ".")) continue;
      p = p.substr(prefix.size() + 1);
    }
    p = p.substr(0, p.find('.'));
    if (std::find(names.begin(), names.end(), p) == names.end()) names.push_back(p);
  }
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string allFields() {
  std::string out;
  for (const Field& f : schema()) out += (out.empty() ? "" : ", ") + std::string(f.path);
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) parts.push_back(cur);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

std::string fmtNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string fmtJson(const json& v) {
  if (v.is_array()) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + fmtJson(v[i]);
    return out + "]";
  }
  // A string from `--set` is raw bytes; invalid UTF-8 is shown as U+FFFD instead of throwing
  // json::type_error from inside an error message (found by the scene-file fuzzer).
  return v.dump(-1, ' ', false, json::error_handler_t::replace);
}

const char* typeName(Type t) {
  switch (t) {
    case Type::Int:
      return "integer";
    case Type::Number:
      return "number";
    case Type::Bool:
      return "boolean";
    case Type::String:
      return "string";
    case Type::Vec3:
      return "array of 3 numbers";
    case Type::Vec4:
      return "array of 4 numbers";
    case Type::Vec2List:
      return "array of [x, y] pairs";
  }
  return "?";
}

std::string describeCheck(const Field& f) {
  const Check& c = f.check;
  const bool vec = f.type == Type::Vec3 || f.type == Type::Vec4 || f.type == Type::Vec2List;
  std::string out;
  if (!c.names.empty()) {
    out = "one of ";
    for (size_t i = 0; i < c.names.size(); ++i) out += (i ? ", " : "") + c.names[i];
  } else if (!c.oneOf.empty()) {
    out = "one of ";
    for (size_t i = 0; i < c.oneOf.size(); ++i) out += (i ? ", " : "") + std::to_string(c.oneOf[i]);
  } else if (c.lo && c.hi) {
    out = std::string(c.loOpen ? "(" : "[") + fmtNumber(*c.lo) + ", " + fmtNumber(*c.hi) +
          (c.hiOpen ? ")" : "]");
    if (vec) out = "each in " + out;
  } else if (c.lo) {
    out = std::string(c.loOpen ? "> " : ">= ") + fmtNumber(*c.lo);
    if (vec) out = "each " + out;
  } else if (c.hi) {
    out = std::string(c.hiOpen ? "< " : "<= ") + fmtNumber(*c.hi);
    if (vec) out = "each " + out;
  }
  if (c.nonZero) out += std::string(out.empty() ? "" : ", ") + "non-zero";
  if (f.type == Type::String && out.empty()) out = "non-empty";
  return out.empty() ? "any" : out;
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
};

// Rejects unknown fields and non-object groups. Values of known fields are checked later.
void checkStructure(const json& obj, const std::string& prefix, const Context& ctx) {
  for (const auto& [key, value] : obj.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    // A key with a dot would alias a nested field ("camera.fov" at the top level); refuse it.
    if (key.find('.') == std::string::npos && !key.empty()) {
      if (findField(path)) continue;
      if (isGroup(path)) {
        if (!value.is_object())
          ctx.fail(path, "expected an object with fields " + childrenOf(path) + ", got " +
                             fmtJson(value));
        checkStructure(value, path, ctx);
        continue;
      }
    }
    ctx.fail(path, "unknown field; known fields here: " + childrenOf(prefix));
  }
}

const json* lookup(const json& doc, const std::string& path) {
  const json* cur = &doc;
  for (const std::string& part : split(path, '.')) {
    if (!cur->is_object()) return nullptr;
    auto it = cur->find(part);
    if (it == cur->end()) return nullptr;
    cur = &*it;
  }
  return cur;
}

bool inRange(double v, const Check& c) {
  if (c.lo && (c.loOpen ? !(v > *c.lo) : !(v >= *c.lo))) return false;
  if (c.hi && (c.hiOpen ? !(v < *c.hi) : !(v <= *c.hi))) return false;
  return true;
}

bool isFiniteNumber(const json& v) {
  return v.is_number() && std::isfinite(v.get<double>());
}

void validate(const Field& f, const json& v, const Context& ctx) {
  auto typeError = [&](const std::string& expected) {
    ctx.fail(f.path, "expected " + expected + ", got " + fmtJson(v));
  };
  const Check& c = f.check;
  switch (f.type) {
    case Type::Bool:
      if (!v.is_boolean()) typeError("true or false");
      return;
    case Type::String:
      if (!v.is_string()) typeError("a string");
      if (v.get<std::string>().empty()) ctx.fail(f.path, "must not be empty");
      if (!c.names.empty() &&
          std::find(c.names.begin(), c.names.end(), v.get<std::string>()) == c.names.end())
        ctx.fail(f.path, "value " + fmtJson(v) + " is not allowed; allowed: " + describeCheck(f));
      return;
    case Type::Int:
    case Type::Number: {
      if (f.type == Type::Int ? !v.is_number_integer() : !isFiniteNumber(v))
        typeError(f.type == Type::Int ? "an integer" : "a finite number");
      const double d = v.get<double>();
      if (!c.oneOf.empty() && std::find(c.oneOf.begin(), c.oneOf.end(), d) == c.oneOf.end())
        ctx.fail(f.path, "value " + fmtJson(v) + " is not allowed; allowed: " + describeCheck(f));
      if (!inRange(d, c) || (f.type == Type::Int && std::abs(d) > 2147483647.0))
        ctx.fail(f.path, "value " + fmtJson(v) + " is out of range; allowed: " + describeCheck(f));
      return;
    }
    case Type::Vec3:
    case Type::Vec4: {
      const size_t n = f.type == Type::Vec3 ? 3 : 4;
      if (!v.is_array() || v.size() != n ||
          !std::all_of(v.begin(), v.end(), [](const json& e) { return isFiniteNumber(e); }))
        typeError(std::string("an ") + typeName(f.type));
      bool allZero = true;
      for (const json& e : v) {
        if (!inRange(e.get<double>(), c))
          ctx.fail(f.path,
                   "value " + fmtJson(v) + " is out of range; allowed: " + describeCheck(f));
        allZero = allZero && e.get<double>() == 0.0;
      }
      if (c.nonZero && allZero) ctx.fail(f.path, "value " + fmtJson(v) + " must be non-zero");
      return;
    }
    case Type::Vec2List: {
      auto pairOk = [](const json& e) {
        return e.is_array() && e.size() == 2 && isFiniteNumber(e[0]) && isFiniteNumber(e[1]);
      };
      if (!v.is_array() || v.empty() || !std::all_of(v.begin(), v.end(), pairOk))
        typeError("a non-empty array of [x, y] pairs");
      for (const json& e : v)
        if (!inRange(e[0].get<double>(), c) || !inRange(e[1].get<double>(), c))
          ctx.fail(f.path,
                   "value " + fmtJson(e) + " is out of range; allowed: " + describeCheck(f));
      return;
    }
  }
}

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
    for (const std::string& part : split(text, ',')) {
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
  const Field* f = findField(key);
  if (!f)
    throw InputError(ctx.file, key,
                     "unknown field (from --set " + text + "); known fields: " + allFields());
  ctx.overrideOf[key] = text;
  json* cur = &doc;
  std::string path;
  const std::vector<std::string> parts = split(key, '.');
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
  if (env.file.empty()) {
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
  const std::vector<std::string> parts = split(key, '.');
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
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        ctx.fail(path + "." + block, "unknown block; known blocks: " + list);
      }
      if (!value.is_object())
        ctx.fail(path + "." + block, "expected an object, got " + fmtJson(value));
    }
  }
}

// `gltfBase`: the folder a relative, file-given "gltf" is relative to. Override-given paths are
// command-line paths, relative to the working directory like every other argument.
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
  checkStructure(doc, "", ctx);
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
  for (const Field& f : schema()) {
    const json* v = lookup(doc, f.path);
    if (!v) {
      if (f.def.kind == Default::Required) ctx.fail(f.path, "required field is missing");
      if (f.def.kind == Default::Value) f.apply(out, f.def.value);
      continue;
    }
    validate(f, *v, ctx);
    f.apply(out, *v);
  }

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
      "lightmap",    // light maps (issue 7; gltf_loader.cpp lightmapOf)
      "mapping",     // projection mappings, issue 7 (io/mapping_block.hpp)
      "reflection",  // environment mapping: factor, roughness (io/reflection_block.hpp)
      "special",     // special texture maps, issue 7 (io/special_block parseSpecialBlock)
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
  std::string out =
      "| Field | Type | Default | Allowed | Description |\n"
      "|-------|------|---------|---------|-------------|\n";
  for (const Field& f : schema()) {
    std::string def;
    if (f.def.kind == Default::Required) def = "required";
    if (f.def.kind == Default::Optional) def = "absent";
    if (f.def.kind == Default::Value) def.append("`").append(fmtJson(f.def.value)).append("`");
    out += "| `" + std::string(f.path) + "` | " + typeName(f.type) + " | " + def + " | " +
           describeCheck(f) + " | " + f.doc + " |\n";
  }
  return out;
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
    sub = startsWith(sub, prefix) ? sub.substr(prefix.size()) : "." + sub;
    const std::string msg = std::string(e.what()).substr(e.field().size() + 2);
    throw InputError(file, field + sub, msg);
  }
}

std::vector<SceneFieldInfo> sceneFieldSchema() {
  std::vector<SceneFieldInfo> out;
  for (const Field& f : schema()) {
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
  for (const Field& f : schema()) out.emplace_back(f.path);
  return out;
}

}  // namespace moire

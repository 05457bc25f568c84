#pragma once
// Render settings: everything a scene file says besides the glTF itself. The scene-file parser
// (src/io/scene_file) fills this from JSON with validation; renderers only read it. Later issues
// extend the `render` part (texture filtering, environment, anti-aliasing, post-processing).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/caps.hpp"
#include "core/environment.hpp"
#include "core/mapping.hpp"
#include "core/probe.hpp"
#include "core/texture_settings.hpp"

namespace moire {

// render.camera_path (core/camera_path.hpp): how the look-at camera moves over the frames of
// `moire render --frames N`. none: every frame sees `camera` as given.
enum class CameraPathType { None, Orbit, Dolly };
struct CameraPath {
  CameraPathType type = CameraPathType::None;
  glm::vec3 center{0.0f};     // orbit: the point circled (and looked at)
  float radius = 3.0f;        // orbit: horizontal distance from center
  float height = 1.0f;        // orbit: eye height above center
  float startDegrees = 0.0f;  // orbit: the first frame's azimuth (0: on +z)
  float degreesPerFrame = 1.0f;
  glm::vec3 from{0.0f, 1.0f, 4.0f};  // dolly: the eye moves from `from` to `to` over `frames`
  glm::vec3 to{0.0f, 1.0f, 2.0f};
  glm::vec3 target{0.0f};  // dolly: the point looked at
  int frames = 16;
};

struct CameraSettings {
  // A glTF camera by index. Without it and without `position`: the glTF's first camera, else a
  // camera that frames the scene's bounds.
  std::optional<int> index;
  // A look-at camera (wins over `index` when given).
  std::optional<glm::vec3> position;
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovDegrees = 45.0f;    // vertical field of view of the look-at / framing camera
  std::optional<float> znear;  // overrides the camera's near plane
  std::optional<float> zfar;   // overrides the camera's far plane
};

struct LightSettings {
  bool enabled = true;
  glm::vec3 direction{-0.4f, -1.0f, -0.5f};  // direction the light travels, world space
  glm::vec3 color{1.0f};                     // linear, times intensity
  float intensity = 1.0f;
  float ambient = 0.25f;  // constant term so unlit sides are not black
};

// Geometry anti-aliasing (scene file: render.aa; docs/techniques/msaa-and-sample-patterns.md). The
// defaults are plain hardware MSAA with the spec's standard sample locations, shaded once per
// pixel. csaa: CSAA / EQAA, `samples` coverage samples sharing `colorSamples` stored colour/depth
// entries per pixel (CPU reference; docs/RENDERING.md "CSAA / EQAA").
enum class AaMethod { None, Msaa, Fsaa, Csaa };
// Where the sample positions come from: the standard table (pattern standard on hardware MSAA),
// VK_EXT_sample_locations, or one pass per sample with a sub-pixel projection offset.
enum class SampleLocationsMode { Auto, Extension, Emulated };
enum class SamplePattern {
  Standard,
  OrderedGrid,
  Rgss,
  NRooks,
  Queens8,
  Jittered,
  Poisson,
  Custom
};

struct AaSettings {
  AaMethod method = AaMethod::Msaa;  // none forces 1 sample; fsaa renders fsaaFactor times larger
  int samples = 1;                   // MSAA sample count (hardware: the device must support it)
  int fsaaFactor = 2;                // fsaa: render at k x the size, box-filter k x k blocks down
  int colorSamples = 4;              // csaa: stored colour/depth entries per pixel (< samples)
  bool sampleShading = false;        // sampleShadingEnable (spec 28.5 "Sample Shading")
  float minSampleShading = 1.0f;     // minSampleShading
  bool centroid = false;             // GLSL `centroid` on every interpolated input
  // alphaToCoverageEnable for MASK materials when rasterSamples() > 1 (spec "Fragment
  // Operations", "Multisample Coverage"): the fragment keeps its alpha and covers the samples s
  // with alpha > s / N instead of being discarded below alphaCutoff (docs/RENDERING.md "Alpha to
  // coverage").
  bool alphaToCoverage = false;
  SampleLocationsMode sampleLocations = SampleLocationsMode::Auto;
  SamplePattern pattern = SamplePattern::Standard;
  std::vector<glm::vec2> positions;  // pattern custom: one per sample, in [0, 1)^2 from top-left
  uint32_t seed = 1;                 // jittered, poisson, n_rooks
  // Samples actually taken per pixel by the rasterizer (none: 1).
  int rasterSamples() const { return method == AaMethod::None ? 1 : samples; }
};

// Post-processing anti-aliasing (scene file: render.post). Runs on the renderer's output after
// rasterization (and MSAA resolve); docs/techniques/fxaa.md "What it is" says where the colour
// space changes. method None leaves the image exactly as rendered.
enum class PostMethod { None, Fxaa, Smaa, Taa };
enum class FxaaLuma { Alpha, Green };  // FXAA 3.11: luma in alpha (computed first) or green

struct FxaaSettings {
  int preset = 12;                   // FXAA_QUALITY__PRESET: 10..15, 20..29, 39 (fxaaPresetSteps)
  float edgeThreshold = 0.166f;      // fxaaQualityEdgeThreshold
  float edgeThresholdMin = 0.0833f;  // fxaaQualityEdgeThresholdMin
  float subpix = 0.75f;              // fxaaQualitySubpix
  FxaaLuma luma = FxaaLuma::Alpha;
  bool debugEdges = false;  // show the pixels FXAA treats as edges and their direction instead
};

// SMAA 1x (core/smaa.hpp): preset values unless overridden (a negative threshold, 0 search
// steps or -1 diagonal steps mean "the preset's").
enum class SmaaPreset { Low, Medium, High, Ultra };
enum class SmaaEdgeMode { Luma, Color, Depth };
struct SmaaSettings {
  SmaaPreset preset = SmaaPreset::High;
  SmaaEdgeMode edgeMode = SmaaEdgeMode::Luma;
  float threshold = -1.0f;  // SMAA_THRESHOLD override
  int searchSteps = 0;      // SMAA_MAX_SEARCH_STEPS override, 1..32
  int diagSteps = -1;       // SMAA_MAX_SEARCH_STEPS_DIAG override, 0 (off)..16
  bool debugEdges = false;  // show the detected edges (left red, top green) instead
};

// Temporal AA (core/taa.hpp, docs/techniques/taa.md): a sub-pixel projection jitter per frame
// from a sequence, the history reprojected by the camera's motion (depth + the previous frame's
// view-projection), fetched with a Catmull-Rom filter, clamped or variance-clipped to the current
// 3x3 neighbourhood in RGB or YCoCg, and blended exponentially; rejected on disocclusion.
enum class TaaSequence { Halton, Pattern };  // Halton(2, 3), or a render.aa-style sample pattern
enum class TaaClip { Clamp, Variance };      // min/max clamp, or clip to mean +- gamma sigma
enum class TaaSpace { Rgb, Ycocg };
enum class TaaDebug { None, History, Motion, Rejected };
struct TaaSettings {
  TaaSequence sequence = TaaSequence::Halton;
  int length = 8;                               // frames before the jitter sequence repeats
  SamplePattern pattern = SamplePattern::Rgss;  // sequence pattern: its positions in order
  uint32_t seed = 1;                            // the random patterns' seed
  float alpha = 0.1f;  // weight of the current frame in the exponential blend
  TaaClip clip = TaaClip::Variance;
  TaaSpace space = TaaSpace::Ycocg;
  float gamma = 1.0f;            // variance clipping: the box is mean +- gamma sigma
  float depthTolerance = 0.05f;  // disocclusion: relative linear-depth slack
  TaaDebug debug = TaaDebug::None;
};

struct PostSettings {
  PostMethod method = PostMethod::None;
  FxaaSettings fxaa;
  SmaaSettings smaa;
  TaaSettings taa;
  bool overlay = false;  // a HUD label composited after the AA pass (never blurred by it)
};

// The GPU path's colour target (render.target_format). 32-bit float is where parity is judged;
// 16-bit float halves the bytes every pass moves (targets, MSAA resolve, readback, post input)
// for display and speed, at half precision (11 significant bits, about 3.3 decimal digits). The
// CPU reference always computes and stores 32-bit floats.
enum class TargetFormat { Rgba32f, Rgba16f };

// render.shading: how lit materials respond to the light (docs/techniques/pbr-materials.md):
// moire's Lambert term (docs/RENDERING.md "Shading"), or the glTF 2.0 metallic-roughness BRDF
// (Appendix B). KHR_materials_unlit materials are unlit under both.
enum class ShadingModel { Lambert, Pbr };

struct RenderSettings {
  int width = 800;
  int height = 600;
  glm::vec4 background{0.05f, 0.06f, 0.08f, 1.0f};  // linear RGBA
  CameraSettings camera;
  LightSettings light;
  AaSettings aa;                    // scene file: render.aa
  TextureSettings texture;          // scene file: render.texture (absent: as the glTF says)
  PostSettings post;                // scene file: render.post
  EnvironmentSettings environment;  // scene file: render.environment
  // scene file: render.environment.source / probe_point / probe_size / reflection
  // (core/probe.hpp): cube maps captured from the scene, the ray-traced reflection reference.
  ProbeSettings probe;
  // scene file: render.debug (the distortion heat map)
  DebugView debug = DebugView::None;
  TargetFormat targetFormat = TargetFormat::Rgba32f;  // scene file: render.target_format
  ShadingModel shading = ShadingModel::Lambert;       // scene file: render.shading
  // scene file: render.normal_maps -- glTF normalTexture on (glTF 2.0 3.9.3) or left out, to see
  // what the normal map adds (and aliases).
  bool normalMaps = true;
  CameraPath cameraPath;  // scene file: render.camera_path
  // The frame of a sequence (moire render --frames, the viewer): render.post.method = taa takes
  // its jitter from it, and frame 0 starts a new history. Set by the caller, not the file.
  int frameIndex = 0;
  // A sub-pixel offset of the projection, in pixels (x right, y down): the scene is sampled at
  // pixel centre + jitter (core/camera.cpp). Set by the TAA frame (core/taa.hpp), else zero.
  glm::vec2 jitter{0.0f};
};

// Which route render.aa's sample positions take on a device: hardware MSAA with the standard
// locations, VK_EXT_sample_locations, or the per-sample-pass emulation. Throws InputError for
// sample_locations = extension on a device without the extension.
enum class LocationsPath { Hardware, Extension, Emulated };
LocationsPath locationsPath(const AaSettings& aa, const DeviceCaps& caps, const std::string& file);
// Why VK_EXT_sample_locations cannot reproduce aa's pattern exactly on this device (the count is
// not in sampleLocationSampleCounts, a position is outside sampleLocationCoordinateRange or off
// the 2^-sampleLocationSubPixelBits grid), or "" when it can.
std::string extensionLimitation(const AaSettings& aa, const DeviceCaps& caps);

// Checks what depends on the device; throws InputError naming the field (and listing what is
// supported) when the device cannot do it. `file` is the scene file for the message.
void validateAgainstDevice(const RenderSettings& s, const DeviceCaps& caps,
                           const std::string& file);

}  // namespace moire

#pragma once
// The Vulkan 1.3 renderer (headless: dynamic rendering, synchronization2, offscreen float target).
// Vulkan types stay inside src/gpu; this header exposes only moire's own types.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/renderer.hpp"
#include "core/smaa.hpp"
#include "core/texture_settings.hpp"

namespace moire {

struct GpuOptions {
  // Physical device index as `moire info` lists them; absent: MOIRE_DEVICE, else lavapipe, else 0.
  std::optional<int> deviceIndex;
  // Enable VK_LAYER_KHRONOS_validation and collect every error/warning it reports.
  // Also forced on by MOIRE_VALIDATION=1.
  bool validation = false;
  // Where shaders/ lives; empty: MOIRE_SHADER_DIR, else beside the executable, else the install
  // prefix's share/moire/shaders.
  std::string shaderDir;
  // Where compiled SPIR-V is cached; empty: $XDG_CACHE_HOME/moire, else ~/.cache/moire.
  std::string cacheDir;
  // Extra Vulkan extensions (the viewer's surface and swapchain ones); see gpu::ContextOptions.
  std::vector<std::string> instanceExtensions;
  std::vector<std::string> deviceExtensions;
};

// GPU time of one pass from timestamp queries, summed over the submissions since the last
// takePassTimes. Passes: "submission" (whole command buffers), "texture upload",
// "mip generation", "geometry", "resolve", "readback" (absent when render.post runs on the
// device image), "post input" (the frame copied into the post pass on the device) or "post
// upload" (from the host), "fxaa", "smaa", "overlay", "post readback", "taa input" (the frame
// copied into the TAA pass on the device) or "taa upload" (from the host), "taa", "taa readback"
// (render.post.method = taa), "display" (a frame in flight without readback
// copied into the presenter's image), "envmap conversion".
struct GpuPassTime {
  std::string pass;
  double ms = 0.0;
};

// Device memory allocated by moire's Vulkan code in this process (all devices together).
struct GpuMemoryStats {
  uint64_t currentBytes = 0;
  uint64_t peakBytes = 0;  // since the last resetGpuMemoryPeak
  uint64_t allocations = 0;
  // Every allocation so far, freed or not: a frame that keeps its resources on the device
  // (the same scene and settings as the frame before) adds none.
  uint64_t allocationsMade = 0;
};
GpuMemoryStats gpuMemoryStats();
void resetGpuMemoryPeak();

class GpuRenderer : public Renderer {
 public:
  explicit GpuRenderer(const GpuOptions& options = {});
  ~GpuRenderer() override;
  std::string name() const override { return "gpu"; }
  const DeviceCaps& caps() const override;
  ImageF render(const Scene& scene, const RenderSettings& settings) override;

  // Frames in flight. submitFrame records the frame and submits it without waiting for the
  // device, so the host prepares the next frame while the device runs this one; it waits only
  // for the frame two submissions back, whose slot it reuses (two frames in flight). With
  // `readback`, waitFrame returns the frame's pixels (render()'s image, post pass included);
  // without, the frame stays on the device (waitFrame returns an empty image). Temporal AA
  // frames stay in flight too, their resolve recorded with the frame against the history the
  // frame before left on the device (in queue order). Frames made on the host from several
  // renders (FSAA, emulated sample locations, probe captures, SMAA depth edges, TAA under the
  // HUD or over such frames) or rendered in bands are rendered before submitFrame returns.
  // waitFrame throws
  // std::invalid_argument for a frame that is no longer kept (only the last two are).
  // render() waits for every frame in flight first. Frames in flight are timed like renders:
  // waitFrame (or the wait for a slot) adds their passes to takePassTimes.
  uint64_t submitFrame(const Scene& scene, const RenderSettings& settings, bool readback = true);
  ImageF waitFrame(uint64_t frame);
  // Whether submitFrame keeps frames of these settings in flight (false: it renders them whole,
  // see above; a frame in bands is known only once its size is).
  bool keepsInFlight(const RenderSettings& settings) const;

  // Validation-layer errors and warnings seen so far (empty when validation is off).
  std::vector<std::string> validationMessages() const;

  // GPU pass timing for `moire bench` (timestamp queries; see GpuPassTime). Off by default; the
  // passes are not measured when the queue has no timestamps (timestampsSupported()).
  void setProfiling(bool on);
  bool timestampsSupported() const;
  uint32_t timestampValidBits() const;
  double timestampPeriodNs() const;
  std::vector<GpuPassTime> takePassTimes();
  // Frees the render targets and the post pass's images kept for the next render of the same
  // size (moire bench: each configuration's device memory is then its own). The next render
  // re-creates them.
  void releaseCachedTargets();
  // The most bytes of render targets (colour, multisampled colour, depth, their readback) one
  // band of a frame may take; a frame whose targets exceed it is rendered in horizontal bands
  // (on lavapipe device memory is host memory: this bounds the peak RSS of a large frame).
  // 0: the default (96 MiB). Tests set a small budget to render small frames in bands.
  void setFrameBandBudget(uint64_t bytes);
  // Whether the VkPipelineCache was loaded from a valid file at start-up.
  bool pipelineCacheLoaded() const;
  // Whether VK_LAYER_KHRONOS_validation is enabled (GpuOptions::validation or MOIRE_VALIDATION=1).
  bool validationEnabled() const;
  // The shaders folder and the SPIR-V cache folder in use ("" when there is no cache).
  const std::string& shaderDir() const;
  const std::string& cacheDir() const;

  // Test hook: uploads `image` as a texture exactly as render() does (R8G8B8A8_SRGB when srgb,
  // else R8G8B8A8_UNORM; mip chain by vkCmdBlitImage, or by the compute shader when
  // mip.generation is Compute) and reads every level back, level 0 first. Each returned Image
  // holds the raw RGBA8 texels of one level (format RGBA8_SRGB / RGBA8_UNORM).
  std::vector<Image> textureMipChain(const Image& image, bool srgb, const MipSpec& mip = {});

  // The post-processing pass alone (render.post: FXAA, overlay) on a given linear image, exactly
  // as render() runs it on its own output; for parity tests and `moire post`.
  // `depth` (red channel) feeds SMAA's depth edge detection; `passes` receives SMAA's edge and
  // weight images (gpu/post_pass.hpp).
  ImageF postProcess(const ImageF& linear, const PostSettings& s, const ImageF* depth = nullptr,
                     SmaaPassImages* passes = nullptr);

  // Throws InputError when this device or this path cannot render `settings` (the same checks,
  // and the same messages, render() starts with). The viewer greys out options by it.
  void checkSupported(const RenderSettings& settings) const;

  // Recompiles mesh.vert / mesh.frag from shaderDir() and drops every cached pipeline (mesh, post,
  // mip compute) so the next render builds them from the files on disk. Throws ShaderError (file
  // and line) and leaves the current shaders and pipelines in use when a file does not compile.
  void reloadShaders();

  // Access to the device for code that shares it (the viewer presents with it):
  // gpu/gpu_renderer_internals.hpp. Declared here without naming any Vulkan type or namespace.
  struct Internals;
  friend struct Internals;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Every physical device, without creating a logical device. Throws DeviceError when there is no
// Vulkan loader/ICD at all (the message names the Debian packages to install).
std::vector<DeviceCaps> enumerateDevices();

}  // namespace moire

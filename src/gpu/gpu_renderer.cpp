#include "gpu/gpu_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <set>
#include <utility>

#include "core/camera.hpp"
#include "core/error.hpp"
#include "core/frame_plan.hpp"
#include "core/ibl_key.hpp"
#include "core/mixed_samples.hpp"
#include "core/post.hpp"
#include "core/sample_patterns.hpp"
#include "core/smaa.hpp"
#include "core/taa.hpp"
#include "gpu/display_image.hpp"
#include "gpu/draw_data.hpp"
#include "gpu/env_images.hpp"
#include "gpu/frame_geometry.hpp"
#include "gpu/frame_targets.hpp"
#include "gpu/geometry_pass.hpp"
#include "gpu/gpu_layout.hpp"
#include "gpu/gpu_renderer_internals.hpp"
#include "gpu/ibl_bake.hpp"
#include "gpu/lightmap_gpu.hpp"
#include "gpu/material_sets.hpp"
#include "gpu/mesh_pipelines.hpp"
#include "gpu/mip_compute.hpp"
#include "gpu/mip_disk_cache.hpp"
#include "gpu/post_pass.hpp"
#include "gpu/resources.hpp"
#include "gpu/shader_compiler.hpp"
#include "gpu/special_maps_gpu.hpp"
#include "gpu/taa_pass.hpp"
#include "gpu/texture_cache.hpp"
#include "gpu/vk_check.hpp"
#include "gpu/vk_context.hpp"

namespace moire {

using namespace gpu;

namespace {

OwnedSetLayout createSetLayout(VkContext& ctx, const std::vector<VkDescriptorSetLayoutBinding>& b,
                               const char* name) {
  VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  ci.bindingCount = static_cast<uint32_t>(b.size());
  ci.pBindings = b.data();
  VkDescriptorSetLayout raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &ci, nullptr, &raw));
  ctx.name(VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, raw, name);
  return OwnedSetLayout(ctx.device(), raw);
}

// Set 0: frame UBO + per-draw SSBO (both stages) + render.debug's per-triangle values (read by
// mesh.vert only).
OwnedSetLayout createFrameSetLayout(VkContext& ctx) {
  const VkShaderStageFlags both = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  return createSetLayout(
      ctx,
      {{MOIRE_BINDING_FRAME_UBO, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, both, nullptr},
       {MOIRE_BINDING_DRAW_SSBO, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, both, nullptr},
       {MOIRE_BINDING_DISTORTION_SSBO, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
        VK_SHADER_STAGE_VERTEX_BIT, nullptr},
       // render.environment.lighting's maps (placeholders when off).
       {MOIRE_BINDING_IBL_IRRADIANCE, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
        VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
       {MOIRE_BINDING_IBL_SPECULAR, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
        VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
       {MOIRE_BINDING_IBL_LUT, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
        VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}},
      "set 0: frame + draws");
}

// Set 1: base colour; the special maps' 1D texture (also read by mesh.vert for
// pre-classification) and 3D volume; the light map; the environment's cube and 2D-array views;
// the emissive, metallic-roughness, occlusion, relief height and normal textures.
OwnedSetLayout createMaterialSetLayout(VkContext& ctx) {
  std::vector<VkDescriptorSetLayoutBinding> bs;
  for (uint32_t binding : {uint32_t{MOIRE_BINDING_BASE_COLOR}, uint32_t{MOIRE_BINDING_TEX1D},
                           uint32_t{MOIRE_BINDING_TEX3D}, uint32_t{MOIRE_BINDING_LIGHTMAP},
                           uint32_t{MOIRE_BINDING_ENV}, uint32_t{MOIRE_BINDING_ENV_FLAT},
                           uint32_t{MOIRE_BINDING_EMISSIVE}, uint32_t{MOIRE_BINDING_METAL_ROUGH},
                           uint32_t{MOIRE_BINDING_OCCLUSION}, uint32_t{MOIRE_BINDING_HEIGHT},
                           uint32_t{MOIRE_BINDING_NORMAL}}) {
    VkDescriptorSetLayoutBinding b{};
    b.binding = binding;
    b.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    b.descriptorCount = 1;
    b.stageFlags = binding == MOIRE_BINDING_TEX1D
                       ? VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT
                       : VK_SHADER_STAGE_FRAGMENT_BIT;
    bs.push_back(b);
  }
  return createSetLayout(ctx, bs, "set 1: base colour texture");
}

OwnedPipelineLayout createMeshLayout(VkContext& ctx, VkDescriptorSetLayout frame,
                                     VkDescriptorSetLayout material) {
  VkDescriptorSetLayout sets[2] = {frame, material};
  VkPushConstantRange pcr{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                          sizeof(PushConstants)};
  VkPipelineLayoutCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  ci.setLayoutCount = 2;
  ci.pSetLayouts = sets;
  ci.pushConstantRangeCount = 1;
  ci.pPushConstantRanges = &pcr;
  VkPipelineLayout raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreatePipelineLayout(ctx.device(), &ci, nullptr, &raw));
  ctx.name(VK_OBJECT_TYPE_PIPELINE_LAYOUT, raw, "mesh pipeline layout");
  return OwnedPipelineLayout(ctx.device(), raw);
}

// Host-visible buffer of at least `bytes`, kept while big enough (a frame's UBO and SSBO are
// rewritten in place: every earlier submission has completed when the next frame writes them).
void ensureBuffer(VkContext& ctx, Buffer& b, VkDeviceSize bytes, VkBufferUsageFlags usage,
                  const char* name) {
  if (b.buffer && b.size >= bytes) return;
  { Buffer old = std::move(b); }
  b = createBuffer(ctx, std::max<VkDeviceSize>(bytes, 256), usage, true, name);
}

}  // namespace

// What one frame (one band loop) is made of, filled stage by stage by renderDirect.
struct FrameWork {
  ViewSetup view;
  std::vector<DrawItem> items;
  std::vector<int> order;
  FrameGeometry geometry;
  MaterialPlan plan;
  // The frame's textures by (image, srgb): from the cache, or recorded into `uploads` by the
  // first band's command buffer (null until then).
  std::map<std::pair<int, bool>, const GpuImage*> images;
  std::vector<std::pair<std::pair<int, bool>, TextureKey>> toUpload;
  std::vector<OwnedSampler> samplers;  // per slot - 1 (null for the white texture's)
  FrameUploads uploads;
  // The environment: the map (or the background colour as a constant 1x1 map) when a drawn
  // material reflects it or it is the background.
  bool useEnv = false, envBackground = false;
  std::shared_ptr<const EnvMap> envMap;
  bool useIbl = false;  // render.environment.lighting under render.shading = pbr
  // Probe cubes (render.environment.source = probe): per capture, and per draw k its capture.
  std::vector<GpuEnvironment> probeImages;
  std::vector<int> probeOfDraw;
  std::vector<DrawData> draws;
  std::vector<DrawCall> calls;
  FrameData frame{};
  std::vector<VkDescriptorSet> sets;
};

// What one frame in flight owns: its targets, shader data, descriptor sets and post pass, the
// work it was recorded from (samplers, uploads, probe cubes: alive until it completes), its
// submission and, once it has completed, its pixels. render() uses slot 0 and waits;
// submitFrame() alternates between the two slots, so the host records one frame while the
// device runs the other.
struct FrameSlot {
  Targets targets;
  // The frame UBO and the draw SSBO, and the descriptor pool (reset every frame; made again
  // when a frame needs more sets than it holds).
  Buffer frameUbo, drawSsbo;
  OwnedDescriptorPool pool;
  uint32_t poolMaterialSets = 0, poolProbeSets = 0;
  std::unique_ptr<PostPass> post;  // render.post, created on first use
  std::unique_ptr<FrameWork> work;
  VkContext::InFlight inFlight;
  uint64_t id = 0;            // submitFrame's number of the frame in this slot (0: none)
  bool readback = false;      // its pixels go to the host when it completes
  uint32_t height = 0;        // the frame's rows
  bool postOnDevice = false;  // they are the post pass's result
  bool taaOnDevice = false;   // they are the TAA resolve's (TaaPass::result of this slot)
  bool hasResult = false;
  ImageF result;
  // Frames without readback (submitFrame(..., false)) leave their image here for a presenter.
  GpuImage display;
  bool displayed = false;  // `display` holds this slot's last frame
};

struct GpuRenderer::Impl {
  // Declared first so that it is destroyed last: every other member holds objects of its device.
  std::unique_ptr<VkContext> ctx;
  std::string shaderDir, cacheDir;
  OwnedSetLayout frameLayout, materialLayout;
  OwnedPipelineLayout pipelineLayout;
  std::unique_ptr<MeshPipelines> pipes;
  TextureCache textures;
  GeometryBuffers geometry;
  std::array<FrameSlot, 2> slots;
  FrameSlot* cur = &slots[0];  // the slot renderDirect records into
  size_t nextSlot = 0;         // submitFrame's next slot
  uint64_t nextId = 1;
  bool async = false;                // renderDirect submits without waiting (submitFrame)
  FrameSlot* lastDisplay = nullptr;  // the slot of the last completed frame left for display
  GpuImage white;
  OwnedSampler whiteSampler;
  // Light maps: the sampler, and the 1x1 float image bound at MOIRE_BINDING_LIGHTMAP by draws
  // without one (every binding needs a valid descriptor).
  GpuImage lightmapDummy;
  OwnedSampler lightmapSampler;
  SpecialTextures specialDummies;  // one-texel 1D and 3D images for draws without special maps
  // Environment mapping: placeholders for the two environment bindings of the material set, the
  // samplers (lat-long: REPEAT in u; the others CLAMP_TO_EDGE; a cube ignores them: seamless),
  // and the uploaded map of the last render (kept while the settings hold the same map).
  GpuImage envDummyCube, envDummyFlat;
  OwnedSampler envRepeatU, envClamp;
  std::shared_ptr<const EnvMap> envSource;
  GpuEnvironment envImage;
  // render.environment.lighting: the bake (gpu/ibl_bake.hpp, made on first use) and its maps,
  // kept while the settings hold the same map and bake settings.
  std::unique_ptr<IblBake> iblBake;
  std::shared_ptr<const EnvMap> iblSource;
  IblSettings iblKey;
  uint64_t iblHash = 0;  // iblBakeKey of the bake held (0: none)
  GpuIblImages iblImages;
  std::unique_ptr<MipCompute> mips;  // render.texture.mip_generation = compute, on first use
  // The most bytes the render targets of one band may take (setFrameBandBudget; 0: the
  // default). 96 MiB: a 1080p MSAA 4x frame in three bands (77 MB of targets instead of 232 MB,
  // docs/PERFORMANCE.md), a 1080p frame without AA or a 720p MSAA 4x one in one band.
  static constexpr uint64_t kDefaultBandBudget = uint64_t{96} << 20;
  uint64_t bandBudget = kDefaultBandBudget;
  // One pass of renderEmulated: the sample's offset and whether inputs are interpolated back at
  // the pixel centre. Zero / false for every other render.
  PassShift pass;
  // FSAA: the k-times frame is box-filtered down by this factor band by band as it is read
  // back. 1 for every other render.
  int fsaaDown = 1;
  // render.post on the device (set by render for the frame it renders): a frame of one band
  // runs the post pass in its own command buffer on the colour target, without a host copy,
  // and sets postDone. Null, or a frame of several bands: the host path (PostPass::run).
  const PostSettings* devicePost = nullptr;
  bool postDone = false;
  // render.post.method = taa: the camera of the frame before and the device-resident history.
  TaaTracker taaTracker;
  std::unique_ptr<TaaPass> taa;
  // Set by renderTaa for the frame it renders: a frame of one band with an RGBA32F target
  // records the resolve in its own command buffer on the colour target and the depth (no host
  // copy; renderDirect sets taaThisFrame). Null, or any other frame: the host path
  // (TaaPass::resolve).
  const TaaParams* deviceTaa = nullptr;
  bool taaThisFrame = false;

  explicit Impl(const GpuOptions& o);
  void createPlaceholders();
  ImageF render(const Scene& scene, const RenderSettings& s);
  ImageF renderTaa(const Scene& scene, const RenderSettings& s);
  // renderTaa without the HUD: also submitFrame's TAA frame, recorded into the current slot and
  // left in flight with its resolve (an empty image returned); a frame in bands is resolved on
  // the host as in render().
  ImageF resolveTaa(const Scene& scene, const RenderSettings& s);
  int slotIndex(const FrameSlot& slot) const { return static_cast<int>(&slot - slots.data()); }
  // The frame before render.post; `depth` (when not null) receives the depth of sample 0 of
  // each pixel in red (docs/techniques/smaa.md "Depth edges").
  ImageF renderFrame(const Scene& scene, const RenderSettings& s, ImageF* depth);
  ImageF renderFsaa(const Scene& scene, const RenderSettings& s, ImageF* depth);
  ImageF renderEmulated(const Scene& scene, const RenderSettings& s, ImageF* depth);
  ImageF renderDirect(const Scene& scene, const RenderSettings& s, ImageF* depth);
  // The stages of renderDirect, in order.
  void prepareTextures(FrameWork& f, const Scene& scene, const RenderSettings& s);
  void prepareEnvironment(FrameWork& f, const Scene& scene, const RenderSettings& s);
  void prepareIbl(FrameWork& f, const RenderSettings& s);
  void prepareProbes(FrameWork& f, const RenderSettings& s);
  void recordUploads(FrameWork& f, const Scene& scene, const MipSpec& mip, VkCommandBuffer cmd);
  // One texture and its mip chain (the blit chain through the disk cache, mip_disk_cache.hpp).
  GpuImage uploadTexture(FrameWork& f, const Image& image, bool srgb, uint64_t hash,
                         const MipSpec& mip, VkCommandBuffer cmd, const std::string& name);
  std::optional<MipCacheDevice> mipDevice;
  SetBindings bindings(FrameWork& f, VkCommandBuffer cmd);
  void allocateSets(FrameWork& f, VkCommandBuffer cmd);
  // The frame's multisample state: every draw's pipeline shares it.
  MeshPipeKey meshKey(const RenderSettings& s) const;
  void checkSupported(const RenderSettings& s) const;
  void reloadShaders();
  std::vector<Image> mipChain(const Image& image, bool srgb, const MipSpec& mip);
  void releaseCaches();
  MipCompute* mipCompute(const MipSpec& m) {
    if (m.generation != MipGeneration::Compute) return nullptr;
    if (!mips) mips = std::make_unique<MipCompute>(*ctx, shaderDir, cacheDir);
    return mips.get();
  }
  PostPass& postPass(FrameSlot& slot) {
    if (!slot.post) slot.post = std::make_unique<PostPass>(*ctx, shaderDir, cacheDir);
    return *slot.post;
  }
  PostPass& postPass() { return postPass(slots[0]); }
  // Frames in flight: submitFrame / waitFrame, and what waits for them.
  uint64_t submitFrame(const Scene& scene, const RenderSettings& s, bool readback);
  ImageF waitFrame(uint64_t id);
  bool asyncEligible(const RenderSettings& s) const;
  // Whether the frame is made on the host from several renders: FSAA's filter applied per band
  // as it is read back, emulated sample locations' passes averaged there. The device-side passes
  // (render.post, TAA) and frames in flight need one render on the device.
  bool composedOnHost(const RenderSettings& s) const {
    return s.aa.method == AaMethod::Fsaa ||
           locationsPath(s.aa, ctx->caps(), "") == LocationsPath::Emulated;
  }
  // Waits for the slot's frame (if any), commits its uploads, and takes its pixels.
  void finishSlot(FrameSlot& slot);
  void finishAll();
  void recordBands(FrameWork& f, const Scene& scene, const RenderSettings& s, GeometryPass& gp,
                   const BandPlan& bands, ImageF* depth, ImageF& out, bool post);
  void prepareFrame(FrameWork& f, const Scene& scene, const RenderSettings& s);
  void submitInFlight(std::unique_ptr<FrameWork> work, const Scene& scene, const RenderSettings& s,
                      GeometryPass& gp, bool post);
  bool anyInFlight() const;
  ~Impl() {
    // Nothing may be destroyed while the device uses it.
    try {
      finishAll();
    } catch (...) {
      vkDeviceWaitIdle(ctx->device());
    }
  }
};

GpuRenderer::Impl::Impl(const GpuOptions& o) {
  ContextOptions co;
  co.deviceIndex = o.deviceIndex;
  co.validation = o.validation;
  cacheDir = resolveCacheDir(o.cacheDir);
  co.pipelineCacheFile = pipelineCachePath(cacheDir);
  co.instanceExtensions = o.instanceExtensions;
  co.deviceExtensions = o.deviceExtensions;
  ctx = std::make_unique<VkContext>(co);
  shaderDir = resolveShaderDir(o.shaderDir);
  frameLayout = createFrameSetLayout(*ctx);
  materialLayout = createMaterialSetLayout(*ctx);
  pipelineLayout = createMeshLayout(*ctx, frameLayout.get(), materialLayout.get());
  pipes = std::make_unique<MeshPipelines>(*ctx, shaderDir, cacheDir, pipelineLayout.get());
  createPlaceholders();
}

void GpuRenderer::Impl::createPlaceholders() {
  // The 1x1 white texture sampled by materials without a base colour texture.
  Image w;
  w.name = "white";
  w.width = w.height = 1;
  w.data = {255, 255, 255, 255};
  std::vector<Buffer> staging;
  ctx->submitNow([&](VkCommandBuffer cmd) {
    white = recordTextureUpload(*ctx, cmd, w, false, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                                staging, "white texture");
    lightmapDummy = recordLightmapUpload(*ctx, cmd, ImageF(1, 1, glm::vec4(1.0f)), staging,
                                         "light map placeholder");
    specialDummies = recordSpecialUpload(*ctx, cmd, SpecialMaps{}, staging, "no special maps");
  });
  whiteSampler = createSampler(*ctx, SamplerDesc{}, "white sampler");
  lightmapSampler = createLightmapSampler(*ctx, "light map sampler");
  // The placeholders of the unused environment bindings (1x1, cleared so that they are valid to
  // sample; spec "Descriptor Set Updates": every statically used descriptor must be valid) and
  // the samplers: bilinear within a level, LINEAR between levels (reflection.glsl always gives
  // an explicit LOD).
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  envDummyCube = createLayered(*ctx, 1, 1, 6, true, usage, "environment placeholder cube");
  envDummyFlat = createLayered(*ctx, 1, 1, 1, false, usage, "environment placeholder 2d");
  ctx->submitNow([&](VkCommandBuffer cmd) {
    for (VkImage im : {envDummyCube.image.get(), envDummyFlat.image.get()})
      recordPlaceholderClear(cmd, im, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
  });
  SamplerDesc esd;
  esd.magFilter = esd.minFilter = Filter::Linear;
  esd.mipmapMode = MipmapMode::Linear;
  esd.addressModeU = AddressMode::Repeat;
  esd.addressModeV = esd.addressModeW = AddressMode::ClampToEdge;
  envRepeatU = createSampler(*ctx, esd, "environment repeat-u sampler");
  esd.addressModeU = AddressMode::ClampToEdge;
  envClamp = createSampler(*ctx, esd, "environment clamp sampler");
}

ImageF GpuRenderer::Impl::render(const Scene& scene, const RenderSettings& s) {
  // The synchronous path records into slot 0: whatever is in flight completes first.
  finishAll();
  if (s.post.method == PostMethod::Taa) return renderTaa(scene, s);
  // render.post.smaa.edge_detection = depth: the frame's depth goes with it; otherwise none is
  // read back (no extra work on the ordinary path).
  ImageF depth;
  ImageF* const want = smaaNeedsDepth(s.post) ? &depth : nullptr;
  // The post pass on the device image unless SMAA's depth edges need the depth on the host, or
  // the frame is made on the host from several renders (FSAA's filter is applied per band as
  // it is read back; emulated locations average their passes there).
  const bool onDevice = postActive(s.post) && !want && !composedOnHost(s);
  devicePost = onDevice ? &s.post : nullptr;
  postDone = false;
  ImageF frame;
  try {
    frame = renderFrame(scene, s, want);
  } catch (...) {
    devicePost = nullptr;
    throw;
  }
  devicePost = nullptr;
  // Without render.post `frame` is returned as is: moved, not copied (PostPass::run's copy of a
  // 1080p float image was 33 MB of peak RSS).
  if (!postActive(s.post) || postDone) return frame;
  return postPass().run(frame, s.post, want);  // render.post (post_pass.cpp)
}

// render.post.method = taa: the frame rasterized with this frame's jitter and resolved against the
// history (gpu/taa_pass.hpp): on the device in the frame's command buffer from its colour target
// and depth (sample 0's, as for SMAA's depth edges) when renderDirect can (one band, RGBA32F),
// else from the frame and depth read back; the HUD after it.
ImageF GpuRenderer::Impl::renderTaa(const Scene& scene, const RenderSettings& s) {
  ImageF out = resolveTaa(scene, s);
  return s.post.overlay ? postPass().run(out, s.post) : out;
}

ImageF GpuRenderer::Impl::resolveTaa(const Scene& scene, const RenderSettings& s) {
  RenderSettings centred = s;
  centred.jitter = glm::vec2(0.0f);
  const ViewSetup view = resolveView(scene, centred);
  const TaaParams p = taaTracker.begin(view, s);
  if (!taa) taa = std::make_unique<TaaPass>(*ctx, shaderDir, cacheDir);
  const RenderSettings fs = taaFrameSettings(s);
  // On the device unless the frame is made on the host from several renders (as render.post).
  deviceTaa = composedOnHost(fs) ? nullptr : &p;
  taaThisFrame = false;
  ImageF depth, frame;
  try {
    frame = renderFrame(scene, fs, &depth);
  } catch (...) {
    deviceTaa = nullptr;
    taaThisFrame = false;
    throw;
  }
  deviceTaa = nullptr;
  const bool resolved = taaThisFrame;  // the frame is the resolve's output
  taaThisFrame = false;
  ImageF out = resolved ? std::move(frame) : taa->resolve(frame, depth, p);
  taaTracker.end(view, s);
  return out;
}

void GpuRenderer::Impl::checkSupported(const RenderSettings& s) const {
  validateAgainstDevice(s, ctx->caps(), "");
  if (s.probe.reflection == ReflectionMethod::Raytrace)
    throw InputError("", "render.environment.reflection",
                     "raytrace is the CPU reference's (a BVH traced on the CPU); the GPU path "
                     "looks the environment up: use --backend cpu or reflection lookup");
  const LocationsPath lp = locationsPath(s.aa, ctx->caps(), "");
  if (lp == LocationsPath::Emulated && s.aa.method != AaMethod::Fsaa) {
    // Each emulated pass rasterizes one sample at the pixel centre: there is no partial coverage
    // inside a pass for the centroid to move towards.
    if (s.aa.centroid && s.aa.rasterSamples() > 1)
      throw InputError("", "render.aa.centroid",
                       "is not implemented with emulated sample locations (one sample per pass); "
                       "use pattern standard");
    // Each emulated pass has one sample, so the hardware cannot make a mask from alpha there.
    if (s.aa.alphaToCoverage && s.aa.rasterSamples() > 1)
      throw InputError("", "render.aa.alpha_to_coverage",
                       "is not implemented with emulated sample locations (one sample per pass); "
                       "use pattern standard");
  }
}

ImageF GpuRenderer::Impl::renderFrame(const Scene& scene, const RenderSettings& s, ImageF* depth) {
  checkSupported(s);
  const LocationsPath lp = locationsPath(s.aa, ctx->caps(), "");
  if (lp == LocationsPath::Emulated && s.aa.method != AaMethod::Fsaa)
    return renderEmulated(scene, s, depth);
  if (s.aa.method == AaMethod::Fsaa) return renderFsaa(scene, s, depth);
  return renderDirect(scene, s, depth);
}

ImageF GpuRenderer::Impl::renderFsaa(const Scene& scene, const RenderSettings& s, ImageF* depth) {
  const FsaaPlan fsaa = planFsaa(s);  // core/frame_plan: the k-times frame both paths render
  const int k = fsaa.factor;
  if (locationsPath(fsaa.raster.aa, ctx->caps(), "") != LocationsPath::Emulated) {
    // The k x k box filter band by band as each band is read back (fsaaDown): the k-times
    // frame never exists whole on the host (133 MB at 1080p FSAA 2x).
    fsaaDown = k;
    try {
      ImageF out = renderFrame(scene, fsaa.raster, depth);
      fsaaDown = 1;
      return out;
    } catch (...) {
      fsaaDown = 1;
      throw;
    }
  }
  // Emulated locations: the k-times frame is the mean of its passes, then filtered whole (the
  // same sums in the same order as copyBandToHost).
  ImageF hiDepth;
  const ImageF hi = renderFrame(scene, fsaa.raster, depth ? &hiDepth : nullptr);
  if (depth) *depth = smaaFsaaDepth(hiDepth, k);
  ImageF out(s.width, s.height);
  const float inv = 1.0f / static_cast<float>(k * k);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      glm::vec4 sum(0.0f);
      for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) sum += hi.at(x * k + i, y * k + j);
      out.set(x, y, sum * inv);
    }
  return out;
}

void GpuRenderer::Impl::prepareTextures(FrameWork& f, const Scene& scene, const RenderSettings& s) {
  textures.beginFrame();
  const MipSpec mip = mipSpec(s.texture);
  for (const auto& key : f.plan.slotImage) {
    if (key.first < 0 || f.images.count(key)) continue;
    const TextureKey tk = textureKey(scene.images[static_cast<size_t>(key.first)], key.second, mip);
    f.images[key] = textures.find(tk);  // null: recorded by recordUploads
    if (!f.images[key]) f.toUpload.emplace_back(key, tk);
  }
  const MaterialPlan& plan = f.plan;
  for (size_t k = 0; k < plan.slotTexture.size(); ++k)
    f.samplers.push_back(
        plan.slotTexture[k] < 0
            ? OwnedSampler{}  // the white texture's (light maps)
            : createSampler(*ctx, plan.slotResolved[k].sampler,
                            "texture " + std::to_string(plan.slotTexture[k]) + " sampler"));
  for (const std::string& n : plan.notes) std::cerr << "moire: note: " << n << "\n";
}

void GpuRenderer::Impl::prepareEnvironment(FrameWork& f, const Scene& scene,
                                           const RenderSettings& s) {
  const EnvironmentSettings& es = s.environment;
  bool anyReflective = false;
  for (int i : f.order) {
    const DrawItem& it = f.items[static_cast<size_t>(i)];
    anyReflective |= materialOf(scene, scene.meshes[static_cast<size_t>(it.mesh)]
                                           .primitives[static_cast<size_t>(it.primitive)])
                         .reflection.reflective();
  }
  f.envBackground = es.background && es.map != nullptr;
  f.useEnv = anyReflective || f.envBackground;
  f.envMap = es.map;
  if (f.useEnv && !f.envMap) {
    auto constant = std::make_shared<EnvMap>();
    constant->faces.emplace_back(1, 1, glm::vec4(glm::vec3(s.background), 1.0f));
    f.envMap = std::move(constant);
  }
  if (!f.useEnv || f.envMap == envSource) return;
  finishAll();  // a frame in flight may still read the old map
  // Uploaded with its blit chain and kept for the next render while the settings hold the map.
  { GpuEnvironment old = std::move(envImage); }  // handles before memory
  envSource.reset();
  std::vector<Buffer> staging;
  ctx->submitNow([&](VkCommandBuffer cmd) {
    envImage =
        recordEnvironmentUpload(*ctx, cmd, *f.envMap, true, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                staging, "environment map");
  });
  envSource = f.envMap;
}

void GpuRenderer::Impl::prepareIbl(FrameWork& f, const RenderSettings& s) {
  const EnvironmentSettings& es = s.environment;
  f.useIbl = s.shading == ShadingModel::Pbr && es.lighting.enabled && es.map != nullptr;
  if (!f.useIbl) return;
  const IblSettings& k = es.lighting;
  if (iblSource == es.map && iblSameBake(iblKey, k)) return;
  // Another map object (a reload, another scene file): the same texels keep the bake.
  const uint64_t hash = iblBakeKey(*es.map, k);
  if (iblHash != 0 && hash == iblHash) {
    iblSource = es.map;
    iblKey = k;
    return;
  }
  finishAll();  // a frame in flight may still read the old maps
  { GpuIblImages old = std::move(iblImages); }
  iblSource.reset();
  if (!iblBake) iblBake = std::make_unique<IblBake>(*ctx, shaderDir, cacheDir);
  // Baked on the device by compute shaders and kept there (docs/techniques/
  // image-based-lighting.md); only the 9 SH coefficients are read by the host, into FrameData.
  std::vector<Buffer> staging;
  ctx->submitNow([&](VkCommandBuffer cmd) {
    iblImages = iblBake->record(cmd, *es.map, k, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, staging);
  });
  iblBake->resetSets();
  { GpuEnvironment input = std::move(iblImages.input); }  // the upload is no longer read
  iblSource = es.map;
  iblKey = k;
  iblHash = hash;
}

void GpuRenderer::Impl::prepareProbes(FrameWork& f, const RenderSettings& s) {
  // Each capture (core/probe.hpp) uploaded as a cube with its blit chain (read back from the six
  // face renders and uploaded again: the faces come from GpuRenderer::render like any image);
  // the draws of its object get material sets of their own that bind it instead of the file
  // environment (DrawData::envReflect.z = 1).
  f.probeOfDraw.assign(f.order.size(), -1);
  if (s.probe.captures.empty()) return;
  std::vector<Buffer> staging;
  ctx->submitNow([&](VkCommandBuffer cmd) {
    for (size_t c = 0; c < s.probe.captures.size(); ++c)
      f.probeImages.push_back(recordEnvironmentUpload(*ctx, cmd, *s.probe.captures[c].cube, true,
                                                      VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                                      staging, "probe cube " + std::to_string(c)));
  });
  for (size_t k = 0; k < f.order.size(); ++k)
    for (size_t c = 0; c < s.probe.captures.size(); ++c) {
      const std::vector<int>& d = s.probe.captures[c].draws;
      if (std::find(d.begin(), d.end(), f.order[k]) != d.end())
        f.probeOfDraw[k] = static_cast<int>(c);
    }
}

void GpuRenderer::Impl::recordUploads(FrameWork& f, const Scene& scene, const MipSpec& mip,
                                      VkCommandBuffer cmd) {
  // Texture uploads and their mip chains, ending in SHADER_READ_ONLY_OPTIMAL; only those not in
  // the cache (two scene images with the same texels share one).
  for (const auto& [key, tk] : f.toUpload) {
    auto it = f.uploads.textures.find(tk);
    if (it == f.uploads.textures.end())
      it = f.uploads.textures
               .emplace(tk, uploadTexture(f, scene.images[static_cast<size_t>(key.first)],
                                          key.second, tk.hash, mip, cmd,
                                          "image " + std::to_string(key.first) +
                                              (key.second ? " (srgb)" : " (unorm)")))
               .first;
    f.images[key] = &it->second;
  }
}

GpuImage GpuRenderer::Impl::uploadTexture(FrameWork& f, const Image& image, bool srgb,
                                          uint64_t hash, const MipSpec& mip, VkCommandBuffer cmd,
                                          const std::string& name) {
  const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  // The compute chain costs no JIT of its own (moire's shader, in Mesa's cache): made each time.
  if (mipCompute(mip) || cacheDir.empty())
    return recordTextureUpload(*ctx, cmd, image, srgb, ro, f.uploads.staging, name, mipCompute(mip),
                               mip.filter);
  // The blit chain: from the disk cache when this device stored it, else blitted and stored.
  if (!mipDevice) mipDevice = mipCacheDevice(ctx->physicalDevice());
  const std::string file = mipChainFile(cacheDir, hash, image, srgb);
  std::vector<uint8_t> chain;
  if (readMipChainFile(file, *mipDevice, image, srgb, &chain))
    return recordChainUpload(*ctx, cmd, chain, image, srgb, f.uploads.staging, name);
  PendingMipChain& p = f.uploads.mipChains.emplace_back();
  p.file = file;
  p.device = *mipDevice;
  return recordUploadKeepingChain(*ctx, cmd, image, srgb, f.uploads.staging, name, p);
}

SetBindings GpuRenderer::Impl::bindings(FrameWork& f, VkCommandBuffer cmd) {
  const MaterialPlan& plan = f.plan;
  const size_t nTex = plan.slotTexture.size() + 1;
  SetBindings b;
  b.frameUbo = cur->frameUbo.buffer.get();
  b.drawSsbo = cur->drawSsbo.buffer.get();
  b.heatSsbo = geometry.heat();
  const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  b.baseColor.assign(nTex, {whiteSampler.get(), white.view.get(), ro});
  for (size_t k = 0; k < plan.slotTexture.size(); ++k)
    if (plan.slotTexture[k] >= 0)
      b.baseColor[k + 1] = {f.samplers[k].get(), f.images.at(plan.slotImage[k])->view.get(), ro};
  // Each set's light map, the placeholder where none: from the cache (by content, as the
  // textures), else uploaded by this frame.
  b.lightmap.assign(nTex, {lightmapSampler.get(), lightmapDummy.view.get(), ro});
  for (size_t k = 0; k < plan.slotLightmap.size(); ++k) {
    const ImageF* lm = plan.slotLightmap[k];
    if (!lm) continue;
    const TextureKey lk = lightmapKey(*lm);
    const GpuImage* img = textures.find(lk);
    if (!img) {
      auto it = f.uploads.textures.find(lk);
      if (it == f.uploads.textures.end())
        it = f.uploads.textures
                 .emplace(lk, recordLightmapUpload(*ctx, cmd, *lm, f.uploads.staging,
                                                   "light map " + std::to_string(k + 1)))
                 .first;
      img = &it->second;
    }
    b.lightmap[k + 1].imageView = img->view.get();
  }
  // The special maps of each set's material, baked on the CPU (or the dummies).
  for (const MaterialPlan::SetKey& key : plan.setKeys)
    b.special.push_back(
        key.special < 0
            ? &specialDummies
            : &textures.special(*ctx, cmd, *plan.specialOf.at(key.special), f.uploads,
                                "materials[" + std::to_string(key.special) + "] special"));
  const bool cube = f.useEnv && f.envMap->type == EnvMapType::Cube;
  b.env = {
      VkDescriptorImageInfo{envClamp.get(),
                            cube ? envImage.image.view.get() : envDummyCube.view.get(), ro},
      VkDescriptorImageInfo{
          f.useEnv && f.envMap->type == EnvMapType::LatLong ? envRepeatU.get() : envClamp.get(),
          f.useEnv ? envImage.arrayView() : envDummyFlat.view.get(), ro}};
  b.ibl = {
      VkDescriptorImageInfo{
          envClamp.get(), f.useIbl ? iblImages.irradiance.view.get() : envDummyCube.view.get(), ro},
      VkDescriptorImageInfo{envClamp.get(),
                            f.useIbl ? iblImages.specular.view.get() : envDummyCube.view.get(), ro},
      VkDescriptorImageInfo{envClamp.get(),
                            f.useIbl ? iblImages.lut.view.get() : envDummyFlat.view.get(), ro}};
  for (size_t k = 0; k < f.order.size(); ++k) {
    if (f.probeOfDraw[k] < 0) continue;
    const GpuEnvironment& pe = f.probeImages[static_cast<size_t>(f.probeOfDraw[k])];
    b.probes.push_back({k,
                        {VkDescriptorImageInfo{envClamp.get(), pe.image.view.get(), ro},
                         VkDescriptorImageInfo{envClamp.get(), pe.arrayView(), ro}}});
  }
  return b;
}

void GpuRenderer::Impl::allocateSets(FrameWork& f, VkCommandBuffer cmd) {
  const SetBindings b = bindings(f, cmd);
  const auto nSets = static_cast<uint32_t>(f.plan.setKeys.size());
  const auto nProbes = static_cast<uint32_t>(b.probes.size());
  FrameSlot& slot = *cur;
  if (!slot.pool || nSets > slot.poolMaterialSets || nProbes > slot.poolProbeSets) {
    slot.poolMaterialSets = std::max(nSets, slot.poolMaterialSets);
    slot.poolProbeSets = std::max(nProbes, slot.poolProbeSets);
    slot.pool = createFramePool(*ctx, slot.poolMaterialSets, slot.poolProbeSets);
  } else {
    // The previous frame's sets are no longer in use: its submissions have completed.
    MOIRE_VK_CHECK(vkResetDescriptorPool(ctx->device(), slot.pool.get(), 0));
  }
  f.sets = writeFrameSets(ctx->device(), slot.pool.get(), frameLayout.get(), materialLayout.get(),
                          f.plan, b);
  // Each draw's material set: its probe set, else its material's.
  size_t probe = 0;
  for (size_t k = 0; k < f.calls.size(); ++k)
    f.calls[k].materialSet =
        f.probeOfDraw[k] >= 0 ? f.sets[1 + nSets + probe++] : f.sets[1 + f.plan.drawSet[k]];
}

MeshPipeKey GpuRenderer::Impl::meshKey(const RenderSettings& s) const {
  const int samples = s.aa.rasterSamples();
  MeshPipeKey key;
  key.samples = samples;
  // VK_EXT_sample_locations: the pattern's positions go into the pipelines.
  if (samples > 1 && locationsPath(s.aa, ctx->caps(), "") == LocationsPath::Extension)
    for (const glm::vec2& p : samplePattern(s.aa)) {
      key.locations.push_back(p.x);
      key.locations.push_back(p.y);
    }
  // render.aa.method = csaa (checkSupported let it through only on a mixed-sample device): the
  // colour attachment has render.aa.color_samples samples, the depth render.aa.samples.
  key.colorSamples = samples;
  if (s.aa.method == AaMethod::Csaa) {
    const MixedSamplesPlan plan = planMixedSamples(s.aa, ctx->caps());
    if (!plan.ok())
      throw InputError("", "render.aa.method",
                       "csaa runs on the CPU reference only (--backend cpu): " + plan.whyNot);
    key.colorSamples = plan.colorSamples;
  }
  // Sample shading off is 0 in the key; minSampleShading 0 with the flag on shades once per
  // pixel anyway (ceil(N * 0) <= 1), so the two are the same pipeline state in effect.
  key.minSampleShading =
      s.aa.sampleShading && samples > 1 ? std::max(s.aa.minSampleShading, 1e-6f) : 0.0f;
  key.atCentre = pass.atCentre;
  key.centroid = s.aa.centroid && samples > 1;
  key.colorFormat = s.targetFormat == TargetFormat::Rgba16f ? kColorFormat16 : kColorFormat;
  return key;
}

void GpuRenderer::Impl::prepareFrame(FrameWork& f, const Scene& scene, const RenderSettings& s) {
  // 1. The scene on the host (docs/RENDERING.md "Transform"): the view, the flattened items in
  //    the contract's draw order (a probe capture leaves out its own object, core/probe.hpp),
  //    the geometry and the material plan.
  f.view = resolveView(scene, s);
  f.items = flatten(scene);
  f.order = drawOrder(scene, f.items, f.view.view);
  if (!s.probe.hiddenDraws.empty())
    std::erase_if(f.order, [&](int i) { return s.probe.hidden(i); });
  f.geometry = buildFrameGeometry(scene, f.items, f.order, s.debug);
  f.plan = planMaterials(scene, f.items, f.order, s.texture, ctx->caps(),
                         s.shading == ShadingModel::Pbr, s.normalMaps);
  // 2. What the device already holds: textures, environment, probes.
  prepareTextures(f, scene, s);
  prepareEnvironment(f, scene, s);
  prepareIbl(f, s);
  prepareProbes(f, s);
  // 3. The shader data, the geometry buffers (kept while unchanged; a frame in flight may read
  //    the old ones, so it completes first), the draw calls.
  f.draws = buildDrawData(scene, f.items, f.order, f.plan, f.geometry, s,
                          f.useEnv ? f.envMap.get() : nullptr, f.probeOfDraw);
  f.frame = buildFrameData(f.view, s, pass, f.useEnv ? f.envMap.get() : nullptr, envImage.levels);
  if (f.useIbl)
    setIblFrameData(f.frame, s.environment.lighting, iblImages.specularLevels,
                    static_cast<const glm::vec4*>(iblImages.sh.mapped));
  const uint64_t geometryHash = GeometryBuffers::hashOf(f.geometry);
  if (!geometry.holds(geometryHash)) {
    finishAll();
    geometry.upload(*ctx, f.geometry, geometryHash);
  }
  FrameSlot& slot = *cur;
  ensureBuffer(*ctx, slot.frameUbo, sizeof(FrameData), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
               "frame data");
  ensureBuffer(*ctx, slot.drawSsbo, std::max<size_t>(f.draws.size(), 1) * sizeof(DrawData),
               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "draw data");
  if (!f.draws.empty())
    std::memcpy(slot.drawSsbo.mapped, f.draws.data(), f.draws.size() * sizeof(DrawData));
  for (int i : f.order) {
    const DrawItem& it = f.items[static_cast<size_t>(i)];
    const Range& r = f.geometry.range(it);
    f.calls.push_back({r.firstIndex, r.indexCount, r.vertexOffset, it.mirrored, VK_NULL_HANDLE});
  }
}

ImageF GpuRenderer::Impl::renderDirect(const Scene& scene, const RenderSettings& s, ImageF* depth) {
  if (s.width <= 0 || s.height <= 0)
    throw InputError("", "image",
                     std::to_string(s.width) + "x" + std::to_string(s.height) + " is not a size");
  const auto W = static_cast<uint32_t>(s.width), H = static_cast<uint32_t>(s.height);
  auto work = std::make_unique<FrameWork>();
  FrameWork& f = *work;
  prepareFrame(f, scene, s);
  FrameSlot& slot = *cur;
  // 4. The multisample state, the targets and the bands.
  const MeshPipeKey key = meshKey(s);
  TargetSpec ts{W,
                0,
                key.samples,
                key.colorSamples,
                !key.locations.empty(),
                depth != nullptr,
                key.colorFormat};
  // Bands (core planBands) when the targets would exceed bandBudget: on lavapipe device memory
  // is host memory, and the 4-sample RGBA32F colour of a 1080p frame alone is 133 MB of RSS
  // (docs/PERFORMANCE.md, peak RSS). Rows a multiple of FSAA's factor and even.
  const auto down = static_cast<uint32_t>(fsaaDown);
  const BandPlan bands = planBands(H, targetBytesPerRow(ts), bandBudget, std::lcm(2u, down));
  ts.height = bands.rows;
  ensureTargets(*ctx, slot.targets, ts);

  GeometryPass gp;
  gp.targets = &slot.targets;
  gp.width = W;
  gp.height = H;
  gp.clear = s.background;
  gp.background = f.envBackground;
  gp.pipelines = pipes.get();
  gp.key = &key;
  gp.layout = pipelineLayout.get();
  gp.vertices = geometry.vertices();
  gp.indices = geometry.indices();
  gp.draws = &f.draws;
  gp.calls = &f.calls;
  // render.post on the device: one band only (the post pass needs the whole frame); temporal AA
  // likewise, from an RGBA32F target (its input is copied, not converted).
  const bool post = devicePost && bands.count == 1 && fsaaDown == 1;
  taaThisFrame = deviceTaa && bands.count == 1 && fsaaDown == 1 &&
                 key.colorFormat == VK_FORMAT_R32G32B32A32_SFLOAT;
  // In flight (submitFrame, one band): read back only when asked; a frame in bands is made on
  // the host from its bands' readbacks.
  const bool inFlight = async && bands.count == 1;
  gp.readColor = !post && !taaThisFrame && (!inFlight || slot.readback);
  if (post) postPass(slot).plan(W, H, *devicePost);
  if (inFlight) {
    submitInFlight(std::move(work), scene, s, gp, post);
    return ImageF{};
  }
  ImageF out;
  recordBands(f, scene, s, gp, bands, depth, out, post);
  return out;
}

// A frame in flight (submitFrame): recorded and submitted, not waited for; finishSlot takes its
// pixels when it has completed. Its work stays with the slot until then.
void GpuRenderer::Impl::submitInFlight(std::unique_ptr<FrameWork> work, const Scene& scene,
                                       const RenderSettings& s, GeometryPass& gp, bool post) {
  FrameSlot& slot = *cur;
  FrameWork& f = *work;
  std::memcpy(slot.frameUbo.mapped, &f.frame, sizeof f.frame);
  const MipSpec mip = mipSpec(s.texture);
  const VkFormat format = gp.key->colorFormat;
  const auto record = [&](VkCommandBuffer cmd) {
    recordUploads(f, scene, mip, cmd);
    allocateSets(f, cmd);
    gp.frameSet = f.sets[0];
    gp.firstMaterialSet = f.sets[1];
    recordGeometryBand(*ctx, cmd, gp, 0, gp.height);
    if (taaThisFrame) {
      // The resolve reads back or fills the presenter's image itself (its own output image).
      taa->record(cmd, slot.targets.color.image.get(), slot.targets.depthReadback.buffer.get(),
                  *deviceTaa,
                  {slotIndex(slot), slot.readback, slot.readback ? nullptr : &slot.display});
      return;
    }
    if (post) postPass(slot).recordFromImage(cmd, slot.targets.color.image.get(), format);
    if (slot.readback) return;
    // For a presenter: the final image, copied on the device.
    ctx->passBegin(cmd, "display");
    recordToDisplay(*ctx, cmd, post ? postPass(slot).outputImage() : slot.targets.color.image.get(),
                    post ? VK_FORMAT_R32G32B32A32_SFLOAT : format, gp.width, gp.height,
                    slot.display);
    ctx->passEnd(cmd, "display");
  };
  slot.inFlight = ctx->submitAsync(static_cast<int>(&slot - slots.data()), record);
  slot.displayed = !slot.readback;
  slot.work = std::move(work);
  slot.postOnDevice = post;
  slot.taaOnDevice = taaThisFrame;
  slot.height = gp.height;
  postDone = post;
}

void GpuRenderer::Impl::recordBands(FrameWork& f, const Scene& scene, const RenderSettings& s,
                                    GeometryPass& gp, const BandPlan& bands, ImageF* depth,
                                    ImageF& out, bool post) {
  FrameSlot& slot = *cur;
  const uint32_t H = gp.height;
  const MipSpec mip = mipSpec(s.texture);
  const int outW = s.width / fsaaDown, outH = s.height / fsaaDown;
  // The device passes' results replace `out`; the depth stays on the device with them.
  const bool onDevice = post || taaThisFrame;
  if (!onDevice) out = ImageF(outW, outH);
  if (depth && !onDevice) *depth = ImageF(outW, outH, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  // Band by band: the previous band's submission has completed (submitNow waits) before the
  // next reuses the targets and rewrites the frame UBO. The background shader adds the band's
  // first row back (envViewport.w) to find the full frame's pixel.
  for (uint32_t y0 = 0; y0 < H; y0 += bands.rows) {
    const uint32_t rows = std::min(bands.rows, H - y0);
    f.frame.envViewport.w = static_cast<float>(y0);
    std::memcpy(slot.frameUbo.mapped, &f.frame, sizeof f.frame);
    ctx->submitNow([&](VkCommandBuffer cmd) {
      if (y0 == 0) {
        recordUploads(f, scene, mip, cmd);
        allocateSets(f, cmd);
        gp.frameSet = f.sets[0];
        gp.firstMaterialSet = f.sets[1];
      }
      recordGeometryBand(*ctx, cmd, gp, y0, rows);
      if (post)
        postPass(slot).recordFromImage(cmd, slot.targets.color.image.get(), gp.key->colorFormat);
      if (taaThisFrame)
        taa->record(cmd, slot.targets.color.image.get(), slot.targets.depthReadback.buffer.get(),
                    *deviceTaa, {slotIndex(slot), true, nullptr});
    });
    if (y0 == 0) {
      if (mips && !anyInFlight()) mips->releaseRecorded();  // the submission has completed
      textures.commit(f.uploads);
    }
    if (post) {
      postDone = true;
      out = postPass(slot).result();
      return;
    }
    if (taaThisFrame) {
      out = taa->result(slotIndex(slot));
      return;
    }
    copyBandToHost(slot.targets, y0, rows, fsaaDown, out, depth);
  }
}

bool GpuRenderer::Impl::anyInFlight() const {
  return std::any_of(slots.begin(), slots.end(),
                     [](const FrameSlot& s) { return s.inFlight.pending(); });
}

void GpuRenderer::Impl::finishSlot(FrameSlot& slot) {
  if (!slot.inFlight.pending()) return;
  ctx->wait(slot.inFlight);
  if (mips && !anyInFlight()) mips->releaseRecorded();
  if (slot.work) textures.commit(slot.work->uploads);
  slot.work.reset();  // its samplers, staging and probe cubes
  if (slot.postOnDevice) {
    ImageF img = postPass(slot).result();
    if (slot.readback) slot.result = std::move(img);
  } else if (slot.taaOnDevice) {
    if (slot.readback) slot.result = taa->result(slotIndex(slot));
  } else if (slot.readback) {
    slot.result = ImageF(static_cast<int>(slot.targets.spec.width), static_cast<int>(slot.height));
    copyBandToHost(slot.targets, 0, slot.height, 1, slot.result, nullptr);
  }
  slot.hasResult = slot.readback;
  if (slot.displayed) lastDisplay = &slot;
}

void GpuRenderer::Impl::finishAll() {
  for (FrameSlot& s : slots) finishSlot(s);
}

bool GpuRenderer::Impl::asyncEligible(const RenderSettings& s) const {
  // Frames made of several renders on the host (FSAA's filter, emulated locations' passes,
  // probe captures) or needing the depth on the host (SMAA depth edges) are rendered whole.
  // Temporal AA: where its resolve runs on the device (renderDirect's taaThisFrame: not made on
  // the host, an RGBA32F target; a frame in bands is waited for band by band and resolved on the
  // host there) and without the HUD, which renderTaa draws on the host image. A 16-bit target
  // would leave the frame in flight with no resolve recorded, so it is rendered whole.
  const bool taaOk = s.post.method != PostMethod::Taa ||
                     (!composedOnHost(taaFrameSettings(s)) && !s.post.overlay &&
                      s.targetFormat == TargetFormat::Rgba32f);
  return !composedOnHost(s) && !probesWanted(s) && !smaaNeedsDepth(s.post) && taaOk;
}

uint64_t GpuRenderer::Impl::submitFrame(const Scene& scene, const RenderSettings& s,
                                        bool readback) {
  FrameSlot& slot = slots[nextSlot];
  nextSlot = (nextSlot + 1) % slots.size();
  finishSlot(slot);  // its previous frame: the host waits here, one frame behind the device
  slot.result = ImageF{};
  slot.hasResult = false;
  slot.postOnDevice = false;
  slot.taaOnDevice = false;
  slot.displayed = false;  // its display image is the frame before's until this one is in flight
  slot.id = nextId++;
  slot.readback = readback;
  if (!asyncEligible(s)) {
    finishAll();
    slot.result = render(scene, s);
    slot.hasResult = true;
    return slot.id;
  }
  cur = &slot;
  async = true;
  const bool taaFrame = s.post.method == PostMethod::Taa;
  devicePost = postActive(s.post) && !taaFrame ? &s.post : nullptr;
  postDone = false;
  const auto restore = [&] {
    cur = &slots[0];
    async = false;
    devicePost = nullptr;
  };
  ImageF img;
  try {
    checkSupported(s);
    img = taaFrame ? resolveTaa(scene, s) : renderDirect(scene, s, nullptr);
  } catch (...) {
    restore();
    slot.id = 0;
    throw;
  }
  restore();
  if (!slot.inFlight.pending()) {
    // Rendered in bands, waited for band by band: the pixels are here already (TAA's resolved).
    slot.result = postActive(s.post) && !postDone && !taaFrame ? postPass(slot).run(img, s.post)
                                                               : std::move(img);
    slot.hasResult = true;
  }
  return slot.id;
}

ImageF GpuRenderer::Impl::waitFrame(uint64_t id) {
  for (FrameSlot& slot : slots) {
    if (slot.id != id || id == 0) continue;
    finishSlot(slot);
    slot.id = 0;
    return slot.hasResult ? std::move(slot.result) : ImageF{};
  }
  throw std::invalid_argument("GpuRenderer::waitFrame: frame " + std::to_string(id) +
                              " is not in flight (already waited for, or overwritten: at most "
                              "two frames are kept)");
}

// render.aa.sample_locations = emulated: one single-sample pass per sample of the pattern, each
// with the projection offset to that sample and its own depth buffer, averaged on the host (the
// resolve: a box filter over the samples, spec "Multisampling": the resolve of a float format is
// the mean). Shading: once per pixel at the pixel centre (mesh.frag interpolateAtOffset, MSAA
// semantics), or at each sample's position when sample shading asks for more than one invocation
// per pixel (supersampling semantics, the CPU reference's rule).
ImageF GpuRenderer::Impl::renderEmulated(const Scene& scene, const RenderSettings& s,
                                         ImageF* depth) {
  const std::vector<glm::vec2> pos = samplePattern(s.aa);
  const int n = static_cast<int>(pos.size());
  const bool perSample = s.aa.sampleShading && n > 1 &&
                         std::ceil(static_cast<float>(n) * s.aa.minSampleShading) > 1.0f;
  RenderSettings one = s;
  one.aa = AaSettings{};
  one.aa.method = AaMethod::None;
  one.post = PostSettings{};
  ImageF sum(s.width, s.height, glm::vec4(0.0f));
  for (size_t k = 0; k < pos.size(); ++k) {
    pass = PassShift{pos[k] - glm::vec2(0.5f), !perSample};
    ImageF img;
    try {
      // Sample 0's pass is the depth of sample 0, what SAMPLE_ZERO resolves on the MSAA path.
      img = renderFrame(scene, one, k == 0 ? depth : nullptr);
    } catch (...) {
      pass = PassShift{};
      throw;
    }
    for (size_t i = 0; i < sum.pixels.size(); ++i) sum.pixels[i] += img.pixels[i];
  }
  pass = PassShift{};
  const float inv = 1.0f / static_cast<float>(n);
  for (float& v : sum.pixels) v *= inv;
  return sum;
}

std::vector<Image> GpuRenderer::Impl::mipChain(const Image& image, bool srgb, const MipSpec& mip) {
  std::vector<Buffer> staging;
  GpuImage tex;
  std::vector<Image> levels;
  Buffer readback;
  ctx->submitNow([&](VkCommandBuffer cmd) {
    tex = recordTextureUpload(*ctx, cmd, image, srgb, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging,
                              "mip chain test image", mipCompute(mip), mip.filter);
    std::vector<VkBufferImageCopy> copies;
    VkDeviceSize offset = 0;
    for (uint32_t i = 0; i < tex.levels; ++i) {
      Image l;
      l.name = image.name + " level " + std::to_string(i);
      l.width = static_cast<int>(std::max(1u, tex.width >> i));
      l.height = static_cast<int>(std::max(1u, tex.height >> i));
      l.format = srgb ? PixelFormat::RGBA8_SRGB : PixelFormat::RGBA8_UNORM;
      VkBufferImageCopy c{};
      c.bufferOffset = offset;
      c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, i, 0, 1};
      c.imageExtent = {static_cast<uint32_t>(l.width), static_cast<uint32_t>(l.height), 1};
      copies.push_back(c);
      offset += VkDeviceSize{4} * static_cast<uint32_t>(l.width) * static_cast<uint32_t>(l.height);
      levels.push_back(std::move(l));
    }
    readback = createBuffer(*ctx, offset, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "mip readback");
    vkCmdCopyImageToBuffer(cmd, tex.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           readback.buffer.get(), static_cast<uint32_t>(copies.size()),
                           copies.data());
    transferToHostBarrier(cmd, readback.buffer.get());
  });
  if (mips) mips->releaseRecorded();
  size_t offset = 0;
  for (Image& l : levels) {
    const size_t n = static_cast<size_t>(l.width) * static_cast<size_t>(l.height) * 4;
    l.data.resize(n);
    std::memcpy(l.data.data(), static_cast<const uint8_t*>(readback.mapped) + offset, n);
    offset += n;
  }
  return levels;
}

void GpuRenderer::Impl::releaseCaches() {
  finishAll();
  lastDisplay = nullptr;
  for (FrameSlot& slot : slots) {
    releaseTargets(slot.targets);
    { GpuImage old = std::move(slot.display); }
    slot.displayed = false;
    slot.post.reset();
    slot.id = 0;
    slot.result = ImageF{};
  }
  textures.clear();  // each configuration's first frame uploads its textures again
  geometry.release();
  taa.reset();
  taaTracker.reset();
  { GpuEnvironment old = std::move(envImage); }  // handles before memory
  envSource.reset();
  { GpuIblImages old = std::move(iblImages); }
  iblSource.reset();
  iblHash = 0;
}

void GpuRenderer::Impl::reloadShaders() {
  // MeshPipelines::reload compiles everything before it replaces anything, so a ShaderError
  // leaves the old state intact; the device must be idle before the old pipelines go.
  finishAll();
  MOIRE_VK_CHECK(vkDeviceWaitIdle(ctx->device()));
  pipes->reload();
  for (FrameSlot& slot : slots) slot.post.reset();
  taa.reset();  // its history goes with it: the next TAA frame starts a new one
  taaTracker.reset();
  mips.reset();
  textures.clear();  // chains made by the old mip compute shader
}

GpuRenderer::GpuRenderer(const GpuOptions& options) : impl_(std::make_unique<Impl>(options)) {}
GpuRenderer::~GpuRenderer() = default;

const DeviceCaps& GpuRenderer::caps() const {
  return impl_->ctx->caps();
}

ImageF GpuRenderer::render(const Scene& scene, const RenderSettings& settings) {
  // render.environment.source = probe: the cubes are captured with this renderer first (six
  // renders per reflective object, core/probe.hpp), every call.
  if (probesWanted(settings)) return impl_->render(scene, resolveProbes(*this, scene, settings));
  return impl_->render(scene, settings);
}

uint64_t GpuRenderer::submitFrame(const Scene& scene, const RenderSettings& settings,
                                  bool readback) {
  if (probesWanted(settings)) {
    // The probe cubes are captured by renders of their own first (core/probe.hpp).
    return impl_->submitFrame(scene, resolveProbes(*this, scene, settings), readback);
  }
  return impl_->submitFrame(scene, settings, readback);
}

ImageF GpuRenderer::waitFrame(uint64_t frame) {
  return impl_->waitFrame(frame);
}

bool GpuRenderer::keepsInFlight(const RenderSettings& settings) const {
  return impl_->asyncEligible(settings);
}

std::vector<std::string> GpuRenderer::validationMessages() const {
  return impl_->ctx->messages();
}
bool GpuRenderer::validationEnabled() const {
  return impl_->ctx->validationEnabled();
}
const std::string& GpuRenderer::shaderDir() const {
  return impl_->shaderDir;
}
const std::string& GpuRenderer::cacheDir() const {
  return impl_->cacheDir;
}

std::vector<Image> GpuRenderer::textureMipChain(const Image& image, bool srgb, const MipSpec& mip) {
  impl_->finishAll();  // a synchronous submission: nothing in flight (the query pool, the queue)
  return impl_->mipChain(image, srgb, mip);
}

ImageF GpuRenderer::postProcess(const ImageF& linear, const PostSettings& s, const ImageF* depth,
                                SmaaPassImages* passes) {
  impl_->finishAll();  // slot 0's post pass and the query pool: nothing in flight
  return impl_->postPass().run(linear, s, depth, passes);
}

void GpuRenderer::setProfiling(bool on) {
  impl_->ctx->setProfiling(on);
}
bool GpuRenderer::timestampsSupported() const {
  return impl_->ctx->timestampsSupported();
}
uint32_t GpuRenderer::timestampValidBits() const {
  return impl_->ctx->timestampValidBits();
}
double GpuRenderer::timestampPeriodNs() const {
  return impl_->ctx->timestampPeriod();
}
std::vector<GpuPassTime> GpuRenderer::takePassTimes() {
  std::vector<GpuPassTime> out;
  for (const gpu::PassTime& t : impl_->ctx->takePassTimes()) out.push_back({t.pass, t.ms});
  return out;
}
void GpuRenderer::releaseCachedTargets() {
  impl_->releaseCaches();
}
void GpuRenderer::setFrameBandBudget(uint64_t bytes) {
  impl_->bandBudget = bytes == 0 ? Impl::kDefaultBandBudget : bytes;
}
bool GpuRenderer::pipelineCacheLoaded() const {
  return impl_->ctx->pipelineCacheLoaded();
}

GpuMemoryStats gpuMemoryStats() {
  const DeviceMemoryStats m = deviceMemoryStats();
  return {m.currentBytes, m.peakBytes, m.allocations, m.allocationsMade};
}
void resetGpuMemoryPeak() {
  resetDeviceMemoryPeak();
}

void GpuRenderer::checkSupported(const RenderSettings& settings) const {
  impl_->checkSupported(settings);
}
void GpuRenderer::reloadShaders() {
  impl_->reloadShaders();
}
gpu::VkContext& GpuRenderer::Internals::context(GpuRenderer& r) {
  return *r.impl_->ctx;
}

GpuRenderer::Internals::Display GpuRenderer::Internals::display(GpuRenderer& r) {
  const FrameSlot* s = r.impl_->lastDisplay;
  if (!s || !s->display.image) return {};
  return {s->display.image.get(), s->display.view.get(), s->display.width, s->display.height};
}

ImageF GpuRenderer::Internals::readDisplay(GpuRenderer& r) {
  const FrameSlot* s = r.impl_->lastDisplay;
  if (!s || !s->display.image) return {};
  return gpu::readDisplay(*r.impl_->ctx, s->display);
}

std::vector<DeviceCaps> enumerateDevices() {
  return enumerateDeviceCaps();
}

}  // namespace moire

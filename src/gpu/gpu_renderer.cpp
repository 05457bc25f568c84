#include "gpu/gpu_renderer.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <iostream>
#include <list>
#include <map>
#include <numeric>
#include <set>
#include <tuple>
#include <utility>

#include "core/camera.hpp"
#include "core/distortion_field.hpp"
#include "core/error.hpp"
#include "core/mixed_samples.hpp"
#include "core/post.hpp"
#include "core/sample_patterns.hpp"
#include "core/smaa.hpp"
#include "gpu/env_images.hpp"
#include "gpu/fullscreen_pipeline.hpp"
#include "gpu/gpu_layout.hpp"
#include "gpu/gpu_renderer_internals.hpp"
#include "gpu/lightmap_gpu.hpp"
#include "gpu/mip_compute.hpp"
#include "gpu/mixed_samples_vk.hpp"
#include "gpu/post_pass.hpp"
#include "gpu/resources.hpp"
#include "gpu/shader_compiler.hpp"
#include "gpu/special_maps_gpu.hpp"
#include "gpu/vk_context.hpp"

namespace fs = std::filesystem;

namespace moire {

using namespace gpu;

namespace {

constexpr VkFormat kColorFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// Index [0]: mesh.frag with kShaderPaths = false (hardware sampler only: the shader filters and
// debug views are compiled out); [1]: with them. llvmpipe runs both sides of a branch on a flat
// input with masked lanes, so the uber-shader made every draw pay for every shader filter
// (docs/PERFORMANCE.md: 1080p MSAA 4x geometry went from about 1.1 s to ... ms).
// Indexed by the variant: one bit per specialization-constant feature of mesh.frag (kVar*).
// mesh.frag's optional features, each behind a specialization constant (spec 10.9) so that a
// draw that does not use one does not pay for it: llvmpipe executes both sides of a branch on a
// flat input for every pixel (docs/PERFORMANCE.md). A pipeline is made per variant on first use.
enum Variant : uint32_t {
  kVarShaderPaths = 1u,  // constant_id 0: shader filters and texture debug views (issue 3)
  kVarLightmap = 2u,     // constant_id 13: light maps (issue 7)
  kVarMapping = 4u,      // constant_id 11: projection mappings and the heat map (issue 7)
  kVarEnv = 8u,          // constant_id 10: reflection and environment background (issue 4)
  kVarSpecial = 16u,     // constant_id 12: 1D/3D textures, classification (issue 7)
};
// Bits 5-7: the shader filter (moire::TextureFilter + 1) that mesh.frag's kShaderFilter
// (constant_id 14) compiles in alone; 0: chosen per draw at run time (issue 9: the others'
// masked-off code cost the anisotropic filters most of their time on llvmpipe).
constexpr uint32_t kVarFilterShift = 5u;
constexpr size_t kVariantCount = 256;
struct Pipelines {
  std::array<OwnedPipeline, kVariantCount> opaque;  // OPAQUE and MASK: no blending, depth writes
  std::array<OwnedPipeline, kVariantCount> blend;   // BLEND: src*a + dst*(1-a), depth writes off
  std::array<OwnedPipeline, kVariantCount> a2c;     // MASK with render.aa.alpha_to_coverage
};

// Render targets, kept across renders of the same size and sample count.
struct Targets {
  uint32_t width = 0, height = 0;
  int samples = 0;               // rasterization and depth
  int colorSamples = 0;          // the colour attachment: fewer than samples only for csaa
  bool customLocations = false;  // depth made SAMPLE_LOCATIONS_COMPATIBLE
  GpuImage color;    // single-sample float image read back (the resolve target under MSAA)
  GpuImage colorMs;  // multisampled colour (samples > 1 only)
  GpuImage depth;
  Buffer readback;
  // SMAA depth edges only (render.post.smaa.edge_detection = depth): the depth read back, from
  // `depth` itself when single-sample, else from a SAMPLE_ZERO resolve into `depthResolve`.
  bool depthOut = false;
  GpuImage depthResolve;
  Buffer depthReadback;
};

// A primitive's place in the shared vertex and index buffers.
struct Range {
  uint32_t firstIndex = 0, indexCount = 0;
  int32_t vertexOffset = 0;
  uint32_t heatOffset = 0;  // render.debug: its first triangle's value in the distortion buffer
};

// A texture's identity in the texture cache: its texels (a hash of the bytes), size and format,
// and what its mip chain was made with (the filter matters only to the compute path; the blit
// chain is always a 2x2 box).
struct TextureKey {
  bool lightmap = false;  // a light map (RGBA32F, one level) rather than a base colour texture
  uint64_t hash = 0;
  size_t bytes = 0;
  int width = 0, height = 0;
  bool srgb = false;
  MipGeneration generation = MipGeneration::Blit;
  MipFilter filter = MipFilter::Box;
  auto operator<=>(const TextureKey&) const = default;
};

// 64-bit hash of a texture's bytes: four independent multiply-xor lanes over 8-byte words (about
// 8 GB/s, against ~1 GB/s for a byte-at-a-time hash: a 2048^2 RGBA8 texture in ~2 ms) folded
// with the tail and the length. Not cryptographic; a changed texel changes its lane's value.
uint64_t hashBytes(const void* bytes, size_t size) {
  const auto* data = static_cast<const uint8_t*>(bytes);
  constexpr uint64_t kMul = 0x9E3779B97F4A7C15ull;  // 2^64 / golden ratio
  uint64_t lane[4] = {1, 2, 3, 4};
  const size_t words = size / 8;
  size_t i = 0;
  for (; i + 4 <= words; i += 4)
    for (size_t l = 0; l < 4; ++l) {
      uint64_t w = 0;
      std::memcpy(&w, data + 8 * (i + l), 8);
      lane[l] = (lane[l] ^ w) * kMul;
      lane[l] ^= lane[l] >> 29;
    }
  uint64_t h = size;
  for (size_t b = 8 * i; b < size; ++b) h = (h ^ data[b]) * kMul;
  for (uint64_t l : lane) h = ((h ^ l) * kMul) ^ (h >> 31);
  return h;
}

glm::mat4 mat4FromMat3(const glm::mat3& m) {
  glm::mat4 out(0.0f);
  for (int c = 0; c < 3; ++c) out[c] = glm::vec4(m[c], 0.0f);
  out[3][3] = 1.0f;
  return out;
}

}  // namespace

struct GpuRenderer::Impl {
  // Declared first so that it is destroyed last: every other member holds objects of its device.
  std::unique_ptr<VkContext> ctx;
  std::string shaderDir, cacheDir;
  OwnedSetLayout frameLayout, materialLayout;
  OwnedPipelineLayout pipelineLayout;
  OwnedShaderModule vert, frag;
  // mesh.frag with MOIRE_PER_SAMPLE: inputs at gl_SampleID's position, for sample shading (made
  // on first use; a separate module because any static use of SampleId forces sample shading,
  // spec "Sample Shading").
  OwnedShaderModule fragPerSample;
  // By sample count, the sample-shading fraction (0: sample shading off), whether the pass is an
  // emulated pass shaded at the pixel centre (mesh.frag kAtCentre), and the custom sample
  // locations of VK_EXT_sample_locations (x0, y0, x1, ...; empty: the standard locations), and
  // the colour attachment's sample count (the first count unless csaa on a mixed-sample device),
  // and render.aa.centroid under MSAA (mesh.frag kCentroid).
  using PipeKey = std::tuple<int, float, bool, std::vector<float>, int, bool>;
  std::map<PipeKey, Pipelines> pipelines;
  Targets targets;
  // Uploaded base colour textures with their mip chains, kept across renders (the upload and the
  // chain were redone every frame before, docs/PERFORMANCE.md): keyed by content, so a changed
  // image or mip setting makes a new entry; entries the last two renders did not use are dropped.
  struct CachedTexture {
    GpuImage image;
    uint64_t lastUse = 0;
  };
  std::map<TextureKey, CachedTexture> textureCache;  // base colour textures and light maps
  // Special texture maps (issue 7): baked on the CPU from the block's parameters alone, kept
  // like the textures (the wood volume is 64 MB baked at size 256), found by the parameters.
  struct CachedSpecial {
    SpecialMaps params;
    SpecialTextures textures;
    uint64_t lastUse = 0;
  };
  // A list: erasing destroys an entry (view, image, then memory) instead of move-assigning the
  // next one onto it (which would free the memory before the image, see ensureTargets).
  std::list<CachedSpecial> specialCache;
  uint64_t frameSerial = 0;  // renderFrame calls, for CachedTexture::lastUse
  GpuImage white;
  OwnedSampler whiteSampler;
  // Light maps (issue 7): the sampler, and the 1x1 float image bound at MOIRE_BINDING_LIGHTMAP
  // by draws without one (every binding needs a valid descriptor).
  GpuImage lightmapDummy;
  OwnedSampler lightmapSampler;
  SpecialTextures specialDummies;  // one-texel 1D and 3D images for draws without special maps
  std::unique_ptr<PostPass> post;  // render.post, created on first use

  explicit Impl(const GpuOptions& o);
  OwnedShaderModule loadShader(const std::string& file, ShaderStage stage,
                               const std::string& preamble = "");
  OwnedPipeline makePipeline(const PipeKey& key, bool blend, bool a2c, uint32_t variant);
  // Environment mapping (issue 4): placeholders for the two environment bindings of the
  // material set, the samplers (lat-long: REPEAT in u; the others CLAMP_TO_EDGE; a cube ignores
  // them: seamless), the uploaded map of the last render (kept while the settings hold the same
  // map), and the background pass (shaders/env_background.*, one pipeline per sample count).
  GpuImage envDummyCube, envDummyFlat;
  OwnedSampler envRepeatU, envClamp;
  std::shared_ptr<const EnvMap> envSource;
  GpuEnvironment envImage;
  OwnedShaderModule bgVert, bgFrag;
  std::map<int, OwnedPipeline> bgPipelines;
  // colorSamples: the colour attachment's count (below samples only for csaa, as makePipeline).
  OwnedPipeline makeBackgroundPipeline(int samples, int colorSamples);
  // csaa on a mixed-sample device (colorSamples < samples): the plan's structures chained into
  // the pipeline (gpu/mixed_samples_vk.hpp); nothing otherwise. `mixed` must outlive creation.
  void attachMixedSamples(int samples, int colorSamples, MixedSampleState& mixed,
                          VkGraphicsPipelineCreateInfo& ci,
                          VkPipelineMultisampleStateCreateInfo& ms) const;
  Pipelines& pipelinesFor(const PipeKey& key);
  // customLocations: the depth target is made
  // VK_IMAGE_CREATE_SAMPLE_LOCATIONS_COMPATIBLE_DEPTH_BIT_EXT; depthOut: the depth can be read
  // back (render.post.smaa.edge_detection = depth).
  // colorSamples: the colour attachment's count (below samples only for csaa).
  void ensureTargets(uint32_t w, uint32_t h, int samples, bool customLocations, bool depthOut,
                     int colorSamples);
  // The most bytes the render targets of one band may take (setFrameBandBudget; 0: the
  // default). 96 MiB: a 1080p MSAA 4x frame in three bands (77 MB of targets instead of 232 MB,
  // docs/PERFORMANCE.md), a 1080p frame without AA or a 720p MSAA 4x one in one band.
  static constexpr uint64_t kDefaultBandBudget = uint64_t{96} << 20;
  uint64_t bandBudget = kDefaultBandBudget;
  // Rows of a band: the most that fit bandBudget (at least 1), evened out over the bands.
  uint32_t bandRowsFor(uint32_t w, uint32_t h, int samples, int colorSamples, bool depthOut) const;
  ImageF render(const Scene& scene, const RenderSettings& s);
  // The frame before render.post; `depth` (when not null) receives the depth of sample 0 of
  // each pixel in red (docs/FEATURES.md SMAA "Depth edges in scene renders").
  ImageF renderFrame(const Scene& scene, const RenderSettings& s, ImageF* depth);
  void checkSupported(const RenderSettings& s) const;
  void reloadShaders();
  ImageF renderEmulated(const Scene& scene, const RenderSettings& s, ImageF* depth);
  // One pass of renderEmulated: the sample's offset from the pixel centre in pixels (the
  // projection moves the scene by minus this), and whether inputs are interpolated back at the
  // pixel centre (MSAA semantics). Zero / false for every other render.
  glm::vec2 passOffset{0.0f};
  bool passAtCentre = false;
  // FSAA: renderFrame of the k-times frame returns it box-filtered down by this factor (and its
  // depth as smaaFsaaDepth takes it), band by band. 1 for every other render.
  int fsaaDown = 1;
  std::vector<Image> mipChain(const Image& image, bool srgb, const MipSpec& mip);
  std::unique_ptr<MipCompute> mips;  // render.texture.mip_generation = compute, on first use
  MipCompute* mipCompute(const MipSpec& m) {
    if (m.generation != MipGeneration::Compute) return nullptr;
    if (!mips) mips = std::make_unique<MipCompute>(*ctx, shaderDir, cacheDir);
    return mips.get();
  }
  PostPass& postPass() {
    if (!post) post = std::make_unique<PostPass>(*ctx, shaderDir, cacheDir);
    return *post;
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
  VkDevice dev = ctx->device();

  // Set 0: frame UBO + per-draw SSBO (both stages); set 1: the draw's base colour texture.
  {
    VkDescriptorSetLayoutBinding b[3]{};
    b[0].binding = MOIRE_BINDING_FRAME_UBO;
    b[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    b[0].descriptorCount = 1;
    b[0].stageFlags = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    b[1].binding = MOIRE_BINDING_DRAW_SSBO;
    b[1].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    b[1].descriptorCount = 1;
    b[1].stageFlags = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    // render.debug's per-triangle values (issue 7), read by mesh.vert only.
    b[2].binding = MOIRE_BINDING_DISTORTION_SSBO;
    b[2].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    b[2].descriptorCount = 1;
    b[2].stageFlags = VK_SHADER_STAGE_VERTEX_BIT;
    VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    ci.bindingCount = 3;
    ci.pBindings = b;
    VkDescriptorSetLayout raw = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateDescriptorSetLayout(dev, &ci, nullptr, &raw));
    frameLayout = OwnedSetLayout(dev, raw);
    ctx->name(VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, raw, "set 0: frame + draws");
  }
  {
    // Base colour; special texture maps (issue 7): the 1D texture (also read by mesh.vert for
    // pre-classification) and the 3D volume; the light map (issue 7); the environment's cube and
    // 2D-array views (issue 4).
    std::vector<VkDescriptorSetLayoutBinding> bs;
    for (uint32_t binding : {uint32_t{MOIRE_BINDING_BASE_COLOR}, uint32_t{MOIRE_BINDING_TEX1D},
                             uint32_t{MOIRE_BINDING_TEX3D}, uint32_t{MOIRE_BINDING_LIGHTMAP},
                             uint32_t{MOIRE_BINDING_ENV}, uint32_t{MOIRE_BINDING_ENV_FLAT}}) {
      VkDescriptorSetLayoutBinding b{};
      b.binding = binding;
      b.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      b.descriptorCount = 1;
      b.stageFlags = binding == MOIRE_BINDING_TEX1D
                         ? VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT
                         : VK_SHADER_STAGE_FRAGMENT_BIT;
      bs.push_back(b);
    }
    VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    ci.bindingCount = static_cast<uint32_t>(bs.size());
    ci.pBindings = bs.data();
    VkDescriptorSetLayout raw = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateDescriptorSetLayout(dev, &ci, nullptr, &raw));
    materialLayout = OwnedSetLayout(dev, raw);
    ctx->name(VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, raw, "set 1: base colour texture");
  }
  {
    VkDescriptorSetLayout sets[2] = {frameLayout.get(), materialLayout.get()};
    VkPushConstantRange pcr{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                            sizeof(PushConstants)};
    VkPipelineLayoutCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    ci.setLayoutCount = 2;
    ci.pSetLayouts = sets;
    ci.pushConstantRangeCount = 1;
    ci.pPushConstantRanges = &pcr;
    VkPipelineLayout raw = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreatePipelineLayout(dev, &ci, nullptr, &raw));
    pipelineLayout = OwnedPipelineLayout(dev, raw);
    ctx->name(VK_OBJECT_TYPE_PIPELINE_LAYOUT, raw, "mesh pipeline layout");
  }
  vert = loadShader("mesh.vert", ShaderStage::Vertex);
  frag = loadShader("mesh.frag", ShaderStage::Fragment);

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

  // Environment mapping: the placeholders of the unused environment bindings (1x1, cleared so
  // that they are valid to sample; spec 14.2.4: every statically used descriptor must be valid)
  // and the samplers: bilinear within a level, LINEAR between levels (reflection.glsl always
  // gives an explicit LOD).
  envDummyCube = createLayered(*ctx, 1, 1, 6, true,
                               VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                               "environment placeholder cube");
  envDummyFlat = createLayered(*ctx, 1, 1, 1, false,
                               VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                               "environment placeholder 2d");
  ctx->submitNow([&](VkCommandBuffer cmd) {
    for (VkImage im : {envDummyCube.image.get(), envDummyFlat.image.get()}) {
      recordPlaceholderClear(cmd, im, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
    }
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

// The background pass (render.environment.background): one full-viewport triangle without
// vertex input, no culling, depth test and writes off (it is drawn first, on the cleared
// attachments), the draws' sample count, no sample shading (shaded at the pixel centre).
void GpuRenderer::Impl::attachMixedSamples(int samples, int colorSamples, MixedSampleState& mixed,
                                           VkGraphicsPipelineCreateInfo& ci,
                                           VkPipelineMultisampleStateCreateInfo& ms) const {
  if (colorSamples == samples) return;
  AaSettings csaa;
  csaa.method = AaMethod::Csaa;
  csaa.samples = samples;
  csaa.colorSamples = colorSamples;
  const MixedSamplesPlan plan = planMixedSamples(csaa, ctx->caps());
  if (!plan.ok()) throw InputError("", "render.aa.method", plan.whyNot);
  mixed.fill(plan);
  mixed.attach(ci, ms);
}

OwnedPipeline GpuRenderer::Impl::makeBackgroundPipeline(int samples, int colorSamples) {
  if (!bgVert) bgVert = loadShader("env_background.vert", ShaderStage::Vertex);
  if (!bgFrag) bgFrag = loadShader("env_background.frag", ShaderStage::Fragment);
  FullscreenPipelineDesc d;
  d.vert = bgVert.get();
  d.frag = bgFrag.get();
  d.layout = pipelineLayout.get();
  d.samples = static_cast<VkSampleCountFlagBits>(samples);
  // The mesh pass's attachments; no depth test or writes: drawn first, under everything.
  d.colorFormats = &kColorFormat;
  d.depthFormat = kDepthFormat;
  d.cache = ctx->pipelineCache();
  // csaa on a mixed-sample device: the same attachment sample counts as the mesh pipelines.
  MixedSampleState mixed;
  d.adjust = [&](VkGraphicsPipelineCreateInfo& ci, VkPipelineMultisampleStateCreateInfo& ms) {
    attachMixedSamples(samples, colorSamples, mixed, ci, ms);
  };
  d.name = "environment background x" + std::to_string(samples);
  return createFullscreenPipeline(*ctx, d);
}

OwnedShaderModule GpuRenderer::Impl::loadShader(const std::string& file, ShaderStage stage,
                                                const std::string& preamble) {
  ShaderCompileOptions o;
  o.preamble = preamble;
  o.includeDirs = {(fs::path(shaderDir) / "include").string()};
  o.cacheDir = cacheDir;
  const CompiledShader c = compileShaderFile((fs::path(shaderDir) / file).string(), stage, o);
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = c.spirv.size() * sizeof(uint32_t);
  ci.pCode = c.spirv.data();
  VkShaderModule raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateShaderModule(ctx->device(), &ci, nullptr, &raw));
  ctx->name(VK_OBJECT_TYPE_SHADER_MODULE, raw, file);
  return OwnedShaderModule(ctx->device(), raw);
}

OwnedPipeline GpuRenderer::Impl::makePipeline(const PipeKey& key, bool blend, bool a2c,
                                              uint32_t variant) {
  const auto& [samples, minSampleShading, atCentre, locations, colorSamples, centroid] = key;
  const bool shaderPaths = (variant & kVarShaderPaths) != 0u;
  // Sample shading that shades more than once per pixel (ceil(N * minSampleShading) > 1, spec
  // "Sample Shading") takes the per-sample variant of mesh.frag: without the Sample decoration
  // or interpolateAtSample the spec lets inputs be interpolated anywhere in the pixel, and
  // lavapipe takes the centre for every sample, which makes the N shadings identical.
  const bool perSample =
      minSampleShading > 0.0f && std::ceil(static_cast<float>(samples) * minSampleShading) > 1.0f;
  if (perSample && !fragPerSample)
    fragPerSample = loadShader("mesh.frag", ShaderStage::Fragment, "#define MOIRE_PER_SAMPLE 1\n");
  // mesh.frag constant_id 0 = kShaderPaths, 1 = kAtCentre (VkBool32 each, spec 10.9
  // "Specialization Constants").
  // The feature constants of Variant: 13 kLightmap, 11 kMapping, 10 kEnv, 12 kSpecial.
  const auto on = [&](uint32_t bit) { return (variant & bit) != 0u ? VK_TRUE : VK_FALSE; };
  // 14 kShaderFilter (uint32; 15: run-time dispatch); 2 kCentroid.
  const uint32_t filterBits = variant >> kVarFilterShift;
  const uint32_t spec[8] = {shaderPaths ? VK_TRUE : VK_FALSE,
                            atCentre ? VK_TRUE : VK_FALSE,
                            on(kVarLightmap),
                            on(kVarMapping),
                            on(kVarEnv),
                            on(kVarSpecial),
                            filterBits == 0u ? 15u : filterBits - 1u,
                            centroid ? VK_TRUE : VK_FALSE};
  constexpr uint32_t kB = sizeof(VkBool32);
  static_assert(sizeof(VkBool32) == sizeof(uint32_t));
  const VkSpecializationMapEntry entries[8] = {{0, 0, kB},       {1, kB, kB},      {13, 2 * kB, kB},
                                               {11, 3 * kB, kB}, {10, 4 * kB, kB}, {12, 5 * kB, kB},
                                               {14, 6 * kB, kB}, {2, 7 * kB, kB}};
  VkSpecializationInfo si{};
  si.mapEntryCount = 8;
  si.pMapEntries = entries;
  si.dataSize = sizeof spec;
  si.pData = spec;
  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vert.get();
  stages[0].pName = "main";
  stages[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = perSample ? fragPerSample.get() : frag.get();
  stages[1].pName = "main";
  stages[1].pSpecializationInfo = &si;

  const VkVertexInputBindingDescription binding{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
  const VkVertexInputAttributeDescription attrs[5] = {
      {MOIRE_LOC_POSITION, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
      {MOIRE_LOC_NORMAL, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
      {MOIRE_LOC_UV0, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv0)},
      {MOIRE_LOC_UV1, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv1)},
      {MOIRE_LOC_COLOR, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, color)},
  };
  VkPipelineVertexInputStateCreateInfo vi{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vi.vertexBindingDescriptionCount = 1;
  vi.pVertexBindingDescriptions = &binding;
  vi.vertexAttributeDescriptionCount = 5;
  vi.pVertexAttributeDescriptions = attrs;

  VkPipelineInputAssemblyStateCreateInfo ia{
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;

  // Viewport and scissor are dynamic so one pipeline serves every image size.
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;

  // Clipping against 0 <= z <= w stays on (depthClampEnable false, spec 27.4 "Primitive
  // Clipping"). cullMode / frontFace are dynamic (VK_DYNAMIC_STATE_CULL_MODE / FRONT_FACE, core
  // 1.3) and set per draw; the values here are ignored.
  VkPipelineRasterizationStateCreateInfo rs{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_BACK_BIT;
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.0f;

  // MSAA: coverage and depth per sample, shading once per pixel unless render.aa.sample_shading
  // (minSampleShading > 0 here) asks for ceil(samples * minSampleShading) invocations per pixel,
  // spec 28.4 "Multisampling" / 28.5 "Sample Shading".
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = static_cast<VkSampleCountFlagBits>(samples);
  ms.sampleShadingEnable = minSampleShading > 0.0f ? VK_TRUE : VK_FALSE;
  ms.minSampleShading = minSampleShading;
  // render.aa.alpha_to_coverage: the coverage mask from alpha is implementation-dependent (spec
  // "Multisample Coverage"); on lavapipe sample s stays covered iff alpha > s / N.
  ms.alphaToCoverageEnable = a2c ? VK_TRUE : VK_FALSE;
  // render.aa.sample_locations = extension: the pattern as static pipeline state
  // (VK_EXT_sample_locations, spec "Custom Sample Locations"). A 1 x 1 pixel grid (every
  // maxSampleLocationGridSize allows it), the same positions in every pixel, in [0, 1] from the
  // pixel's top-left corner like the CPU reference's; core/settings extensionLimitation has
  // already checked the count against sampleLocationSampleCounts and each position against
  // sampleLocationCoordinateRange and the sampleLocationSubPixelBits grid. Static state, set once
  // per pipeline, so variableSampleLocations = false is no restriction: nothing changes the
  // locations inside a rendering instance.
  std::vector<VkSampleLocationEXT> sampleLocs;
  VkPipelineSampleLocationsStateCreateInfoEXT slci{
      VK_STRUCTURE_TYPE_PIPELINE_SAMPLE_LOCATIONS_STATE_CREATE_INFO_EXT};
  if (!locations.empty()) {
    for (size_t i = 0; i + 1 < locations.size(); i += 2)
      sampleLocs.push_back({locations[i], locations[i + 1]});
    slci.sampleLocationsEnable = VK_TRUE;
    slci.sampleLocationsInfo.sType = VK_STRUCTURE_TYPE_SAMPLE_LOCATIONS_INFO_EXT;
    slci.sampleLocationsInfo.sampleLocationsPerPixel = static_cast<VkSampleCountFlagBits>(samples);
    slci.sampleLocationsInfo.sampleLocationGridSize = {1, 1};
    slci.sampleLocationsInfo.sampleLocationsCount = static_cast<uint32_t>(sampleLocs.size());
    slci.sampleLocationsInfo.pSampleLocations = sampleLocs.data();
    ms.pNext = &slci;
  }

  VkPipelineDepthStencilStateCreateInfo ds{
      VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = VK_TRUE;
  ds.depthWriteEnable = blend ? VK_FALSE : VK_TRUE;
  ds.depthCompareOp = VK_COMPARE_OP_LESS;

  // BLEND: colour = src.rgb * src.a + dst.rgb * (1 - src.a); alpha = src.a + dst.a * (1 - src.a)
  // (spec 29.1.1 "Blend Factors").
  VkPipelineColorBlendAttachmentState att{};
  att.blendEnable = blend ? VK_TRUE : VK_FALSE;
  att.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
  att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  att.colorBlendOp = VK_BLEND_OP_ADD;
  att.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
  att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  att.alphaBlendOp = VK_BLEND_OP_ADD;
  att.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                       VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &att;

  const VkDynamicState dyn[4] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR,
                                 VK_DYNAMIC_STATE_CULL_MODE, VK_DYNAMIC_STATE_FRONT_FACE};
  VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dy.dynamicStateCount = 4;
  dy.pDynamicStates = dyn;

  // Dynamic rendering: the attachment formats replace a render pass (VkPipelineRenderingCreateInfo,
  // VUID-VkGraphicsPipelineCreateInfo-renderPass-06574 family).
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  ri.colorAttachmentCount = 1;
  ri.pColorAttachmentFormats = &kColorFormat;
  ri.depthAttachmentFormat = kDepthFormat;

  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
  // render.aa.method = csaa on a mixed-sample device: a colour attachment with fewer samples
  // than the rasterizer and the depth. The plan is a pure function of the counts and the device
  // (core/mixed_samples.hpp); its structures go into the chains here (gpu/mixed_samples_vk.hpp).
  // Written to the spec; no device this project runs on has either extension.
  MixedSampleState mixed;
  attachMixedSamples(samples, colorSamples, mixed, ci, ms);
  ci.stageCount = 2;
  ci.pStages = stages;
  ci.pVertexInputState = &vi;
  ci.pInputAssemblyState = &ia;
  ci.pViewportState = &vp;
  ci.pRasterizationState = &rs;
  ci.pMultisampleState = &ms;
  ci.pDepthStencilState = &ds;
  ci.pColorBlendState = &cb;
  ci.pDynamicState = &dy;
  ci.layout = pipelineLayout.get();
  VkPipeline raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(
      vkCreateGraphicsPipelines(ctx->device(), ctx->pipelineCache(), 1, &ci, nullptr, &raw));
  ctx->name(VK_OBJECT_TYPE_PIPELINE, raw,
            std::string(blend ? "mesh blend"
                        : a2c ? "mesh a2c"
                              : "mesh opaque") +
                " x" + std::to_string(samples) +
                (colorSamples != samples ? " csaa colour x" + std::to_string(colorSamples) : "") +
                " variant " + std::to_string(variant));
  return OwnedPipeline(ctx->device(), raw);
}

Pipelines& GpuRenderer::Impl::pipelinesFor(const PipeKey& key) {
  auto it = pipelines.find(key);
  if (it != pipelines.end()) return it->second;
  // The variants are made when a draw first needs them (the draw loop).
  return pipelines.emplace(key, Pipelines{}).first->second;
}

void GpuRenderer::Impl::ensureTargets(uint32_t w, uint32_t h, int samples, bool customLocations,
                                      bool depthOut, int colorSamples) {
  // Targets able to hand out depth serve a render that needs none too (an emulated render with
  // depth edges asks for depth in its first pass only; no rebuild per pass).
  if (targets.width == w && targets.height == h && targets.samples == samples &&
      targets.colorSamples == colorSamples && targets.customLocations == customLocations &&
      (targets.depthOut || !depthOut))
    return;
  {
    // Move the old targets out and let them die here, each handle before its memory (a
    // member-wise move assignment would free the memory first).
    Targets old = std::move(targets);
  }
  targets = Targets{};
  const auto count = static_cast<VkSampleCountFlagBits>(samples);
  const auto colorCount = static_cast<VkSampleCountFlagBits>(colorSamples);
  // Format support: colour attachment with blending and transfer source for the float target,
  // depth attachment for D32 (both are required formats, spec 34.3 "Required Format Support"),
  // and the sample count for these exact images (vkGetPhysicalDeviceImageFormatProperties).
  auto checkSamples = [&](VkFormat f, VkImageUsageFlags usage, const char* what,
                          VkSampleCountFlagBits n, int nInt) {
    VkImageFormatProperties ip{};
    const VkResult r = vkGetPhysicalDeviceImageFormatProperties(
        ctx->physicalDevice(), f, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL, usage, 0, &ip);
    // Out of memory is reported as such, not as "cannot render" from the zeroed properties.
    if (r != VK_SUCCESS && r != VK_ERROR_FORMAT_NOT_SUPPORTED) MOIRE_VK_CHECK(r);
    if (r == VK_ERROR_FORMAT_NOT_SUPPORTED || !(ip.sampleCounts & n) || ip.maxExtent.width < w ||
        ip.maxExtent.height < h)
      throw DeviceError(std::string("the device cannot render ") + std::to_string(w) + "x" +
                        std::to_string(h) + " " + what + " images with " + std::to_string(nInt) +
                        " samples");
    MOIRE_VK_CHECK(r);
  };
  const VkImageUsageFlags colorUsage =
      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  checkSamples(kColorFormat, colorUsage, "R32G32B32A32_SFLOAT", colorCount, colorSamples);
  // The depth attachment is a transfer source only when it is read back single-sample; the
  // no-depth-output path keeps its usage (and so its layout choices on real hardware) as is.
  const VkImageUsageFlags depthUsage =
      VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT |
      (depthOut && samples == 1 ? VkImageUsageFlags{VK_IMAGE_USAGE_TRANSFER_SRC_BIT}
                                : VkImageUsageFlags{0});
  checkSamples(kDepthFormat, depthUsage, "D32_SFLOAT", count, samples);
  if (colorSamples > 1)
    checkSamples(kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, "R32G32B32A32_SFLOAT",
                 colorCount, colorSamples);

  ImageDesc c;
  c.width = w;
  c.height = h;
  c.format = kColorFormat;
  c.usage = colorUsage;
  targets.color = createImage(*ctx, c, "colour target");
  if (colorSamples > 1) {
    c.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    c.samples = colorCount;
    targets.colorMs = createImage(*ctx, c, "colour target (multisampled)");
  }
  ImageDesc d;
  d.width = w;
  d.height = h;
  d.format = kDepthFormat;
  d.usage = depthUsage;
  d.samples = count;
  d.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
  // A depth attachment rendered with custom sample locations must be made for them
  // (VUID-VkGraphicsPipelineCreateInfo-sampleLocationsEnable-01524 family,
  // VK_IMAGE_CREATE_SAMPLE_LOCATIONS_COMPATIBLE_DEPTH_BIT_EXT). Its contents are cleared at the
  // start of every render (loadOp CLEAR from UNDEFINED), so no transition needs the locations.
  if (customLocations) d.flags |= VK_IMAGE_CREATE_SAMPLE_LOCATIONS_COMPATIBLE_DEPTH_BIT_EXT;
  targets.depth = createImage(*ctx, d, "depth target");
  if (depthOut) {
    if (samples > 1) {
      // Depth resolve in dynamic rendering (Vulkan 1.2 core; spec "Render Pass",
      // VkRenderingAttachmentInfo::resolveMode): the spec requires SAMPLE_ZERO in
      // supportedDepthResolveModes ("Limits", VkPhysicalDeviceDepthStencilResolveProperties);
      // checked anyway so a driver without it fails clearly instead of at validation.
      VkPhysicalDeviceDepthStencilResolveProperties dsr{
          VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DEPTH_STENCIL_RESOLVE_PROPERTIES};
      VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
      p2.pNext = &dsr;
      vkGetPhysicalDeviceProperties2(ctx->physicalDevice(), &p2);
      if (!(dsr.supportedDepthResolveModes & VK_RESOLVE_MODE_SAMPLE_ZERO_BIT))
        throw DeviceError(
            "the device offers no SAMPLE_ZERO depth resolve, which SMAA depth edges "
            "with MSAA need");
      d.samples = VK_SAMPLE_COUNT_1_BIT;
      d.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
      checkSamples(kDepthFormat, d.usage, "D32_SFLOAT (depth resolve)", VK_SAMPLE_COUNT_1_BIT, 1);
      targets.depthResolve = createImage(*ctx, d, "depth resolve target");
    }
    // The depth aspect of D32_SFLOAT copies as one 32-bit float per texel (spec "Copying Data
    // Between Buffers and Images", depth/stencil aspect copies).
    targets.depthReadback = createBuffer(*ctx, VkDeviceSize{w} * h * 4,
                                         VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "depth readback");
  }
  targets.readback = createBuffer(*ctx, VkDeviceSize{w} * h * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                  true, "readback");
  targets.width = w;
  targets.height = h;
  targets.samples = samples;
  targets.colorSamples = colorSamples;
  targets.customLocations = customLocations;
  targets.depthOut = depthOut;
}

uint32_t GpuRenderer::Impl::bandRowsFor(uint32_t w, uint32_t h, int samples, int colorSamples,
                                        bool depthOut) const {
  // Bytes per row of the targets ensureTargets makes: the single-sample colour and its readback
  // (16 bytes a texel each), the multisampled colour, the depth (4 bytes a sample), and for
  // SMAA depth edges the depth resolve and its readback.
  uint64_t perRow = uint64_t{w} * (16 + 16 + 4 * static_cast<uint64_t>(samples));
  if (colorSamples > 1) perRow += uint64_t{w} * 16 * static_cast<uint64_t>(colorSamples);
  if (depthOut) perRow += uint64_t{w} * (samples > 1 ? 8 : 4);
  const uint64_t fit = std::clamp<uint64_t>(bandBudget / perRow, 1, h);
  const uint64_t bands = (h + fit - 1) / fit;
  return static_cast<uint32_t>((h + bands - 1) / bands);
}

ImageF GpuRenderer::Impl::render(const Scene& scene, const RenderSettings& s) {
  // render.post.smaa.edge_detection = depth: the frame's depth goes with it; otherwise none is
  // read back (no extra work on the ordinary path).
  ImageF depth;
  ImageF* const want = smaaNeedsDepth(s.post) ? &depth : nullptr;
  ImageF frame = renderFrame(scene, s, want);
  // Without render.post `frame` is returned as is: moved, not copied (PostPass::run's copy of a
  // 1080p float image was 33 MB of peak RSS).
  if (!postActive(s.post)) return frame;
  return postPass().run(frame, s.post, want);  // render.post (post_pass.cpp)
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
  if (s.aa.method == AaMethod::Fsaa) {
    // FSAA the trivial way: render at k times the size, then a k x k box filter. The filter
    // runs on the host after the readback (a float average), not in a compute pass.
    RenderSettings big = s;
    const int k = s.aa.fsaaFactor;
    big.width *= k;
    big.height *= k;
    big.aa.method = AaMethod::Msaa;
    big.post = PostSettings{};
    if (locationsPath(big.aa, ctx->caps(), "") != LocationsPath::Emulated) {
      // The k x k box filter band by band as each band is read back (fsaaDown): the k-times
      // frame never exists whole on the host (133 MB at 1080p FSAA 2x). Same sums in the same
      // order as below.
      fsaaDown = k;
      try {
        ImageF out = renderFrame(scene, big, depth);
        fsaaDown = 1;
        return out;
      } catch (...) {
        fsaaDown = 1;
        throw;
      }
    }
    ImageF hiDepth;
    const ImageF hi = renderFrame(scene, big, depth ? &hiDepth : nullptr);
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
  if (s.width <= 0 || s.height <= 0)
    throw InputError("", "image",
                     std::to_string(s.width) + "x" + std::to_string(s.height) + " is not a size");
  const auto W = static_cast<uint32_t>(s.width), H = static_cast<uint32_t>(s.height);
  VkDevice dev = ctx->device();

  // docs/RENDERING.md "Transform": the view, the flattened items and the contract's draw order.
  const ViewSetup view = resolveView(scene, s);
  const std::vector<DrawItem> items = flatten(scene);
  std::vector<int> order = drawOrder(scene, items, view.view);
  // A probe capture leaves out the object it is made for (core/probe.hpp).
  if (!s.probe.hiddenDraws.empty()) std::erase_if(order, [&](int i) { return s.probe.hidden(i); });

  // Geometry: every drawn primitive once in one vertex and one index buffer.
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  std::map<std::pair<int, int>, Range> ranges;
  // render.debug (issue 7): every primitive drawn de-indexed (3 vertices per triangle) so that
  // mesh.vert finds the triangle from gl_VertexIndex; its values (core distortionField) in one
  // buffer.
  const bool heatMap = s.debug != DebugView::None;
  std::vector<float> heat;
  for (int i : order) {
    const DrawItem& it = items[static_cast<size_t>(i)];
    const auto key = std::make_pair(it.mesh, it.primitive);
    if (ranges.count(key)) continue;
    const Primitive& p =
        scene.meshes[static_cast<size_t>(it.mesh)].primitives[static_cast<size_t>(it.primitive)];
    // Out-of-range indices would read outside the vertex buffer (undefined without
    // robustBufferAccess), so they are an input error here.
    for (uint32_t x : p.indices)
      if (x >= p.vertices.size())
        throw InputError(scene.sourcePath,
                         "meshes[" + std::to_string(it.mesh) + "].primitives[" +
                             std::to_string(it.primitive) + "]",
                         "index " + std::to_string(x) + " out of range of " +
                             std::to_string(p.vertices.size()) + " vertices");
    Range r;
    r.firstIndex = static_cast<uint32_t>(indices.size());
    r.indexCount = static_cast<uint32_t>(p.indices.size() / 3 * 3);
    r.vertexOffset = static_cast<int32_t>(vertices.size());
    if (heatMap) {
      r.heatOffset = static_cast<uint32_t>(heat.size());
      const Material& pm = materialOf(scene, p);
      const std::vector<float> field = distortionField(p, pm.baseColorTexture.texCoord, s.debug);
      heat.insert(heat.end(), field.begin(), field.end());
      for (uint32_t k = 0; k < r.indexCount; ++k) {
        vertices.push_back(p.vertices[p.indices[k]]);
        indices.push_back(k);
      }
      ranges[key] = r;
      continue;
    }
    vertices.insert(vertices.end(), p.vertices.begin(), p.vertices.end());
    indices.insert(indices.end(), p.indices.begin(), p.indices.begin() + r.indexCount);
    ranges[key] = r;
  }

  // Textures: slot 0 is the white texture; one VkImage per (image, srgb) pair, one sampler and
  // one descriptor set per (scene texture, material): render.texture overrides may differ per
  // material (core resolveTexture).
  std::map<std::pair<int, int>, size_t> textureSlot;  // (scene texture, material) -> slot
  std::vector<std::pair<int, bool>> slotImage;        // slot - 1 -> (image, srgb)
  std::vector<int> slotTexture;                       // slot - 1 -> scene texture
  std::vector<ResolvedTexture> slotResolved;          // slot - 1 -> its sampler and modes
  std::vector<const ImageF*> slotLightmap;            // slot - 1 -> light map (issue 7) or null
  std::set<std::string> notes;
  std::vector<size_t> drawSlot;
  for (int i : order) {
    const DrawItem& it = items[static_cast<size_t>(i)];
    const Primitive& p =
        scene.meshes[static_cast<size_t>(it.mesh)].primitives[static_cast<size_t>(it.primitive)];
    const Material& m = materialOf(scene, p);
    size_t slot = 0;
    // Light maps (issue 7) are in the material set too: a material with one gets its own set
    // even without a base colour texture (scene texture -1: the white texture).
    const ImageF* lm = m.lightmap.enabled ? &m.lightmap.require() : nullptr;
    if (!m.baseColorTexture.valid() && lm) {
      auto [pos, added] =
          textureSlot.emplace(std::make_pair(-1, p.material), slotTexture.size() + 1);
      if (added) {
        slotTexture.push_back(-1);
        slotImage.emplace_back(-1, false);
        slotResolved.emplace_back();
        slotLightmap.push_back(lm);
      }
      slot = pos->second;
    }
    if (m.baseColorTexture.valid()) {
      const int t = m.baseColorTexture.texture;
      if (t >= static_cast<int>(scene.textures.size()) ||
          scene.textures[static_cast<size_t>(t)].image < 0 ||
          scene.textures[static_cast<size_t>(t)].image >= static_cast<int>(scene.images.size()))
        throw InputError(scene.sourcePath, "materials[" + std::to_string(p.material) + "]",
                         "base colour texture " + std::to_string(t) + " does not exist");
      auto [pos, added] =
          textureSlot.emplace(std::make_pair(t, p.material), slotTexture.size() + 1);
      if (added) {
        slotTexture.push_back(t);
        const Texture& tex = scene.textures[static_cast<size_t>(t)];
        slotImage.emplace_back(tex.image, tex.srgb);
        ResolvedTexture r = resolveTexture(&tex, m, s.texture, ctx->caps());
        if (r.groundTruth)
          throw InputError(
              "",
              p.material >= 0 && m.textureOverrides.filter
                  ? "materials[" + std::to_string(p.material) + "].extras.moire.texture.filter"
                  : "render.texture.filter",
              "ground_truth is the CPU reference's supersampled ideal; the GPU path "
              "cannot render it (use --backend cpu)");
        if (!r.note.empty()) notes.insert(r.note);
        slotResolved.push_back(std::move(r));
        slotLightmap.push_back(lm);
      }
      slot = pos->second;
    }
    drawSlot.push_back(slot);
  }
  // Material descriptor sets: one per (texture slot, material with a special block or -1), since
  // the special maps' 1D / 3D images are per material (issue 7).
  std::map<std::pair<size_t, int>, uint32_t> setOf;
  std::vector<std::pair<size_t, int>> setKeys;
  std::vector<uint32_t> drawSet;
  std::map<int, const SpecialMaps*> specialOf;  // material index -> its block
  for (size_t k = 0; k < order.size(); ++k) {
    const DrawItem& it = items[static_cast<size_t>(order[k])];
    const Primitive& p =
        scene.meshes[static_cast<size_t>(it.mesh)].primitives[static_cast<size_t>(it.primitive)];
    const Material& m = materialOf(scene, p);
    const int sm = m.special.mode != SpecialMode::None ? p.material : -1;
    if (sm >= 0) specialOf[sm] = &m.special;
    auto [pos, added] =
        setOf.emplace(std::make_pair(drawSlot[k], sm), static_cast<uint32_t>(setKeys.size()));
    if (added) setKeys.emplace_back(drawSlot[k], sm);
    drawSet.push_back(pos->second);
  }

  std::vector<Buffer> staging;
  // The frame's textures by (image, srgb): from the cache, or uploaded in the first band's
  // command buffer into `uploaded` and entered in the cache once that has completed (a failed
  // submission leaves no half-made entry).
  ++frameSerial;
  const MipSpec mip = mipSpec(s.texture);
  std::map<std::pair<int, bool>, const GpuImage*> images;
  std::map<TextureKey, GpuImage> uploaded;
  std::vector<std::pair<std::pair<int, bool>, TextureKey>> toUpload;
  for (const auto& key : slotImage) {
    if (key.first < 0 || images.count(key)) continue;
    const Image& img = scene.images[static_cast<size_t>(key.first)];
    const TextureKey tk{
        false,           hashBytes(img.data.data(), img.data.size()),
        img.data.size(), img.width,
        img.height,      key.second,
        mip.generation,  mip.generation == MipGeneration::Compute ? mip.filter : MipFilter::Box};
    if (auto it = textureCache.find(tk); it != textureCache.end()) {
      it->second.lastUse = frameSerial;
      images[key] = &it->second.image;
    } else {
      images[key] = nullptr;  // set when recorded
      toUpload.emplace_back(key, tk);
    }
  }
  std::vector<OwnedSampler> samplers;
  for (size_t k = 0; k < slotTexture.size(); ++k)
    samplers.push_back(
        slotTexture[k] < 0
            ? OwnedSampler{}  // the white texture's (light maps)
            : createSampler(*ctx, slotResolved[k].sampler,
                            "texture " + std::to_string(slotTexture[k]) + " sampler"));
  for (const std::string& n : notes) std::cerr << "moire: note: " << n << "\n";

  // Environment mapping (issue 4): the map, or the background colour as a constant 1x1 map,
  // when a drawn material reflects it or it is the background; uploaded with its blit chain and
  // kept for the next render while the settings hold the same map.
  const EnvironmentSettings& es = s.environment;
  bool anyReflective = false;
  for (int i : order) {
    const DrawItem& it = items[static_cast<size_t>(i)];
    anyReflective |= materialOf(scene, scene.meshes[static_cast<size_t>(it.mesh)]
                                           .primitives[static_cast<size_t>(it.primitive)])
                         .reflection.reflective();
  }
  const bool envBackground = es.background && es.map != nullptr;
  const bool useEnv = anyReflective || envBackground;
  std::shared_ptr<const EnvMap> envMap = es.map;
  if (useEnv && !envMap) {
    auto constant = std::make_shared<EnvMap>();
    constant->faces.emplace_back(1, 1, glm::vec4(glm::vec3(s.background), 1.0f));
    envMap = std::move(constant);
  }
  if (useEnv && envMap != envSource) {
    {
      GpuEnvironment old = std::move(envImage);  // handles before memory (see ensureTargets)
    }
    envSource.reset();
    std::vector<Buffer> envStaging;
    ctx->submitNow([&](VkCommandBuffer cmd) {
      envImage =
          recordEnvironmentUpload(*ctx, cmd, *envMap, true, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                  envStaging, "environment map");
    });
    envSource = envMap;
  }

  // Probe cubes (render.environment.source = probe, core/probe.hpp): each capture uploaded as a
  // cube with its blit chain (read back from the six face renders and uploaded again: the faces
  // come from GpuRenderer::render like any image); the draws of its object get material sets of
  // their own that bind it instead of the file environment (DrawData::envReflect.z = 1).
  std::vector<GpuEnvironment> probeImages;
  std::vector<int> probeOfDraw(order.size(), -1);   // per k: index into s.probe.captures
  std::vector<uint32_t> probeSet(order.size(), 0);  // per k: its set among the probe sets
  uint32_t nProbeSets = 0;
  if (!s.probe.captures.empty()) {
    std::vector<Buffer> probeStaging;
    ctx->submitNow([&](VkCommandBuffer cmd) {
      for (size_t c = 0; c < s.probe.captures.size(); ++c)
        probeImages.push_back(recordEnvironmentUpload(
            *ctx, cmd, *s.probe.captures[c].cube, true, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
            probeStaging, "probe cube " + std::to_string(c)));
    });
    for (size_t k = 0; k < order.size(); ++k)
      for (size_t c = 0; c < s.probe.captures.size(); ++c) {
        const std::vector<int>& d = s.probe.captures[c].draws;
        if (std::find(d.begin(), d.end(), order[k]) == d.end()) continue;
        probeOfDraw[k] = static_cast<int>(c);
        probeSet[k] = nProbeSets++;
      }
  }

  // Per-draw and per-frame data.
  std::vector<DrawData> draws;
  for (size_t k = 0; k < order.size(); ++k) {
    const DrawItem& it = items[static_cast<size_t>(order[k])];
    const Primitive& p =
        scene.meshes[static_cast<size_t>(it.mesh)].primitives[static_cast<size_t>(it.primitive)];
    const Material& m = materialOf(scene, p);
    DrawData d{};
    d.world = it.world;
    d.normalMatrix = mat4FromMat3(it.normalMatrix);
    d.uvTransform = mat4FromMat3(m.baseColorTexture.transform.matrix());
    d.baseColorFactor = m.baseColorFactor;
    d.texCoord = m.baseColorTexture.texCoord == 1 ? 1u : 0u;
    d.alphaMode = static_cast<uint32_t>(m.alphaMode);
    d.alphaCutoff = m.alphaCutoff;
    d.flags = (m.unlit ? MOIRE_FLAG_UNLIT : 0u) | (m.doubleSided ? MOIRE_FLAG_DOUBLE_SIDED : 0u);
    // Alpha to coverage needs more than one sample; with one it stays the alphaCutoff discard.
    if (m.alphaMode == AlphaMode::Mask && s.aa.alphaToCoverage && s.aa.rasterSamples() > 1)
      d.flags |= MOIRE_FLAG_ALPHA_TO_COVERAGE;
    if (m.lightmap.enabled) {  // light maps (issue 7): DrawData::lightmap and flag bits 24-27
      d.flags |= MOIRE_FLAG_LIGHTMAP |
                 static_cast<uint32_t>(m.lightmap.mode) << MOIRE_LIGHTMAP_MODE_SHIFT |
                 (m.lightmap.texcoord == 1 ? MOIRE_FLAG_LIGHTMAP_UV1 : 0u);
      d.lightmap = glm::vec4(m.lightmap.intensity, 0.0f, 0.0f, 0.0f);
    }
    if (drawSlot[k] > 0 && slotTexture[drawSlot[k] - 1] >= 0) {
      const ResolvedTexture& r = slotResolved[drawSlot[k] - 1];
      const SamplerDesc& sd = r.sampler;
      d.texMode.x = (r.interpolation == TexInterpolation::Affine ? MOIRE_TEX_AFFINE : 0u) |
                    (r.impl == FilterImpl::Shader ? MOIRE_TEX_SHADER : 0u) |
                    static_cast<uint32_t>(r.filter) << MOIRE_TEX_FILTER_SHIFT |
                    static_cast<uint32_t>(r.debug) << MOIRE_TEX_DEBUG_SHIFT;
      d.texMode.y = static_cast<uint32_t>(sd.addressModeU) |
                    static_cast<uint32_t>(sd.addressModeV) << 4 |
                    static_cast<uint32_t>(sd.borderColor) << 8;
      d.texLod = glm::vec4(sd.mipLodBias, sd.minLod, sd.maxLod, r.shaderMaxAnisotropy);
    }
    // Projection mappings and the heat map (issue 7): the shared proxy (core resolveMapping).
    const ResolvedMapping rm = resolveMapping(m.mapping, p.bounds, it.world);
    d.mapMatrix = rm.toProxy;
    const Range& range = ranges.at({it.mesh, it.primitive});
    d.mapMode = glm::uvec4(static_cast<uint32_t>(rm.type), static_cast<uint32_t>(s.debug),
                           range.heatOffset, static_cast<uint32_t>(range.vertexOffset));
    d.mapParams = glm::vec4(rm.repeat, rm.uPeriod, 0.0f);
    if (m.reflection.reflective()) {
      d.flags |= MOIRE_FLAG_REFLECTIVE;
      d.envReflect =
          glm::vec4(m.reflection.factor, reflectionLod(*envMap, m.reflection.roughness), 0, 0);
      if (probeOfDraw[k] >= 0) {
        // The probe cube: its own LOD rule input, intensity 1 (scene radiance already), z = 1,
        // w = the manual face lookup of render.environment.cube_lookup = faces.
        const EnvMap& cube = *s.probe.captures[static_cast<size_t>(probeOfDraw[k])].cube;
        d.envReflect = glm::vec4(m.reflection.factor, reflectionLod(cube, m.reflection.roughness),
                                 1.0f, es.cubeLookup == CubeLookup::Faces ? 1.0f : 0.0f);
      }
    }
    if (m.special.mode != SpecialMode::None) {
      // Special texture maps (issue 7): the parameters the shaders read (shared.h DrawData).
      const SpecialMaps& sm = m.special;
      d.flags |= MOIRE_FLAG_SPECIAL;
      d.special =
          glm::uvec4(static_cast<uint32_t>(sm.mode), sm.space == HeightSpace::World ? 1u : 0u,
                     static_cast<uint32_t>(sm.scalar), 0u);
      // Normalised here, as ref::makeSpecialState does it (axis / |axis|), so both paths use the
      // same float axis.
      d.specialAxis = glm::vec4(sm.axis / glm::length(sm.axis), sm.spacing);
      d.specialRange = glm::vec4(sm.offset, sm.range.x, sm.range.y, 0.0f);
      d.specialBoxMin = glm::vec4(sm.boxMin, 0.0f);
      d.specialBoxMax = glm::vec4(sm.boxMax, 0.0f);
    }
    draws.push_back(d);
  }
  FrameData frame{};
  // Emulated sample locations (docs/RENDERING.md): x_fb = (x_clip / w + 1) * W / 2, so adding
  // -2 dx / W times w_clip to x_clip moves the scene by -dx px and the pixel centre samples the
  // scene at centre + dx; likewise y (the projection already points y down). Identity otherwise.
  glm::mat4 offset(1.0f);
  offset[3][0] = -2.0f * passOffset.x / static_cast<float>(s.width);
  offset[3][1] = -2.0f * passOffset.y / static_cast<float>(s.height);
  frame.viewProj = offset * view.proj * view.view;
  frame.aaOffset = glm::vec4(-passOffset, passAtCentre ? 1.0f : 0.0f,
                             s.aa.centroid && s.aa.rasterSamples() > 1 ? 1.0f : 0.0f);
  frame.lightDirection = glm::vec4(s.light.direction, s.light.enabled ? 1.0f : 0.0f);
  frame.lightColor = glm::vec4(s.light.color, s.light.intensity);
  frame.lightAmbient = glm::vec4(s.light.ambient, 0.0f, 0.0f, 0.0f);
  frame.eye = glm::vec4(view.eye, view.orthographic ? 0.0f : 1.0f);
  // The camera looks down its -z (glTF 3.10.1): the third row of the world -> camera rotation.
  frame.viewForward = glm::vec4(-glm::vec3(glm::transpose(view.view)[2]), 0.0f);
  frame.invViewProj = glm::inverse(view.proj * view.view);
  if (useEnv) {
    // MOIRE_ENV_* (envmap.glsl) are the EnvMapType values in order.
    frame.envParams =
        glm::vec4(static_cast<float>(static_cast<int>(envMap->type)), es.intensity,
                  envMap->type == EnvMapType::Cube && es.cubeLookup == CubeLookup::Faces,
                  static_cast<float>(envImage.levels));
    frame.envSphereToViewer = glm::vec4(envMap->sphere.toViewer, 0.0f);
    frame.envSphereUp = glm::vec4(envMap->sphere.up, 0.0f);
  }
  frame.envViewport = glm::vec4(static_cast<float>(s.width), static_cast<float>(s.height), 0, 0);

  // Host-visible, coherent buffers: host writes before vkQueueSubmit2 are visible to the device
  // without a barrier (spec 7.9 "Host Write Ordering Guarantees").
  Buffer vbo = createBuffer(*ctx, vertices.size() * sizeof(Vertex),
                            VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true, "vertices");
  Buffer ibo = createBuffer(*ctx, indices.size() * sizeof(uint32_t),
                            VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true, "indices");
  Buffer ssbo = createBuffer(*ctx, draws.size() * sizeof(DrawData),
                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, "draw data");
  Buffer ubo =
      createBuffer(*ctx, sizeof(FrameData), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true, "frame data");
  if (!vertices.empty()) std::memcpy(vbo.mapped, vertices.data(), vertices.size() * sizeof(Vertex));
  if (!indices.empty()) std::memcpy(ibo.mapped, indices.data(), indices.size() * sizeof(uint32_t));
  if (!draws.empty()) std::memcpy(ssbo.mapped, draws.data(), draws.size() * sizeof(DrawData));
  // render.debug's values; one unused float when off (a descriptor must point at a buffer).
  if (heat.empty()) heat.push_back(0.0f);
  Buffer heatBuf = createBuffer(*ctx, heat.size() * sizeof(float),
                                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, "distortion values");
  std::memcpy(heatBuf.mapped, heat.data(), heat.size() * sizeof(float));
  std::memcpy(ubo.mapped, &frame, sizeof frame);

  const int samples = s.aa.rasterSamples();
  // VK_EXT_sample_locations: the pattern's positions go into the pipelines (makePipeline).
  std::vector<float> locations;
  if (samples > 1 && locationsPath(s.aa, ctx->caps(), "") == LocationsPath::Extension)
    for (const glm::vec2& p : samplePattern(s.aa)) {
      locations.push_back(p.x);
      locations.push_back(p.y);
    }
  const bool depthOut = depth != nullptr;
  // render.aa.method = csaa (checkSupported let it through only on a mixed-sample device): the
  // colour attachment has render.aa.color_samples samples, the depth render.aa.samples.
  int colorSamples = samples;
  if (s.aa.method == AaMethod::Csaa) {
    const MixedSamplesPlan plan = planMixedSamples(s.aa, ctx->caps());
    if (!plan.ok())
      throw InputError("", "render.aa.method",
                       "csaa runs on the CPU reference only (--backend cpu): " + plan.whyNot);
    colorSamples = plan.colorSamples;
  }
  // The frame is rendered in horizontal bands when its render targets would exceed
  // bandBudget (bandRows): on lavapipe device memory is host memory, and the 4-sample RGBA32F
  // colour of a 1080p frame alone is 133 MB of RSS (docs/PERFORMANCE.md, peak RSS).
  // FSAA's box filter needs whole k x k blocks in a band: rows a multiple of fsaaDown. Every
  // band also starts on an even row, so that the 2x2 quads of the derivatives (spec "Derivative
  // Operations": quads are aligned to even framebuffer coordinates) are the full frame's quads.
  const auto down = static_cast<uint32_t>(fsaaDown);
  const uint32_t align = std::lcm(2u, down);
  const uint32_t bandRows =
      std::max(align, bandRowsFor(W, H, samples, colorSamples, depthOut) / align * align);
  ensureTargets(W, bandRows, samples, !locations.empty(), depthOut, colorSamples);
  // Sample shading off is 0 in the key; minSampleShading 0 with the flag on shades once per
  // pixel anyway (ceil(N * 0) <= 1), so the two are the same pipeline state in effect.
  const float pipesMinSampleShading =
      s.aa.sampleShading && samples > 1 ? std::max(s.aa.minSampleShading, 1e-6f) : 0.0f;
  const PipeKey pipeKey{samples,      pipesMinSampleShading,
                        passAtCentre, locations,
                        colorSamples, s.aa.centroid && s.aa.rasterSamples() > 1};
  Pipelines& pipes = pipelinesFor(pipeKey);

  // Descriptors, in a pool that lives for this render only.
  const auto nTex = static_cast<uint32_t>(slotTexture.size() + 1);
  const auto nSets = static_cast<uint32_t>(std::max<size_t>(setKeys.size(), 1));
  const VkDescriptorPoolSize sizes[3] = {
      {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
      {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2},
      // base colour, 1D, 3D, light map, the two environment views
      {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 6 * (nSets + nProbeSets)}};
  VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pci.maxSets = 1 + nSets + nProbeSets;
  pci.poolSizeCount = 3;
  pci.pPoolSizes = sizes;
  VkDescriptorPool rawPool = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateDescriptorPool(dev, &pci, nullptr, &rawPool));
  OwnedDescriptorPool pool(dev, rawPool);
  ctx->name(VK_OBJECT_TYPE_DESCRIPTOR_POOL, rawPool, "frame descriptor pool");

  std::vector<VkDescriptorSetLayout> layouts(1 + nSets + nProbeSets, materialLayout.get());
  layouts[0] = frameLayout.get();
  std::vector<VkDescriptorSet> sets(layouts.size());
  VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dai.descriptorPool = rawPool;
  dai.descriptorSetCount = static_cast<uint32_t>(layouts.size());
  dai.pSetLayouts = layouts.data();
  MOIRE_VK_CHECK(vkAllocateDescriptorSets(dev, &dai, sets.data()));

  std::vector<Buffer>* stagingPtr = &staging;
  // By material: from specialCache, or baked into freshSpecials (a deque: the pointers stay
  // valid) and entered in the cache after the first band's submission, like the textures.
  std::map<int, const SpecialTextures*> specials;
  std::deque<CachedSpecial> freshSpecials;
  // Recorded into the first band's command buffer: the uploads and the descriptor writes.
  auto recordSetup = [&](VkCommandBuffer cmd) {
    // 1. Texture uploads and their mip chains, ending in SHADER_READ_ONLY_OPTIMAL.
    //    Only those not in the texture cache (two scene images with the same texels share one).
    for (const auto& [key, tk] : toUpload) {
      auto it = uploaded.find(tk);
      if (it == uploaded.end())
        it = uploaded
                 .emplace(tk, recordTextureUpload(
                                  *ctx, cmd, scene.images[static_cast<size_t>(key.first)],
                                  key.second, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, *stagingPtr,
                                  "image " + std::to_string(key.first) +
                                      (key.second ? " (srgb)" : " (unorm)"),
                                  mipCompute(mip), mip.filter))
                 .first;
      images[key] = &it->second;
    }
    // Special texture maps (issue 7): each block's 1D texture and 3D volume, baked on the CPU.
    for (const auto& [mi, sm] : specialOf) {
      const auto same = [&](const CachedSpecial& c) { return c.params == *sm; };
      if (auto it = std::find_if(specialCache.begin(), specialCache.end(), same);
          it != specialCache.end()) {
        it->lastUse = frameSerial;
        specials[mi] = &it->textures;
        continue;
      }
      if (auto it = std::find_if(freshSpecials.begin(), freshSpecials.end(), same);
          it != freshSpecials.end()) {
        specials[mi] = &it->textures;
        continue;
      }
      freshSpecials.push_back({*sm,
                               recordSpecialUpload(*ctx, cmd, *sm, *stagingPtr,
                                                   "materials[" + std::to_string(mi) + "] special"),
                               frameSerial});
      specials[mi] = &freshSpecials.back().textures;
    }

    // Descriptor writes may happen while recording: the sets are not bound yet and are consumed
    // only at submission (spec 14.2.4 "Descriptor Set Updates" allow updates until bound).
    VkDescriptorBufferInfo uboInfo{ubo.buffer.get(), 0, VK_WHOLE_SIZE};
    VkDescriptorBufferInfo ssboInfo{ssbo.buffer.get(), 0, VK_WHOLE_SIZE};
    VkDescriptorBufferInfo heatInfo{heatBuf.buffer.get(), 0, VK_WHOLE_SIZE};
    std::vector<VkDescriptorImageInfo> imageInfos(nTex);
    imageInfos[0] = {whiteSampler.get(), white.view.get(),
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    for (size_t k = 0; k < slotTexture.size(); ++k)
      imageInfos[k + 1] =
          slotTexture[k] < 0
              ? imageInfos[0]
              : VkDescriptorImageInfo{samplers[k].get(), images.at(slotImage[k])->view.get(),
                                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    // Light maps (issue 7): each set's MOIRE_BINDING_LIGHTMAP, the placeholder where none.
    std::vector<VkDescriptorImageInfo> lightmapInfos(
        nTex, {lightmapSampler.get(), lightmapDummy.view.get(),
               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
    for (size_t k = 0; k < slotLightmap.size(); ++k)
      if (const ImageF* lm = slotLightmap[k]) {
        // From the cache (by content, as the textures), else uploaded once per frame.
        TextureKey lk;
        lk.lightmap = true;
        lk.bytes = lm->pixels.size() * sizeof(float);
        lk.hash = hashBytes(lm->pixels.data(), lk.bytes);
        lk.width = lm->width;
        lk.height = lm->height;
        if (auto c = textureCache.find(lk); c != textureCache.end()) {
          c->second.lastUse = frameSerial;
          lightmapInfos[k + 1].imageView = c->second.image.view.get();
          continue;
        }
        auto it = uploaded.find(lk);
        if (it == uploaded.end())
          it = uploaded
                   .emplace(lk, recordLightmapUpload(*ctx, cmd, *lm, *stagingPtr,
                                                     "light map " + std::to_string(k + 1)))
                   .first;
        lightmapInfos[k + 1].imageView = it->second.view.get();
      }
    const bool envCube = useEnv && envMap->type == EnvMapType::Cube;
    const VkDescriptorImageInfo envInfos[2] = {
        {envClamp.get(), envCube ? envImage.image.view.get() : envDummyCube.view.get(),
         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
        {useEnv && envMap->type == EnvMapType::LatLong ? envRepeatU.get() : envClamp.get(),
         useEnv ? envImage.arrayView() : envDummyFlat.view.get(),
         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
    std::vector<VkWriteDescriptorSet> writes;
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = sets[0];
    w.descriptorCount = 1;
    w.dstBinding = MOIRE_BINDING_FRAME_UBO;
    w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    w.pBufferInfo = &uboInfo;
    writes.push_back(w);
    w.dstBinding = MOIRE_BINDING_DRAW_SSBO;
    w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w.pBufferInfo = &ssboInfo;
    writes.push_back(w);
    w.dstBinding = MOIRE_BINDING_DISTORTION_SSBO;
    w.pBufferInfo = &heatInfo;
    writes.push_back(w);
    // Bindings 1 and 2 (special maps) of every set: the material's images or the dummies.
    std::vector<VkDescriptorImageInfo> specialInfos(2 * setKeys.size());
    for (size_t j = 0; j < setKeys.size(); ++j) {
      const auto [slot, sm] = setKeys[j];
      const SpecialTextures& st = sm >= 0 ? *specials.at(sm) : specialDummies;
      specialInfos[2 * j] = {st.sampler1d.get(), st.tex1d.view.get(),
                             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
      specialInfos[2 * j + 1] = {st.sampler3d.get(), st.tex3d.view.get(),
                                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
      VkWriteDescriptorSet t{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      t.dstSet = sets[1 + j];
      t.dstBinding = MOIRE_BINDING_BASE_COLOR;
      t.descriptorCount = 1;
      t.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      t.pImageInfo = &imageInfos[slot];
      writes.push_back(t);
      t.dstBinding = MOIRE_BINDING_TEX1D;
      t.pImageInfo = &specialInfos[2 * j];
      writes.push_back(t);
      t.dstBinding = MOIRE_BINDING_TEX3D;
      t.pImageInfo = &specialInfos[2 * j + 1];
      writes.push_back(t);
      t.dstBinding = MOIRE_BINDING_LIGHTMAP;
      t.pImageInfo = &lightmapInfos[slot];
      writes.push_back(t);
      // The environment (issue 4) in every material set: the cube view of a cube map and the
      // 2D-array view of every map, placeholders where unused.
      t.dstBinding = MOIRE_BINDING_ENV;
      t.pImageInfo = &envInfos[0];
      writes.push_back(t);
      t.dstBinding = MOIRE_BINDING_ENV_FLAT;
      t.pImageInfo = &envInfos[1];
      writes.push_back(t);
    }
    // The probe draws' sets: the draw's base colour texture and its object's probe cube (the
    // cube view and the six faces as a 2D array).
    std::vector<std::array<VkDescriptorImageInfo, 2>> probeInfos(nProbeSets);
    for (size_t k = 0; k < order.size(); ++k) {
      if (probeOfDraw[k] < 0) continue;
      const GpuEnvironment& pe = probeImages[static_cast<size_t>(probeOfDraw[k])];
      probeInfos[probeSet[k]] = {VkDescriptorImageInfo{envClamp.get(), pe.image.view.get(),
                                                       VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                 VkDescriptorImageInfo{envClamp.get(), pe.arrayView(),
                                                       VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
    }
    for (size_t k = 0; k < order.size(); ++k) {
      if (probeOfDraw[k] < 0) continue;
      VkWriteDescriptorSet t{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      t.dstSet = sets[1 + nSets + probeSet[k]];
      t.descriptorCount = 1;
      t.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      t.dstBinding = MOIRE_BINDING_BASE_COLOR;
      t.pImageInfo = &imageInfos[drawSlot[k]];
      writes.push_back(t);
      t.dstBinding = MOIRE_BINDING_LIGHTMAP;  // the draw's light map or the placeholder
      t.pImageInfo = &lightmapInfos[drawSlot[k]];
      writes.push_back(t);
      t.dstBinding = MOIRE_BINDING_TEX1D;  // the draw's special maps or the dummies
      t.pImageInfo = &specialInfos[2 * drawSet[k]];
      writes.push_back(t);
      t.dstBinding = MOIRE_BINDING_TEX3D;
      t.pImageInfo = &specialInfos[2 * drawSet[k] + 1];
      writes.push_back(t);
      t.dstBinding = MOIRE_BINDING_ENV;
      t.pImageInfo = &probeInfos[probeSet[k]][0];
      writes.push_back(t);
      t.dstBinding = MOIRE_BINDING_ENV_FLAT;
      t.pImageInfo = &probeInfos[probeSet[k]][1];
      writes.push_back(t);
    }
    vkUpdateDescriptorSets(dev, static_cast<uint32_t>(writes.size()), writes.data(), 0, nullptr);
  };

  // Band by band (one band unless the targets would exceed bandBudget): each band is rendered
  // into targets `bandRows` high with the full frame's viewport moved up by the band's first row
  // y0 (viewport y = -y0, spec "Controlling the Viewport": x_f = o_x + p_x/2 x_d, so every
  // framebuffer position is the full frame's minus y0), clipped by the scissor and the render
  // area to the band, and read back into its rows of `out`. The background shader adds y0 back
  // (envViewport.w) to find the full frame's pixel. The previous band's submission has completed
  // (submitNow waits) before the next reuses the targets and rewrites the frame UBO.
  const int outW = s.width / fsaaDown, outH = s.height / fsaaDown;
  ImageF out(outW, outH);
  if (depth) *depth = ImageF(outW, outH, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  for (uint32_t y0 = 0; y0 < H; y0 += bandRows) {
    const uint32_t rows = std::min(bandRows, H - y0);
    frame.envViewport.w = static_cast<float>(y0);
    std::memcpy(ubo.mapped, &frame, sizeof frame);
    ctx->submitNow([&](VkCommandBuffer cmd) {
      if (y0 == 0) recordSetup(cmd);

      // 2. Attachments to their attachment layouts. The previous render's readback (COPY) and
      //    attachment use are the only earlier accesses; UNDEFINED discards the old contents,
      //    which the clear overwrites anyway.
      // Colour and depth multisampled; they differ only for csaa (colour fewer, or single).
      const bool msaa = colorSamples > 1;
      const bool msaaDepth = samples > 1;
      barrier(cmd, {targets.color.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
      if (msaa)
        barrier(cmd,
                {targets.colorMs.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_NONE,
                 VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                 VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
      const VkPipelineStageFlags2 fragTests = VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                                              VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
      barrier(cmd, {targets.depth.image.get(), VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, fragTests,
                    VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, fragTests,
                    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                        VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                    VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL});

      // 3. Dynamic rendering (spec 8.10 "Render Pass... vkCmdBeginRendering"). Under MSAA the
      //    multisampled colour is resolved with AVERAGE into the float image at the end of
      //    rendering (VkRenderingAttachmentInfo::resolveMode).
      VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
      color.imageView = msaa ? targets.colorMs.view.get() : targets.color.view.get();
      color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
      if (msaa) {
        color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
        color.resolveImageView = targets.color.view.get();
        color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
      }
      color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
      color.storeOp = msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
      color.clearValue.color = {{s.background.r, s.background.g, s.background.b, s.background.a}};
      if (depthOut && msaaDepth)
        // Resolve writes happen in COLOR_ATTACHMENT_OUTPUT with COLOR_ATTACHMENT_WRITE access,
        // "whether the attachments are color or depth/stencil attachments" (spec "Render Pass",
        // multisample resolve operations).
        barrier(cmd,
                {targets.depthResolve.image.get(), VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_NONE,
                 VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL});
      VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
      depth.imageView = targets.depth.view.get();
      depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
      depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
      // Read back single-sample: STORE; under MSAA the SAMPLE_ZERO resolve writes the copy source
      // and the multisampled depth itself is still not needed after the pass.
      depth.storeOp =
          depthOut && !msaaDepth ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE;
      depth.clearValue.depthStencil = {1.0f, 0};
      if (depthOut && msaaDepth) {
        depth.resolveMode = VK_RESOLVE_MODE_SAMPLE_ZERO_BIT;
        depth.resolveImageView = targets.depthResolve.view.get();
        depth.resolveImageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
      }
      ctx->passBegin(cmd, "geometry");
      VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
      ri.renderArea = {{0, 0}, {W, rows}};
      ri.layerCount = 1;
      ri.colorAttachmentCount = 1;
      ri.pColorAttachments = &color;
      ri.pDepthAttachment = &depth;
      vkCmdBeginRendering(cmd, &ri);

      // Plain viewport (0, 0, w, h, 0, 1): the projection already flips y (docs "Transform").
      const VkViewport viewport{
          0.0f, -static_cast<float>(y0), static_cast<float>(W), static_cast<float>(H), 0.0f, 1.0f};
      const VkRect2D scissor{{0, 0}, {W, rows}};
      vkCmdSetViewport(cmd, 0, 1, &viewport);
      vkCmdSetScissor(cmd, 0, 1, &scissor);
      if (envBackground) {
        // render.environment.background: drawn first, under everything (env_background.frag).
        OwnedPipeline& bp = bgPipelines[samples * 256 + colorSamples];
        if (!bp) bp = makeBackgroundPipeline(samples, colorSamples);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bp.get());
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelineLayout.get(),
                                MOIRE_SET_FRAME, 2, &sets[0], 0, nullptr);
        vkCmdDraw(cmd, 3, 1, 0, 0);
      }
      if (!order.empty()) {
        const VkDeviceSize zero = 0;
        VkBuffer vb = vbo.buffer.get();
        vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
        vkCmdBindIndexBuffer(cmd, ibo.buffer.get(), 0, VK_INDEX_TYPE_UINT32);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelineLayout.get(),
                                MOIRE_SET_FRAME, 1, &sets[0], 0, nullptr);
      }
      VkPipeline bound = VK_NULL_HANDLE;
      for (size_t k = 0; k < order.size(); ++k) {
        const DrawItem& it = items[static_cast<size_t>(order[k])];
        const Range& r = ranges.at({it.mesh, it.primitive});
        if (r.indexCount == 0) continue;
        const bool blend = draws[k].alphaMode == MOIRE_ALPHA_BLEND;
        const bool a2c = (draws[k].flags & MOIRE_FLAG_ALPHA_TO_COVERAGE) != 0u;
        // The shader filters and debug views live only in the kShaderPaths variant.
        uint32_t variant =
            (draws[k].texMode.x & (MOIRE_TEX_SHADER | 15u << MOIRE_TEX_DEBUG_SHIFT)) != 0u
                ? kVarShaderPaths
                : 0u;
        // The shader filter compiled in alone (kShaderFilter), when there is no debug view.
        if ((draws[k].texMode.x & (MOIRE_TEX_SHADER | 15u << MOIRE_TEX_DEBUG_SHIFT)) ==
            MOIRE_TEX_SHADER)
          variant |= (((draws[k].texMode.x >> MOIRE_TEX_FILTER_SHIFT) & 15u) + 1u)
                     << kVarFilterShift;
        // Light maps (issue 7): the kLightmap variant only for draws that have one.
        if ((draws[k].flags & MOIRE_FLAG_LIGHTMAP) != 0u) variant |= kVarLightmap;
        // Projection mappings and the heat map live only in the kMapping variant.
        if (draws[k].mapMode.x != MOIRE_MAP_UV || draws[k].mapMode.y != 0u) variant |= kVarMapping;
        // Special texture maps live only in the kSpecial variant (constant_id 12).
        if ((draws[k].flags & MOIRE_FLAG_SPECIAL) != 0u) variant |= kVarSpecial;
        // Reflective materials: the kEnvironment variant (mesh.frag constant_id 10, issue 4).
        if ((draws[k].flags & MOIRE_FLAG_REFLECTIVE) != 0u) variant |= kVarEnv;
        OwnedPipeline& p = blend ? pipes.blend[variant]
                           : a2c ? pipes.a2c[variant]
                                 : pipes.opaque[variant];
        if (!p) p = makePipeline(pipeKey, blend, a2c && !blend, variant);
        VkPipeline want = p.get();
        if (want != bound) {
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, want);
          bound = want;
        }
        // glTF front faces are counter-clockwise; a mirrored world matrix flips the winding
        // (glTF 2.0 3.7.4), and the y-flipped projection keeps Vulkan's sign (spec 28.7.1).
        vkCmdSetCullMode(cmd, (draws[k].flags & MOIRE_FLAG_DOUBLE_SIDED) ? VK_CULL_MODE_NONE
                                                                         : VK_CULL_MODE_BACK_BIT);
        vkCmdSetFrontFace(cmd,
                          it.mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
        vkCmdBindDescriptorSets(
            cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelineLayout.get(), MOIRE_SET_MATERIAL, 1,
            probeOfDraw[k] >= 0 ? &sets[1 + nSets + probeSet[k]] : &sets[1 + drawSet[k]], 0,
            nullptr);
        const PushConstants pc{static_cast<uint32_t>(k)};
        vkCmdPushConstants(cmd, pipelineLayout.get(),
                           VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof pc,
                           &pc);
        vkCmdDrawIndexed(cmd, r.indexCount, 1, r.firstIndex, r.vertexOffset, 0);
      }
      // The resolve happens at the end of the render pass instance: timestamps around
      // vkCmdEndRendering measure it (on a tiler such as llvmpipe the rasterization of the last
      // bins may land there too; docs/PERFORMANCE.md says what lavapipe shows).
      ctx->passEnd(cmd, "geometry");
      if (msaa) ctx->passBegin(cmd, "resolve");
      vkCmdEndRendering(cmd);
      if (msaa) ctx->passEnd(cmd, "resolve");
      ctx->passBegin(cmd, "readback");

      // 4. Readback: colour (or the resolve, written in COLOR_ATTACHMENT_OUTPUT) -> buffer -> host.
      barrier(cmd, {targets.color.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
      VkBufferImageCopy copy{};
      copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      copy.imageExtent = {W, rows, 1};
      vkCmdCopyImageToBuffer(cmd, targets.color.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                             targets.readback.buffer.get(), 1, &copy);
      transferToHostBarrier(cmd, targets.readback.buffer.get());
      if (depthOut) {
        // Depth: the attachment (written in the fragment tests) or its resolve (written in
        // COLOR_ATTACHMENT_OUTPUT) -> buffer -> host.
        const GpuImage& src = msaaDepth ? targets.depthResolve : targets.depth;
        barrier(cmd, {src.image.get(), VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1,
                      msaaDepth ? VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT : fragTests,
                      msaaDepth ? VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT
                                : VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                      VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                      VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
        VkBufferImageCopy dc{};
        dc.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
        dc.imageExtent = {W, rows, 1};
        vkCmdCopyImageToBuffer(cmd, src.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               targets.depthReadback.buffer.get(), 1, &dc);
        transferToHostBarrier(cmd, targets.depthReadback.buffer.get());
      }
      ctx->passEnd(cmd, "readback");
    });
    if (y0 == 0) {
      if (mips) mips->releaseRecorded();  // the submission has completed
      // The uploads are done: into the cache, which keeps only what this frame uses.
      for (auto& [tk, img] : uploaded)
        textureCache[tk] = CachedTexture{std::move(img), frameSerial};
      uploaded.clear();
      // Kept: what this frame or the one before used (the viewer's A/B comparison renders two
      // settings in turn; a mip setting that differs between them would otherwise evict on every
      // frame). At most two frames' textures stay on the device.
      std::erase_if(textureCache,
                    [&](const auto& e) { return e.second.lastUse + 1 < frameSerial; });
      for (CachedSpecial& c : freshSpecials) specialCache.push_back(std::move(c));
      freshSpecials.clear();
      std::erase_if(specialCache,
                    [&](const CachedSpecial& c) { return c.lastUse + 1 < frameSerial; });
      staging.clear();
    }

    // Vulkan's image row 0 is framebuffer y = 0, the top row: the copy is already in ImageF order,
    // band row r is frame row y0 + r.
    const auto* z = depth ? static_cast<const float*>(targets.depthReadback.mapped) : nullptr;
    if (fsaaDown == 1) {
      const size_t first = size_t{y0} * W, n = size_t{rows} * W;
      std::memcpy(out.pixels.data() + 4 * first, targets.readback.mapped, 4 * n * sizeof(float));
      if (z)
        for (size_t i = 0; i < n; ++i) depth->pixels[4 * (first + i)] = z[i];
      continue;
    }
    // FSAA: each output pixel the mean of its k x k block (rows j, then columns i, as the
    // whole-frame filter in the FSAA branch sums them); its depth the block's top-left texel's.
    const int k = fsaaDown;
    const float inv = 1.0f / static_cast<float>(k * k);
    const auto* c = static_cast<const glm::vec4*>(targets.readback.mapped);
    for (int oy = static_cast<int>(y0) / k; oy < static_cast<int>(y0 + rows) / k; ++oy) {
      const size_t by = static_cast<size_t>(oy * k) - y0;  // the block's first row in the band
      for (int x = 0; x < outW; ++x) {
        glm::vec4 sum(0.0f);
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i) sum += c[(by + static_cast<size_t>(j)) * W + x * k + i];
        out.set(x, oy, sum * inv);
        if (z) depth->pixels[4 * (static_cast<size_t>(oy) * outW + x)] = z[by * W + x * k];
      }
    }
  }
  return out;
}

// render.aa.sample_locations = emulated: one single-sample pass per sample of the pattern, each
// with the projection offset to that sample and its own depth buffer, averaged on the host (the
// resolve: a box filter over the samples, spec 28.4's resolve for float formats is the mean).
// Shading: once per pixel at the pixel centre (mesh.frag interpolateAtOffset, MSAA semantics), or
// at each sample's position when sample shading asks for more than one invocation per pixel
// (supersampling semantics, the CPU reference's rule).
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
    passOffset = pos[k] - glm::vec2(0.5f);
    passAtCentre = !perSample;
    ImageF pass;
    try {
      // Sample 0's pass is the depth of sample 0, what SAMPLE_ZERO resolves on the MSAA path.
      pass = renderFrame(scene, one, k == 0 ? depth : nullptr);
    } catch (...) {
      passOffset = glm::vec2(0.0f);
      passAtCentre = false;
      throw;
    }
    for (size_t i = 0; i < sum.pixels.size(); ++i) sum.pixels[i] += pass.pixels[i];
  }
  passOffset = glm::vec2(0.0f);
  passAtCentre = false;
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
  return impl_->mipChain(image, srgb, mip);
}

ImageF GpuRenderer::postProcess(const ImageF& linear, const PostSettings& s, const ImageF* depth,
                                SmaaPassImages* passes) {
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
  {
    Targets old = std::move(impl_->targets);  // handles before memory (see ensureTargets)
  }
  impl_->targets = Targets{};
  impl_->post.reset();
  impl_->textureCache.clear();  // each configuration's first frame uploads its textures again
  impl_->specialCache.clear();
  {
    GpuEnvironment old = std::move(impl_->envImage);  // the environment map (issue 4)
  }
  impl_->envSource.reset();
}
void GpuRenderer::setFrameBandBudget(uint64_t bytes) {
  impl_->bandBudget = bytes == 0 ? Impl::kDefaultBandBudget : bytes;
}
bool GpuRenderer::pipelineCacheLoaded() const {
  return impl_->ctx->pipelineCacheLoaded();
}

GpuMemoryStats gpuMemoryStats() {
  const DeviceMemoryStats m = deviceMemoryStats();
  return {m.currentBytes, m.peakBytes, m.allocations};
}
void resetGpuMemoryPeak() {
  resetDeviceMemoryPeak();
}

void GpuRenderer::Impl::reloadShaders() {
  // Both compile before anything is replaced, so a ShaderError leaves the old state intact.
  OwnedShaderModule v = loadShader("mesh.vert", ShaderStage::Vertex);
  OwnedShaderModule f = loadShader("mesh.frag", ShaderStage::Fragment);
  // The environment background pass too (issue 4), when it has been used.
  OwnedShaderModule bv, bf;
  if (bgVert) bv = loadShader("env_background.vert", ShaderStage::Vertex);
  if (bgFrag) bf = loadShader("env_background.frag", ShaderStage::Fragment);
  MOIRE_VK_CHECK(vkDeviceWaitIdle(ctx->device()));
  vert = std::move(v);
  frag = std::move(f);
  pipelines.clear();
  bgPipelines.clear();
  if (bv) bgVert = std::move(bv);
  if (bf) bgFrag = std::move(bf);
  post.reset();
  mips.reset();
  textureCache.clear();  // chains made by the old mip compute shader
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

std::vector<DeviceCaps> enumerateDevices() {
  return enumerateDeviceCaps();
}

}  // namespace moire

#include "gpu/post_pass.hpp"
#include "gpu/shader_module.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "core/error.hpp"
#include "core/post.hpp"
#include "core/smaa.hpp"
#include "gpu/fullscreen_pipeline.hpp"
#include "gpu/shader_compiler.hpp"
#include "post.h"

namespace fs = std::filesystem;

namespace moire::gpu {

namespace {

using post::PostPush;
static_assert(sizeof(PostPush) == 112, "PostPush must match its std430 push constant layout");
static_assert(offsetof(PostPush, steps) == 32 && offsetof(PostPush, hud) == 80);
static_assert(MOIRE_SMAA_AREA_SIDE == kSmaaAreaSide, "shaders/include/post.h vs core/smaa.hpp");
static_assert(MOIRE_SMAA_DIAG_SIDE == kSmaaDiagSide, "shaders/include/post.h vs core/smaa.hpp");
static_assert(kSmaaMinDiagCells == 4, "shaders/smaa_weights.comp hard-codes it");

// Float storage + linear filtering keeps the encoded values unquantised between the passes.
constexpr VkFormat kPostFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
// FXAA's edge marks (fxaa_detect.frag): 0 at edge pixels, the clear value 1 elsewhere. Both are
// exact in D16_UNORM, which every implementation supports as a depth attachment (spec 34.3.7).
constexpr VkFormat kMarkFormat = VK_FORMAT_D16_UNORM;
// FXAA's luma (post_prepare.frag's second output), apart from the encoded colour: the luma
// fetches of detect and FXAA read one channel instead of four.
constexpr VkFormat kLumaFormat = VK_FORMAT_R32_SFLOAT;

// Images and host buffers, kept across runs of the same size; FXAA's and SMAA's own are made on
// the first run that needs them (an FXAA run holds no SMAA images, and the other way round).
struct PostTargets {
  uint32_t width = 0, height = 0;
  bool fxaaReady = false, smaaReady = false;
  GpuImage src, enc, dst;
  GpuImage luma, marks;            // FXAA: luma (kLumaFormat), the edge pixels (kMarkFormat)
  GpuImage edges, weights, depth;  // SMAA
  Buffer upload, readback, depthUpload, edgesReadback, weightsReadback;
  Buffer glyphs;  // the HUD's glyph rows
};

}  // namespace

struct PostPass::Impl {
  VkContext& ctx;
  std::string shaderDir, cacheDir;
  OwnedSetLayout setLayout;
  OwnedPipelineLayout layout;
  OwnedShaderModule overlayModule;
  OwnedShaderModule smaaEdgesModule, smaaWeightsModule, smaaBlendModule;
  OwnedPipeline overlay, smaaEdges, smaaWeights, smaaBlend;
  // FXAA's fragment passes: their own set layout (fragment stage, two sampled images).
  OwnedSetLayout fxaaSetLayout;
  OwnedPipelineLayout fxaaLayout;
  OwnedShaderModule fullscreenModule, prepareModule, detectModule, fxaaModule;
  OwnedPipeline prepare, detect, fxaa, fxaaAll;  // fxaaAll: no depth test (the debug view)
  OwnedSampler sampler;
  GpuImage areaTex, searchTex, levelsTex;  // core/smaa.hpp tables, uploaded once, GENERAL
  PostTargets t;

  Impl(VkContext& c, std::string sd, std::string cd)
      : ctx(c), shaderDir(std::move(sd)), cacheDir(std::move(cd)) {}

  OwnedShaderModule load(const std::string& file, ShaderStage stage = ShaderStage::Compute) {
    return loadShaderModule(ctx, shaderDir, cacheDir, file, stage);
  }

  OwnedPipeline makePipeline(VkShaderModule module, const char* name) {
    return createComputePipeline(ctx, layout.get(), module, name);
  }

  // The depth attachment (the edge marks) in one FXAA pipeline: absent, present but unused,
  // written (ALWAYS, the triangle's depth 0) or tested (EQUAL 0, no writes).
  enum class Marks { Absent, Unused, Write, Test };

  // A full-screen fragment pass of FXAA (post_fullscreen.vert + `fs`) with dynamic rendering:
  // the colour attachment(s) written with `colorMask` (prepare: the encoded image and the luma;
  // detect and FXAA: the input image), and the marks.
  OwnedPipeline makeFullscreen(VkShaderModule fs, VkColorComponentFlags colorMask, Marks marks,
                               const char* name, bool debugView = false) {
    // fxaa.frag constant_id 0: the debug view (VkBool32).
    const VkBool32 spec = debugView ? VK_TRUE : VK_FALSE;
    const VkSpecializationMapEntry entry{0, 0, sizeof spec};
    const VkSpecializationInfo si{1, &entry, sizeof spec, &spec};
    // prepare writes the encoded colour and the luma; detect and FXAA draw on the input.
    const bool prepareTargets = marks == Marks::Absent;
    const VkFormat formats[2] = {kPostFormat, kLumaFormat};
    FullscreenPipelineDesc d;
    d.vert = fullscreenModule.get();
    d.frag = fs;
    d.fragSpecialization = &si;
    d.layout = fxaaLayout.get();
    d.colorCount = prepareTargets ? 2 : 1;  // the luma image has only R
    d.colorWriteMask = colorMask;
    d.depthTest = marks == Marks::Write || marks == Marks::Test;
    d.depthWrite = marks == Marks::Write;
    d.depthCompare = marks == Marks::Test ? VK_COMPARE_OP_EQUAL : VK_COMPARE_OP_ALWAYS;
    // detect and FXAA share one rendering instance (colour + marks); prepare has the colour only.
    d.colorFormats = formats;
    d.depthFormat = marks == Marks::Absent ? VK_FORMAT_UNDEFINED : kMarkFormat;
    d.cache = ctx.pipelineCache();
    d.name = name;
    return createFullscreenPipeline(ctx, d);
  }

  void initFxaa() {
    PassLayout fl =
        createPassLayout(ctx,
                         {{MOIRE_FXAA_BINDING_TEX, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                          {MOIRE_FXAA_BINDING_LUMA, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}},
                         sizeof(PostPush), "fxaa", VK_SHADER_STAGE_FRAGMENT_BIT);
    fxaaSetLayout = std::move(fl.set);
    fxaaLayout = std::move(fl.layout);

    fullscreenModule = load("post_fullscreen.vert", ShaderStage::Vertex);
    prepareModule = load("post_prepare.frag", ShaderStage::Fragment);
    // Quad operations in fragment shaders are optional (Vulkan 1.1 subgroup properties): without
    // them, or with MOIRE_FXAA_QUAD=0 (the test that both variants mark the same pixels),
    // detect fetches all five values of the cross itself.
    const char* quadEnv = std::getenv("MOIRE_FXAA_QUAD");
    const bool quad = ctx.caps().fragmentQuadOps && !(quadEnv && std::string(quadEnv) == "0");
    detectModule =
        loadShaderModule(ctx, shaderDir, cacheDir, "fxaa_detect.frag", ShaderStage::Fragment,
                         quad ? "#define MOIRE_FXAA_QUAD 1\n" : "");
    fxaaModule = load("fxaa.frag", ShaderStage::Fragment);
    constexpr VkColorComponentFlags kRgb =
        VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT;
    prepare = makeFullscreen(prepareModule.get(), 0xF, Marks::Absent, "post prepare");
    detect = makeFullscreen(detectModule.get(), 0, Marks::Write, "fxaa detect");
    fxaa = makeFullscreen(fxaaModule.get(), kRgb, Marks::Test, "fxaa");
    fxaaAll = makeFullscreen(fxaaModule.get(), kRgb, Marks::Unused, "fxaa (debug view)", true);
  }

  void init() {
    // The float format must be a storage image and linearly filterable here (neither is a
    // required feature for R32G32B32A32_SFLOAT filtering, spec 34.3): say so instead of failing
    // validation.
    VkFormatProperties fp{};
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), kPostFormat, &fp);
    // COLOR_ATTACHMENT is required for it (spec 34.3.7, "Mandatory format support"); checked
    // anyway, with the rest.
    const VkFormatFeatureFlags need =
        VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
        VK_FORMAT_FEATURE_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT |
        VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT;
    VkFormatProperties lp{};
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), kLumaFormat, &lp);
    const VkFormatFeatureFlags needLuma =
        VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT | VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT;
    if ((fp.optimalTilingFeatures & need) != need ||
        (lp.optimalTilingFeatures & needLuma) != needLuma)
      throw DeviceError(
          "render.post needs R32G32B32A32_SFLOAT storage images and colour attachments and "
          "R32_SFLOAT colour attachments, both with linear filtering, which " +
          ctx.caps().name + " does not support");
    PassLayout cl =
        createPassLayout(ctx,
                         {{MOIRE_POST_BINDING_SRC, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                          {MOIRE_POST_BINDING_DST, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                          {MOIRE_POST_BINDING_GLYPHS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                          {MOIRE_POST_BINDING_SMAA_EDGES, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                          {MOIRE_POST_BINDING_SMAA_WEIGHTS, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                          {MOIRE_POST_BINDING_SMAA_AREA, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                          {MOIRE_POST_BINDING_SMAA_SEARCH, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                          {MOIRE_POST_BINDING_DEPTH, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
                          {MOIRE_POST_BINDING_SMAA_LEVELS, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}},
                         sizeof(PostPush), "post");
    setLayout = std::move(cl.set);
    layout = std::move(cl.layout);

    initFxaa();
    overlayModule = load("post_overlay.comp");
    overlay = makePipeline(overlayModule.get(), "post overlay");
    smaaEdgesModule = load("smaa_edges.comp");
    smaaWeightsModule = load("smaa_weights.comp");
    smaaBlendModule = load("smaa_blend.comp");
    smaaEdges = makePipeline(smaaEdgesModule.get(), "smaa edges");
    smaaWeights = makePipeline(smaaWeightsModule.get(), "smaa weights");
    smaaBlend = makePipeline(smaaBlendModule.get(), "smaa blend");
    uploadTables();

    // Bilinear, clamp to edge, level 0 only: FXAA's FxaaTexTop / FxaaTexOff.
    SamplerDesc sd;
    sd.magFilter = sd.minFilter = Filter::Linear;
    sd.mipmapMode = MipmapMode::Nearest;
    sd.addressModeU = sd.addressModeV = sd.addressModeW = AddressMode::ClampToEdge;
    sd.maxLod = 0.0f;
    sampler = createSampler(ctx, sd, "post sampler");
  }

  // The area and search tables as rgba32f storage images (read by texel: no filtering, so the
  // GPU sees exactly the values the CPU reference reads). Left in GENERAL for every later run.
  void uploadTables() {
    SmaaTable levels;
    levels.width = 255;
    levels.height = 1;
    levels.channels = 1;
    levels.data = smaaLevelThresholds();
    const SmaaTable* tables[3] = {&smaaAreaTable(), &smaaSearchTable(), &levels};
    GpuImage* images[3] = {&areaTex, &searchTex, &levelsTex};
    const char* names[3] = {"smaa area table", "smaa search table", "smaa level thresholds"};
    Buffer staging[3];
    for (int i = 0; i < 3; ++i) {
      const SmaaTable& t = *tables[i];
      ImageDesc d;
      d.width = static_cast<uint32_t>(t.width);
      d.height = static_cast<uint32_t>(t.height);
      d.format = kPostFormat;
      d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
      *images[i] = createImage(ctx, d, names[i]);
      std::vector<float> rgba(static_cast<size_t>(t.width) * static_cast<size_t>(t.height) * 4,
                              0.0f);
      for (size_t k = 0; k < rgba.size() / 4; ++k)
        for (int c = 0; c < t.channels; ++c)
          rgba[k * 4 + static_cast<size_t>(c)] =
              t.data[k * static_cast<size_t>(t.channels) + static_cast<size_t>(c)];
      staging[i] = createBuffer(ctx, rgba.size() * sizeof(float), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                true, std::string(names[i]) + " upload");
      std::memcpy(staging[i].mapped, rgba.data(), rgba.size() * sizeof(float));
    }
    ctx.submitNow([&](VkCommandBuffer cmd) {
      for (int i = 0; i < 3; ++i) {
        barrier(cmd, {images[i]->image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {static_cast<uint32_t>(tables[i]->width),
                            static_cast<uint32_t>(tables[i]->height), 1};
        vkCmdCopyBufferToImage(cmd, staging[i].buffer.get(), images[i]->image.get(),
                               VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
        barrier(cmd, {images[i]->image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_GENERAL});
      }
    });
  }

  void ensureTargets(uint32_t w, uint32_t h, bool fxaa, bool smaa) {
    if (t.width != w || t.height != h) {
      {
        PostTargets old = std::move(t);  // handles before memory, as in GpuRenderer
      }
      t = PostTargets{};
      t.width = w;
      t.height = h;
    }
    ImageDesc d;
    d.width = w;
    d.height = h;
    d.format = kPostFormat;
    const VkDeviceSize bytes = VkDeviceSize{16} * w * h;
    if (!t.src.image) {
      // The input is also FXAA's output: prepare samples it, FXAA draws into it (in place).
      d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
      t.src = createImage(ctx, d, "post input");
      t.upload = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, "post upload");
      t.readback =
          createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "post readback");
    }
    if (fxaa && !t.fxaaReady) {
      d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
      t.enc = createImage(ctx, d, "post encoded");
      ImageDesc ld = d;
      ld.format = kLumaFormat;
      t.luma = createImage(ctx, ld, "fxaa luma");
      ImageDesc md = d;
      md.format = kMarkFormat;
      md.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
      md.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
      t.marks = createImage(ctx, md, "fxaa edge marks");
      t.fxaaReady = true;
    }
    if (smaa && !t.smaaReady) {
      d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
      t.dst = createImage(ctx, d, "post output");
      t.edges = createImage(ctx, d, "smaa edges");
      t.weights = createImage(ctx, d, "smaa weights");
      d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
      t.depth = createImage(ctx, d, "post depth");
      t.depthUpload =
          createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, "post depth upload");
      t.edgesReadback =
          createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "smaa edges readback");
      t.weightsReadback =
          createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "smaa weights readback");
      t.smaaReady = true;
    }
  }

  // One run's state between plan() and result(): the settings as push constants, the HUD's
  // glyphs and the descriptor sets.
  struct Run {
    uint32_t width = 0, height = 0;
    PostSettings settings;
    bool fxaa = false, smaa = false, depthEdges = false, readPasses = false;
    PostPush push{};
    HudLayout hud;
    OwnedDescriptorPool pool;
    VkDescriptorSet set = VK_NULL_HANDLE, prepareSet = VK_NULL_HANDLE, fxaaSet = VK_NULL_HANDLE;
  };
  Run r;

  ImageF run(const ImageF& in, const PostSettings& s, const ImageF* depth, SmaaPassImages* passes) {
    if (!postActive(s) || in.empty()) return in;
    const bool depthEdges = s.method == PostMethod::Smaa && s.smaa.edgeMode == SmaaEdgeMode::Depth;
    if (depthEdges && (!depth || depth->width != in.width || depth->height != in.height))
      throw std::invalid_argument("SMAA depth edge detection needs a depth image of the same size");
    plan(static_cast<uint32_t>(in.width), static_cast<uint32_t>(in.height), s, passes != nullptr);
    std::memcpy(t.upload.mapped, in.pixels.data(), in.pixels.size() * sizeof(float));
    if (depthEdges)
      std::memcpy(t.depthUpload.mapped, depth->pixels.data(), depth->pixels.size() * sizeof(float));
    ctx.submitNow([&](VkCommandBuffer cmd) {
      recordUpload(cmd);
      recordPasses(cmd);
    });
    return result(passes);
  }

  PostPush pushFor(const PostSettings& s, bool depthEdges) const {
    PostPush push{};
    if (s.method == PostMethod::Fxaa) {
      const std::vector<float>& steps = fxaaPresetSteps(s.fxaa.preset);
      push.size.z = (s.fxaa.luma == FxaaLuma::Green ? MOIRE_POST_FLAG_LUMA_GREEN : 0) |
                    (s.fxaa.debugEdges ? MOIRE_POST_FLAG_DEBUG_EDGES : 0);
      push.size.w = static_cast<int>(steps.size());
      push.params = glm::vec4(s.fxaa.edgeThreshold, s.fxaa.edgeThresholdMin, s.fxaa.subpix, 0.0f);
      for (size_t k = 0; k < steps.size(); ++k)
        push.steps[k / 4][static_cast<int>(k % 4)] = steps[k];
    }
    if (s.method == PostMethod::Smaa) {
      const SmaaPresetValues v = smaaEffective(s.smaa);
      push.size.z = (s.smaa.edgeMode == SmaaEdgeMode::Color ? MOIRE_POST_FLAG_SMAA_COLOR : 0) |
                    (depthEdges ? MOIRE_POST_FLAG_SMAA_DEPTH : 0) |
                    (s.smaa.debugEdges ? MOIRE_POST_FLAG_DEBUG_EDGES : 0);
      push.size.w = v.searchSteps;
      push.params =
          glm::vec4(static_cast<float>(smaaThresholdUnits(v.threshold)),
                    smaaDepthThreshold(v.threshold), static_cast<float>(v.diagSteps), 0.0f);
    }
    return push;
  }

  // Host-side set-up of a run of size w x h: the targets, push constants, glyphs and sets.
  void plan(uint32_t w, uint32_t h, const PostSettings& s, bool readPasses) {
    if (!layout) init();
    { Run old = std::move(r); }  // handles before memory (see ensureTargets)
    r = Run{};
    r.width = w;
    r.height = h;
    r.settings = s;
    r.fxaa = s.method == PostMethod::Fxaa;
    r.smaa = s.method == PostMethod::Smaa;
    r.depthEdges = r.smaa && s.smaa.edgeMode == SmaaEdgeMode::Depth;
    r.readPasses = r.smaa && readPasses;
    ensureTargets(w, h, r.fxaa, r.smaa);
    r.push = pushFor(s, r.depthEdges);
    r.push.size.x = static_cast<int>(w);
    r.push.size.y = static_cast<int>(h);
    r.hud = hudLayout(postLabel(s));
    r.push.hud = glm::ivec4(r.hud.x, r.hud.y, r.hud.w, r.hud.h);
    r.push.hudText =
        glm::ivec4(r.hud.textX, r.hud.textY, r.hud.scale, static_cast<int>(r.hud.text.size()));
    std::vector<uint32_t> rows;
    for (char c : r.hud.text)
      for (uint8_t g : glyphRows(c)) rows.push_back(g);
    // Kept while large enough: every earlier run has completed (its fence) when this one writes.
    const size_t glyphBytes = std::max<size_t>(4, rows.size() * 4);
    if (!t.glyphs.buffer || t.glyphs.size < glyphBytes) {
      { Buffer old = std::move(t.glyphs); }
      t.glyphs = createBuffer(ctx, std::max<size_t>(glyphBytes, 256),
                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, "post glyphs");
    }
    if (!rows.empty()) std::memcpy(t.glyphs.mapped, rows.data(), rows.size() * 4);
    writeSets();
  }

  // Descriptors: the compute set (SMAA, overlay) and FXAA's two sets (prepare samples the
  // input; detect and FXAA the encoded image and the luma).
  void writeSets() {
    VkDevice dev = ctx.device();
    const VkDescriptorPoolSize sizes[3] = {{VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 8},
                                           {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4},
                                           {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}};
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pci.maxSets = 3;
    pci.poolSizeCount = 3;
    pci.pPoolSizes = sizes;
    VkDescriptorPool rawPool = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateDescriptorPool(dev, &pci, nullptr, &rawPool));
    r.pool = OwnedDescriptorPool(dev, rawPool);
    VkDescriptorSet sets[3] = {};
    const VkDescriptorSetLayout sl[3] = {setLayout.get(), fxaaSetLayout.get(), fxaaSetLayout.get()};
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = rawPool;
    dai.descriptorSetCount = 3;
    dai.pSetLayouts = sl;
    MOIRE_VK_CHECK(vkAllocateDescriptorSets(dev, &dai, sets));
    r.set = sets[0];
    r.prepareSet = sets[1];
    r.fxaaSet = sets[2];
    // FXAA and the overlay alone draw on the input image itself; SMAA writes dst.
    GpuImage& out = r.smaa ? t.dst : t.src;
    // Storage accesses use GENERAL (spec "Image Layouts").
    const VkDescriptorBufferInfo glyphInfo{t.glyphs.buffer.get(), 0, VK_WHOLE_SIZE};
    // Without SMAA its images do not exist: its bindings (not used by the overlay) name the
    // input instead, so that every descriptor of the bound set is valid.
    const auto general = [&](const GpuImage& i) {
      return VkDescriptorImageInfo{VK_NULL_HANDLE, i.view ? i.view.get() : t.src.view.get(),
                                   VK_IMAGE_LAYOUT_GENERAL};
    };
    const VkDescriptorImageInfo srcInfo = general(t.src), dstInfo = general(out);
    const VkDescriptorImageInfo edgesInfo = general(t.edges), weightsInfo = general(t.weights);
    const VkDescriptorImageInfo areaInfo = general(areaTex), searchInfo = general(searchTex);
    const VkDescriptorImageInfo depthInfo = general(t.depth), levelsInfo = general(levelsTex);
    const VkDescriptorImageInfo srcTexInfo{sampler.get(), t.src.view.get(),
                                           VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    const VkDescriptorImageInfo encTexInfo{sampler.get(), t.enc.view.get(),
                                           VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    const VkDescriptorImageInfo lumaTexInfo{sampler.get(), t.luma.view.get(),
                                            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    constexpr int kImages = 8;
    VkWriteDescriptorSet w[kImages + 5]{};
    const VkDescriptorImageInfo* infos[kImages] = {&srcInfo,  &dstInfo,    &edgesInfo, &weightsInfo,
                                                   &areaInfo, &searchInfo, &depthInfo, &levelsInfo};
    const uint32_t bindings[kImages] = {
        MOIRE_POST_BINDING_SRC,        MOIRE_POST_BINDING_DST,
        MOIRE_POST_BINDING_SMAA_EDGES, MOIRE_POST_BINDING_SMAA_WEIGHTS,
        MOIRE_POST_BINDING_SMAA_AREA,  MOIRE_POST_BINDING_SMAA_SEARCH,
        MOIRE_POST_BINDING_DEPTH,      MOIRE_POST_BINDING_SMAA_LEVELS};
    for (int i = 0; i < kImages; ++i) {
      w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      w[i].dstSet = r.set;
      w[i].dstBinding = bindings[i];
      w[i].descriptorCount = 1;
      w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
      w[i].pImageInfo = infos[i];
    }
    w[kImages].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[kImages].dstSet = r.set;
    w[kImages].dstBinding = MOIRE_POST_BINDING_GLYPHS;
    w[kImages].descriptorCount = 1;
    w[kImages].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w[kImages].pBufferInfo = &glyphInfo;
    // prepare's set: the input; its luma binding, unused by prepare, names the input too (a
    // bound set with a never-written descriptor crashed lavapipe 22.3 in the draw, although
    // the spec only asks statically used descriptors to be valid). detect's and FXAA's set: the
    // encoded image and the luma. Written only for FXAA (its images exist then).
    const VkDescriptorImageInfo* fxaaInfos[4] = {&srcTexInfo, &srcTexInfo, &encTexInfo,
                                                 &lumaTexInfo};
    for (int i = 0; i < 4; ++i) {
      VkWriteDescriptorSet& f = w[kImages + 1 + i];
      f.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      f.dstSet = i < 2 ? r.prepareSet : r.fxaaSet;
      f.dstBinding = i % 2 == 0 ? MOIRE_FXAA_BINDING_TEX : MOIRE_FXAA_BINDING_LUMA;
      f.descriptorCount = 1;
      f.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      f.pImageInfo = fxaaInfos[i];
    }
    vkUpdateDescriptorSets(dev, kImages + (r.fxaa ? 5 : 1), w, 0, nullptr);
  }

  // The input's last writer was the copy or blit into t.src (any transfer stage): on to
  // prepare's sampled reads (FXAA), or compute reads (and the overlay's writes when it draws on
  // src).
  void inputToPasses(VkCommandBuffer cmd) {
    if (r.fxaa)
      barrier(cmd, {t.src.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                    VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
    else
      barrier(cmd, {t.src.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                    VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_IMAGE_LAYOUT_GENERAL});
  }

  // The previous run's accesses finished before its fence; UNDEFINED discards.
  void srcToTransferDst(VkCommandBuffer cmd) {
    barrier(cmd, {t.src.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                  VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
  }

  // The input from the host (run): the upload buffer into t.src.
  void recordUpload(VkCommandBuffer cmd) {
    ctx.passBegin(cmd, "post upload");
    srcToTransferDst(cmd);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {r.width, r.height, 1};
    vkCmdCopyBufferToImage(cmd, t.upload.buffer.get(), t.src.image.get(),
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    inputToPasses(cmd);
    ctx.passEnd(cmd, "post upload");
  }

  // The input from the device (the renderer's frame, no host copy): `image` (RGBA32F, the run's
  // size, in TRANSFER_SRC_OPTIMAL with its writes made available to COPY) copied into t.src.
  void recordCopyIn(VkCommandBuffer cmd, VkImage image, VkFormat format) {
    ctx.passBegin(cmd, "post input");
    srcToTransferDst(cmd);
    // Another float format (render.target_format = rgba16f) is widened exactly.
    recordCopyImage(cmd, image, format, t.src, r.width, r.height);
    inputToPasses(cmd);
    ctx.passEnd(cmd, "post input");
  }

  // FXAA or SMAA, the overlay, and the readback of the result.
  void recordPasses(VkCommandBuffer cmd) {
    const auto groups = [](uint32_t n) { return (n + MOIRE_POST_GROUP - 1) / MOIRE_POST_GROUP; };
    constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    const uint32_t W = r.width, H = r.height;
    GpuImage& out = r.smaa ? t.dst : t.src;
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {W, H, 1};
    // The last access to `out` before the overlay and the readback.
    VkPipelineStageFlags2 outStage = kCompute;
    VkAccessFlags2 outAccess = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    VkImageLayout outLayout = VK_IMAGE_LAYOUT_GENERAL;
    if (r.fxaa) {
      ctx.passBegin(cmd, "fxaa");  // prepare (encode + luma), detect and FXAA
      recordFxaa(cmd, W, H, r.push, r.prepareSet, r.fxaaSet, r.settings.fxaa.debugEdges);
      ctx.passEnd(cmd, "fxaa");
      outStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
      outAccess = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
      outLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    }
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.get(), 0, 1, &r.set, 0,
                            nullptr);
    vkCmdPushConstants(cmd, layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof r.push, &r.push);
    if (r.smaa) {
      ctx.passBegin(cmd, "smaa");  // edges, blending weights, neighbourhood blending
      recordSmaa(cmd, W, H, r.depthEdges, r.readPasses, copy);
      ctx.passEnd(cmd, "smaa");
    }
    if (r.settings.overlay) {
      // The AA result is complete before the HUD overwrites part of it (write-after-write).
      barrier(cmd,
              {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, outStage, outAccess, outLayout,
               kCompute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL});
      outStage = kCompute;
      outAccess = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
      outLayout = VK_IMAGE_LAYOUT_GENERAL;
      ctx.passBegin(cmd, "overlay");
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, overlay.get());
      vkCmdDispatch(cmd, groups(static_cast<uint32_t>(r.hud.w)),
                    groups(static_cast<uint32_t>(r.hud.h)), 1);
      ctx.passEnd(cmd, "overlay");
    }
    ctx.passBegin(cmd, "post readback");
    barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, outStage, outAccess, outLayout,
                  VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
    vkCmdCopyImageToBuffer(cmd, out.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           t.readback.buffer.get(), 1, &copy);
    transferToHostBarrier(cmd, t.readback.buffer.get());
    ctx.passEnd(cmd, "post readback");
  }

  // After the submission that recorded the passes has completed.
  ImageF result(SmaaPassImages* passes) {
    const int w = static_cast<int>(r.width), h = static_cast<int>(r.height);
    ImageF out(w, h);
    const size_t bytes = out.pixels.size() * sizeof(float);
    std::memcpy(out.pixels.data(), t.readback.mapped, bytes);
    if (r.readPasses && passes) {
      passes->edges = ImageF(w, h);
      passes->weights = ImageF(w, h);
      std::memcpy(passes->edges.pixels.data(), t.edgesReadback.mapped, bytes);
      std::memcpy(passes->weights.pixels.data(), t.weightsReadback.mapped, bytes);
    }
    { Run old = std::move(r); }  // the glyphs and the sets are this run's only
    r = Run{};
    return out;
  }

  // FXAA's fragment passes (the input already in SHADER_READ_ONLY_OPTIMAL for prepare):
  //  1. prepare: the input -> the encoded image (its own rendering instance: detect and FXAA
  //     read neighbours that prepare writes in other tiles);
  //  2. detect and 3. FXAA: one rendering instance on the input image (colour, LOAD) and the edge
  //     marks (depth, cleared to 1). Depth writes and tests of draws in one instance are in
  //     primitive order (spec 28.1 "Primitive Order"), so FXAA's early test sees detect's marks
  //     without a barrier. The input ends in COLOR_ATTACHMENT_OPTIMAL after colour writes.
  void recordFxaa(VkCommandBuffer cmd, uint32_t W, uint32_t H, const PostPush& push,
                  VkDescriptorSet prepareSet, VkDescriptorSet fxaaSet, bool debugView) {
    constexpr VkPipelineStageFlags2 kFragment = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    constexpr VkPipelineStageFlags2 kColorOut = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    constexpr VkPipelineStageFlags2 kTests =
        VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
    const VkViewport viewport{0.0f, 0.0f, static_cast<float>(W), static_cast<float>(H), 0.0f, 1.0f};
    const VkRect2D area{{0, 0}, {W, H}};
    const auto begin = [&](VkImageView color, VkAttachmentLoadOp load, VkImageView luma,
                           VkImageView marks) {
      VkRenderingAttachmentInfo c[2]{};
      for (int i = 0; i < 2; ++i) {
        c[i].sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO;
        c[i].imageView = i == 0 ? color : luma;
        c[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        c[i].loadOp = load;
        c[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
      }
      VkRenderingAttachmentInfo d{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
      d.imageView = marks;
      d.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
      d.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
      d.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
      d.clearValue.depthStencil = {1.0f, 0};
      VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
      ri.renderArea = area;
      ri.layerCount = 1;
      ri.colorAttachmentCount = luma ? 2 : 1;
      ri.pColorAttachments = c;
      ri.pDepthAttachment = marks ? &d : nullptr;
      vkCmdBeginRendering(cmd, &ri);
      vkCmdSetViewport(cmd, 0, 1, &viewport);
      vkCmdSetScissor(cmd, 0, 1, &area);
    };
    const auto draw = [&](VkPipeline p, VkDescriptorSet set) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, fxaaLayout.get(), 0, 1, &set, 0,
                              nullptr);
      vkCmdPushConstants(cmd, fxaaLayout.get(), VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof push,
                         &push);
      vkCmdDraw(cmd, 3, 1, 0, 0);
    };
    // 1. prepare. The encoded image is rewritten in full: UNDEFINED discards the last run's.
    for (GpuImage* i : {&t.enc, &t.luma})
      barrier(cmd, {i->image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kFragment, VK_ACCESS_2_NONE,
                    VK_IMAGE_LAYOUT_UNDEFINED, kColorOut, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
    begin(t.enc.view.get(), VK_ATTACHMENT_LOAD_OP_DONT_CARE, t.luma.view.get(), VK_NULL_HANDLE);
    draw(prepare.get(), prepareSet);
    vkCmdEndRendering(cmd);
    // prepare's colour writes -> the sampled reads of detect and FXAA; prepare's reads of the
    // input -> FXAA's colour reads (LOAD) and writes of it (write-after-read); the marks start
    // undefined (cleared by the load op, a depth write).
    for (GpuImage* i : {&t.enc, &t.luma})
      barrier(cmd, {i->image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kColorOut,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, kFragment,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
    barrier(cmd, {t.src.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kFragment,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  kColorOut,
                  VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                  VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
    barrier(cmd, {t.marks.image.get(), VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, kTests, VK_ACCESS_2_NONE,
                  VK_IMAGE_LAYOUT_UNDEFINED, kTests,
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                  VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL});
    // 2. + 3. The debug view skips the marks: its FXAA draw covers every pixel.
    begin(t.src.view.get(), VK_ATTACHMENT_LOAD_OP_LOAD, VK_NULL_HANDLE, t.marks.view.get());
    if (!debugView) draw(detect.get(), fxaaSet);
    draw(debugView ? fxaaAll.get() : fxaa.get(), fxaaSet);
    vkCmdEndRendering(cmd);
  }

  // SMAA's three dispatches (descriptors and push constants already bound). The edge and weight
  // images are rewritten in full each run, so their old contents are discarded (UNDEFINED).
  void recordSmaa(VkCommandBuffer cmd, uint32_t W, uint32_t H, bool depthEdges, bool readPasses,
                  const VkBufferImageCopy& copy) {
    constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    const auto groups = [](uint32_t n) { return (n + MOIRE_POST_GROUP - 1) / MOIRE_POST_GROUP; };
    const auto fresh = [&](GpuImage& i) {
      barrier(cmd,
              {i.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
               kCompute | VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
               kCompute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL});
    };
    fresh(t.edges);
    fresh(t.weights);
    fresh(t.dst);
    if (depthEdges) {
      barrier(cmd, {t.depth.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                    kCompute | VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                    VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
      vkCmdCopyBufferToImage(cmd, t.depthUpload.buffer.get(), t.depth.image.get(),
                             VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
      barrier(cmd,
              {t.depth.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, VK_PIPELINE_STAGE_2_COPY_BIT,
               VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kCompute,
               VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_GENERAL});
    } else {
      // Statically used by smaa_edges.comp even when not read: it must be in its layout.
      barrier(cmd, {t.depth.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kCompute,
                    VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, kCompute,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_GENERAL});
    }
    const auto written = [&](GpuImage& i) {  // a dispatch's writes -> the next one's reads
      barrier(cmd, {i.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kCompute,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL, kCompute,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_GENERAL});
    };
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, smaaEdges.get());
    vkCmdDispatch(cmd, groups(W), groups(H), 1);
    written(t.edges);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, smaaWeights.get());
    vkCmdDispatch(cmd, groups(W), groups(H), 1);
    written(t.weights);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, smaaBlend.get());
    vkCmdDispatch(cmd, groups(W), groups(H), 1);
    if (readPasses) {
      // After the last reads by the weight and blend passes: TRANSFER_SRC for the copies.
      for (GpuImage* i : {&t.edges, &t.weights})
        barrier(cmd, {i->image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kCompute,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                      VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
      vkCmdCopyImageToBuffer(cmd, t.edges.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                             t.edgesReadback.buffer.get(), 1, &copy);
      vkCmdCopyImageToBuffer(cmd, t.weights.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                             t.weightsReadback.buffer.get(), 1, &copy);
      transferToHostBarrier(cmd, t.edgesReadback.buffer.get());
      transferToHostBarrier(cmd, t.weightsReadback.buffer.get());
    }
  }
};

PostPass::PostPass(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir)
    : impl_(std::make_unique<Impl>(ctx, shaderDir, cacheDir)) {}
PostPass::~PostPass() = default;

ImageF PostPass::run(const ImageF& linear, const PostSettings& s, const ImageF* depth,
                     SmaaPassImages* passes) {
  return impl_->run(linear, s, depth, passes);
}

void PostPass::plan(uint32_t width, uint32_t height, const PostSettings& s) {
  if (s.method == PostMethod::Smaa && s.smaa.edgeMode == SmaaEdgeMode::Depth)
    throw std::invalid_argument("SMAA depth edges take the host path (PostPass::run)");
  impl_->plan(width, height, s, false);
}

void PostPass::recordFromImage(VkCommandBuffer cmd, VkImage image, VkFormat format) {
  impl_->recordCopyIn(cmd, image, format);
  impl_->recordPasses(cmd);
}

VkImage PostPass::outputImage() const {
  return impl_->r.smaa ? impl_->t.dst.image.get() : impl_->t.src.image.get();
}

ImageF PostPass::result() {
  return impl_->result(nullptr);
}

}  // namespace moire::gpu

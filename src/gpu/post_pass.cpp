#include "gpu/post_pass.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "core/error.hpp"
#include "core/post.hpp"
#include "core/smaa.hpp"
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

// Images and host buffers, kept across runs of the same size.
struct PostTargets {
  uint32_t width = 0, height = 0;
  GpuImage src, enc, dst;
  GpuImage edges, weights, depth;  // SMAA
  Buffer upload, readback, depthUpload, edgesReadback, weightsReadback;
  Buffer fxaaEdges;  // FXAA's edge-pixel list: 4 words (indirect dispatch, count) + 1 per pixel
};

}  // namespace

struct PostPass::Impl {
  VkContext& ctx;
  std::string shaderDir, cacheDir;
  OwnedSetLayout setLayout;
  OwnedPipelineLayout layout;
  OwnedShaderModule prepareModule, detectModule, fxaaModule, overlayModule;
  OwnedShaderModule smaaEdgesModule, smaaWeightsModule, smaaBlendModule;
  OwnedPipeline prepare, detect, fxaa, overlay, smaaEdges, smaaWeights, smaaBlend;
  OwnedSampler sampler;
  GpuImage areaTex, searchTex, levelsTex;  // core/smaa.hpp tables, uploaded once, GENERAL
  PostTargets t;

  Impl(VkContext& c, std::string sd, std::string cd)
      : ctx(c), shaderDir(std::move(sd)), cacheDir(std::move(cd)) {}

  OwnedShaderModule load(const std::string& file) {
    ShaderCompileOptions o;
    o.includeDirs = {(fs::path(shaderDir) / "include").string()};
    o.cacheDir = cacheDir;
    const CompiledShader c =
        compileShaderFile((fs::path(shaderDir) / file).string(), ShaderStage::Compute, o);
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = c.spirv.size() * sizeof(uint32_t);
    ci.pCode = c.spirv.data();
    VkShaderModule raw = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateShaderModule(ctx.device(), &ci, nullptr, &raw));
    ctx.name(VK_OBJECT_TYPE_SHADER_MODULE, raw, file);
    return OwnedShaderModule(ctx.device(), raw);
  }

  OwnedPipeline makePipeline(VkShaderModule module, const char* name) {
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module;
    ci.stage.pName = "main";
    ci.layout = layout.get();
    VkPipeline raw = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(
        vkCreateComputePipelines(ctx.device(), ctx.pipelineCache(), 1, &ci, nullptr, &raw));
    ctx.name(VK_OBJECT_TYPE_PIPELINE, raw, name);
    return OwnedPipeline(ctx.device(), raw);
  }

  void init() {
    // The float format must be a storage image and linearly filterable here (neither is a
    // required feature for R32G32B32A32_SFLOAT filtering, spec 34.3): say so instead of failing
    // validation.
    VkFormatProperties fp{};
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), kPostFormat, &fp);
    const VkFormatFeatureFlags need =
        VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
        VK_FORMAT_FEATURE_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
    if ((fp.optimalTilingFeatures & need) != need)
      throw DeviceError(
          "render.post needs R32G32B32A32_SFLOAT storage images with linear filtering, which " +
          ctx.caps().name + " does not support");
    ComputeLayout cl = createComputeLayout(
        ctx,
        {{MOIRE_POST_BINDING_SRC, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
         {MOIRE_POST_BINDING_ENC, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
         {MOIRE_POST_BINDING_ENC_TEX, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
         {MOIRE_POST_BINDING_DST, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
         {MOIRE_POST_BINDING_GLYPHS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
         {MOIRE_POST_BINDING_SMAA_EDGES, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
         {MOIRE_POST_BINDING_SMAA_WEIGHTS, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
         {MOIRE_POST_BINDING_SMAA_AREA, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
         {MOIRE_POST_BINDING_SMAA_SEARCH, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
         {MOIRE_POST_BINDING_DEPTH, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
         {MOIRE_POST_BINDING_SMAA_LEVELS, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
         {MOIRE_POST_BINDING_EDGES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}},
        sizeof(PostPush), "post");
    setLayout = std::move(cl.set);
    layout = std::move(cl.layout);

    prepareModule = load("post_prepare.comp");
    detectModule = load("fxaa_detect.comp");
    fxaaModule = load("fxaa.comp");
    overlayModule = load("post_overlay.comp");
    prepare = makePipeline(prepareModule.get(), "post prepare");
    detect = makePipeline(detectModule.get(), "fxaa detect");
    fxaa = makePipeline(fxaaModule.get(), "fxaa");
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

  void ensureTargets(uint32_t w, uint32_t h) {
    if (t.width == w && t.height == h) return;
    {
      PostTargets old = std::move(t);  // handles before memory, as in GpuRenderer
    }
    t = PostTargets{};
    t.width = w;
    t.height = h;
    ImageDesc d;
    d.width = w;
    d.height = h;
    d.format = kPostFormat;
    d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
              VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    t.src = createImage(ctx, d, "post input");
    t.dst = createImage(ctx, d, "post output");
    d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    t.enc = createImage(ctx, d, "post encoded");
    d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    t.edges = createImage(ctx, d, "smaa edges");
    t.weights = createImage(ctx, d, "smaa weights");
    d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    t.depth = createImage(ctx, d, "post depth");
    const VkDeviceSize bytes = VkDeviceSize{16} * w * h;
    t.upload = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, "post upload");
    t.depthUpload =
        createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, "post depth upload");
    t.readback = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "post readback");
    t.edgesReadback =
        createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "smaa edges readback");
    t.weightsReadback =
        createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "smaa weights readback");
    t.fxaaEdges =
        createBuffer(ctx, VkDeviceSize{4} * (4 + VkDeviceSize{w} * h),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                         VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                     false, "fxaa edge pixels");
  }

  ImageF run(const ImageF& in, const PostSettings& s, const ImageF* depth, SmaaPassImages* passes) {
    if (!postActive(s) || in.empty()) return in;
    const bool doSmaa = s.method == PostMethod::Smaa;
    const bool depthEdges = doSmaa && s.smaa.edgeMode == SmaaEdgeMode::Depth;
    if (depthEdges && (!depth || depth->width != in.width || depth->height != in.height))
      throw std::invalid_argument("SMAA depth edge detection needs a depth image of the same size");
    if (!layout) init();
    const auto W = static_cast<uint32_t>(in.width), H = static_cast<uint32_t>(in.height);
    ensureTargets(W, H);
    std::memcpy(t.upload.mapped, in.pixels.data(), in.pixels.size() * sizeof(float));
    if (depthEdges)
      std::memcpy(t.depthUpload.mapped, depth->pixels.data(), depth->pixels.size() * sizeof(float));

    const bool doFxaa = s.method == PostMethod::Fxaa;
    PostPush push{};
    push.size = glm::ivec4(in.width, in.height, 0, 0);
    if (doFxaa) {
      const std::vector<float>& steps = fxaaPresetSteps(s.fxaa.preset);
      push.size.z = (s.fxaa.luma == FxaaLuma::Green ? MOIRE_POST_FLAG_LUMA_GREEN : 0) |
                    (s.fxaa.debugEdges ? MOIRE_POST_FLAG_DEBUG_EDGES : 0);
      push.size.w = static_cast<int>(steps.size());
      push.params = glm::vec4(s.fxaa.edgeThreshold, s.fxaa.edgeThresholdMin, s.fxaa.subpix, 0.0f);
      for (size_t k = 0; k < steps.size(); ++k)
        push.steps[k / 4][static_cast<int>(k % 4)] = steps[k];
    }
    if (doSmaa) {
      const SmaaPresetValues v = smaaEffective(s.smaa);
      push.size.z = (s.smaa.edgeMode == SmaaEdgeMode::Color ? MOIRE_POST_FLAG_SMAA_COLOR : 0) |
                    (depthEdges ? MOIRE_POST_FLAG_SMAA_DEPTH : 0) |
                    (s.smaa.debugEdges ? MOIRE_POST_FLAG_DEBUG_EDGES : 0);
      push.size.w = v.searchSteps;
      push.params =
          glm::vec4(static_cast<float>(smaaThresholdUnits(v.threshold)),
                    smaaDepthThreshold(v.threshold), static_cast<float>(v.diagSteps), 0.0f);
    }
    const HudLayout hud = hudLayout(postLabel(s));
    push.hud = glm::ivec4(hud.x, hud.y, hud.w, hud.h);
    push.hudText = glm::ivec4(hud.textX, hud.textY, hud.scale, static_cast<int>(hud.text.size()));
    std::vector<uint32_t> rows;
    for (char c : hud.text)
      for (uint8_t r : glyphRows(c)) rows.push_back(r);
    Buffer glyphs = createBuffer(ctx, std::max<size_t>(4, rows.size() * 4),
                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, "post glyphs");
    if (!rows.empty()) std::memcpy(glyphs.mapped, rows.data(), rows.size() * 4);

    // Descriptors: one set; without FXAA the overlay draws on the input image itself.
    VkDevice dev = ctx.device();
    const VkDescriptorPoolSize sizes[3] = {{VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 9},
                                           {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1},
                                           {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2}};
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pci.maxSets = 1;
    pci.poolSizeCount = 3;
    pci.pPoolSizes = sizes;
    VkDescriptorPool rawPool = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateDescriptorPool(dev, &pci, nullptr, &rawPool));
    OwnedDescriptorPool pool(dev, rawPool);
    VkDescriptorSet set = VK_NULL_HANDLE;
    VkDescriptorSetLayout sl = setLayout.get();
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = rawPool;
    dai.descriptorSetCount = 1;
    dai.pSetLayouts = &sl;
    MOIRE_VK_CHECK(vkAllocateDescriptorSets(dev, &dai, &set));
    GpuImage& out = doFxaa || doSmaa ? t.dst : t.src;
    // Storage and sampled accesses all use GENERAL (spec 12.4 "Image Layouts": valid for both).
    const VkDescriptorImageInfo srcInfo{VK_NULL_HANDLE, t.src.view.get(), VK_IMAGE_LAYOUT_GENERAL};
    const VkDescriptorImageInfo encInfo{VK_NULL_HANDLE, t.enc.view.get(), VK_IMAGE_LAYOUT_GENERAL};
    const VkDescriptorImageInfo texInfo{sampler.get(), t.enc.view.get(), VK_IMAGE_LAYOUT_GENERAL};
    const VkDescriptorImageInfo dstInfo{VK_NULL_HANDLE, out.view.get(), VK_IMAGE_LAYOUT_GENERAL};
    const VkDescriptorBufferInfo glyphInfo{glyphs.buffer.get(), 0, VK_WHOLE_SIZE};
    const auto general = [](const GpuImage& i) {
      return VkDescriptorImageInfo{VK_NULL_HANDLE, i.view.get(), VK_IMAGE_LAYOUT_GENERAL};
    };
    const VkDescriptorBufferInfo fxaaEdgesInfo{t.fxaaEdges.buffer.get(), 0, VK_WHOLE_SIZE};
    const VkDescriptorImageInfo edgesInfo = general(t.edges), weightsInfo = general(t.weights);
    const VkDescriptorImageInfo areaInfo = general(areaTex), searchInfo = general(searchTex);
    const VkDescriptorImageInfo depthInfo = general(t.depth), levelsInfo = general(levelsTex);
    constexpr int kImages = 10;
    VkWriteDescriptorSet w[kImages + 2]{};
    const VkDescriptorImageInfo* infos[kImages] = {&srcInfo,   &encInfo,     &texInfo,  &dstInfo,
                                                   &edgesInfo, &weightsInfo, &areaInfo, &searchInfo,
                                                   &depthInfo, &levelsInfo};
    VkDescriptorType types[kImages];
    std::fill(types, types + kImages, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE);
    types[2] = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    const uint32_t bindings[kImages] = {
        MOIRE_POST_BINDING_SRC,        MOIRE_POST_BINDING_ENC,
        MOIRE_POST_BINDING_ENC_TEX,    MOIRE_POST_BINDING_DST,
        MOIRE_POST_BINDING_SMAA_EDGES, MOIRE_POST_BINDING_SMAA_WEIGHTS,
        MOIRE_POST_BINDING_SMAA_AREA,  MOIRE_POST_BINDING_SMAA_SEARCH,
        MOIRE_POST_BINDING_DEPTH,      MOIRE_POST_BINDING_SMAA_LEVELS};
    for (int i = 0; i < kImages; ++i) {
      w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      w[i].dstSet = set;
      w[i].dstBinding = bindings[i];
      w[i].descriptorCount = 1;
      w[i].descriptorType = types[i];
      w[i].pImageInfo = infos[i];
    }
    w[kImages].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[kImages].dstSet = set;
    w[kImages].dstBinding = MOIRE_POST_BINDING_GLYPHS;
    w[kImages].descriptorCount = 1;
    w[kImages].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w[kImages].pBufferInfo = &glyphInfo;
    w[kImages + 1] = w[kImages];
    w[kImages + 1].dstBinding = MOIRE_POST_BINDING_EDGES;
    w[kImages + 1].pBufferInfo = &fxaaEdgesInfo;
    vkUpdateDescriptorSets(dev, kImages + 2, w, 0, nullptr);

    const auto groups = [](uint32_t n) { return (n + MOIRE_POST_GROUP - 1) / MOIRE_POST_GROUP; };
    constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    ctx.submitNow([&](VkCommandBuffer cmd) {
      // Upload: the previous run's accesses finished before its fence; UNDEFINED discards.
      ctx.passBegin(cmd, "post upload");
      barrier(cmd,
              {t.src.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, VK_PIPELINE_STAGE_2_COPY_BIT,
               VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COPY_BIT,
               VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
      VkBufferImageCopy copy{};
      copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      copy.imageExtent = {W, H, 1};
      vkCmdCopyBufferToImage(cmd, t.upload.buffer.get(), t.src.image.get(),
                             VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
      // The copy's writes -> compute reads (and the overlay's writes when it draws on src).
      barrier(cmd,
              {t.src.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, VK_PIPELINE_STAGE_2_COPY_BIT,
               VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kCompute,
               VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
               VK_IMAGE_LAYOUT_GENERAL});
      ctx.passEnd(cmd, "post upload");
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.get(), 0, 1, &set, 0,
                              nullptr);
      vkCmdPushConstants(cmd, layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
      if (doFxaa) {
        ctx.passBegin(cmd, "fxaa");  // prepare (encode + luma), detect and FXAA
        barrier(cmd, {t.enc.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kCompute,
                      VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, kCompute,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL});
        barrier(cmd, {t.dst.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kCompute,
                      VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, kCompute,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL});
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, prepare.get());
        vkCmdDispatch(cmd, groups(W), groups(H), 1);
        // prepare's storage writes -> fxaa's sampled reads and texel fetches.
        barrier(cmd, {t.enc.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kCompute,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL, kCompute,
                      VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_GENERAL});
        // The edge list starts empty: {groupsX 0, groupsY 1, groupsZ 1, count 0}.
        const uint32_t header[4] = {0, 1, 1, 0};
        vkCmdUpdateBuffer(cmd, t.fxaaEdges.buffer.get(), 0, sizeof header, header);
        bufferBarrier(cmd, t.fxaaEdges.buffer.get(), VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                      VK_ACCESS_2_TRANSFER_WRITE_BIT, kCompute,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        // Every pixel's early exit; the edge pixels are listed (fxaa_detect.comp says why).
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, detect.get());
        vkCmdDispatch(cmd, groups(W), groups(H), 1);
        // The list -> the indirect dispatch's parameters and fxaa's reads; detect's output
        // writes -> fxaa's writes of the other pixels (no overlap, ordered anyway).
        bufferBarrier(cmd, t.fxaaEdges.buffer.get(), kCompute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | kCompute,
                      VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
        barrier(cmd, {t.dst.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kCompute,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL, kCompute,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL});
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fxaa.get());
        vkCmdDispatchIndirect(cmd, t.fxaaEdges.buffer.get(), 0);
        ctx.passEnd(cmd, "fxaa");
      }
      if (doSmaa) {
        ctx.passBegin(cmd, "smaa");  // edges, blending weights, neighbourhood blending
        recordSmaa(cmd, W, H, depthEdges, passes != nullptr, copy);
        ctx.passEnd(cmd, "smaa");
      }
      if (s.overlay) {
        // The AA result is complete before the HUD overwrites part of it (write-after-write).
        barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kCompute,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL, kCompute,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL});
        ctx.passBegin(cmd, "overlay");
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, overlay.get());
        vkCmdDispatch(cmd, groups(static_cast<uint32_t>(hud.w)),
                      groups(static_cast<uint32_t>(hud.h)), 1);
        ctx.passEnd(cmd, "overlay");
      }
      ctx.passBegin(cmd, "post readback");
      barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, kCompute,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
      vkCmdCopyImageToBuffer(cmd, out.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                             t.readback.buffer.get(), 1, &copy);
      transferToHostBarrier(cmd, t.readback.buffer.get());
      ctx.passEnd(cmd, "post readback");
    });
    ImageF result(in.width, in.height);
    std::memcpy(result.pixels.data(), t.readback.mapped, result.pixels.size() * sizeof(float));
    if (doSmaa && passes) {
      passes->edges = ImageF(in.width, in.height);
      passes->weights = ImageF(in.width, in.height);
      std::memcpy(passes->edges.pixels.data(), t.edgesReadback.mapped,
                  result.pixels.size() * sizeof(float));
      std::memcpy(passes->weights.pixels.data(), t.weightsReadback.mapped,
                  result.pixels.size() * sizeof(float));
    }
    return result;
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

}  // namespace moire::gpu

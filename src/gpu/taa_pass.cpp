#include "gpu/taa_pass.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "gpu/display_image.hpp"
#include "gpu/resources.hpp"
#include "gpu/shader_module.hpp"
#include "gpu/vk_check.hpp"
#include "taa.h"

namespace moire::gpu {

namespace {

using taa::TaaUniforms;
static_assert(sizeof(TaaUniforms) == 176, "TaaUniforms must match its std140 layout");
static_assert(static_cast<int>(TaaClip::Clamp) == MOIRE_TAA_CLIP_CLAMP);
static_assert(static_cast<int>(TaaSpace::Ycocg) == MOIRE_TAA_SPACE_YCOCG);
static_assert(static_cast<int>(TaaDebug::History) == MOIRE_TAA_DEBUG_HISTORY);
static_assert(static_cast<int>(TaaDebug::Motion) == MOIRE_TAA_DEBUG_MOTION);
static_assert(static_cast<int>(TaaDebug::Rejected) == MOIRE_TAA_DEBUG_REJECTED);

constexpr VkFormat kTaaFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
// The depths: one float a texel, the format a depth attachment copies out as (spec "Copying Data
// Between Buffers and Images": the depth aspect of D32_SFLOAT), so a frame's depth reaches the
// pass through a buffer copy on the device.
constexpr VkFormat kDepthFormat = VK_FORMAT_R32_SFLOAT;

// Every access of the pass to every image, in one barrier: the images stay in GENERAL and the
// pass is a short chain of copies and dispatches.
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
  VkMemoryBarrier2 mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  mb.srcStageMask = srcStage;
  mb.srcAccessMask = srcAccess;
  mb.dstStageMask = dstStage;
  mb.dstAccessMask = dstAccess;
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.memoryBarrierCount = 1;
  di.pMemoryBarriers = &mb;
  vkCmdPipelineBarrier2(cmd, &di);
}

// The images of one size: this frame's colour and depth, the kept history and previous depth,
// the motion, the output (the next history) and the debug view.
struct TaaTargets {
  uint32_t width = 0, height = 0;
  bool fresh = true;  // still in UNDEFINED
  GpuImage color, depth, prevDepth, history, motion, out, view;
  Buffer colorUpload, depthUpload;
  // One per frame slot (TaaPass::kSlots): a frame in flight keeps its uniforms and its pixels
  // while the next one is recorded.
  Buffer readback[TaaPass::kSlots], uniforms[TaaPass::kSlots];
};

}  // namespace

struct TaaPass::Impl {
  VkContext& ctx;
  std::string shaderDir, cacheDir;
  OwnedSetLayout setLayout;
  OwnedPipelineLayout layout;
  OwnedShaderModule motionModule, resolveModule;
  OwnedPipeline motion, resolvePipe;
  OwnedDescriptorPool pool;
  VkDescriptorSet sets[kSlots] = {};  // the same images, each slot's uniforms
  TaaTargets t;

  Impl(VkContext& c, std::string sd, std::string cd)
      : ctx(c), shaderDir(std::move(sd)), cacheDir(std::move(cd)) {}

  OwnedPipeline makePipeline(VkShaderModule module, const char* name) {
    return createComputePipeline(ctx, layout.get(), module, name);
  }

  void init() {
    std::vector<std::pair<uint32_t, VkDescriptorType>> b;
    for (uint32_t i : {MOIRE_TAA_BINDING_COLOR, MOIRE_TAA_BINDING_DEPTH,
                       MOIRE_TAA_BINDING_PREV_DEPTH, MOIRE_TAA_BINDING_HISTORY,
                       MOIRE_TAA_BINDING_MOTION, MOIRE_TAA_BINDING_OUT, MOIRE_TAA_BINDING_VIEW})
      b.emplace_back(i, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE);
    b.emplace_back(MOIRE_TAA_BINDING_UBO, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
    PassLayout pl = createPassLayout(ctx, b, 0, "taa");
    setLayout = std::move(pl.set);
    layout = std::move(pl.layout);
    motionModule =
        loadShaderModule(ctx, shaderDir, cacheDir, "taa_motion.comp", ShaderStage::Compute);
    resolveModule =
        loadShaderModule(ctx, shaderDir, cacheDir, "taa_resolve.comp", ShaderStage::Compute);
    motion = makePipeline(motionModule.get(), "taa motion");
    resolvePipe = makePipeline(resolveModule.get(), "taa resolve");
  }

  void ensureTargets(uint32_t w, uint32_t h) {
    if (t.width == w && t.height == h) return;
    {
      TaaTargets old = std::move(t);  // handles before memory
    }
    t = TaaTargets{};
    t.width = w;
    t.height = h;
    ImageDesc d;
    d.width = w;
    d.height = h;
    d.format = kTaaFormat;
    d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
              VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    GpuImage* images[7] = {&t.color,  &t.depth, &t.prevDepth, &t.history,
                           &t.motion, &t.out,   &t.view};
    const char* names[7] = {"taa colour", "taa depth",  "taa previous depth", "taa history",
                            "taa motion", "taa output", "taa debug view"};
    for (int i = 0; i < 7; ++i) {
      d.format = images[i] == &t.depth || images[i] == &t.prevDepth ? kDepthFormat : kTaaFormat;
      *images[i] = createImage(ctx, d, names[i]);
    }
    const VkDeviceSize bytes = VkDeviceSize{16} * w * h;
    t.colorUpload = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, "taa upload");
    t.depthUpload =
        createBuffer(ctx, bytes / 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, "taa depth upload");
    for (int i = 0; i < kSlots; ++i) {
      t.readback[i] =
          createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "taa readback");
      t.uniforms[i] = createBuffer(ctx, sizeof(TaaUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                   true, "taa uniforms");
    }
    for (int i = 0; i < kSlots; ++i) writeSet(i);
  }

  // Slot 0 makes the pool (both slots' sets); every slot's set names the same images.
  void writeSet(int slot) {
    VkDevice dev = ctx.device();
    if (slot == 0) {
      const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 7 * kSlots},
                                             {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kSlots}};
      VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
      pci.maxSets = kSlots;
      pci.poolSizeCount = 2;
      pci.pPoolSizes = sizes;
      VkDescriptorPool rawPool = VK_NULL_HANDLE;
      MOIRE_VK_CHECK(vkCreateDescriptorPool(dev, &pci, nullptr, &rawPool));
      pool = OwnedDescriptorPool(dev, rawPool);
    }
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = pool.get();
    dai.descriptorSetCount = 1;
    const VkDescriptorSetLayout sl = setLayout.get();
    dai.pSetLayouts = &sl;
    VkDescriptorSet& set = sets[slot];
    MOIRE_VK_CHECK(vkAllocateDescriptorSets(dev, &dai, &set));
    const GpuImage* images[7] = {&t.color,  &t.depth, &t.prevDepth, &t.history,
                                 &t.motion, &t.out,   &t.view};
    VkDescriptorImageInfo infos[7];
    VkWriteDescriptorSet w[8]{};
    for (uint32_t i = 0; i < 7; ++i) {
      infos[i] = {VK_NULL_HANDLE, images[i]->view.get(), VK_IMAGE_LAYOUT_GENERAL};
      w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      w[i].dstSet = set;
      w[i].dstBinding = i;  // MOIRE_TAA_BINDING_COLOR .. VIEW are 0..6 in this order
      w[i].descriptorCount = 1;
      w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
      w[i].pImageInfo = &infos[i];
    }
    const VkDescriptorBufferInfo ubo{t.uniforms[slot].buffer.get(), 0, sizeof(TaaUniforms)};
    w[7].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[7].dstSet = set;
    w[7].dstBinding = MOIRE_TAA_BINDING_UBO;
    w[7].descriptorCount = 1;
    w[7].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    w[7].pBufferInfo = &ubo;
    vkUpdateDescriptorSets(dev, 8, w, 0, nullptr);
  }

  TaaUniforms uniformsFor(const TaaParams& p) const {
    TaaUniforms u{};
    u.reproject = p.reproject;
    u.prevInvProj = p.prevInvProj;
    u.size =
        glm::ivec4(p.width, p.height, p.historyValid ? 1 : 0, static_cast<int>(p.settings.debug));
    u.mode = glm::ivec4(static_cast<int>(p.settings.clip), static_cast<int>(p.settings.space),
                        p.cameraMoved ? 1 : 0, 0);
    u.params =
        glm::vec4(p.settings.alpha, p.settings.gamma, p.settings.depthTolerance, kTaaFarDepth);
    return u;
  }

  void copyImage(VkCommandBuffer cmd, const GpuImage& from, const GpuImage& to) const {
    recordCopyImage(cmd, from.image.get(), from.format, to, t.width, t.height);
  }

  // Between the images' resting layout (GENERAL, what the dispatches need) and a transfer one.
  // `keep` false: the old content is discarded (UNDEFINED), for images about to be overwritten.
  static void toTransfer(VkCommandBuffer cmd, const GpuImage& im, VkImageLayout layout, bool keep) {
    barrier(cmd, {im.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                  VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  keep ? VK_IMAGE_LAYOUT_GENERAL : VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                  VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT, layout});
  }
  static void toGeneral(VkCommandBuffer cmd, const GpuImage& im, VkImageLayout from) {
    barrier(cmd,
            {im.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
             VK_ACCESS_2_TRANSFER_WRITE_BIT, from, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
             VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
             VK_IMAGE_LAYOUT_GENERAL});
  }

  // This frame's colour and depth into the pass's images: from the host's upload buffers, or
  // (frameColor set) from the frame's colour target and depth buffer on the device.
  void recordInput(VkCommandBuffer cmd, VkImage frameColor, VkBuffer frameDepth) {
    constexpr VkImageLayout kDst = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    const char* pass = frameColor ? "taa input" : "taa upload";
    ctx.passBegin(cmd, pass);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {t.width, t.height, 1};
    toTransfer(cmd, t.color, kDst, false);
    toTransfer(cmd, t.depth, kDst, false);
    if (frameColor)
      recordCopyImage(cmd, frameColor, kTaaFormat, t.color, t.width, t.height);  // RGBA32F
    else
      vkCmdCopyBufferToImage(cmd, t.colorUpload.buffer.get(), t.color.image.get(), kDst, 1, &copy);
    vkCmdCopyBufferToImage(cmd, frameColor ? frameDepth : t.depthUpload.buffer.get(),
                           t.depth.image.get(), kDst, 1, &copy);
    toGeneral(cmd, t.color, kDst);
    toGeneral(cmd, t.depth, kDst);
    ctx.passEnd(cmd, pass);
  }

  void recordDispatches(VkCommandBuffer cmd, int slot) {
    ctx.passBegin(cmd, "taa");
    const uint32_t gx = (t.width + MOIRE_TAA_GROUP - 1) / MOIRE_TAA_GROUP;
    const uint32_t gy = (t.height + MOIRE_TAA_GROUP - 1) / MOIRE_TAA_GROUP;
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.get(), 0, 1, &sets[slot], 0,
                            nullptr);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, motion.get());
    vkCmdDispatch(cmd, gx, gy, 1);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, resolvePipe.get());
    vkCmdDispatch(cmd, gx, gy, 1);
    ctx.passEnd(cmd, "taa");
  }

  // The output becomes the history and this depth the previous one, on the device; the output
  // (or the debug view) goes to the slot's readback buffer and/or a presenter's display image.
  // Every image ends in GENERAL again.
  void recordKeepAndReadback(VkCommandBuffer cmd, bool debugView, const Run& run) {
    constexpr VkImageLayout kSrc = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    constexpr VkImageLayout kDst = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    ctx.passBegin(cmd, "taa readback");
    const GpuImage& shown = debugView ? t.view : t.out;
    toTransfer(cmd, t.out, kSrc, true);
    toTransfer(cmd, t.depth, kSrc, true);
    if (debugView) toTransfer(cmd, t.view, kSrc, true);
    toTransfer(cmd, t.history, kDst, false);
    toTransfer(cmd, t.prevDepth, kDst, false);
    copyImage(cmd, t.out, t.history);
    copyImage(cmd, t.depth, t.prevDepth);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {t.width, t.height, 1};
    if (run.readback) {
      const VkBuffer rb = t.readback[run.slot].buffer.get();
      vkCmdCopyImageToBuffer(cmd, shown.image.get(), kSrc, rb, 1, &copy);
      transferToHostBarrier(cmd, rb);
    }
    if (run.display)
      recordToDisplay(ctx, cmd, shown.image.get(), kTaaFormat, t.width, t.height, *run.display);
    for (const GpuImage* im : {&t.history, &t.prevDepth}) toGeneral(cmd, *im, kDst);
    toGeneral(cmd, t.out, kSrc);
    toGeneral(cmd, t.depth, kSrc);
    if (debugView) toGeneral(cmd, t.view, kSrc);
    ctx.passEnd(cmd, "taa readback");
  }

  void record(VkCommandBuffer cmd, bool debugView, const Run& run,
              VkImage frameColor = VK_NULL_HANDLE, VkBuffer frameDepth = VK_NULL_HANDLE) {
    if (t.fresh) {
      for (const GpuImage* im :
           {&t.color, &t.depth, &t.prevDepth, &t.history, &t.motion, &t.out, &t.view})
        barrier(cmd, {im->image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, VK_PIPELINE_STAGE_2_NONE,
                      VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_IMAGE_LAYOUT_GENERAL});
      t.fresh = false;
    }
    // The previous run (an earlier submission: waited for, or still in flight on the same queue,
    // whose commands this barrier's first scope includes in submission order) and, on the device
    // path, the frame's depth copy into its buffer, before this one's accesses.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                  VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
    recordInput(cmd, frameColor, frameDepth);
    recordDispatches(cmd, run.slot);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    recordKeepAndReadback(cmd, debugView, run);
  }

  ImageF resolve(const ImageF& color, const ImageF& depth, const TaaParams& p) {
    if (!layout) init();
    const auto w = static_cast<uint32_t>(p.width), h = static_cast<uint32_t>(p.height);
    ensureTargets(w, h);
    const TaaUniforms u = uniformsFor(p);
    std::memcpy(t.uniforms[0].mapped, &u, sizeof u);
    std::memcpy(t.colorUpload.mapped, color.pixels.data(), color.pixels.size() * sizeof(float));
    auto* z = static_cast<float*>(t.depthUpload.mapped);
    for (size_t i = 0; i < size_t{w} * h; ++i) z[i] = depth.pixels[4 * i];  // red: the depth
    ctx.submitNow(
        [&](VkCommandBuffer cmd) { record(cmd, p.settings.debug != TaaDebug::None, Run{}); });
    return result(0);
  }

  void recordDevice(VkCommandBuffer cmd, VkImage color, VkBuffer depth, const TaaParams& p,
                    const Run& run) {
    if (run.slot < 0 || run.slot >= kSlots)
      throw std::invalid_argument("TaaPass::record: slot " + std::to_string(run.slot));
    if (!layout) init();
    ensureTargets(static_cast<uint32_t>(p.width), static_cast<uint32_t>(p.height));
    const TaaUniforms u = uniformsFor(p);
    std::memcpy(t.uniforms[run.slot].mapped, &u, sizeof u);
    record(cmd, p.settings.debug != TaaDebug::None, run, color, depth);
  }

  ImageF result(int slot) const {
    ImageF out(static_cast<int>(t.width), static_cast<int>(t.height));
    std::memcpy(out.pixels.data(), t.readback[slot].mapped, out.pixels.size() * sizeof(float));
    return out;
  }
};

TaaPass::TaaPass(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir)
    : impl_(std::make_unique<Impl>(ctx, shaderDir, cacheDir)) {}
TaaPass::~TaaPass() = default;

ImageF TaaPass::resolve(const ImageF& color, const ImageF& depth, const TaaParams& p) {
  return impl_->resolve(color, depth, p);
}

void TaaPass::record(VkCommandBuffer cmd, VkImage color, VkBuffer depth, const TaaParams& p,
                     const Run& run) {
  impl_->recordDevice(cmd, color, depth, p, run);
}

ImageF TaaPass::result(int slot) const {
  if (slot < 0 || slot >= kSlots)
    throw std::invalid_argument("TaaPass::result: slot " + std::to_string(slot));
  return impl_->result(slot);
}

}  // namespace moire::gpu

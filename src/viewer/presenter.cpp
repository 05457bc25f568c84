#include "viewer/presenter.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <iostream>

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_vulkan.h>

#include "core/error.hpp"
#include "gpu/fullscreen_pipeline.hpp"
#include "gpu/shader_compiler.hpp"
#include "gpu/shader_module.hpp"

namespace moire::viewer {

namespace fs = std::filesystem;
using namespace moire::gpu;

namespace {
constexpr VkFormat kTextureFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
}  // namespace

const char* presentModeName(VkPresentModeKHR m) {
  switch (m) {
    case VK_PRESENT_MODE_IMMEDIATE_KHR:
      return "immediate";
    case VK_PRESENT_MODE_MAILBOX_KHR:
      return "mailbox";
    case VK_PRESENT_MODE_FIFO_KHR:
      return "fifo";
    case VK_PRESENT_MODE_FIFO_RELAXED_KHR:
      return "fifo_relaxed";
    default:
      return "other";
  }
}

Presenter::Presenter(VkContext& ctx, GLFWwindow* window, const std::string& presentModeOption,
                     bool vsync)
    : ctx_(&ctx), window_(window) {
  VkDevice dev = ctx_->device();
  MOIRE_VK_CHECK(glfwCreateWindowSurface(ctx_->instance(), window_, nullptr, &surface_));
  VkBool32 ok = VK_FALSE;
  MOIRE_VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx_->physicalDevice(), ctx_->queueFamily(),
                                                      surface_, &ok));
  if (!ok)
    throw DeviceError(ctx_->caps().name + ": its graphics queue cannot present to this window");

  uint32_t nf = 0;
  MOIRE_VK_CHECK(
      vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_->physicalDevice(), surface_, &nf, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(nf);
  MOIRE_VK_CHECK(
      vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_->physicalDevice(), surface_, &nf, formats.data()));
  // UNORM: the composite shader encodes sRGB itself (the PNG writer's curve) and ImGui's colours,
  // authored as sRGB values, are stored unchanged.
  swapFormat_ = formats.empty() ? VK_FORMAT_B8G8R8A8_UNORM : formats.front().format;
  for (const auto& f : formats)
    if ((f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) &&
        f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
      swapFormat_ = f.format;
      break;
    }
  swapIsSrgb_ = swapFormat_ == VK_FORMAT_B8G8R8A8_SRGB || swapFormat_ == VK_FORMAT_R8G8B8A8_SRGB;

  uint32_t np = 0;
  MOIRE_VK_CHECK(
      vkGetPhysicalDeviceSurfacePresentModesKHR(ctx_->physicalDevice(), surface_, &np, nullptr));
  presentModes_.resize(np);
  MOIRE_VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx_->physicalDevice(), surface_, &np,
                                                           presentModes_.data()));
  presentMode_ =
      VK_PRESENT_MODE_FIFO_KHR;  // always supported (spec "Surface Queries": FIFO is required)
  if (!presentModeOption.empty()) {
    bool found = false;
    for (VkPresentModeKHR m : presentModes_)
      if (presentModeOption == presentModeName(m)) {
        presentMode_ = m;
        found = true;
      }
    if (!found)
      throw InputError("", "--present-mode", presentModeOption + " is not offered by this surface");
  } else if (!vsync) {
    for (VkPresentModeKHR m : presentModes_)
      if (noVsyncMode() == presentModeName(m)) presentMode_ = m;
  }

  createRenderPass();

  {
    VkCommandPoolCreateInfo ci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    ci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    ci.queueFamilyIndex = ctx_->queueFamily();
    VkCommandPool raw = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateCommandPool(dev, &ci, nullptr, &raw));
    framePool_ = OwnedCommandPool(dev, raw);
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = raw;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    MOIRE_VK_CHECK(vkAllocateCommandBuffers(dev, &ai, &cmd_));
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    VkFence f = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateFence(dev, &fi, nullptr, &f));
    frameFence_ = OwnedFence(dev, f);
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    MOIRE_VK_CHECK(vkCreateSemaphore(dev, &si, nullptr, &acquired_));
    ctx_->name(VK_OBJECT_TYPE_SEMAPHORE, acquired_, "viewer: image acquired");
  }
  {
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = 2;
    VkQueryPool raw = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateQueryPool(dev, &qi, nullptr, &raw));
    queries_ = Owned<VkQueryPool, vkDestroyQueryPool>(dev, raw);
    timestampNs_ = ctx_->limits().timestampPeriod;
  }
  SamplerDesc sd;  // nearest everywhere: the composite pass reads texels with texelFetch
  sd.magFilter = Filter::Nearest;
  sd.minFilter = Filter::Nearest;
  nearest_ = createSampler(*ctx_, sd, "viewer: nearest");

  {
    // Bindings 0, 1: images A and B.
    gpu::PassLayout pl = gpu::createPassLayout(*ctx_,
                                               {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                                                {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}},
                                               sizeof(CompositePush), "viewer: composite",
                                               VK_SHADER_STAGE_FRAGMENT_BIT);
    compositeSetLayout_ = std::move(pl.set);
    compositeLayout_ = std::move(pl.layout);
    const VkDescriptorSetLayout raw = compositeSetLayout_.get();

    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2};
    VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pi.maxSets = 1;
    pi.poolSizeCount = 1;
    pi.pPoolSizes = &size;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateDescriptorPool(dev, &pi, nullptr, &pool));
    descriptorPool_ = OwnedDescriptorPool(dev, pool);
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &raw;
    MOIRE_VK_CHECK(vkAllocateDescriptorSets(dev, &ai, &compositeSet_));
  }

  // 1x1 placeholders so the descriptors are valid before the first render.
  ImageF black(1, 1, glm::vec4(0.0f));
  for (Texture* t : {&tex_[0], &tex_[1]}) {
    ensureTexture(*t, 1, 1, t == &tex_[0] ? "viewer: image A" : "viewer: image B");
    std::memcpy(t->staging.mapped, black.pixels.data(), 16);
    t->pending = true;
  }
  writeDescriptors();
  if (!createSwapchain()) recreate_ = true;
}

void Presenter::createRenderPass() {
  VkAttachmentDescription a{};
  a.format = swapFormat_;
  a.samples = VK_SAMPLE_COUNT_1_BIT;
  a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  a.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  a.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sp{};
  sp.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sp.colorAttachmentCount = 1;
  sp.pColorAttachments = &ref;
  // The acquire semaphore is waited at COLOR_ATTACHMENT_OUTPUT; the layout transition out of
  // UNDEFINED must come after that wait (spec "WSI Swapchain", vkAcquireNextImageKHR: the image
  // may still be read by the presentation engine until the semaphore signals).
  VkSubpassDependency dep{};
  dep.srcSubpass = VK_SUBPASS_EXTERNAL;
  dep.dstSubpass = 0;
  dep.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dep.srcAccessMask = 0;
  dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  VkRenderPassCreateInfo ci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  ci.attachmentCount = 1;
  ci.pAttachments = &a;
  ci.subpassCount = 1;
  ci.pSubpasses = &sp;
  ci.dependencyCount = 1;
  ci.pDependencies = &dep;
  MOIRE_VK_CHECK(vkCreateRenderPass(ctx_->device(), &ci, nullptr, &renderPass_));
  ctx_->name(VK_OBJECT_TYPE_RENDER_PASS, renderPass_, "viewer: composite + ImGui");
}

// Builds the composite pipeline from viewer_composite.{vert,frag} in the shader folder. Throws
// ShaderError without touching the running pipeline when a file does not compile.
void Presenter::buildComposite(const std::string& shaderDir, const std::string& cacheDir) {
  VkDevice dev = ctx_->device();
  auto module = [&](const char* file, ShaderStage stage) {
    return loadShaderModule(*ctx_, shaderDir, cacheDir, file, stage);
  };
  OwnedShaderModule vs = module("viewer_composite.vert", ShaderStage::Vertex);
  OwnedShaderModule fs = module("viewer_composite.frag", ShaderStage::Fragment);
  // Two variants of one shader (specialization constant 0, kGeneral): every view, and image A
  // alone without the lens, the common case, with the rest compiled out.
  const VkSpecializationMapEntry entry{0, 0, sizeof(VkBool32)};
  auto make = [&](VkBool32 general, const char* name) {
    const VkSpecializationInfo si{1, &entry, sizeof general, &general};
    FullscreenPipelineDesc d;
    d.vert = vs.get();
    d.frag = fs.get();
    d.fragSpecialization = &si;
    d.layout = compositeLayout_.get();
    d.renderPass = renderPass_;  // the swapchain's render pass, shared with ImGui
    d.name = name;
    return createFullscreenPipeline(*ctx_, d);
  };
  OwnedPipeline general = make(VK_TRUE, "viewer: composite");
  OwnedPipeline plain = make(VK_FALSE, "viewer: composite, image A alone");
  MOIRE_VK_CHECK(vkDeviceWaitIdle(dev));
  compositePipeline_ = std::move(general);
  compositePlain_ = std::move(plain);
}

bool Presenter::createSwapchain() {
  VkDevice dev = ctx_->device();
  VkSurfaceCapabilitiesKHR caps{};
  MOIRE_VK_CHECK(
      vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_->physicalDevice(), surface_, &caps));
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  VkExtent2D e = caps.currentExtent;
  // 0xFFFFFFFF: the surface takes the swapchain's size (spec "Surface Queries",
  // VkSurfaceCapabilitiesKHR::currentExtent).
  if (e.width == 0xFFFFFFFFu) {
    e.width = std::clamp(static_cast<uint32_t>(std::max(fw, 0)), caps.minImageExtent.width,
                         caps.maxImageExtent.width);
    e.height = std::clamp(static_cast<uint32_t>(std::max(fh, 0)), caps.minImageExtent.height,
                          caps.maxImageExtent.height);
  }
  // A minimised window has a zero extent, and a zero-sized swapchain is invalid
  // (VUID-VkSwapchainCreateInfoKHR-imageExtent-01689): wait until it has an area again.
  if (e.width == 0 || e.height == 0 || fw == 0 || fh == 0) return false;

  uint32_t count = std::max(caps.minImageCount + 1, 2u);
  if (caps.maxImageCount > 0) count = std::min(count, caps.maxImageCount);
  VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  ci.surface = surface_;
  ci.minImageCount = count;
  ci.imageFormat = swapFormat_;
  ci.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  ci.imageExtent = e;
  ci.imageArrayLayers = 1;
  // TRANSFER_SRC for --screenshot-window where the surface allows it (COLOR_ATTACHMENT is always
  // among supportedUsageFlags).
  canCapture_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
  ci.imageUsage =
      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
      (canCapture_ ? VkImageUsageFlags{VK_IMAGE_USAGE_TRANSFER_SRC_BIT} : VkImageUsageFlags{0});
  ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  ci.preTransform = caps.currentTransform;
  ci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                          ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                          : static_cast<VkCompositeAlphaFlagBitsKHR>(
                                caps.supportedCompositeAlpha & (~caps.supportedCompositeAlpha + 1));
  ci.presentMode = presentMode_;
  ci.clipped = VK_TRUE;
  VkSwapchainKHR old = swapchain_;
  ci.oldSwapchain = old;
  VkSwapchainKHR sc = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateSwapchainKHR(dev, &ci, nullptr, &sc));
  destroySwapchain();  // the old one (retired by oldSwapchain) and its views and framebuffers
  swapchain_ = sc;
  extent_ = e;
  minImageCount_ = count;
  uint32_t n = 0;
  MOIRE_VK_CHECK(vkGetSwapchainImagesKHR(dev, sc, &n, nullptr));
  swapImages_.resize(n);
  MOIRE_VK_CHECK(vkGetSwapchainImagesKHR(dev, sc, &n, swapImages_.data()));
  for (uint32_t i = 0; i < n; ++i) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = swapImages_[i];
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = swapFormat_;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView v = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateImageView(dev, &vi, nullptr, &v));
    swapViews_.push_back(v);
    VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fi.renderPass = renderPass_;
    fi.attachmentCount = 1;
    fi.pAttachments = &v;
    fi.width = e.width;
    fi.height = e.height;
    fi.layers = 1;
    VkFramebuffer fb = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateFramebuffer(dev, &fi, nullptr, &fb));
    framebuffers_.push_back(fb);
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore s = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateSemaphore(dev, &si, nullptr, &s));
    renderDone_.push_back(s);
  }
  windowReadback_ = createBuffer(*ctx_, VkDeviceSize{4} * e.width * e.height,
                                 VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "viewer: window readback");
  if (imguiReady_) ImGui_ImplVulkan_SetMinImageCount(std::max(count, 2u));
  ++recreations_;
  recreate_ = false;
  return true;
}

// Destroys the views, framebuffers and semaphores of the current swapchain images, and the
// swapchain itself unless a new one already replaced it (createSwapchain keeps the new handle).
void Presenter::destroySwapchain() {
  VkDevice dev = ctx_->device();
  MOIRE_VK_CHECK(vkDeviceWaitIdle(dev));
  for (VkFramebuffer f : framebuffers_) vkDestroyFramebuffer(dev, f, nullptr);
  for (VkImageView v : swapViews_) vkDestroyImageView(dev, v, nullptr);
  for (VkSemaphore s : renderDone_) vkDestroySemaphore(dev, s, nullptr);
  framebuffers_.clear();
  swapViews_.clear();
  renderDone_.clear();
  swapImages_.clear();
  if (swapchain_) vkDestroySwapchainKHR(dev, swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
}

void Presenter::ensureTexture(Texture& t, uint32_t w, uint32_t h, const char* name) {
  if (t.image.image && t.image.width == w && t.image.height == h) return;
  MOIRE_VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
  ImageDesc d;
  d.width = w;
  d.height = h;
  d.format = kTextureFormat;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  t.image = createImage(*ctx_, d, name);
  t.staging = createBuffer(*ctx_, VkDeviceSize{16} * w * h, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true,
                           std::string(name) + " staging");
  t.valid = false;
  if (compositeSet_ && tex_[0].image.image && tex_[1].image.image) writeDescriptors();
}

void Presenter::writeDescriptors() {
  const auto view = [](const Texture& t) { return t.external ? t.external : t.image.view.get(); };
  VkDescriptorImageInfo info[2] = {
      {nearest_.get(), view(tex_[0]), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
      {nearest_.get(), view(tex_[1]), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
  VkWriteDescriptorSet w[2]{};
  for (uint32_t i = 0; i < 2; ++i) {
    w[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w[i].dstSet = compositeSet_;
    w[i].dstBinding = i;
    w[i].descriptorCount = 1;
    w[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    w[i].pImageInfo = &info[i];
  }
  vkUpdateDescriptorSets(ctx_->device(), 2, w, 0, nullptr);
}

bool Presenter::draw(const CompositePush& push, ImDrawData* ui, bool captureWindow,
                     ImageF* shotOut) {
  VkDevice dev = ctx_->device();
  VkFence fence = frameFence_.get();
  MOIRE_VK_CHECK(vkWaitForFences(dev, 1, &fence, VK_TRUE, UINT64_MAX));
  if (recreate_ && !createSwapchain()) return false;

  uint32_t index = 0;
  VkResult r =
      vkAcquireNextImageKHR(dev, swapchain_, UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) {
    recreate_ = true;  // nothing was acquired, the semaphore stays unsignalled
    return false;
  }
  if (r == VK_SUBOPTIMAL_KHR)
    recreate_ = true;  // still presentable: draw, then rebuild
  else
    MOIRE_VK_CHECK(r);

  MOIRE_VK_CHECK(vkResetFences(dev, 1, &fence));
  MOIRE_VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  MOIRE_VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
  vkCmdResetQueryPool(cmd_, queries_.get(), 0, 2);
  vkCmdWriteTimestamp2(cmd_, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, queries_.get(), 0);

  // Uploads: staging -> the sampled float images.
  for (Texture* t : {&tex_[0], &tex_[1]}) {
    if (!t->pending) continue;
    barrier(cmd_, {t->image.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                   VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_NONE,
                   VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COPY_BIT,
                   VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
    VkBufferImageCopy c{};
    c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    c.imageExtent = {t->image.width, t->image.height, 1};
    vkCmdCopyBufferToImage(cmd_, t->staging.buffer.get(), t->image.image.get(),
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &c);
    barrier(cmd_, {t->image.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                   VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                   VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
    t->pending = false;
    t->valid = true;
  }

  CompositePush pc = push;
  pc.mode[1] = swapIsSrgb_ ? 1 : 0;  // an sRGB swapchain encodes: the shader writes linear values
  VkClearValue clear{};
  clear.color = {{0.0f, 0.0f, 0.0f, 1.0f}};
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = renderPass_;
  rp.framebuffer = framebuffers_[index];
  rp.renderArea = {{0, 0}, extent_};
  rp.clearValueCount = 1;
  rp.pClearValues = &clear;
  vkCmdBeginRenderPass(cmd_, &rp, VK_SUBPASS_CONTENTS_INLINE);
  VkViewport vp{0.0f, 0.0f, static_cast<float>(extent_.width), static_cast<float>(extent_.height),
                0.0f, 1.0f};
  VkRect2D sc{{0, 0}, extent_};
  vkCmdSetViewport(cmd_, 0, 1, &vp);
  vkCmdSetScissor(cmd_, 0, 1, &sc);
  const bool plain = pc.mode[0] == 0 && !(pc.lens[3] > 0.0f);
  vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS,
                    plain ? compositePlain_.get() : compositePipeline_.get());
  vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, compositeLayout_.get(), 0, 1,
                          &compositeSet_, 0, nullptr);
  vkCmdPushConstants(cmd_, compositeLayout_.get(), VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof pc, &pc);
  vkCmdDraw(cmd_, 3, 1, 0, 0);
  if (ui) ImGui_ImplVulkan_RenderDrawData(ui, cmd_);
  vkCmdEndRenderPass(cmd_);
  vkCmdWriteTimestamp2(cmd_, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, queries_.get(), 1);

  if (captureWindow && !canCapture_)
    std::cerr << "moire: error: this surface's images cannot be copied (no TRANSFER_SRC usage); "
                 "no window screenshot"
              << std::endl;
  const bool capture = captureWindow && canCapture_;
  if (capture) {
    // The presented image, exactly: PRESENT_SRC -> TRANSFER_SRC -> copy -> PRESENT_SRC.
    barrier(cmd_, {swapImages_[index], VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                   VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                   VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                   VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                   VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
    VkBufferImageCopy c{};
    c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    c.imageExtent = {extent_.width, extent_.height, 1};
    vkCmdCopyImageToBuffer(cmd_, swapImages_[index], VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           windowReadback_.buffer.get(), 1, &c);
    barrier(cmd_,
            {swapImages_[index], VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, VK_PIPELINE_STAGE_2_COPY_BIT,
             VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
             VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR});
    transferToHostBarrier(cmd_, windowReadback_.buffer.get());
  }
  MOIRE_VK_CHECK(vkEndCommandBuffer(cmd_));

  const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.waitSemaphoreCount = 1;
  si.pWaitSemaphores = &acquired_;
  si.pWaitDstStageMask = &waitStage;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd_;
  si.signalSemaphoreCount = 1;
  si.pSignalSemaphores = &renderDone_[index];
  MOIRE_VK_CHECK(vkQueueSubmit(ctx_->queue(), 1, &si, fence));

  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &renderDone_[index];
  pi.swapchainCount = 1;
  pi.pSwapchains = &swapchain_;
  pi.pImageIndices = &index;
  r = vkQueuePresentKHR(ctx_->queue(), &pi);
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR)
    recreate_ = true;
  else
    MOIRE_VK_CHECK(r);
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  if (static_cast<uint32_t>(fw) != extent_.width || static_cast<uint32_t>(fh) != extent_.height)
    recreate_ = true;

  MOIRE_VK_CHECK(vkWaitForFences(dev, 1, &fence, VK_TRUE, UINT64_MAX));
  uint64_t ts[2]{};
  if (vkGetQueryPoolResults(dev, queries_.get(), 0, 2, sizeof ts, ts, sizeof(uint64_t),
                            VK_QUERY_RESULT_64_BIT) == VK_SUCCESS)
    compositeMs_ = static_cast<double>(ts[1] - ts[0]) * timestampNs_ * 1e-6;
  if (capture) {
    ImageF shot(static_cast<int>(extent_.width), static_cast<int>(extent_.height));
    const auto* px = static_cast<const uint8_t*>(windowReadback_.mapped);
    const bool bgra =
        swapFormat_ == VK_FORMAT_B8G8R8A8_UNORM || swapFormat_ == VK_FORMAT_B8G8R8A8_SRGB;
    for (size_t i = 0; i < static_cast<size_t>(extent_.width) * extent_.height; ++i) {
      const uint8_t* p = px + 4 * i;
      const float rgb[3] = {p[bgra ? 2 : 0] / 255.0f, p[1] / 255.0f, p[bgra ? 0 : 2] / 255.0f};
      // Stored bytes are sRGB-encoded; writeImage encodes linear values, so decode first (the
      // round trip returns each byte unchanged: the 256 codes are far apart in float).
      for (int c = 0; c < 3; ++c)
        shot.pixels[4 * i + static_cast<size_t>(c)] = srgbToLinear(rgb[c]);
      shot.pixels[4 * i + 3] = 1.0f;
    }
    if (shotOut) *shotOut = std::move(shot);
  }
  return true;
}

Presenter::~Presenter() {
  VkDevice dev = ctx_->device();
  vkDeviceWaitIdle(dev);  // result ignored: nothing useful to do with an error here
  destroySwapchain();
  if (renderPass_) vkDestroyRenderPass(dev, renderPass_, nullptr);
  if (acquired_) vkDestroySemaphore(dev, acquired_, nullptr);
  compositePipeline_.reset();
  compositePlain_.reset();
  tex_[0] = Texture{};
  tex_[1] = Texture{};
  windowReadback_ = Buffer{};
  if (surface_) vkDestroySurfaceKHR(ctx_->instance(), surface_, nullptr);
}

void Presenter::showDevice(int slot, VkImageView view, uint32_t w, uint32_t h) {
  Texture& t = tex_[slot];
  if (t.external == view && t.externalWidth == w && t.externalHeight == h) return;
  // The descriptor set is rewritten: the previous draw, which may read it, completes first.
  VkFence fence = frameFence_.get();
  MOIRE_VK_CHECK(vkWaitForFences(ctx_->device(), 1, &fence, VK_TRUE, UINT64_MAX));
  t.external = view;
  t.externalWidth = w;
  t.externalHeight = h;
  t.pending = false;
  t.valid = true;
  writeDescriptors();
}

void Presenter::upload(int slot, const ImageF& image) {
  Texture& t = tex_[slot];
  if (t.external) {
    VkFence fence = frameFence_.get();
    MOIRE_VK_CHECK(vkWaitForFences(ctx_->device(), 1, &fence, VK_TRUE, UINT64_MAX));
    t.external = VK_NULL_HANDLE;
    writeDescriptors();
  }
  ensureTexture(t, static_cast<uint32_t>(image.width), static_cast<uint32_t>(image.height),
                slot == 0 ? "viewer: image A" : "viewer: image B");
  std::memcpy(t.staging.mapped, image.pixels.data(), image.pixels.size() * sizeof(float));
  t.pending = true;
}

bool Presenter::pending() const {
  return tex_[0].pending || tex_[1].pending;
}
bool Presenter::holds(int slot) const {
  return tex_[slot].valid;
}
uint32_t Presenter::imageWidth(int slot) const {
  return tex_[slot].external ? tex_[slot].externalWidth : tex_[slot].image.width;
}
uint32_t Presenter::imageHeight(int slot) const {
  return tex_[slot].external ? tex_[slot].externalHeight : tex_[slot].image.height;
}

std::string Presenter::noVsyncMode() const {
  auto has = [&](VkPresentModeKHR m) {
    return std::find(presentModes_.begin(), presentModes_.end(), m) != presentModes_.end();
  };
  return has(VK_PRESENT_MODE_MAILBOX_KHR)     ? "mailbox"
         : has(VK_PRESENT_MODE_IMMEDIATE_KHR) ? "immediate"
                                              : "fifo";
}

bool Presenter::setPresentMode(const std::string& name) {
  for (VkPresentModeKHR m : presentModes_)
    if (name == presentModeName(m)) {
      if (m != presentMode_) recreate_ = true;
      presentMode_ = m;
      return true;
    }
  return false;
}

}  // namespace moire::viewer

#pragma once
// The viewer's window side of Vulkan, on the renderer's own device: the surface and swapchain
// (rebuilt on out-of-date / suboptimal / a new framebuffer size, none while minimised), the render
// pass that draws the composite shader and ImGui into the swapchain image, the two sampled float
// images the composite shader reads (A and B), one frame in flight, the window capture.
#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/image.hpp"
#include "gpu/resources.hpp"
#include "gpu/vk_context.hpp"

struct GLFWwindow;
struct ImDrawData;

namespace moire::viewer {

// Push constants of shaders/viewer_composite.frag, std430-compatible (5 x 16 bytes).
struct CompositePush {
  float rect[4];        // the image's rectangle in framebuffer pixels: x, y, width, height
  float lens[4];        // cursor x, y, radius, zoom (0: off)
  float background[4];  // linear RGB outside the image
  int32_t mode[4];      // x: 0 A, 1 wipe, 2 heat map, 3 B; y: set by the presenter (sRGB target)
  float params[4];      // x: wipe position, y: heat-map scale
};
static_assert(sizeof(CompositePush) == 80);

const char* presentModeName(VkPresentModeKHR m);

class Presenter {
 public:
  // `presentMode`: a name from presentModeName, or "" (FIFO with vsync, else noVsyncMode()).
  // Throws InputError for a mode the surface does not offer, DeviceError when the device's queue
  // cannot present to the window.
  Presenter(gpu::VkContext& ctx, GLFWwindow* window, const std::string& presentMode, bool vsync);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  // (Re)builds the composite pipeline from viewer_composite.{vert,frag} in `shaderDir`. Throws
  // ShaderError and keeps the running pipeline when a file does not compile.
  void buildComposite(const std::string& shaderDir, const std::string& cacheDir);
  // Copies `image` into the staging buffer of slot 0 (A) or 1 (B); drawn from the next draw().
  void upload(int slot, const ImageF& image);
  // Samples `view` (w x h, RGBA32F, SHADER_READ_ONLY_OPTIMAL once the submissions before the
  // next draw() have run: the renderer's display image, GpuRenderer::Internals::display) as
  // slot 0 (A) or 1 (B) from the next draw() on, instead of an uploaded image: no host copy.
  // The view must stay valid until another showDevice or upload of the slot.
  void showDevice(int slot, VkImageView view, uint32_t w, uint32_t h);
  bool pending() const;        // an upload waits for the next draw()
  bool holds(int slot) const;  // the slot has been uploaded to at least once
  uint32_t imageWidth(int slot) const;
  uint32_t imageHeight(int slot) const;

  // One frame: uploads, the composite pass with `push`, `ui` (ImGui's draw data, may be null),
  // present. Returns false when nothing was presented (the swapchain was rebuilt or the window
  // has no area). With `capture`, `*shot` receives the presented image (linear RGBA, alpha 1).
  bool draw(const CompositePush& push, ImDrawData* ui, bool capture, ImageF* shot);

  // Present modes: the surface's list, the one in use, switching (rebuilds at the next draw).
  const std::vector<VkPresentModeKHR>& presentModes() const { return presentModes_; }
  VkPresentModeKHR presentMode() const { return presentMode_; }
  bool setPresentMode(const std::string& name);  // false when the surface does not offer it
  // Without vsync: MAILBOX (no tearing, newest frame wins), else IMMEDIATE, else FIFO.
  std::string noVsyncMode() const;

  VkExtent2D extent() const { return extent_; }
  int builds() const { return recreations_; }  // swapchains created so far
  bool rebuildPending() const { return recreate_; }
  double compositeMs() const { return compositeMs_; }  // GPU time of the last draw's pass
  VkRenderPass renderPass() const { return renderPass_; }
  uint32_t minImageCount() const { return minImageCount_; }
  uint32_t imageCount() const { return static_cast<uint32_t>(swapImages_.size()); }
  // Once ImGui's Vulkan backend is initialised, rebuilds tell it the new minimum image count.
  void setImguiReady(bool ready) { imguiReady_ = ready; }

 private:
  struct Texture {
    gpu::GpuImage image;
    gpu::Buffer staging;
    bool pending = false;  // staging holds new texels to copy
    bool valid = false;    // uploaded at least once (then SHADER_READ_ONLY_OPTIMAL)
    // showDevice: another owner's image sampled instead (null: `image`).
    VkImageView external = VK_NULL_HANDLE;
    uint32_t externalWidth = 0, externalHeight = 0;
  };
  void createRenderPass();
  bool createSwapchain();  // false while the window has no area (minimised)
  void destroySwapchain();
  void ensureTexture(Texture& t, uint32_t w, uint32_t h, const char* name);
  void writeDescriptors();

  gpu::VkContext* ctx_;
  GLFWwindow* window_;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkFormat swapFormat_ = VK_FORMAT_UNDEFINED;
  bool swapIsSrgb_ = false;
  VkExtent2D extent_{0, 0};
  VkPresentModeKHR presentMode_ = VK_PRESENT_MODE_FIFO_KHR;
  std::vector<VkPresentModeKHR> presentModes_;
  uint32_t minImageCount_ = 2;
  std::vector<VkImage> swapImages_;
  std::vector<VkImageView> swapViews_;
  std::vector<VkFramebuffer> framebuffers_;
  std::vector<VkSemaphore> renderDone_;  // one per swapchain image (reused only after its present)
  bool recreate_ = false;
  bool canCapture_ = false;  // the swapchain images can be copied from (TRANSFER_SRC)
  int recreations_ = 0;
  bool imguiReady_ = false;

  VkRenderPass renderPass_ = VK_NULL_HANDLE;
  gpu::OwnedSetLayout compositeSetLayout_;
  gpu::OwnedPipelineLayout compositeLayout_;
  gpu::OwnedPipeline compositePipeline_;     // every view
  gpu::OwnedPipeline compositePlain_;        // image A alone, lens off
  gpu::OwnedDescriptorPool descriptorPool_;  // the composite set
  VkDescriptorSet compositeSet_ = VK_NULL_HANDLE;
  gpu::OwnedSampler nearest_;
  gpu::OwnedCommandPool framePool_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  gpu::OwnedFence frameFence_;
  VkSemaphore acquired_ = VK_NULL_HANDLE;
  gpu::Owned<VkQueryPool, vkDestroyQueryPool> queries_;
  double timestampNs_ = 0.0;
  double compositeMs_ = 0.0;
  gpu::Buffer windowReadback_;
  Texture tex_[2];
};

}  // namespace moire::viewer

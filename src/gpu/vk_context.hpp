#pragma once
// The Vulkan instance, the debug messenger, the chosen physical device and the logical device,
// plus the move-only owner every other Vulkan object of src/gpu lives in.
//
// Lifetime style (one for the whole module): each device-level handle is held by an `Owned<>`
// that destroys it when it goes out of scope; the three root objects (instance, messenger,
// device) are held by VkContext, whose destructor destroys them in reverse order of creation.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/caps.hpp"
#include "gpu/vk_check.hpp"

namespace moire::gpu {

// Move-only owner of one device-level handle, destroyed with `Destroy(device, handle, nullptr)`.
template <class T, auto Destroy>
class Owned {
 public:
  Owned() = default;
  Owned(VkDevice device, T handle) : device_(device), handle_(handle) {}
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  Owned(Owned&& o) noexcept : device_(o.device_), handle_(std::exchange(o.handle_, T{})) {}
  Owned& operator=(Owned&& o) noexcept {
    if (this != &o) {
      reset();
      device_ = o.device_;
      handle_ = std::exchange(o.handle_, T{});
    }
    return *this;
  }
  ~Owned() { reset(); }
  void reset() {
    if (handle_ != T{}) Destroy(device_, handle_, nullptr);
    handle_ = T{};
  }
  T get() const { return handle_; }
  explicit operator bool() const { return handle_ != T{}; }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  T handle_{};
};

using OwnedBuffer = Owned<VkBuffer, vkDestroyBuffer>;
using OwnedMemory = Owned<VkDeviceMemory, vkFreeMemory>;
using OwnedImage = Owned<VkImage, vkDestroyImage>;
using OwnedImageView = Owned<VkImageView, vkDestroyImageView>;
using OwnedSampler = Owned<VkSampler, vkDestroySampler>;
using OwnedShaderModule = Owned<VkShaderModule, vkDestroyShaderModule>;
using OwnedPipeline = Owned<VkPipeline, vkDestroyPipeline>;
using OwnedPipelineLayout = Owned<VkPipelineLayout, vkDestroyPipelineLayout>;
using OwnedSetLayout = Owned<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout>;
using OwnedDescriptorPool = Owned<VkDescriptorPool, vkDestroyDescriptorPool>;
using OwnedCommandPool = Owned<VkCommandPool, vkDestroyCommandPool>;
using OwnedFence = Owned<VkFence, vkDestroyFence>;

struct ContextOptions {
  std::optional<int> deviceIndex;  // else MOIRE_DEVICE, else lavapipe, else 0
  bool validation = false;         // or MOIRE_VALIDATION=1
  // Extra extensions the caller needs (the viewer: VK_KHR_surface + the window system's surface
  // extension, VK_KHR_swapchain). Missing ones fail device creation with a DeviceError.
  std::vector<std::string> instanceExtensions;
  std::vector<std::string> deviceExtensions;
};

// The message of the DeviceError thrown when there is no Vulkan implementation to talk to.
extern const char* const kNoDeviceMessage;

class VkContext {
 public:
  explicit VkContext(const ContextOptions& options);
  ~VkContext();
  VkContext(const VkContext&) = delete;
  VkContext& operator=(const VkContext&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physicalDevice() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queueFamily() const { return queueFamily_; }
  const DeviceCaps& caps() const { return caps_; }
  const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
  bool anisotropyEnabled() const { return anisotropy_; }
  bool mirrorClampToEdgeEnabled() const { return mirrorClampToEdge_; }
  bool validationEnabled() const { return validation_; }

  // Validation (and loader) warnings and errors seen so far.
  std::vector<std::string> messages() const;
  void recordMessage(std::string m);

  // A memory type allowed by `typeBits` with all of `required`, preferring `preferred` too.
  // Throws DeviceError when none fits.
  uint32_t memoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                      VkMemoryPropertyFlags preferred = 0) const;
  bool memoryTypeHas(uint32_t type, VkMemoryPropertyFlags flags) const;

  // vkSetDebugUtilsObjectNameEXT when VK_EXT_debug_utils is enabled; a no-op otherwise.
  void setName(VkObjectType type, uint64_t handle, const std::string& name) const;
  template <class T>
  void name(VkObjectType type, T handle, const std::string& n) const {
    setName(type, reinterpret_cast<uint64_t>(handle), n);
  }

  // Records with `record` into a fresh primary command buffer, submits it and waits.
  template <class F>
  void submitNow(F&& record) {
    VkCommandBuffer cmd = beginOneShot();
    try {
      record(cmd);
    } catch (...) {
      vkFreeCommandBuffers(device_, commandPool_, 1, &cmd);
      throw;
    }
    endOneShotAndWait(cmd);
  }

 private:
  void destroy();
  VkCommandBuffer beginOneShot();
  void endOneShotAndWait(VkCommandBuffer cmd);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queueFamily_ = 0;
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  DeviceCaps caps_;
  bool anisotropy_ = false;
  bool mirrorClampToEdge_ = false;
  bool validation_ = false;
  PFN_vkSetDebugUtilsObjectNameEXT setObjectName_ = nullptr;

  mutable std::mutex messagesMutex_;
  std::vector<std::string> messages_;
  bool echoMessages_ = false;  // print each message to stderr as it arrives
};

// Every physical device's capabilities, from a temporary instance without layers.
std::vector<DeviceCaps> enumerateDeviceCaps();

}  // namespace moire::gpu

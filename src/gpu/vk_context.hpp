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
#include "gpu/memory_stats.hpp"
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

// Device memory goes through allocateTracked / freeTracked so `moire bench` can report what is
// allocated (deviceMemoryStats below).
void freeTracked(VkDevice device, VkDeviceMemory memory, const VkAllocationCallbacks* callbacks);

using OwnedBuffer = Owned<VkBuffer, vkDestroyBuffer>;
using OwnedMemory = Owned<VkDeviceMemory, freeTracked>;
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
  // Where the VkPipelineCache is loaded from and saved to on destruction ("" : no persisted
  // cache, an empty in-memory one). A file whose VkPipelineCacheHeaderVersionOne does not match
  // this device is ignored (and replaced on save).
  std::string pipelineCacheFile;
  // Extra extensions the caller needs (the viewer: VK_KHR_surface + the window system's surface
  // extension, VK_KHR_swapchain). Missing ones fail device creation with a DeviceError.
  std::vector<std::string> instanceExtensions;
  std::vector<std::string> deviceExtensions;
};

// vkAllocateMemory, counted in the process-wide statistics below.
VkResult allocateTracked(VkDevice device, const VkMemoryAllocateInfo& info, VkDeviceMemory* out);

// Device memory allocated through allocateTracked and not yet freed, process-wide.
struct DeviceMemoryStats {
  uint64_t currentBytes = 0;
  uint64_t peakBytes = 0;        // since the last resetDeviceMemoryPeak
  uint64_t allocations = 0;      // live allocations
  uint64_t allocationsMade = 0;  // every vkAllocateMemory so far (a steady frame makes none)
};
DeviceMemoryStats deviceMemoryStats();
void resetDeviceMemoryPeak();  // peak := current

// GPU time of one named pass, from timestamp queries (summed over every submission since the
// last takePassTimes). "submission" is the span of whole command buffers.
struct PassTime {
  std::string pass;
  double ms = 0.0;
};

// What a VkPipelineCache file's header says (spec "Pipeline Cache Header",
// VkPipelineCacheHeaderVersionOne); validPipelineCacheHeader compares it with the device.
bool validPipelineCacheHeader(const std::vector<uint8_t>& data,
                              const VkPhysicalDeviceProperties& device);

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

  // GPU pass timing (moire bench). While profiling is on and the queue has timestamps
  // (timestampValidBits > 0), passBegin/passEnd write vkCmdWriteTimestamp2 pairs into a query
  // pool; submitNow reads them after its fence and adds them per pass name. No-ops otherwise.
  void setProfiling(bool on);
  bool profiling() const { return profiling_; }
  bool timestampsSupported() const { return timestampValidBits_ > 0; }
  uint32_t timestampValidBits() const { return timestampValidBits_; }
  float timestampPeriod() const { return properties_.limits.timestampPeriod; }
  void passBegin(VkCommandBuffer cmd, const std::string& pass);
  void passEnd(VkCommandBuffer cmd, const std::string& pass);
  std::vector<PassTime> takePassTimes();

  // The pipeline cache every pipeline of this device is created with (see ContextOptions).
  VkPipelineCache pipelineCache() const { return pipelineCache_; }
  // Whether the cache was loaded from a file whose header matched this device.
  bool pipelineCacheLoaded() const { return pipelineCacheLoaded_; }
  // Writes the cache to ContextOptions::pipelineCacheFile (temp file + rename); never throws.
  void savePipelineCache() const;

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

  struct OpenPass {
    std::string pass;
    uint32_t begin = 0, end = UINT32_MAX;  // query indices
  };
  // A submission that is not waited for (frames in flight): its command buffer and fence, and
  // the passes it timed with their queries.
  struct InFlight {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    OwnedFence fence;
    std::vector<OpenPass> passes;
    uint32_t queryBase = 0, queryEnd = 0;
    bool pending() const { return cmd != VK_NULL_HANDLE; }
  };
  // Records with `record` into a fresh command buffer and submits it without waiting. `lane`
  // (0 or 1) gives it its own range of the query pool, so that two in flight and the
  // synchronous submissions between them are timed apart. Submissions on the queue run in
  // submission order.
  template <class F>
  InFlight submitAsync(int lane, F&& record) {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    try {
      cmd = beginOneShot(lane);
      record(cmd);
    } catch (...) {
      if (cmd) vkFreeCommandBuffers(device_, commandPool_, 1, &cmd);
      throw;
    }
    return endOneShot(cmd);
  }
  // Waits for it (bounded by --timeout, as submitNow), adds its pass times (takePassTimes) and
  // frees its command buffer; nothing for one that is not pending.
  void wait(InFlight& f);

 private:
  void destroy();
  VkCommandBuffer beginOneShot(int lane = -1);
  void endOneShotAndWait(VkCommandBuffer cmd);
  InFlight endOneShot(VkCommandBuffer cmd);
  OwnedFence submitWithFence(VkCommandBuffer cmd);
  void waitFence(VkFence fence);
  void readPassTimes(std::vector<OpenPass>& passes, uint32_t base, uint32_t end);
  uint32_t writeTimestamp(VkCommandBuffer cmd);
  void createPipelineCache(const std::string& file);

  // Profiling: one pool reset at the start of each one-shot command buffer.
  static constexpr uint32_t kSyncQueries = 128, kLaneQueries = 64;
  bool profiling_ = false;
  uint32_t timestampValidBits_ = 0;
  VkQueryPool queryPool_ = VK_NULL_HANDLE;
  uint32_t queriesUsed_ = 0;                          // the next query index
  uint32_t queryBase_ = 0, queryEnd_ = kSyncQueries;  // the recording's range
  std::vector<OpenPass> recorded_;                    // passes of the command buffer being recorded
  std::vector<PassTime> passTimes_;

  VkPipelineCache pipelineCache_ = VK_NULL_HANDLE;
  bool pipelineCacheLoaded_ = false;
  std::string pipelineCacheFile_;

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

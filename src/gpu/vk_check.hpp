#pragma once
// The always-on VkResult check: every Vulkan call that returns a VkResult goes through
// MOIRE_VK_CHECK, which throws moire::DeviceError naming the result, the call and file:line.
// It stays on in release builds on purpose: a driver error must never pass silently.
#include <string>

#include <vulkan/vulkan.h>

#include "core/error.hpp"

namespace moire::gpu {

// "VK_ERROR_OUT_OF_DEVICE_MEMORY" etc.; the number for codes this build does not know.
const char* vkResultName(VkResult r);

[[noreturn]] void throwVkError(VkResult r, const char* call, const char* file, int line);

}  // namespace moire::gpu

// VK_SUCCESS passes; any other code, including positive ones such as VK_INCOMPLETE or VK_TIMEOUT,
// throws: callers that expect those handle them explicitly without this macro.
#define MOIRE_VK_CHECK(call)                                                   \
  do {                                                                         \
    const VkResult moire_vk_result_ = (call);                                  \
    if (moire_vk_result_ != VK_SUCCESS)                                        \
      ::moire::gpu::throwVkError(moire_vk_result_, #call, __FILE__, __LINE__); \
  } while (0)

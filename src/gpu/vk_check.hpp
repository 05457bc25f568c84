#pragma once
// The always-on VkResult check: every Vulkan call that returns a VkResult goes through
// MOIRE_VK_CHECK, which throws moire::DeviceError naming the result, the call and file:line.
// It stays on in release builds on purpose: a driver error must never pass silently.
#include <cstdint>
#include <string>

#include <vulkan/vulkan.h>

#include "core/error.hpp"
#include "gpu/memory_stats.hpp"

namespace moire::gpu {

// "VK_ERROR_OUT_OF_DEVICE_MEMORY" etc.; the number for codes this build does not know.
const char* vkResultName(VkResult r);

[[noreturn]] void throwVkError(VkResult r, const char* call, const char* file, int line);

// Fault injection (docs/TESTING.md): MOIRE_FAULT=<kind>@<N> makes the N-th call that
// goes through MOIRE_VK_CHECK (1-based, counted per process) return the fault's VkResult without
// calling Vulkan, so no object is half-created; kind is device_lost, oom (device memory),
// host_oom, or timeout (then N counts fence waits, and the N-th wait reports VK_TIMEOUT).
// VK_SUCCESS when no fault is due. Reads the environment once.
VkResult injectedFault();
// For fence waits: VK_TIMEOUT when a `timeout@N` fault is due at this wait.
bool injectedTimeout();
// vkCallCounts() (memory_stats.hpp) says how many calls and waits were made so far.
// The longest a fence wait may take before the render fails with a clear message instead of
// hanging is fenceTimeoutSeconds() (`--timeout`, MOIRE_TIMEOUT; seconds). Default 60 s: lavapipe
// renders moire's largest test image in well under a second; 0 means no limit.

}  // namespace moire::gpu

// VK_SUCCESS passes; any other code, including positive ones such as VK_INCOMPLETE or VK_TIMEOUT,
// throws: callers that expect those handle them explicitly without this macro.
// An injected fault replaces the call (it is not made), see injectedFault().
#define MOIRE_VK_CHECK(call)                                                   \
  do {                                                                         \
    VkResult moire_vk_result_ = ::moire::gpu::injectedFault();                 \
    if (moire_vk_result_ == VK_SUCCESS) moire_vk_result_ = (call);             \
    if (moire_vk_result_ != VK_SUCCESS)                                        \
      ::moire::gpu::throwVkError(moire_vk_result_, #call, __FILE__, __LINE__); \
  } while (0)

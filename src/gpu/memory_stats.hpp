#pragma once
// Live device memory, without Vulkan types, for `moire soak` and tests (docs/TESTING.md).
#include <cstdint>

namespace moire::gpu {

// Bytes of device memory allocated through allocateMemoryTracked and not yet freed, and how
// many allocations hold them.
struct DeviceMemoryUse {
  uint64_t bytes = 0;
  uint64_t allocations = 0;
};
DeviceMemoryUse liveDeviceMemory();

// Checked Vulkan calls and fence waits so far in this process (fault-injection sweeps).
struct VkCallCounts {
  uint64_t checked = 0;
  uint64_t fenceWaits = 0;
};
VkCallCounts vkCallCounts();

// This process's resident set size in bytes (proc(5): /proc/self/statm, field 2, in pages); 0
// where it cannot be read. For the soaks (`moire soak`, the viewer's status file). On lavapipe
// device memory is host memory, so it is part of this number too.
uint64_t residentBytes();

// The fence-wait limit in seconds (`--timeout`; 0: none). See vk_check.hpp.
void setFenceTimeoutSeconds(double seconds);
double fenceTimeoutSeconds();

}  // namespace moire::gpu

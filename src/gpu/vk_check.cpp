#include "gpu/vk_check.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <mutex>

#include "gpu/memory_stats.hpp"

namespace moire::gpu {

namespace {

struct FaultPlan {
  VkResult result = VK_SUCCESS;  // VK_TIMEOUT: at a fence wait
  uint64_t at = 0;               // 1-based call (or fence wait) number; 0: none
};

// MOIRE_FAULT=kind@N. A malformed value is a usage error of a test tool: it is reported once and
// ignored rather than failing renders.
FaultPlan readPlan() {
  FaultPlan p;
  const char* env = std::getenv("MOIRE_FAULT");
  if (!env || !*env) return p;
  const std::string v(env);
  const size_t atSign = v.find('@');
  const std::string kind = v.substr(0, atSign);
  char* end = nullptr;
  const unsigned long long n =
      atSign == std::string::npos ? 1ull : std::strtoull(v.c_str() + atSign + 1, &end, 10);
  if (atSign != std::string::npos && (!end || *end != '\0' || n == 0)) return p;
  if (kind == "device_lost")
    p.result = VK_ERROR_DEVICE_LOST;
  else if (kind == "oom")
    p.result = VK_ERROR_OUT_OF_DEVICE_MEMORY;
  else if (kind == "host_oom")
    p.result = VK_ERROR_OUT_OF_HOST_MEMORY;
  else if (kind == "timeout")
    p.result = VK_TIMEOUT;
  else
    return p;
  p.at = n;
  return p;
}

const FaultPlan& plan() {
  static const FaultPlan p = readPlan();
  return p;
}

std::atomic<uint64_t> gChecked{0}, gFenceWaits{0};
std::atomic<double> gTimeout{-1.0};

}  // namespace

VkResult injectedFault() {
  const uint64_t n = ++gChecked;
  const FaultPlan& p = plan();
  if (p.at == 0 || p.result == VK_TIMEOUT || n != p.at) return VK_SUCCESS;
  return p.result;
}

bool injectedTimeout() {
  const uint64_t n = ++gFenceWaits;
  const FaultPlan& p = plan();
  return p.result == VK_TIMEOUT && n == p.at;
}

VkCallCounts vkCallCounts() {
  return {gChecked.load(), gFenceWaits.load()};
}

uint64_t residentBytes() {
  std::ifstream f("/proc/self/statm");
  uint64_t size = 0, resident = 0;
  if (!(f >> size >> resident)) return 0;
  return resident * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
}

void setFenceTimeoutSeconds(double seconds) {
  gTimeout = seconds;
}

double fenceTimeoutSeconds() {
  double t = gTimeout.load();
  if (t >= 0.0) return t;
  if (const char* env = std::getenv("MOIRE_TIMEOUT"); env && *env) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end && *end == '\0' && v >= 0.0) return v;
  }
  return 60.0;
}

const char* vkResultName(VkResult r) {
  switch (r) {
#define MOIRE_CASE(x) \
  case x:             \
    return #x;
    MOIRE_CASE(VK_SUCCESS)
    MOIRE_CASE(VK_NOT_READY)
    MOIRE_CASE(VK_TIMEOUT)
    MOIRE_CASE(VK_EVENT_SET)
    MOIRE_CASE(VK_EVENT_RESET)
    MOIRE_CASE(VK_INCOMPLETE)
    MOIRE_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    MOIRE_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    MOIRE_CASE(VK_ERROR_INITIALIZATION_FAILED)
    MOIRE_CASE(VK_ERROR_DEVICE_LOST)
    MOIRE_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    MOIRE_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    MOIRE_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    MOIRE_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    MOIRE_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    MOIRE_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    MOIRE_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    MOIRE_CASE(VK_ERROR_FRAGMENTED_POOL)
    MOIRE_CASE(VK_ERROR_UNKNOWN)
    MOIRE_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    MOIRE_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    MOIRE_CASE(VK_ERROR_FRAGMENTATION)
    MOIRE_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    MOIRE_CASE(VK_PIPELINE_COMPILE_REQUIRED)
    MOIRE_CASE(VK_ERROR_SURFACE_LOST_KHR)
    MOIRE_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    MOIRE_CASE(VK_SUBOPTIMAL_KHR)
    MOIRE_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    MOIRE_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef MOIRE_CASE
    default:
      return "VK_RESULT_UNKNOWN";
  }
}

void throwVkError(VkResult r, const char* call, const char* file, int line) {
  // What the result means for the user first, then the call for the bug report.
  std::string what;
  switch (r) {
    case VK_ERROR_DEVICE_LOST:
      what = "the Vulkan device was lost (driver reset or GPU fault); nothing was written. ";
      break;
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
      what = "out of GPU memory; try a smaller --size or fewer samples. ";
      break;
    case VK_ERROR_OUT_OF_HOST_MEMORY:
      what = "out of host memory in the Vulkan driver. ";
      break;
    default:
      break;
  }
  throw DeviceError(what + vkResultName(r) + " (" + std::to_string(static_cast<int>(r)) +
                    ") from " + call + " at " + file + ":" + std::to_string(line));
}

}  // namespace moire::gpu

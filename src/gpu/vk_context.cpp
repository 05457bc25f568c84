#include "gpu/vk_context.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <unordered_map>

#include "gpu/mixed_samples_vk.hpp"

namespace moire::gpu {

const char* const kNoDeviceMessage =
    "no Vulkan device found; on Debian install mesa-vulkan-drivers (lavapipe) and libvulkan1";

namespace {

// Validation messages that arrived while a context was destroyed: the object-lifetime checks
// report every object still alive at vkDestroyDevice (VUID-vkDestroyDevice-device-05137) only
// then, after any test could look at messages(). With validation on, the process fails at exit
// when there were any, so a leak fails the test that leaked.
std::atomic<int> gTeardownMessages{0};

void failOnTeardownMessages() {
  if (const int n = gTeardownMessages.load(); n > 0) {
    std::fprintf(stderr,
                 "moire: vulkan validation reported %d message(s) while destroying the device "
                 "(leaked or in-use objects, above); failing the process\n",
                 n);
    std::fflush(stderr);
    _exit(3);
  }
}

void armTeardownCheck() {
  static std::once_flag once;
  std::call_once(once, [] { std::atexit(failOnTeardownMessages); });
}

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool envFlag(const char* name) {
  const char* v = std::getenv(name);
  return v && std::strcmp(v, "1") == 0;
}

// The two-call enumeration idiom (spec 2.7.2 "Enumerating"): VK_INCOMPLETE only means the array
// grew between the calls, so retry instead of treating it as an error.
template <class T, class F>
std::vector<T> enumerate(F&& call) {
  for (;;) {
    uint32_t n = 0;
    MOIRE_VK_CHECK(call(&n, static_cast<T*>(nullptr)));
    std::vector<T> out(n);
    const VkResult r = call(&n, out.data());
    if (r == VK_INCOMPLETE) continue;
    MOIRE_VK_CHECK(r);
    out.resize(n);
    return out;
  }
}

std::vector<int> sampleCountList(VkSampleCountFlags flags) {
  std::vector<int> out;
  for (int c = 1; c <= 64; c *= 2)
    if (flags & static_cast<VkSampleCountFlags>(c)) out.push_back(c);
  return out;
}

const char* deviceTypeName(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "cpu";
    default:
      return "other";
  }
}

std::string versionString(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
         "." + std::to_string(VK_API_VERSION_PATCH(v));
}

struct PhysicalInfo {
  VkPhysicalDevice handle = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties{};
  VkDriverId driverId{};
  DeviceCaps caps;
};

PhysicalInfo describe(VkInstance instance, VkPhysicalDevice pd) {
  PhysicalInfo info;
  info.handle = pd;
  // Driver name/ID are core 1.2 (VkPhysicalDeviceDriverProperties); every device the loader
  // reports through a 1.3 instance answers vkGetPhysicalDeviceProperties2.
  VkPhysicalDeviceSubgroupProperties subgroup{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES,
                                          &subgroup};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
  vkGetPhysicalDeviceProperties2(pd, &props2);
  VkPhysicalDeviceFeatures features{};
  vkGetPhysicalDeviceFeatures(pd, &features);
  info.properties = props2.properties;
  info.driverId = driver.driverID;

  const VkPhysicalDeviceLimits& l = props2.properties.limits;
  DeviceCaps& c = info.caps;
  c.name = props2.properties.deviceName;
  c.driver = std::string(driver.driverName) + " " + driver.driverInfo;
  c.apiVersion = versionString(props2.properties.apiVersion);
  c.deviceType = deviceTypeName(props2.properties.deviceType);
  c.colorSampleCounts = sampleCountList(l.framebufferColorSampleCounts);
  c.depthSampleCounts = sampleCountList(l.framebufferDepthSampleCounts);
  c.fragmentQuadOps = (subgroup.supportedStages & VK_SHADER_STAGE_FRAGMENT_BIT) != 0 &&
                      (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_QUAD_BIT) != 0;
  const auto exts = enumerate<VkExtensionProperties>([&](uint32_t* n, VkExtensionProperties* p) {
    return vkEnumerateDeviceExtensionProperties(pd, nullptr, n, p);
  });
  c.sampleLocations = false;
  for (const auto& e : exts)
    if (std::strcmp(e.extensionName, VK_EXT_SAMPLE_LOCATIONS_EXTENSION_NAME) == 0)
      c.sampleLocations = true;
    else if (std::strcmp(e.extensionName, VK_AMD_MIXED_ATTACHMENT_SAMPLES_EXTENSION_NAME) == 0)
      c.mixedSamples = c.mixedSamplesAmd = true;
    else if (std::strcmp(e.extensionName, VK_NV_FRAMEBUFFER_MIXED_SAMPLES_EXTENSION_NAME) == 0)
      c.mixedSamples = c.mixedSamplesNv = true;
    else if (std::strcmp(e.extensionName, VK_NV_COVERAGE_REDUCTION_MODE_EXTENSION_NAME) == 0)
      c.coverageReductionNv = true;
  // VK_NV_coverage_reduction_mode only matters with the NV mixed samples (csaa,
  // core/mixed_samples.hpp); its feature must be there too to enable it.
  if (c.coverageReductionNv && c.mixedSamplesNv) {
    VkPhysicalDeviceCoverageReductionModeFeaturesNV crf{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_COVERAGE_REDUCTION_MODE_FEATURES_NV};
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &crf};
    vkGetPhysicalDeviceFeatures2(pd, &f2);
    // An instance-level extension command: through vkGetInstanceProcAddr (the loader exports
    // only core commands).
    const auto combos =
        reinterpret_cast<PFN_vkGetPhysicalDeviceSupportedFramebufferMixedSamplesCombinationsNV>(
            vkGetInstanceProcAddr(
                instance, "vkGetPhysicalDeviceSupportedFramebufferMixedSamplesCombinationsNV"));
    c.coverageReductionNv = crf.coverageReductionMode == VK_TRUE && combos != nullptr;
    if (c.coverageReductionNv) {
      const auto list = enumerate<VkFramebufferMixedSamplesCombinationNV>(
          [&](uint32_t* n, VkFramebufferMixedSamplesCombinationNV* p) {
            if (p)
              for (uint32_t i = 0; i < *n; ++i)
                p[i] = {VK_STRUCTURE_TYPE_FRAMEBUFFER_MIXED_SAMPLES_COMBINATION_NV};
            return combos(pd, n, p);
          });
      for (const auto& k : list) {
        if (k.coverageReductionMode != VK_COVERAGE_REDUCTION_MODE_MERGE_NV) continue;
        // depthStencilSamples and colorSamples are masks of the counts allowed with it.
        for (int d = 1; d <= 64; d *= 2)
          for (int col = 1; col <= 64; col *= 2)
            if ((k.depthStencilSamples & static_cast<VkSampleCountFlags>(d)) &&
                (k.colorSamples & static_cast<VkSampleCountFlags>(col)))
              c.coverageMergeCombinations.push_back(
                  {static_cast<int>(k.rasterizationSamples), col, d});
      }
    }
  } else {
    c.coverageReductionNv = false;
  }
  if (c.sampleLocations) {
    // The limits that decide whether a pattern can go through the extension exactly
    // (core/settings extensionLimitation); chained only where the extension exists
    // (VUID-VkPhysicalDeviceProperties2-pNext-pNext lists it as an extension structure).
    VkPhysicalDeviceSampleLocationsPropertiesEXT sl{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SAMPLE_LOCATIONS_PROPERTIES_EXT};
    VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &sl};
    vkGetPhysicalDeviceProperties2(pd, &p2);
    DeviceCaps::SampleLocationLimits& sll = c.sampleLocationLimits;
    sll.sampleCounts = sampleCountList(sl.sampleLocationSampleCounts);
    sll.maxGridWidth = sl.maxSampleLocationGridSize.width;
    sll.maxGridHeight = sl.maxSampleLocationGridSize.height;
    sll.rangeMin = sl.sampleLocationCoordinateRange[0];
    sll.rangeMax = sl.sampleLocationCoordinateRange[1];
    sll.subPixelBits = static_cast<int>(sl.sampleLocationSubPixelBits);
    sll.variable = sl.variableSampleLocations == VK_TRUE;
  }
  c.samplerAnisotropy = features.samplerAnisotropy == VK_TRUE;
  c.maxSamplerAnisotropy = c.samplerAnisotropy ? l.maxSamplerAnisotropy : 1.0f;
  c.subPixelPrecisionBits = static_cast<int>(l.subPixelPrecisionBits);
  c.subTexelPrecisionBits = static_cast<int>(l.subTexelPrecisionBits);
  c.mipmapPrecisionBits = static_cast<int>(l.mipmapPrecisionBits);
  c.maxImageDimension2D = l.maxImageDimension2D;
  return info;
}

VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                             VkDebugUtilsMessageTypeFlagsEXT types,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data,
                                             void* user) {
  std::string m = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning";
  m += (types & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT)    ? " [validation]"
       : (types & VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT) ? " [performance]"
                                                                   : " [general]";
  if (data && data->pMessageIdName) m += std::string(" ") + data->pMessageIdName;
  m += ": ";
  m += (data && data->pMessage) ? data->pMessage : "";
  static_cast<VkContext*>(user)->recordMessage(std::move(m));
  // VK_FALSE: the call that triggered the message proceeds
  // (VUID-PFN_vkDebugUtilsMessengerCallbackEXT says the application should always return VK_FALSE).
  return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messengerInfo(VkContext* self) {
  VkDebugUtilsMessengerCreateInfoEXT ci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  ci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  ci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                   VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                   VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  ci.pfnUserCallback = debugCallback;
  ci.pUserData = self;
  return ci;
}

bool hasInstanceExtension(const std::vector<VkExtensionProperties>& exts, const char* name) {
  for (const auto& e : exts)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

// Creates a 1.3 instance; throws the no-device DeviceError when the loader finds no driver.
VkInstance createInstance(bool validation, bool* debugUtils, VkContext* self,
                          const std::vector<std::string>& extra = {}) {
  // vkEnumerateInstanceVersion is core 1.1; a 1.0 loader cannot create a 1.3 instance.
  uint32_t loaderVersion = VK_API_VERSION_1_0;
  MOIRE_VK_CHECK(vkEnumerateInstanceVersion(&loaderVersion));
  if (loaderVersion < VK_API_VERSION_1_3)
    throw DeviceError("the Vulkan loader is version " + versionString(loaderVersion) +
                      "; moire needs Vulkan 1.3 (install a newer libvulkan1)");

  std::vector<const char*> layers;
  if (validation) {
    const auto avail = enumerate<VkLayerProperties>(
        [](uint32_t* n, VkLayerProperties* p) { return vkEnumerateInstanceLayerProperties(n, p); });
    bool found = false;
    for (const auto& l : avail)
      if (std::strcmp(l.layerName, kValidationLayer) == 0) found = true;
    if (!found)
      throw DeviceError(std::string("validation requested but ") + kValidationLayer +
                        " is not installed; on Debian install vulkan-validationlayers");
    layers.push_back(kValidationLayer);
  }

  const auto exts = enumerate<VkExtensionProperties>([](uint32_t* n, VkExtensionProperties* p) {
    return vkEnumerateInstanceExtensionProperties(nullptr, n, p);
  });
  std::vector<const char*> extensions;
  *debugUtils = hasInstanceExtension(exts, VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (*debugUtils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  VkInstanceCreateFlags flags = 0;
  // Portability drivers (MoltenVK) are only listed when the application opts in
  // (VK_KHR_portability_enumeration); harmless elsewhere.
  if (hasInstanceExtension(exts, VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME)) {
    extensions.push_back(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);
    flags |= VK_INSTANCE_CREATE_ENUMERATE_PORTABILITY_BIT_KHR;
  }
  for (const std::string& e : extra) {
    if (!hasInstanceExtension(exts, e.c_str()))
      throw DeviceError("the Vulkan loader lacks the instance extension " + e);
    extensions.push_back(e.c_str());
  }

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "moire";
  app.pEngineName = "moire";
  app.apiVersion = VK_API_VERSION_1_3;

  // Chaining a messenger create info into vkCreateInstance also reports what happens during
  // instance creation and destruction (VK_EXT_debug_utils, "Debug Messengers").
  VkDebugUtilsMessengerCreateInfoEXT dbg = messengerInfo(self);
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pNext = (*debugUtils && self) ? &dbg : nullptr;
  ci.flags = flags;
  ci.pApplicationInfo = &app;
  ci.enabledLayerCount = static_cast<uint32_t>(layers.size());
  ci.ppEnabledLayerNames = layers.data();
  ci.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  ci.ppEnabledExtensionNames = extensions.data();

  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&ci, nullptr, &instance);
  // The loader answers VK_ERROR_INCOMPATIBLE_DRIVER when it finds no ICD at all.
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
    throw DeviceError(std::string(kNoDeviceMessage) + " (vkCreateInstance: " + vkResultName(r) +
                      ")");
  MOIRE_VK_CHECK(r);
  return instance;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
  uint32_t n = 0;
  const VkResult r = vkEnumeratePhysicalDevices(instance, &n, nullptr);
  if (r == VK_ERROR_INITIALIZATION_FAILED || (r == VK_SUCCESS && n == 0))
    throw DeviceError(kNoDeviceMessage);
  MOIRE_VK_CHECK(r);
  return enumerate<VkPhysicalDevice>(
      [&](uint32_t* c, VkPhysicalDevice* p) { return vkEnumeratePhysicalDevices(instance, c, p); });
}

std::string deviceList(const std::vector<PhysicalInfo>& infos) {
  std::string s;
  for (size_t i = 0; i < infos.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(i) + ": " + infos[i].caps.name + " (" + infos[i].caps.deviceType + ")";
  }
  return s;
}

int pickDevice(const ContextOptions& o, const std::vector<PhysicalInfo>& infos) {
  std::optional<int> idx = o.deviceIndex;
  std::string from = "--device";
  if (!idx) {
    if (const char* env = std::getenv("MOIRE_DEVICE"); env && *env) {
      char* end = nullptr;
      const long v = std::strtol(env, &end, 10);
      if (*end != '\0')
        throw InputError("", "--device",
                         std::string("MOIRE_DEVICE=") + env +
                             " is not a device index; devices: " + deviceList(infos));
      idx = static_cast<int>(v);
      from = "--device (MOIRE_DEVICE)";
    }
  }
  if (idx) {
    if (*idx < 0 || *idx >= static_cast<int>(infos.size()))
      throw InputError(
          "", from,
          "device " + std::to_string(*idx) + " does not exist; devices: " + deviceList(infos));
    return *idx;
  }
  for (size_t i = 0; i < infos.size(); ++i)
    if (infos[i].driverId == VK_DRIVER_ID_MESA_LLVMPIPE) return static_cast<int>(i);
  return 0;
}

}  // namespace

DeviceMemoryUse liveDeviceMemory() {
  const DeviceMemoryStats m = deviceMemoryStats();
  return {m.currentBytes, m.allocations};
}

std::vector<DeviceCaps> enumerateDeviceCaps() {
  bool debugUtils = false;
  VkInstance instance = createInstance(false, &debugUtils, nullptr);
  std::vector<DeviceCaps> out;
  try {
    for (VkPhysicalDevice pd : physicalDevices(instance))
      out.push_back(describe(instance, pd).caps);
  } catch (...) {
    vkDestroyInstance(instance, nullptr);
    throw;
  }
  vkDestroyInstance(instance, nullptr);
  return out;
}

VkContext::VkContext(const ContextOptions& options) {
  validation_ = options.validation || envFlag("MOIRE_VALIDATION");
  bool debugUtils = false;
  instance_ = createInstance(validation_, &debugUtils, this, options.instanceExtensions);
  // Messages are recorded from the start but printed only once an instance exists: when the
  // loader finds no driver, its own messages would bury the one DeviceError the user needs.
  echoMessages_ = true;
  try {
    if (debugUtils) {
      auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
      const VkDebugUtilsMessengerCreateInfoEXT ci = messengerInfo(this);
      if (create) MOIRE_VK_CHECK(create(instance_, &ci, nullptr, &messenger_));
      setObjectName_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
          vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
    }

    std::vector<PhysicalInfo> infos;
    for (VkPhysicalDevice pd : physicalDevices(instance_)) infos.push_back(describe(instance_, pd));
    const PhysicalInfo& chosen = infos[static_cast<size_t>(pickDevice(options, infos))];
    physical_ = chosen.handle;
    properties_ = chosen.properties;
    caps_ = chosen.caps;
    vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
    if (properties_.apiVersion < VK_API_VERSION_1_3)
      throw DeviceError(caps_.name + " supports Vulkan " + caps_.apiVersion +
                        "; moire needs Vulkan 1.3");

    // Features moire uses: dynamic rendering and synchronization2 (core 1.3, still optional to
    // enable, VkPhysicalDeviceVulkan13Features), samplerAnisotropy where the device has it.
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES,
                                         &f12};
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
    vkGetPhysicalDeviceFeatures2(physical_, &f2);
    if (!f13.dynamicRendering || !f13.synchronization2)
      throw DeviceError(caps_.name + " lacks dynamicRendering or synchronization2");
    anisotropy_ = f2.features.samplerAnisotropy == VK_TRUE;
    mirrorClampToEdge_ = f12.samplerMirrorClampToEdge == VK_TRUE;

    // MIRROR_CLAMP_TO_EDGE needs samplerMirrorClampToEdge
    // (VUID-VkSamplerCreateInfo-addressModeU-01079).
    VkPhysicalDeviceVulkan12Features en12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    en12.samplerMirrorClampToEdge = mirrorClampToEdge_ ? VK_TRUE : VK_FALSE;
    VkPhysicalDeviceVulkan13Features en13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES,
                                          &en12};
    en13.dynamicRendering = VK_TRUE;
    en13.synchronization2 = VK_TRUE;
    // maintenance4 (required in 1.3): glslang's SPIR-V 1.6 compute shaders declare their local
    // size with LocalSizeId (VUID-RuntimeSpirv-LocalSizeId-06434).
    en13.maintenance4 = f13.maintenance4;
    // render.aa.method = csaa with VK_NV_coverage_reduction_mode (gpu/mixed_samples_vk.hpp):
    // its feature is enabled with it (VUID-VkDeviceCreateInfo-ppEnabledExtensionNames: the
    // MERGE state needs coverageReductionMode).
    VkPhysicalDeviceCoverageReductionModeFeaturesNV enCr{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_COVERAGE_REDUCTION_MODE_FEATURES_NV, &en13};
    enCr.coverageReductionMode = VK_TRUE;
    VkPhysicalDeviceFeatures2 en2{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2,
        caps_.coverageReductionNv ? static_cast<void*>(&enCr) : static_cast<void*>(&en13)};
    en2.features.samplerAnisotropy = anisotropy_ ? VK_TRUE : VK_FALSE;
    // render.aa.sample_shading (VkPipelineMultisampleStateCreateInfo::sampleShadingEnable needs
    // it, VUID-VkPipelineMultisampleStateCreateInfo-sampleShadingEnable-00784).
    en2.features.sampleRateShading = f2.features.sampleRateShading;

    // One graphics queue: graphics queues also do transfers (spec 5.1 "Queue Family Properties":
    // graphics implies transfer support), which is all moire needs.
    uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> families(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nq, families.data());
    bool found = false;
    for (uint32_t i = 0; i < nq && !found; ++i)
      if (families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
        queueFamily_ = i;
        found = true;
      }
    if (!found) throw DeviceError(caps_.name + " has no graphics queue");
    // Timestamps need timestampValidBits > 0 on the queue family (spec 18.5 "Timestamp
    // Queries", VUID-vkCmdWriteTimestamp2-timestampValidBits-03863).
    timestampValidBits_ = families[queueFamily_].timestampValidBits;

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = queueFamily_;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    std::vector<const char*> deviceExts;
    for (const std::string& e : options.deviceExtensions) deviceExts.push_back(e.c_str());
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &en2};
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    // render.aa.sample_locations = extension (gpu_renderer.cpp): enabled wherever offered.
    if (caps_.sampleLocations) deviceExts.push_back(VK_EXT_SAMPLE_LOCATIONS_EXTENSION_NAME);
    // render.aa.method = csaa (core/mixed_samples.hpp): the mixed-sample extension, where offered.
    for (const char* e : mixedSampleExtensions(caps_)) deviceExts.push_back(e);
    dci.enabledExtensionCount = static_cast<uint32_t>(deviceExts.size());
    dci.ppEnabledExtensionNames = deviceExts.data();
    MOIRE_VK_CHECK(vkCreateDevice(physical_, &dci, nullptr, &device_));
    vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
    name(VK_OBJECT_TYPE_DEVICE, device_, "moire device");
    name(VK_OBJECT_TYPE_QUEUE, queue_, "moire graphics queue");

    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pci.queueFamilyIndex = queueFamily_;
    MOIRE_VK_CHECK(vkCreateCommandPool(device_, &pci, nullptr, &commandPool_));
    name(VK_OBJECT_TYPE_COMMAND_POOL, commandPool_, "moire one-shot pool");
    createPipelineCache(options.pipelineCacheFile);
    if (validation_) armTeardownCheck();
    // MOIRE_FAULT=leak: one buffer never destroyed, to prove that the teardown check fails the
    // process (tests/cli/fault_cli_test.cpp).
    if (const char* f = std::getenv("MOIRE_FAULT"); f && std::strcmp(f, "leak") == 0) {
      VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
      bci.size = 16;
      bci.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
      VkBuffer leaked = VK_NULL_HANDLE;
      MOIRE_VK_CHECK(vkCreateBuffer(device_, &bci, nullptr, &leaked));
      name(VK_OBJECT_TYPE_BUFFER, leaked, "deliberately leaked (MOIRE_FAULT=leak)");
    }
  } catch (...) {
    destroy();
    throw;
  }
}

VkContext::~VkContext() {
  destroy();
}

void VkContext::destroy() {
  size_t before = 0;
  {
    std::lock_guard<std::mutex> lock(messagesMutex_);
    before = messages_.size();
  }
  if (device_) {
    vkDeviceWaitIdle(device_);  // result ignored: nothing useful to do with an error here
    if (pipelineCache_) {
      savePipelineCache();
      vkDestroyPipelineCache(device_, pipelineCache_, nullptr);
    }
    if (queryPool_) vkDestroyQueryPool(device_, queryPool_, nullptr);
    if (commandPool_) vkDestroyCommandPool(device_, commandPool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
  {
    std::lock_guard<std::mutex> lock(messagesMutex_);
    if (validation_ && messages_.size() > before)
      gTeardownMessages += static_cast<int>(messages_.size() - before);
  }
  commandPool_ = VK_NULL_HANDLE;
  pipelineCache_ = VK_NULL_HANDLE;
  queryPool_ = VK_NULL_HANDLE;
  device_ = VK_NULL_HANDLE;
  messenger_ = VK_NULL_HANDLE;
  instance_ = VK_NULL_HANDLE;
}

std::vector<std::string> VkContext::messages() const {
  std::lock_guard<std::mutex> lock(messagesMutex_);
  return messages_;
}

void VkContext::recordMessage(std::string m) {
  std::lock_guard<std::mutex> lock(messagesMutex_);
  if (echoMessages_) std::cerr << "moire: vulkan " << m << "\n";
  messages_.push_back(std::move(m));
}

uint32_t VkContext::memoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                               VkMemoryPropertyFlags preferred) const {
  // Spec 11.2.1 "Device Memory Properties": memory types are ordered so that the first match is
  // the best one for the given properties.
  for (int pass = 0; pass < 2; ++pass) {
    const VkMemoryPropertyFlags want = pass == 0 ? (required | preferred) : required;
    for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
      if ((typeBits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & want) == want) return i;
  }
  throw DeviceError("no Vulkan memory type with the required properties");
}

bool VkContext::memoryTypeHas(uint32_t type, VkMemoryPropertyFlags flags) const {
  return (memory_.memoryTypes[type].propertyFlags & flags) == flags;
}

void VkContext::setName(VkObjectType type, uint64_t handle, const std::string& n) const {
  if (!setObjectName_ || !device_ || handle == 0) return;
  VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
  info.objectType = type;
  info.objectHandle = handle;
  info.pObjectName = n.c_str();
  // Checked, but never thrown: callers name an object right after creating it, before an owner
  // holds it, and a debug name must not turn into a leak. The name only helps messages, so a
  // failure (VK_ERROR_OUT_OF_HOST_MEMORY is its one error code) is dropped on purpose.
  const VkResult r = setObjectName_(device_, &info);
  (void)r;
}

VkCommandBuffer VkContext::beginOneShot(int lane) {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = commandPool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkAllocateCommandBuffers(device_, &ai, &cmd));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  const VkResult r = vkBeginCommandBuffer(cmd, &bi);
  if (r != VK_SUCCESS) {
    vkFreeCommandBuffers(device_, commandPool_, 1, &cmd);
    throwVkError(r, "vkBeginCommandBuffer", __FILE__, __LINE__);
  }
  recorded_.clear();
  // Three ranges of the pool: synchronous submissions (which may run while frames are in flight:
  // a pass's one-time set-up) and the two lanes of frames in flight, so that no reset or write
  // of one touches a query another submission still has to be read.
  queryBase_ = lane < 0 ? 0 : kSyncQueries + static_cast<uint32_t>(lane) * kLaneQueries;
  queryEnd_ = queryBase_ + (lane < 0 ? kSyncQueries : kLaneQueries);
  queriesUsed_ = queryBase_;
  if (profiling_ && queryPool_) {
    // Queries must be reset before they are written (VUID-vkCmdWriteTimestamp2-None-03864);
    // outside any render pass instance, first in the command buffer.
    vkCmdResetQueryPool(cmd, queryPool_, queryBase_, queryEnd_ - queryBase_);
    recorded_.push_back({"submission", writeTimestamp(cmd)});
  }
  return cmd;
}

uint32_t VkContext::writeTimestamp(VkCommandBuffer cmd) {
  if (queriesUsed_ >= queryEnd_) return UINT32_MAX;  // out of queries: that pass goes unmeasured
  const uint32_t q = queriesUsed_++;
  // ALL_COMMANDS: the timestamp is taken once every earlier command has finished (spec 18.5).
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, queryPool_, q);
  return q;
}

void VkContext::setProfiling(bool on) {
  profiling_ = on;
  if (on && !queryPool_ && timestampValidBits_ > 0) {
    VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    ci.queryType = VK_QUERY_TYPE_TIMESTAMP;
    ci.queryCount = kSyncQueries + 2 * kLaneQueries;
    MOIRE_VK_CHECK(vkCreateQueryPool(device_, &ci, nullptr, &queryPool_));
    name(VK_OBJECT_TYPE_QUERY_POOL, queryPool_, "pass timestamps");
  }
}

void VkContext::passBegin(VkCommandBuffer cmd, const std::string& pass) {
  if (!profiling_ || !queryPool_) return;
  recorded_.push_back({pass, writeTimestamp(cmd)});
}

void VkContext::passEnd(VkCommandBuffer cmd, const std::string& pass) {
  if (!profiling_ || !queryPool_) return;
  for (auto it = recorded_.rbegin(); it != recorded_.rend(); ++it)
    if (it->pass == pass && it->end == UINT32_MAX) {
      it->end = writeTimestamp(cmd);
      return;
    }
}

std::vector<PassTime> VkContext::takePassTimes() {
  return std::exchange(passTimes_, {});
}

OwnedFence VkContext::submitWithFence(VkCommandBuffer cmd) {
  MOIRE_VK_CHECK(vkEndCommandBuffer(cmd));
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence rawFence = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateFence(device_, &fci, nullptr, &rawFence));
  OwnedFence fence(device_, rawFence);
  // vkQueueSubmit2 (synchronization2, core 1.3).
  VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cbi.commandBuffer = cmd;
  VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  si.commandBufferInfoCount = 1;
  si.pCommandBufferInfos = &cbi;
  MOIRE_VK_CHECK(vkQueueSubmit2(queue_, 1, &si, fence.get()));
  return fence;
}

void VkContext::waitFence(VkFence fence) {
  // The fence wait also makes device writes to host-coherent memory available and visible to
  // the host once paired with the HOST-stage barrier recorded by the caller (spec 7.9 "Host
  // Write Ordering Guarantees" / 7.3 "Fences").
  //
  // The wait is bounded (`--timeout`): a render that does not finish fails with a message
  // instead of hanging the process.
  const double seconds = fenceTimeoutSeconds();
  const uint64_t ns =
      seconds <= 0.0 || seconds > 1.0e9 ? UINT64_MAX : static_cast<uint64_t>(seconds * 1.0e9);
  VkResult r = injectedTimeout() ? VK_TIMEOUT : injectedFault();
  if (r == VK_SUCCESS) r = vkWaitForFences(device_, 1, &fence, VK_TRUE, ns);
  if (r == VK_TIMEOUT) {
    std::ostringstream what;
    what << "the GPU did not finish within " << seconds
         << " s (--timeout / MOIRE_TIMEOUT); nothing was written";
    // The work may still be running and using the command buffer and the caller's resources,
    // which the unwinding would destroy (VUID-vkDestroyBuffer-buffer-00922 and friends; lavapipe
    // then crashes). Give it a grace period of the time-out, clamped to [0.1 s, 5 s], to finish.
    const double grace = std::clamp(seconds, 0.1, 5.0);
    const VkResult again =
        vkWaitForFences(device_, 1, &fence, VK_TRUE, static_cast<uint64_t>(grace * 1.0e9));
    if (again != VK_SUCCESS) {
      // Still running: nothing can be released safely and waiting longer is the hang the
      // time-out exists to prevent. End the process here with the one message; no output file
      // exists yet (images are written after the render returns).
      std::fflush(stdout);
      std::fprintf(stderr, "moire: error: %s (still running %.1f s later; exiting)\n",
                   what.str().c_str(), grace);
      std::fflush(stderr);
      std::_Exit(2);
    }
    throw DeviceError(what.str() + ". VK_TIMEOUT from vkWaitForFences at " __FILE__);
  }
  if (r != VK_SUCCESS) {
    // Lost or out of memory: let whatever still runs drain (a lost device answers at once) so
    // the unwinding destroys nothing in use.
    vkDeviceWaitIdle(device_);
    throwVkError(r, "vkWaitForFences", __FILE__, __LINE__);
  }
}

void VkContext::readPassTimes(std::vector<OpenPass>& passes, uint32_t base, uint32_t end) {
  if (end <= base) return;
  std::vector<uint64_t> ticks(end - base);
  MOIRE_VK_CHECK(vkGetQueryPoolResults(
      device_, queryPool_, base, end - base, ticks.size() * sizeof(uint64_t), ticks.data(),
      sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  // Only the low timestampValidBits bits count (spec 18.5); the difference is taken modulo
  // 2^bits so a wrap between the two stamps still gives the right span. timestampPeriod is
  // nanoseconds per tick.
  const uint64_t mask =
      timestampValidBits_ >= 64 ? ~uint64_t{0} : (uint64_t{1} << timestampValidBits_) - 1;
  const double period = properties_.limits.timestampPeriod;
  for (const OpenPass& p : passes) {
    if (p.begin < base || p.end < base || p.begin >= end || p.end >= end) continue;
    const double ms =
        static_cast<double>((ticks[p.end - base] - ticks[p.begin - base]) & mask) * period * 1e-6;
    auto it = std::find_if(passTimes_.begin(), passTimes_.end(),
                           [&](const PassTime& t) { return t.pass == p.pass; });
    if (it == passTimes_.end())
      passTimes_.push_back({p.pass, ms});
    else
      it->ms += ms;
  }
  passes.clear();
}

void VkContext::endOneShotAndWait(VkCommandBuffer cmd) {
  struct FreeCmd {
    VkDevice d;
    VkCommandPool p;
    VkCommandBuffer c;
    ~FreeCmd() {
      if (c) vkFreeCommandBuffers(d, p, 1, &c);
    }
  } freeCmd{device_, commandPool_, cmd};
  const bool timed = profiling_ && queryPool_ && !recorded_.empty();
  if (timed) recorded_[0].end = writeTimestamp(cmd);
  OwnedFence fence = submitWithFence(cmd);
  waitFence(fence.get());
  if (timed) readPassTimes(recorded_, queryBase_, queriesUsed_);
}

VkContext::InFlight VkContext::endOneShot(VkCommandBuffer cmd) {
  InFlight f;
  f.cmd = cmd;
  if (profiling_ && queryPool_ && !recorded_.empty()) {
    recorded_[0].end = writeTimestamp(cmd);
    f.passes = std::move(recorded_);
    f.queryBase = queryBase_;
    f.queryEnd = queriesUsed_;
  }
  recorded_.clear();
  try {
    f.fence = submitWithFence(cmd);
  } catch (...) {
    vkFreeCommandBuffers(device_, commandPool_, 1, &cmd);
    throw;
  }
  return f;
}

void VkContext::wait(InFlight& f) {
  if (!f.cmd) return;
  struct Release {
    VkContext& c;
    InFlight& f;
    ~Release() {
      vkFreeCommandBuffers(c.device_, c.commandPool_, 1, &f.cmd);
      f.cmd = VK_NULL_HANDLE;
      f.fence = OwnedFence{};
    }
  } release{*this, f};
  waitFence(f.fence.get());
  readPassTimes(f.passes, f.queryBase, f.queryEnd);
}

bool validPipelineCacheHeader(const std::vector<uint8_t>& data,
                              const VkPhysicalDeviceProperties& device) {
  // VkPipelineCacheHeaderVersionOne (spec 10.7.4 "Pipeline Cache Header"): headerSize (32 for
  // version one), headerVersion, vendorID, deviceID, pipelineCacheUUID[VK_UUID_SIZE], in the
  // implementation's byte order. Anything else (a truncated file, another driver's or GPU's
  // cache, garbage) is ignored rather than handed to the driver.
  constexpr size_t kHeader = 16 + VK_UUID_SIZE;
  if (data.size() < kHeader) return false;
  uint32_t headerSize = 0, version = 0, vendor = 0, deviceId = 0;
  std::memcpy(&headerSize, data.data(), 4);
  std::memcpy(&version, data.data() + 4, 4);
  std::memcpy(&vendor, data.data() + 8, 4);
  std::memcpy(&deviceId, data.data() + 12, 4);
  return headerSize >= kHeader && headerSize <= data.size() &&
         version == VK_PIPELINE_CACHE_HEADER_VERSION_ONE && vendor == device.vendorID &&
         deviceId == device.deviceID &&
         std::memcmp(data.data() + 16, device.pipelineCacheUUID, VK_UUID_SIZE) == 0;
}

void VkContext::createPipelineCache(const std::string& file) {
  pipelineCacheFile_ = file;
  std::vector<uint8_t> data;
  if (!file.empty()) {
    std::ifstream in(file, std::ios::binary);
    if (in) data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  pipelineCacheLoaded_ = validPipelineCacheHeader(data, properties_);
  VkPipelineCacheCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  if (pipelineCacheLoaded_) {
    ci.initialDataSize = data.size();
    ci.pInitialData = data.data();
  }
  VkResult r = vkCreatePipelineCache(device_, &ci, nullptr, &pipelineCache_);
  if (r != VK_SUCCESS && pipelineCacheLoaded_) {
    // The driver may still refuse data it wrote itself (another build): start empty.
    pipelineCacheLoaded_ = false;
    ci.initialDataSize = 0;
    ci.pInitialData = nullptr;
    r = vkCreatePipelineCache(device_, &ci, nullptr, &pipelineCache_);
  }
  MOIRE_VK_CHECK(r);
  name(VK_OBJECT_TYPE_PIPELINE_CACHE, pipelineCache_, "moire pipeline cache");
}

void VkContext::savePipelineCache() const {
  if (!pipelineCache_ || pipelineCacheFile_.empty()) return;
  try {
    size_t n = 0;
    if (vkGetPipelineCacheData(device_, pipelineCache_, &n, nullptr) != VK_SUCCESS || n == 0)
      return;
    std::vector<uint8_t> data(n);
    if (vkGetPipelineCacheData(device_, pipelineCache_, &n, data.data()) != VK_SUCCESS) return;
    data.resize(n);
    namespace fs = std::filesystem;
    const fs::path path(pipelineCacheFile_);
    std::error_code ec;
    if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
    // Temp file + rename: a concurrent reader sees the old file or the new one, never half.
    const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) return;
      out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(n));
      if (!out) {
        out.close();
        fs::remove(tmp, ec);
        return;
      }
    }
    fs::rename(tmp, path, ec);
    if (ec) fs::remove(tmp, ec);
  } catch (...) {
    // A cache that cannot be written costs the next start-up time, nothing else.
  }
}

namespace {
std::mutex gMemoryMutex;
std::unordered_map<uint64_t, VkDeviceSize> gAllocations;
DeviceMemoryStats gMemory;
}  // namespace

VkResult allocateTracked(VkDevice device, const VkMemoryAllocateInfo& info, VkDeviceMemory* out) {
  const VkResult r = vkAllocateMemory(device, &info, nullptr, out);
  if (r != VK_SUCCESS) return r;
  std::lock_guard<std::mutex> lock(gMemoryMutex);
  gAllocations[reinterpret_cast<uint64_t>(*out)] = info.allocationSize;
  gMemory.currentBytes += info.allocationSize;
  gMemory.peakBytes = std::max(gMemory.peakBytes, gMemory.currentBytes);
  ++gMemory.allocations;
  ++gMemory.allocationsMade;
  return r;
}

void freeTracked(VkDevice device, VkDeviceMemory memory, const VkAllocationCallbacks* callbacks) {
  vkFreeMemory(device, memory, callbacks);
  std::lock_guard<std::mutex> lock(gMemoryMutex);
  auto it = gAllocations.find(reinterpret_cast<uint64_t>(memory));
  if (it == gAllocations.end()) return;
  gMemory.currentBytes -= it->second;
  --gMemory.allocations;
  gAllocations.erase(it);
}

DeviceMemoryStats deviceMemoryStats() {
  std::lock_guard<std::mutex> lock(gMemoryMutex);
  return gMemory;
}

void resetDeviceMemoryPeak() {
  std::lock_guard<std::mutex> lock(gMemoryMutex);
  gMemory.peakBytes = gMemory.currentBytes;
}

}  // namespace moire::gpu

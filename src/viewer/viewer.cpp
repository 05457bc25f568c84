// `moire view`: window, swapchain, composite pass, panel, hot reload, compare, lens, screenshots.
//
// Frame structure (one frame in flight: the renderer itself submits and waits, so overlapping
// frames would gain nothing on one queue):
//   1. events, file watches (shaders, scene), command file
//   2. ImGui panel -> edits of the scene document (JSON) -> re-parse by io/scene_file
//   3. when something changed: GpuRenderer::render (A, and B for an A/B compare); the CPU
//      reference is asked for a render on its own thread and shown when it arrives
//   4. one command buffer: upload A/B into sampled float images, composite (wipe / heat map /
//      lens) + ImGui into the swapchain image, optional copy of it for --screenshot-window
//   5. submit, present; OUT_OF_DATE / SUBOPTIMAL / a new framebuffer size recreate the swapchain
#include "viewer/viewer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>
#include <nlohmann/json.hpp>

#include "core/camera.hpp"
#include "core/error.hpp"
#include "gpu/gpu_renderer.hpp"
#include "gpu/resources.hpp"
#include "gpu/shader_compiler.hpp"
#include "gpu/vk_context.hpp"
#include "io/envmap_io.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "ref/envmap.hpp"
#include "viewer/cpu_worker.hpp"
#include "viewer/orbit_camera.hpp"
#include "viewer/schema_panel.hpp"
#include "viewer/shader_watch.hpp"

namespace moire::viewer {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace moire::gpu;

namespace {

constexpr float kPanelWidth = 400.0f;
constexpr VkFormat kTextureFormat = VK_FORMAT_R32G32B32A32_SFLOAT;

// Push constants of shaders/viewer_composite.frag, std430-compatible (5 x 16 bytes).
struct CompositePush {
  float rect[4];
  float lens[4];
  float background[4];
  int32_t mode[4];
  float params[4];
};
static_assert(sizeof(CompositePush) == 80);

enum class ViewMode { A = 0, Wipe = 1, Heat = 2, B = 3 };
enum class BSource { SettingsB = 0, CpuReference = 1 };

std::string glfwErrorText;
void glfwError(int code, const char* what) {
  glfwErrorText = std::string(what ? what : "") + " (GLFW error " + std::to_string(code) + ")";
}

void checkImgui(VkResult r) {
  if (r != VK_SUCCESS)
    throw DeviceError(std::string("Dear ImGui Vulkan backend: ") + vkResultName(r));
}

std::string lowerExt(const std::string& p) {
  std::string e = fs::path(p).extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

bool isModel(const std::string& p) {
  const std::string e = lowerExt(p);
  return e == ".gltf" || e == ".glb";
}
bool isSceneFile(const std::string& p) {
  return lowerExt(p) == ".json";
}
bool isEnvMap(const std::string& p) {
  const std::string e = lowerExt(p);
  return e == ".hdr" || e == ".exr" || e == ".png" || e == ".jpg" || e == ".jpeg";
}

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

// "key=value" -> the document, value as JSON when it parses (as `--set` does), else a string.
void applySet(json& doc, const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("", text, "malformed override \"" + text + "\"; expected key=value");
  const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  json v = json::parse(value, nullptr, false);
  if (v.is_discarded()) v = value;
  jsonSet(doc, key, v);
}

// Temp file + rename, so a reader never sees half a status file.
void writeTextAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
}

struct Texture {
  GpuImage image;
  Buffer staging;
  bool pending = false;  // staging holds new texels to copy
  bool valid = false;    // ever uploaded (the layout is SHADER_READ_ONLY_OPTIMAL)
};

class Viewer {
 public:
  explicit Viewer(const ViewerOptions& o) : opt_(o) {}
  ~Viewer() { shutdown(); }
  int run();
  void drop(std::string path) { drops_.push_back(std::move(path)); }

 private:
  // Set-up and tear-down.
  void initWindow(int w, int h);
  void initVulkan();
  void initImgui();
  void shutdown();
  void createRenderPass();
  void createComposite();  // (re)builds the composite pipeline from the shader folder
  bool createSwapchain();  // false while the window has no area (minimised)
  void destroySwapchain();
  void ensureTexture(Texture& t, uint32_t w, uint32_t h, const char* name);
  void writeDescriptors();

  // Scene and settings.
  void loadInput(const std::string& path);
  void reloadScene();
  void setEnvMap(const std::string& path);
  bool parseDocs();
  RenderSettings withCamera(RenderSettings s) const;
  void resetCamera();
  std::string whyNot(const std::string& path, const json& value);

  // Per frame.
  void pollWatches();
  void pollCommands();
  void processDrops();
  void takeCpuResult();
  // Without vsync: MAILBOX (no tearing, newest frame wins), else IMMEDIATE, else FIFO.
  std::string noVsyncMode() const {
    auto has = [&](VkPresentModeKHR m) {
      return std::find(presentModes_.begin(), presentModes_.end(), m) != presentModes_.end();
    };
    return has(VK_PRESENT_MODE_MAILBOX_KHR)     ? "mailbox"
           : has(VK_PRESENT_MODE_IMMEDIATE_KHR) ? "immediate"
                                                : "fifo";
  }
  void setBSource(BSource b) {
    if (b == bSource_) return;
    bSource_ = b;
    haveB_ = false;  // the B image on hand belongs to the other source
    cpuKey_.clear();
    dirty_ = true;
  }
  void handleInput();
  void buildPanel();
  void renderImages();
  bool drawFrame(bool captureWindow);
  void writeStatus();
  double frameAverage() const {
    double sum = 0.0;
    for (double v : frameMs_) sum += v;
    return frameMs_.empty() ? 0.0 : sum / static_cast<double>(frameMs_.size());
  }
  json unsupported();
  void writeRenderScreenshot(const std::string& path);
  void writeWindowScreenshot(const std::string& path);
  int resizeTest();

  ViewerOptions opt_;
  // Declared first, destroyed last (shutdown() destroys everything else explicitly first).
  std::unique_ptr<GpuRenderer> gpu_;
  VkContext* ctx_ = nullptr;
  GLFWwindow* window_ = nullptr;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;

  // Swapchain.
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
  bool canCapture_ = false;
  std::vector<std::string> pendingShots_;  // `screenshot` commands of this frame
  int sceneReloads_ = 0;
  int settleFrames_ = 3;  // the swapchain images can be copied from
  int recreations_ = 0;

  VkRenderPass renderPass_ = VK_NULL_HANDLE;
  OwnedSetLayout compositeSetLayout_;
  OwnedPipelineLayout compositeLayout_;
  OwnedPipeline compositePipeline_;
  OwnedDescriptorPool descriptorPool_;  // the composite set
  VkDescriptorSet compositeSet_ = VK_NULL_HANDLE;
  OwnedDescriptorPool imguiPool_;
  OwnedSampler nearest_;
  OwnedCommandPool framePool_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  OwnedFence frameFence_;
  VkSemaphore acquired_ = VK_NULL_HANDLE;
  Owned<VkQueryPool, vkDestroyQueryPool> queries_;
  double timestampNs_ = 0.0;
  Buffer windowReadback_;
  bool imguiReady_ = false;

  Texture texA_, texB_;

  // Scene state.
  std::string scenePath_;  // the scene file ("" for a glTF or nothing)
  json docA_, docB_;       // the scene documents of settings sets A and B
  uint64_t docVersion_ = 1, parsedVersion_ = 0;
  SceneFile fileA_, fileB_;
  std::shared_ptr<Scene> scene_ = std::make_shared<Scene>();
  std::string loadedGltf_;
  std::string sceneError_, settingsError_, renderError_;
  std::map<std::string, std::string> whyNotCache_;
  uint64_t whyNotVersion_ = 0;
  std::vector<SceneFieldInfo> schema_ = sceneFieldSchema();
  bool editB_ = false;
  std::optional<EnvMap> env_;  // a dropped environment map, shown by "view environment"
  ImageF envImage_;            // env_ as one lat-long image (converted when it is another type)
  std::string envPath_;
  bool showEnv_ = false;

  // Camera.
  OrbitCamera orbit_;
  bool cameraOverride_ = false;

  // Rendering and compare.
  bool dirty_ = true;
  bool continuous_ = false;
  ImageF imageA_, imageB_;
  bool haveB_ = false;
  ViewMode view_ = ViewMode::A;
  BSource bSource_ = BSource::SettingsB;
  float wipe_ = 0.5f, heatScale_ = 0.05f;
  std::unique_ptr<CpuWorker> cpu_;
  uint64_t cpuJob_ = 0;
  std::string cpuKey_, cpuError_;
  double cpuMs_ = 0.0;
  bool lens_ = false;
  int lensZoom_ = 8;
  float lensRadius_ = 90.0f;
  float imageRect_[4] = {0, 0, 1, 1};

  // Hot reload.
  FileWatch shaderWatch_, sceneWatch_;
  std::chrono::steady_clock::time_point lastPoll_{};
  int shaderGeneration_ = 0;
  std::string shaderError_;

  // Timing.
  std::deque<double> frameMs_;
  std::chrono::steady_clock::time_point lastFrame_{};
  std::vector<PassTime> passTimes_;
  double renderMs_ = 0.0, compositeMs_ = 0.0;
  int frame_ = 0;
  bool quit_ = false;
  bool wantWindowShot_ = false;
  std::string windowShotPath_;
  std::string lastMessage_;
  std::vector<std::string> drops_;
  std::optional<ImVec2> cursorOverride_;
  uint64_t unsupportedVersion_ = 0;
  json unsupported_ = json::array();  // `cursor x y` command: the lens follows it
  bool prevKeys_[3] = {false, false, false};
};

// ---------------------------------------------------------------------------------------------
// Set-up

void Viewer::initWindow(int w, int h) {
  glfwSetErrorCallback(glfwError);
  if (!glfwInit())
    throw DeviceError("cannot open a window: " + glfwErrorText +
                      "; set DISPLAY (or run under xvfb-run)");
  if (!glfwVulkanSupported())
    throw DeviceError("GLFW finds no Vulkan loader that can present to a window");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  window_ = glfwCreateWindow(w, h, "moire view", nullptr, nullptr);
  if (!window_) throw DeviceError("cannot create the window: " + glfwErrorText);
  glfwSetWindowUserPointer(window_, this);
  glfwSetDropCallback(window_, [](GLFWwindow* w, int n, const char** paths) {
    auto* self = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
    for (int i = 0; i < n; ++i) self->drop(paths[i]);
  });
}

// Drag and drop: a glTF replaces the model of both settings sets, a scene file replaces
// everything, an environment map is loaded and shown (the render block has no environment
// lighting field; the map is displayed as image A until "show environment map" is switched off).
void Viewer::processDrops() {
  std::vector<std::string> drops;
  drops.swap(drops_);
  for (const std::string& p : drops) {
    try {
      if (isModel(p)) {
        const std::string abs = fs::absolute(p).string();
        jsonSet(docA_, "gltf", abs);
        jsonSet(docB_, "gltf", abs);
        ++docVersion_;
        if (!parseDocs()) throw InputError(p, "", settingsError_);
        reloadScene();
        showEnv_ = false;
      } else if (isSceneFile(p)) {
        loadInput(p);
        showEnv_ = false;
      } else if (isEnvMap(p)) {
        setEnvMap(p);
      } else {
        throw InputError(p, "", "dropped file is not a scene file, a glTF or an environment map");
      }
      std::vector<fs::path> watched;
      if (!scenePath_.empty()) watched.emplace_back(scenePath_);
      if (!fileA_.gltfPath.empty()) watched.emplace_back(fileA_.gltfPath);
      sceneWatch_.setPaths(watched);
      sceneWatch_.changed();
      lastMessage_ = "loaded " + p;
    } catch (const std::exception& e) {
      sceneError_ = e.what();
    }
  }
}

void Viewer::initVulkan() {
  GpuOptions go;
  go.deviceIndex = opt_.device;
  go.shaderDir = opt_.shaderDir;
  uint32_t n = 0;
  const char** exts = glfwGetRequiredInstanceExtensions(&n);
  if (!exts) throw DeviceError("GLFW reports no Vulkan surface extensions: " + glfwErrorText);
  for (uint32_t i = 0; i < n; ++i) go.instanceExtensions.emplace_back(exts[i]);
  go.deviceExtensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
  gpu_ = std::make_unique<GpuRenderer>(go);
  ctx_ = &gpu_->context();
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
  if (!opt_.presentMode.empty()) {
    bool found = false;
    for (VkPresentModeKHR m : presentModes_)
      if (opt_.presentMode == presentModeName(m)) {
        presentMode_ = m;
        found = true;
      }
    if (!found)
      throw InputError("", "--present-mode", opt_.presentMode + " is not offered by this surface");
  } else if (!opt_.vsync) {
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
    VkDescriptorSetLayoutBinding b[2]{};
    for (uint32_t i = 0; i < 2; ++i) {
      b[i].binding = i;
      b[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      b[i].descriptorCount = 1;
      b[i].stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT;
    }
    VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    ci.bindingCount = 2;
    ci.pBindings = b;
    VkDescriptorSetLayout raw = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateDescriptorSetLayout(dev, &ci, nullptr, &raw));
    compositeSetLayout_ = OwnedSetLayout(dev, raw);
    VkPushConstantRange pcr{VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(CompositePush)};
    VkPipelineLayoutCreateInfo li{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    li.setLayoutCount = 1;
    li.pSetLayouts = &raw;
    li.pushConstantRangeCount = 1;
    li.pPushConstantRanges = &pcr;
    VkPipelineLayout pl = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreatePipelineLayout(dev, &li, nullptr, &pl));
    compositeLayout_ = OwnedPipelineLayout(dev, pl);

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
  createComposite();

  // 1x1 placeholders so the descriptors are valid before the first render.
  ImageF black(1, 1, glm::vec4(0.0f));
  for (Texture* t : {&texA_, &texB_}) {
    ensureTexture(*t, 1, 1, t == &texA_ ? "viewer: image A" : "viewer: image B");
    std::memcpy(t->staging.mapped, black.pixels.data(), 16);
    t->pending = true;
  }
  writeDescriptors();
  if (!createSwapchain()) recreate_ = true;
}

void Viewer::createRenderPass() {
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
void Viewer::createComposite() {
  VkDevice dev = ctx_->device();
  ShaderCompileOptions o;
  o.includeDirs = {(fs::path(gpu_->shaderDir()) / "include").string()};
  o.cacheDir = gpu_->cacheDir();
  auto module = [&](const char* file, ShaderStage stage) {
    const CompiledShader c =
        compileShaderFile((fs::path(gpu_->shaderDir()) / file).string(), stage, o);
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = c.spirv.size() * sizeof(uint32_t);
    ci.pCode = c.spirv.data();
    VkShaderModule raw = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateShaderModule(dev, &ci, nullptr, &raw));
    return OwnedShaderModule(dev, raw);
  };
  OwnedShaderModule vs = module("viewer_composite.vert", ShaderStage::Vertex);
  OwnedShaderModule fs = module("viewer_composite.frag", ShaderStage::Fragment);
  VkPipelineShaderStageCreateInfo st[2]{};
  st[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
           nullptr,
           0,
           VK_SHADER_STAGE_VERTEX_BIT,
           vs.get(),
           "main",
           nullptr};
  st[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
           nullptr,
           0,
           VK_SHADER_STAGE_FRAGMENT_BIT,
           fs.get(),
           "main",
           nullptr};
  VkPipelineVertexInputStateCreateInfo vi{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo ia{
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo rs{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineColorBlendAttachmentState att{};
  att.colorWriteMask = 0xF;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &att;
  const VkDynamicState dyn[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dy.dynamicStateCount = 2;
  dy.pDynamicStates = dyn;
  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  ci.stageCount = 2;
  ci.pStages = st;
  ci.pVertexInputState = &vi;
  ci.pInputAssemblyState = &ia;
  ci.pViewportState = &vp;
  ci.pRasterizationState = &rs;
  ci.pMultisampleState = &ms;
  ci.pColorBlendState = &cb;
  ci.pDynamicState = &dy;
  ci.layout = compositeLayout_.get();
  ci.renderPass = renderPass_;
  VkPipeline raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &ci, nullptr, &raw));
  ctx_->name(VK_OBJECT_TYPE_PIPELINE, raw, "viewer: composite");
  MOIRE_VK_CHECK(vkDeviceWaitIdle(dev));
  compositePipeline_ = OwnedPipeline(dev, raw);
}

bool Viewer::createSwapchain() {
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
void Viewer::destroySwapchain() {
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

void Viewer::ensureTexture(Texture& t, uint32_t w, uint32_t h, const char* name) {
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
  if (compositeSet_ && texA_.image.image && texB_.image.image) writeDescriptors();
}

void Viewer::writeDescriptors() {
  VkDescriptorImageInfo info[2] = {
      {nearest_.get(), texA_.image.view.get(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
      {nearest_.get(), texB_.image.view.get(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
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

void Viewer::initImgui() {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the working directory
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 0.0f;
  ImGui_ImplGlfw_InitForVulkan(window_, true);
  VkDevice dev = ctx_->device();
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
  VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  pi.maxSets = 4;
  pi.poolSizeCount = 1;
  pi.pPoolSizes = &size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateDescriptorPool(dev, &pi, nullptr, &pool));
  imguiPool_ = OwnedDescriptorPool(dev, pool);
  ImGui_ImplVulkan_InitInfo ii{};
  ii.Instance = ctx_->instance();
  ii.PhysicalDevice = ctx_->physicalDevice();
  ii.Device = dev;
  ii.QueueFamily = ctx_->queueFamily();
  ii.Queue = ctx_->queue();
  ii.DescriptorPool = pool;
  ii.MinImageCount = std::max(minImageCount_, 2u);
  ii.ImageCount = std::max(static_cast<uint32_t>(swapImages_.size()), ii.MinImageCount);
  ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  ii.CheckVkResultFn = checkImgui;
  if (!ImGui_ImplVulkan_Init(&ii, renderPass_))
    throw DeviceError("Dear ImGui's Vulkan backend failed to initialise");
  imguiReady_ = true;
  ctx_->submitNow([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

void Viewer::shutdown() {
  cpu_.reset();  // joins the reference thread
  if (ctx_) {
    vkDeviceWaitIdle(ctx_->device());
    if (imguiReady_) {
      ImGui_ImplVulkan_Shutdown();
      ImGui_ImplGlfw_Shutdown();
      ImGui::DestroyContext();
      imguiReady_ = false;
    }
    destroySwapchain();
    VkDevice dev = ctx_->device();
    if (renderPass_) vkDestroyRenderPass(dev, renderPass_, nullptr);
    renderPass_ = VK_NULL_HANDLE;
    if (acquired_) vkDestroySemaphore(dev, acquired_, nullptr);
    acquired_ = VK_NULL_HANDLE;
    compositePipeline_.reset();
    compositeLayout_.reset();
    compositeSetLayout_.reset();
    descriptorPool_.reset();
    imguiPool_.reset();
    nearest_.reset();
    framePool_.reset();
    frameFence_.reset();
    queries_.reset();
    windowReadback_ = Buffer{};
    texA_ = Texture{};
    texB_ = Texture{};
    if (surface_) vkDestroySurfaceKHR(ctx_->instance(), surface_, nullptr);
    surface_ = VK_NULL_HANDLE;
  }
  if (gpu_) {
    // Every validation message seen in this run, again at the end: a test reads stderr.
    gpu_.reset();
    ctx_ = nullptr;
  }
  if (window_) glfwDestroyWindow(window_);
  window_ = nullptr;
  glfwTerminate();
}

// ---------------------------------------------------------------------------------------------
// Scene and settings

void Viewer::loadInput(const std::string& path) {
  if (path.empty()) {
    docA_ = json{{"gltf", "-"}};  // "-": no model (the parser needs a non-empty path)
    scenePath_.clear();
  } else if (isSceneFile(path)) {
    (void)loadSceneFile(path);  // the file's own errors, with their file and field
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    docA_ = json::parse(text.str());
    scenePath_ = path;
  } else if (isModel(path)) {
    docA_ = json{{"gltf", fs::absolute(path).string()}};
    scenePath_.clear();
  } else if (isEnvMap(path)) {
    setEnvMap(path);
    docA_ = json{{"gltf", "-"}};  // "-": no model (the parser needs a non-empty path)
    scenePath_.clear();
  } else {
    throw InputError(path, "",
                     "unsupported input \"" + lowerExt(path) +
                         "\": expected a scene file (.json), a glTF (.gltf, .glb) or an "
                         "environment map (.hdr, .exr, .png)");
  }
  for (const std::string& o : opt_.overrides) applySet(docA_, o);
  docB_ = docA_;
  ++docVersion_;
  if (!parseDocs()) throw InputError(scenePath_, "", settingsError_);
  reloadScene();
  if (!sceneError_.empty()) throw InputError(fileA_.gltfPath, "", sceneError_);
  std::vector<fs::path> watched;
  if (!scenePath_.empty()) watched.emplace_back(scenePath_);
  if (!fileA_.gltfPath.empty()) watched.emplace_back(fileA_.gltfPath);
  sceneWatch_.setPaths(watched);
  sceneWatch_.changed();
}

// Loads an environment map for display: lat-long as it is, other types resampled to lat-long by
// the CPU reference's conversion (ref::convertEnv, one bilinear tap per texel) at a face size that
// keeps the source's angular resolution.
void Viewer::setEnvMap(const std::string& path) {
  EnvMap e = readEnvMap(path);
  if (e.faces.empty()) throw InputError(path, "", "environment map has no image");
  if (e.type == EnvMapType::LatLong) {
    envImage_ = e.faces.front();
  } else {
    const int size = std::max(e.faces.front().height, e.faces.front().width / 2);
    envImage_ = ref::convertEnv(e, EnvMapType::LatLong, std::max(size, 1)).faces.front();
  }
  env_ = std::move(e);
  envPath_ = path;
  showEnv_ = true;
  dirty_ = true;
}

// (Re)loads the glTF of settings set A; keeps the previous scene on error.
void Viewer::reloadScene() {
  const std::string gltf = fileA_.gltfPath;
  sceneError_.clear();
  if (gltf.empty() || gltf == "-") {
    scene_ = std::make_shared<Scene>();
  } else {
    try {
      scene_ = std::make_shared<Scene>(loadGltf(gltf));
    } catch (const std::exception& e) {
      sceneError_ = e.what();
      return;
    }
  }
  loadedGltf_ = gltf;
  resetCamera();
  dirty_ = true;
}

// Parses both documents when they changed; on error keeps the last good settings.
bool Viewer::parseDocs() {
  if (parsedVersion_ == docVersion_) return settingsError_.empty();
  parsedVersion_ = docVersion_;
  try {
    SceneFile a = parseSceneFile(docA_.dump(), scenePath_);
    SceneFile b = parseSceneFile(docB_.dump(), scenePath_);
    fileA_ = std::move(a);
    fileB_ = std::move(b);
    settingsError_.clear();
    dirty_ = true;
    return true;
  } catch (const InputError& e) {
    settingsError_ = e.what();
    return false;
  }
}

RenderSettings Viewer::withCamera(RenderSettings s) const {
  if (cameraOverride_) {
    s.camera.position = orbit_.eye();
    s.camera.target = orbit_.target;
    s.camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
    s.camera.index.reset();
  }
  return s;
}

void Viewer::resetCamera() {
  cameraOverride_ = false;
  const RenderSettings& s = fileA_.settings;
  glm::vec3 target = s.camera.target;
  if (!s.camera.position) {
    const Aabb b = worldBounds(*scene_);
    target = b.valid() ? (b.min + b.max) * 0.5f : glm::vec3(0.0f);
  }
  glm::vec3 eye = target + glm::vec3(0.0f, 0.0f, 3.0f);
  try {
    eye = resolveView(*scene_, s).eye;
  } catch (const std::exception&) {
    // An empty scene has nothing to frame: keep the default pose.
  }
  orbit_ = OrbitCamera::lookingAt(eye, target);
}

std::string Viewer::whyNot(const std::string& path, const json& value) {
  if (whyNotVersion_ != docVersion_) {
    whyNotCache_.clear();
    whyNotVersion_ = docVersion_;
  }
  const std::string key = path + "=" + value.dump();
  const auto it = whyNotCache_.find(key);
  if (it != whyNotCache_.end()) return it->second;
  json doc = editB_ ? docB_ : docA_;
  jsonSet(doc, path, value);
  std::string why;
  try {
    const SceneFile f = parseSceneFile(doc.dump(), scenePath_);
    gpu_->checkSupported(f.settings);
  } catch (const InputError& e) {
    why = e.what();
    // The message names the scene file first; the panel shows the field and the reason only.
    const std::string prefix = scenePath_.empty() ? "" : scenePath_ + ": ";
    if (!prefix.empty() && why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
  }
  whyNotCache_[key] = why;
  return why;
}

// ---------------------------------------------------------------------------------------------
// Per frame

void Viewer::pollWatches() {
  const auto now = std::chrono::steady_clock::now();
  if (now - lastPoll_ < std::chrono::milliseconds(100)) return;
  lastPoll_ = now;
  if (shaderWatch_.changed()) {
    // Every shader of the folder must compile before anything is swapped: a broken file keeps
    // the last good pipelines running (the renderer's and the composite pass's).
    const auto t0 = std::chrono::steady_clock::now();
    std::string err = compileAllShaders(gpu_->shaderDir(), gpu_->cacheDir());
    if (err.empty()) {
      try {
        gpu_->reloadShaders();
        createComposite();
      } catch (const std::exception& e) {
        err = e.what();
      }
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (err.empty()) {
      ++shaderGeneration_;
      shaderError_.clear();
      dirty_ = true;
      std::cout << "moire: shaders reloaded (generation " << shaderGeneration_ << ", "
                << static_cast<int>(ms) << " ms)" << std::endl;
    } else if (err != shaderError_) {
      shaderError_ = err;
      std::cerr << "moire: shader error (keeping the last good pipelines): " << err << std::endl;
    }
  }
  if (sceneWatch_.changed()) {
    if (!scenePath_.empty()) {
      try {
        (void)loadSceneFile(scenePath_);
        std::ifstream in(scenePath_, std::ios::binary);
        std::stringstream text;
        text << in.rdbuf();
        json doc = json::parse(text.str());
        for (const std::string& o : opt_.overrides) applySet(doc, o);
        docA_ = doc;
        ++docVersion_;
        sceneError_.clear();
        ++sceneReloads_;
        std::cout << "moire: scene file reloaded" << std::endl;
      } catch (const std::exception& e) {
        sceneError_ = e.what();
        std::cerr << "moire: scene reload failed (keeping the last good scene): " << e.what()
                  << std::endl;
      }
    }
    if (sceneError_.empty() && parseDocs()) reloadScene();
  }
}

// The command file (tests and scripts drive the viewer through it): one command per line.
void Viewer::pollCommands() {
  if (opt_.commandFile.empty()) return;
  std::error_code ec;
  if (!fs::exists(opt_.commandFile, ec)) return;
  std::ifstream in(opt_.commandFile);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  in.close();
  fs::remove(opt_.commandFile, ec);
  for (const std::string& l : lines) {
    std::istringstream s(l);
    std::string c;
    s >> c;
    std::string rest;
    std::getline(s, rest);
    rest.erase(0, rest.find_first_not_of(' '));
    if (c == "quit") {
      quit_ = true;
    } else if (c == "screenshot") {
      // Written after this frame's render, so it shows every change made before it.
      pendingShots_.push_back(rest);
    } else if (c == "screenshot-window") {
      wantWindowShot_ = true;
      windowShotPath_ = rest;
    } else if (c == "resize") {
      int w = 0, h = 0;
      std::istringstream(rest) >> w >> h;
      if (w > 0 && h > 0) glfwSetWindowSize(window_, w, h);
    } else if (c == "set") {
      try {
        applySet(editB_ ? docB_ : docA_, rest);
        ++docVersion_;
      } catch (const std::exception& e) {
        settingsError_ = e.what();
      }
    } else if (c == "view") {
      view_ = rest == "wipe"   ? ViewMode::Wipe
              : rest == "heat" ? ViewMode::Heat
              : rest == "b"    ? ViewMode::B
                               : ViewMode::A;
      dirty_ = true;  // B is rendered only while a view needs it
    } else if (c == "compare") {
      setBSource(rest == "cpu" ? BSource::CpuReference : BSource::SettingsB);
    } else if (c == "setb") {
      try {
        applySet(docB_, rest);
        ++docVersion_;
      } catch (const std::exception& e) {
        settingsError_ = e.what();
      }
    } else if (c == "wipe") {
      wipe_ = std::stof(rest);
    } else if (c == "cursor") {
      double x = 0, y = 0;
      std::istringstream(rest) >> x >> y;
      glfwSetCursorPos(window_, x, y);
      ImGui::GetIO().MousePos = ImVec2(static_cast<float>(x), static_cast<float>(y));
      cursorOverride_ = ImVec2(static_cast<float>(x), static_cast<float>(y));
    } else if (c == "orbit" || c == "pan" || c == "zoom") {
      // The mouse's camera moves, by the same functions (pixels, or scroll steps for zoom).
      float a = 0, b = 0;
      std::istringstream(rest) >> a >> b;
      if (c == "orbit") orbit_.orbit(a, b);
      if (c == "pan") orbit_.pan(a, b, imageRect_[3], fileA_.settings.camera.fovDegrees);
      if (c == "zoom") orbit_.zoom(a);
      cameraOverride_ = true;
      dirty_ = true;
    } else if (c == "present-mode" || c == "vsync") {
      // vsync on: FIFO (always offered); off: as --no-vsync; or a mode by name. Rebuilds.
      const std::string want = c == "vsync" ? (rest == "off" ? noVsyncMode() : "fifo") : rest;
      bool found = false;
      for (VkPresentModeKHR m : presentModes_)
        if (want == presentModeName(m)) {
          presentMode_ = m;
          found = true;
        }
      if (found)
        recreate_ = true;
      else
        std::cerr << "moire: present mode \"" << want << "\" is not offered" << std::endl;
    } else if (c == "continuous") {
      continuous_ = rest != "off";
    } else if (c == "reset-camera") {
      resetCamera();
      dirty_ = true;
    } else if (c == "drop") {
      drop(rest);
    } else if (c == "lens") {
      lens_ = rest != "off";
    } else {
      std::cerr << "moire: unknown viewer command \"" << l << "\"" << std::endl;
    }
  }
}

void Viewer::handleInput() {
  ImGuiIO& io = ImGui::GetIO();
  // Screenshot keys (edge-triggered): F12 the exact frame as PNG, Shift+F12 as EXR,
  // Ctrl+F12 the whole window (panel included) as PNG.
  const bool f12 = glfwGetKey(window_, GLFW_KEY_F12) == GLFW_PRESS;
  if (f12 && !prevKeys_[0]) {
    const bool shift = glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS;
    const bool ctrl = glfwGetKey(window_, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS;
    const std::string base = "moire-" + std::to_string(frame_);
    if (ctrl) {
      wantWindowShot_ = true;
      windowShotPath_ = base + "-window.png";
    } else {
      writeRenderScreenshot(base + (shift ? ".exr" : ".png"));
    }
  }
  prevKeys_[0] = f12;
  const bool f1 = glfwGetKey(window_, GLFW_KEY_F1) == GLFW_PRESS;
  if (f1 && !prevKeys_[1]) opt_.panel = !opt_.panel;
  prevKeys_[1] = f1;
  const bool l = glfwGetKey(window_, GLFW_KEY_L) == GLFW_PRESS && !io.WantCaptureKeyboard;
  if (l && !prevKeys_[2]) lens_ = !lens_;
  prevKeys_[2] = l;

  if (io.WantCaptureMouse) return;
  // ImGui's mouse is in window coordinates, the image rectangle in framebuffer pixels.
  const ImVec2 m(io.MousePos.x * io.DisplayFramebufferScale.x,
                 io.MousePos.y * io.DisplayFramebufferScale.y);
  const bool inImage = m.x >= imageRect_[0] && m.y >= imageRect_[1] &&
                       m.x < imageRect_[0] + imageRect_[2] && m.y < imageRect_[1] + imageRect_[3];
  bool moved = false;
  const bool shift = io.KeyShift;
  if (io.MouseDown[0] && !shift && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
    orbit_.orbit(io.MouseDelta.x, io.MouseDelta.y);
    moved = true;
  } else if ((io.MouseDown[1] || io.MouseDown[2] || (io.MouseDown[0] && shift)) &&
             (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
    orbit_.pan(io.MouseDelta.x, io.MouseDelta.y, imageRect_[3], fileA_.settings.camera.fovDegrees);
    moved = true;
  }
  if (inImage && io.MouseWheel != 0.0f) {
    orbit_.zoom(io.MouseWheel);
    moved = true;
  }
  if (moved) {
    cameraOverride_ = true;
    dirty_ = true;
  }
}

void Viewer::buildPanel() {
  if (!opt_.panel) return;
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(
      kPanelWidth, static_cast<float>(extent_.height) / ImGui::GetIO().DisplayFramebufferScale.y));
  ImGui::Begin("moire", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const DeviceCaps& caps = gpu_->caps();
  ImGui::TextWrapped("%s (%s)", caps.name.c_str(), caps.deviceType.c_str());

  // Timing: frame time over the last frames, the renderer's passes (GPU timestamps), the
  // viewer's own composite + ImGui pass.
  if (ImGui::CollapsingHeader("Timing", ImGuiTreeNodeFlags_DefaultOpen)) {
    double sum = 0.0, worst = 0.0;
    for (double v : frameMs_) {
      sum += v;
      worst = std::max(worst, v);
    }
    const double avg = frameMs_.empty() ? 0.0 : sum / static_cast<double>(frameMs_.size());
    ImGui::Text("frame %.2f ms avg, %.2f ms max (%zu frames)", avg, worst, frameMs_.size());
    ImGui::Text("render (host) %.2f ms", renderMs_);
    for (const PassTime& p : passTimes_) ImGui::Text("  gpu %-14s %7.3f ms", p.pass.c_str(), p.ms);
    ImGui::Text("  gpu %-14s %7.3f ms", "composite+ui", compositeMs_);
    ImGui::Text("present %s, swapchain %ux%u (%d builds)", presentModeName(presentMode_),
                extent_.width, extent_.height, recreations_);
    if (ImGui::BeginCombo("present mode", presentModeName(presentMode_))) {
      for (VkPresentModeKHR pm : presentModes_)
        if (ImGui::Selectable(presentModeName(pm), pm == presentMode_) && pm != presentMode_) {
          presentMode_ = pm;
          recreate_ = true;
        }
      ImGui::EndCombo();
    }
    ImGui::Checkbox("render every frame", &continuous_);
  }

  if (ImGui::CollapsingHeader("Compare / lens", ImGuiTreeNodeFlags_DefaultOpen)) {
    const int v0 = static_cast<int>(view_);
    int v = v0;
    ImGui::RadioButton("A", &v, 0);
    ImGui::SameLine();
    ImGui::RadioButton("wipe A|B", &v, 1);
    ImGui::SameLine();
    ImGui::RadioButton("heat |A-B|", &v, 2);
    ImGui::SameLine();
    ImGui::RadioButton("B", &v, 3);
    view_ = static_cast<ViewMode>(v);
    if (v != v0) dirty_ = true;
    int b = static_cast<int>(bSource_);
    ImGui::Text("B is");
    ImGui::SameLine();
    ImGui::RadioButton("settings set B", &b, 0);
    ImGui::SameLine();
    ImGui::RadioButton("CPU reference", &b, 1);
    setBSource(static_cast<BSource>(b));
    if (bSource_ == BSource::CpuReference) {
      if (cpu_ && cpu_->busy())
        ImGui::TextColored(ImVec4(1, 1, 0.4f, 1), "CPU reference rendering...");
      else if (!cpuError_.empty())
        ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "CPU reference: %s", cpuError_.c_str());
      else if (haveB_)
        ImGui::Text("CPU reference ready (%.0f ms)", cpuMs_);
    }
    ImGui::SliderFloat("wipe", &wipe_, 0.0f, 1.0f);
    ImGui::SliderFloat("heat scale", &heatScale_, 0.001f, 1.0f, "%.3f",
                       ImGuiSliderFlags_Logarithmic);
    ImGui::Checkbox("pixel lens (L)", &lens_);
    ImGui::SameLine();
    ImGui::SliderInt("zoom", &lensZoom_, 4, 16);
    if (ImGui::Button("reset camera")) {
      resetCamera();
      dirty_ = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("screenshot (F12)"))
      writeRenderScreenshot("moire-" + std::to_string(frame_) + ".png");
    if (env_) {
      if (ImGui::Checkbox("show environment map", &showEnv_)) dirty_ = true;
      ImGui::SameLine();
      ImGui::TextDisabled("%s", fs::path(envPath_).filename().string().c_str());
    }
  }

  if (ImGui::CollapsingHeader("Shaders / scene", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::TextWrapped("shaders: %s (generation %d)", gpu_->shaderDir().c_str(), shaderGeneration_);
    if (!shaderError_.empty())
      ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", shaderError_.c_str());
    ImGui::TextWrapped("scene: %s",
                       scenePath_.empty() ? fileA_.gltfPath.c_str() : scenePath_.c_str());
    for (const std::string* e : {&sceneError_, &settingsError_, &renderError_})
      if (!e->empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", e->c_str());
    if (!lastMessage_.empty()) ImGui::TextWrapped("%s", lastMessage_.c_str());
  }

  if (ImGui::CollapsingHeader("Settings", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::Text("editing");
    ImGui::SameLine();
    int e = editB_ ? 1 : 0;
    ImGui::RadioButton("set A", &e, 0);
    ImGui::SameLine();
    ImGui::RadioButton("set B", &e, 1);
    if ((e == 1) != editB_) {
      editB_ = e == 1;
      ++docVersion_;  // the why-not cache answers for the set being edited
    }
    ImGui::SameLine();
    if (ImGui::Button("B = A")) {
      docB_ = docA_;
      ++docVersion_;
    }
    json& doc = editB_ ? docB_ : docA_;
    const WhyNot why = [this](const std::string& p, const json& v) { return whyNot(p, v); };
    bool changed = schemaWidgets(doc, schema_, "render.", why);
    if (ImGui::TreeNode("image, camera, light")) {
      changed |= schemaWidgets(doc, schema_, "image.", why);
      changed |= schemaWidgets(doc, schema_, "camera.", why);
      changed |= schemaWidgets(doc, schema_, "light.", why);
      changed |= schemaWidgets(doc, schema_, "background", why);
      ImGui::TreePop();
    }
    if (changed) ++docVersion_;
  }
  ImGui::End();
}

void Viewer::renderImages() {
  const bool parsed = parseDocs();
  if (!dirty_ && !continuous_) return;
  dirty_ = false;
  if (!parsed && fileA_.path.empty() && fileA_.gltfPath.empty() && !scene_) return;
  const RenderSettings sa = withCamera(fileA_.settings);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (showEnv_ && env_) {
      imageA_ = envImage_;
      passTimes_.clear();
    } else {
      imageA_ = gpu_->render(*scene_, sa);
      passTimes_ = gpu_->lastPassTimes();
    }
    renderError_.clear();
  } catch (const std::exception& e) {
    renderError_ = e.what();
    return;
  }
  renderMs_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ensureTexture(texA_, static_cast<uint32_t>(imageA_.width), static_cast<uint32_t>(imageA_.height),
                "viewer: image A");
  std::memcpy(texA_.staging.mapped, imageA_.pixels.data(), imageA_.pixels.size() * sizeof(float));
  texA_.pending = true;

  const bool wantB = view_ != ViewMode::A;
  if (!wantB) return;
  if (bSource_ == BSource::SettingsB) {
    try {
      imageB_ = gpu_->render(*scene_, withCamera(fileB_.settings));
      haveB_ = true;
    } catch (const std::exception& e) {
      renderError_ = std::string("set B: ") + e.what();
      haveB_ = false;
    }
  } else {
    // The reference sees exactly the settings A was rendered with.
    const std::string key =
        json(sa.camera.position ? std::vector<float>{sa.camera.position->x, sa.camera.position->y,
                                                     sa.camera.position->z}
                                : std::vector<float>{})
            .dump() +
        docA_.dump() + std::to_string(reinterpret_cast<uintptr_t>(scene_.get()));
    if (key != cpuKey_) {
      if (!cpu_) cpu_ = std::make_unique<CpuWorker>(opt_.cpuThreads);
      cpuKey_ = key;
      cpuJob_ = cpu_->request(scene_, sa);
      haveB_ = false;
    }
    return;  // B arrives later (renderImages is not waiting for it)
  }
  if (haveB_) {
    ensureTexture(texB_, static_cast<uint32_t>(imageB_.width),
                  static_cast<uint32_t>(imageB_.height), "viewer: image B");
    std::memcpy(texB_.staging.mapped, imageB_.pixels.data(), imageB_.pixels.size() * sizeof(float));
    texB_.pending = true;
  }
}

bool Viewer::drawFrame(bool captureWindow) {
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
  for (Texture* t : {&texA_, &texB_}) {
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

  // The image's place: the area right of the panel, 1:1 when it fits, else scaled down to fit.
  const ImVec2 fbScale = ImGui::GetIO().DisplayFramebufferScale;  // window -> framebuffer
  const float areaX = opt_.panel ? kPanelWidth * fbScale.x : 0.0f;
  const float areaW = std::max(1.0f, static_cast<float>(extent_.width) - areaX);
  const float areaH = static_cast<float>(extent_.height);
  const float iw = static_cast<float>(texA_.image.width),
              ih = static_cast<float>(texA_.image.height);
  const float scale = std::min(1.0f, std::min(areaW / iw, areaH / ih));
  imageRect_[2] = std::max(1.0f, std::floor(iw * scale));
  imageRect_[3] = std::max(1.0f, std::floor(ih * scale));
  imageRect_[0] = areaX + std::floor((areaW - imageRect_[2]) * 0.5f);
  imageRect_[1] = std::floor((areaH - imageRect_[3]) * 0.5f);

  CompositePush pc{};
  std::copy(imageRect_, imageRect_ + 4, pc.rect);
  const ImVec2 mouse = cursorOverride_ ? *cursorOverride_
                                       : ImVec2(ImGui::GetIO().MousePos.x * fbScale.x,
                                                ImGui::GetIO().MousePos.y * fbScale.y);
  const bool lensOn =
      lens_ && (cursorOverride_ || !ImGui::GetIO().WantCaptureMouse) && mouse.x >= 0.0f;
  pc.lens[0] = mouse.x;
  pc.lens[1] = mouse.y;
  pc.lens[2] = lensRadius_;
  pc.lens[3] = lensOn ? static_cast<float>(lensZoom_) : 0.0f;
  const glm::vec4 bg = fileA_.settings.background;
  pc.background[0] = bg.r;
  pc.background[1] = bg.g;
  pc.background[2] = bg.b;
  pc.background[3] = 1.0f;
  const bool bReady = haveB_ && texB_.valid;
  pc.mode[0] = bReady ? static_cast<int32_t>(view_) : 0;
  pc.mode[1] = swapIsSrgb_ ? 1 : 0;  // the swapchain encodes: the shader writes linear values
  pc.params[0] = wipe_;
  pc.params[1] = heatScale_;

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
  vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, compositePipeline_.get());
  vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, compositeLayout_.get(), 0, 1,
                          &compositeSet_, 0, nullptr);
  vkCmdPushConstants(cmd_, compositeLayout_.get(), VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof pc, &pc);
  vkCmdDraw(cmd_, 3, 1, 0, 0);
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd_);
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
    const std::string path = windowShotPath_;
    writeImage(shot, path);
    lastMessage_ = "wrote " + path;
    std::cout << "moire: wrote " << path << std::endl;
  }
  return true;
}

void Viewer::writeRenderScreenshot(const std::string& path) {
  if (imageA_.width == 0) {
    std::cerr << "moire: no frame rendered yet; screenshot " << path << " not written" << std::endl;
    return;
  }
  try {
    writeImage(imageA_, path);  // linear float: EXR exact, PNG the same encode as `moire render`
    lastMessage_ = "wrote " + path;
    std::cout << "moire: wrote " << path << std::endl;
  } catch (const std::exception& e) {
    lastMessage_ = e.what();
    std::cerr << "moire: error: " << e.what() << std::endl;
  }
}

void Viewer::writeStatus() {
  if (opt_.statusFile.empty()) return;
  int fw = 0, fh = 0, ww = 0, wh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  glfwGetWindowSize(window_, &ww, &wh);
  json passes = json::array();
  for (const PassTime& p : passTimes_) passes.push_back({{"pass", p.pass}, {"ms", p.ms}});
  json s = {{"frame", frame_},
            {"shader_generation", shaderGeneration_},
            {"shader_error", shaderError_},
            {"scene_error", sceneError_},
            {"settings_error", settingsError_},
            {"render_error", renderError_},
            {"swapchain", {extent_.width, extent_.height}},
            {"swapchain_builds", recreations_},
            {"framebuffer", {fw, fh}},
            {"present_mode", presentModeName(presentMode_)},
            {"frame_ms", frameMs_.empty() ? 0.0 : frameMs_.back()},
            {"frame_ms_avg", frameAverage()},
            {"render_ms", renderMs_},
            {"composite_ms", compositeMs_},
            {"passes", passes},
            {"image", {imageA_.width, imageA_.height}},
            {"scene", scenePath_},
            {"scene_reloads", sceneReloads_},
            {"gltf", loadedGltf_},
            {"showing_environment", showEnv_ && env_.has_value()},
            {"camera_eye", {orbit_.eye().x, orbit_.eye().y, orbit_.eye().z}},
            {"cpu_reference_ready", haveB_ && bSource_ == BSource::CpuReference},
            {"validation", gpu_->validationEnabled()},
            {"validation_messages", gpu_->validationMessages().size()},
            {"unsupported", unsupported()}};
  writeTextAtomically(opt_.statusFile, s.dump(1) + "\n");
}

// Every option the panel greys out for the current settings, with the reason (what the panel
// shows as tooltip), for the status file. Recomputed when the document changes.
json Viewer::unsupported() {
  json& cached = unsupported_;
  if (unsupportedVersion_ == docVersion_) return cached;
  unsupportedVersion_ = docVersion_;
  cached = json::array();
  for (const SceneFieldInfo& f : schema_) {
    std::vector<json> options;
    if (!f.names.empty())
      options.assign(f.names.begin(), f.names.end());
    else if (!f.oneOf.empty())
      options.assign(f.oneOf.begin(), f.oneOf.end());
    else if (f.type == SceneFieldInfo::Type::Bool)
      options = {json(true)};
    for (const json& o : options)
      if (const std::string why = whyNot(f.path, o); !why.empty())
        cached.push_back({{"field", f.path}, {"value", o}, {"reason", why}});
  }
  return cached;
}

// Resizes the window through sizes that grow, shrink and change the aspect, hides and shows it,
// and checks after each step that the swapchain follows the framebuffer. Prints one line a step.
int Viewer::resizeTest() {
  int fails = 0;
  auto settle = [&](int w, int h) {
    // The X server answers the resize asynchronously: pump events and frames until the
    // framebuffer and the swapchain both have the new size (bounded: 3 s).
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    int fw = 0, fh = 0;
    while (std::chrono::steady_clock::now() < until) {
      glfwPollEvents();
      ImGui_ImplVulkan_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      buildPanel();
      ImGui::Render();
      renderImages();
      drawFrame(false);
      ++frame_;
      glfwGetFramebufferSize(window_, &fw, &fh);
      if (fw == w && fh == h && extent_.width == static_cast<uint32_t>(w) &&
          extent_.height == static_cast<uint32_t>(h) && !recreate_)
        break;
    }
    const bool ok =
        extent_.width == static_cast<uint32_t>(w) && extent_.height == static_cast<uint32_t>(h);
    std::cout << "resize " << w << "x" << h << ": framebuffer " << fw << "x" << fh << ", swapchain "
              << extent_.width << "x" << extent_.height << (ok ? " ok" : " MISMATCH") << std::endl;
    if (!ok) ++fails;
  };
  int w0 = 0, h0 = 0;
  glfwGetWindowSize(window_, &w0, &h0);
  const int sizes[][2] = {{w0, h0}, {320, 240}, {1000, 700}, {257, 511}, {w0, h0}};
  for (const auto& s : sizes) {
    glfwSetWindowSize(window_, s[0], s[1]);
    settle(s[0], s[1]);
  }
  // Hidden (unmapped) and shown again: presenting must neither fail nor hang. A real minimise
  // (zero framebuffer) needs a window manager; drawFrame/createSwapchain skip frames then.
  glfwHideWindow(window_);
  for (int i = 0; i < 3; ++i) {
    glfwPollEvents();
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    ImGui::Render();
    drawFrame(false);
  }
  glfwShowWindow(window_);
  glfwIconifyWindow(window_);
  glfwRestoreWindow(window_);
  settle(w0, h0);
  std::cout << "resize test: " << recreations_ << " swapchain builds, " << fails << " mismatches"
            << std::endl;
  return fails == 0 ? 0 : 1;
}

// A finished CPU reference render becomes image B when it is the one asked for last.
void Viewer::takeCpuResult() {
  if (!cpu_) return;
  if (auto r = cpu_->take(); r && r->job == cpuJob_) {
    cpuError_ = r->error;
    cpuMs_ = r->ms;
    if (r->error.empty()) {
      imageB_ = std::move(r->image);
      haveB_ = true;
      ensureTexture(texB_, static_cast<uint32_t>(imageB_.width),
                    static_cast<uint32_t>(imageB_.height), "viewer: image B");
      std::memcpy(texB_.staging.mapped, imageB_.pixels.data(),
                  imageB_.pixels.size() * sizeof(float));
      texB_.pending = true;
    }
  }
}

int Viewer::run() {
  // Window size: the image (scene's image.width/height) plus the panel, unless given.
  {
    SceneFile probe;
    if (isSceneFile(opt_.input))
      probe = loadSceneFile(opt_.input, opt_.overrides);
    else if (isModel(opt_.input))
      probe = sceneFileForGltf(opt_.input, opt_.overrides);
    const int w = opt_.windowWidth > 0
                      ? opt_.windowWidth
                      : probe.settings.width + (opt_.panel ? static_cast<int>(kPanelWidth) : 0);
    const int h = opt_.windowHeight > 0 ? opt_.windowHeight
                                        : std::max(probe.settings.height, opt_.panel ? 600 : 1);
    initWindow(w, h);
  }
  initVulkan();
  loadInput(opt_.input);
  initImgui();
  shaderWatch_.setPaths({fs::path(gpu_->shaderDir())});
  shaderWatch_.changed();

  if (opt_.resizeTest) {
    const int rc = resizeTest();
    return rc;
  }

  const auto start = std::chrono::steady_clock::now();
  lastFrame_ = start;
  while (!quit_ && !glfwWindowShouldClose(window_)) {
    // Idle (nothing to render or upload, no script driving it): sleep until an event, waking
    // every 50 ms for the file watches and the CPU reference, instead of spinning a core that
    // the reference thread could use. A few frames after each wake let ImGui settle.
    const bool busy = dirty_ || continuous_ || texA_.pending || texB_.pending || opt_.frames > 0 ||
                      !opt_.commandFile.empty() || settleFrames_ > 0;
    if (busy) {
      glfwPollEvents();
      if (settleFrames_ > 0) --settleFrames_;
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      glfwWaitEventsTimeout(0.05);
      const bool event = std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(45);
      pollWatches();
      takeCpuResult();
      if (!event && !dirty_ && !texA_.pending && !texB_.pending) continue;
      settleFrames_ = 3;
    }
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    if (fw == 0 || fh == 0) {
      // Minimised: nothing to present; wake on events (bounded so watches keep running).
      glfwWaitEventsTimeout(0.1);
      pollWatches();
      continue;
    }
    if (opt_.timeoutSeconds > 0 && std::chrono::steady_clock::now() - start >
                                       std::chrono::duration<double>(opt_.timeoutSeconds)) {
      std::cerr << "moire: error: --timeout " << opt_.timeoutSeconds << " s reached" << std::endl;
      return 2;
    }
    pollWatches();
    pollCommands();
    processDrops();
    takeCpuResult();
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handleInput();
    buildPanel();
    ImGui::Render();
    renderImages();
    for (const std::string& p : pendingShots_) writeRenderScreenshot(p);
    pendingShots_.clear();

    const bool last = opt_.frames > 0 && frame_ + 1 >= opt_.frames;
    bool capture = wantWindowShot_;
    if (last && !opt_.screenshotWindow.empty()) {
      capture = true;
      windowShotPath_ = opt_.screenshotWindow;
    }
    if (!drawFrame(capture)) continue;  // swapchain rebuilt or minimised: try again
    if (capture) wantWindowShot_ = false;
    ++frame_;
    const auto now = std::chrono::steady_clock::now();
    frameMs_.push_back(std::chrono::duration<double, std::milli>(now - lastFrame_).count());
    if (frameMs_.size() > 120) frameMs_.pop_front();
    lastFrame_ = now;
    writeStatus();
    if (last) break;
  }
  if (!opt_.screenshot.empty()) writeRenderScreenshot(opt_.screenshot);
  if (!renderError_.empty()) {
    std::cerr << "moire: error: " << renderError_ << std::endl;
    return 2;
  }
  return 0;
}

}  // namespace

int run(const ViewerOptions& options) {
  Viewer v(options);
  return v.run();
}

}  // namespace moire::viewer

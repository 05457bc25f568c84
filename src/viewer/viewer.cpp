// `moire view`: the application side — window, scene and settings, panel, hot reload, compare,
// lens, screenshots, status and command files. The swapchain and the composite pass are
// viewer/presenter.cpp.
//
// Frame structure:
//   1. events, file watches (shaders, scene), command file
//   2. ImGui panel -> edits of the scene document (JSON) -> re-parse by io/scene_file
//   3. when something changed (or every frame with "render every frame"): A by
//      GpuRenderer::submitFrame without readback, presented from the renderer's display image (two
//      frames in flight when rendering every frame: frame N renders while N-1 is shown); B for an
//      A/B compare by GpuRenderer::render; the CPU reference on its own thread, shown when it
//      arrives
//   4. Presenter::draw, one command buffer: uploads of host images (B, frames made on the host)
//      into sampled float images, composite (wipe / heat map / lens) + ImGui into the swapchain
//      image, optional copy of it for --screenshot-window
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
#include "gpu/gpu_renderer_internals.hpp"
#include "gpu/memory_stats.hpp"
#include "gpu/resources.hpp"
#include "gpu/shader_compiler.hpp"
#include "gpu/vk_context.hpp"
#include "io/envmap_io.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "ref/envmap.hpp"
#include "ref/ibl.hpp"
#include "viewer/cpu_worker.hpp"
#include "viewer/material_panel.hpp"
#include "viewer/orbit_camera.hpp"
#include "viewer/presenter.hpp"
#include "viewer/schema_panel.hpp"
#include "viewer/shader_watch.hpp"

namespace moire::viewer {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace moire::gpu;

namespace {

constexpr float kPanelWidth = 400.0f;

enum class ViewMode { A = 0, Wipe = 1, Heat = 2, B = 3 };
// B: the settings of set B on the GPU, the CPU reference with A's settings, or the ground truth
// of A's settings: the CPU reference's k x k FSAA, what `moire procedural-quality` and the AA
// studies judge against (ref renderAaGroundTruth).
enum class BSource { SettingsB = 0, CpuReference = 1, GroundTruth = 2 };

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

  // Scene and settings.
  void loadInput(const std::string& path);
  void reloadScene();
  void setEnvMap(const std::string& path);
  ImageF envDisplay();
  bool parseDocs();
  RenderSettings withCamera(RenderSettings s) const;
  void resetCamera();
  std::string whyNot(const std::string& path, const json& value);

  // Per frame.
  void pollWatches();
  void pollCommands();
  void processDrops();
  void takeCpuResult();
  void setBSource(BSource b) {
    if (b == bSource_) return;
    bSource_ = b;
    haveB_ = false;  // the B image on hand belongs to the other source
    cpuKey_.clear();
    dirty_ = true;
  }
  // A's settings as the ground truth renders them: k x k FSAA, no post pass.
  RenderSettings truthSettings(RenderSettings s) const {
    s.aa = AaSettings{};
    s.aa.method = AaMethod::Fsaa;
    s.aa.fsaaFactor = truthSamples_;
    s.post = PostSettings{};
    return s;
  }
  void handleInput();
  void buildPanel();
  void renderImages();
  RenderSettings nextTaaFrame(RenderSettings s);
  void renderA(const RenderSettings& sa);
  void showA(ImageF host);
  bool drawFrame(bool captureWindow);
  void writeStatus();
  double frameAverage() const {
    double sum = 0.0;
    for (double v : frameMs_) sum += v;
    return frameMs_.empty() ? 0.0 : sum / static_cast<double>(frameMs_.size());
  }
  json unsupported();
  void writeRenderScreenshot(const std::string& path);
  int resizeTest();

  ViewerOptions opt_;
  // Declared first, destroyed last (shutdown() destroys everything else explicitly first).
  std::unique_ptr<GpuRenderer> gpu_;
  VkContext* ctx_ = nullptr;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<Presenter> presenter_;  // after gpu_: destroyed before the device
  OwnedDescriptorPool imguiPool_;
  bool imguiReady_ = false;
  std::vector<std::string> pendingShots_;  // `screenshot` commands of this frame
  int sceneReloads_ = 0;
  int sceneLoads_ = 0;    // every load of the glTF (the first, file changes, materials edits)
  int settleFrames_ = 3;  // frames drawn after an event before the loop sleeps again

  // Scene state.
  std::string scenePath_;  // the scene file ("" for a glTF or nothing)
  json docA_, docB_;       // the scene documents of settings sets A and B
  uint64_t docVersion_ = 1, parsedVersion_ = 0;
  SceneFile fileA_, fileB_;
  std::shared_ptr<Scene> scene_ = std::make_shared<Scene>();
  std::string loadedGltf_;
  std::string loadedMaterials_;  // the materials block the scene was loaded with (JSON text)
  std::string sceneError_, settingsError_, renderError_;
  std::map<std::string, std::string> whyNotCache_;
  uint64_t whyNotVersion_ = 0;
  std::vector<SceneFieldInfo> schema_ = sceneFieldSchema();
  bool editB_ = false;
  std::optional<EnvMap> env_;  // a dropped environment map, shown by "view environment"
  ImageF envImage_;            // env_ as one lat-long image (converted when it is another type)
  // What "show environment map" shows: the map, or render.environment.lighting's irradiance,
  // specular level envLevel_ or split-sum table (the CPU reference's bake, ref::cachedIbl).
  int envShow_ = 0;
  int envLevel_ = 0;
  std::string envPath_;
  bool showEnv_ = false;

  // Camera.
  OrbitCamera orbit_;
  bool cameraOverride_ = false;

  // Rendering and compare.
  bool dirty_ = true;
  bool continuous_ = false;
  // render.post.method = taa: the frame of the sequence, and the settings it belongs to.
  int taaFrame_ = 0;
  uint64_t taaDoc_ = 0;
  ImageF imageA_, imageB_;
  // A is presented from the renderer's device image (no host copy) unless the frame had to be
  // made on the host (FSAA, emulated locations, bands): then imageA_ holds it.
  bool aOnDevice_ = false;
  uint64_t inFlightA_ = 0;  // "render every frame": the frame rendering while the last is shown
  bool haveB_ = false;
  ViewMode view_ = ViewMode::A;
  BSource bSource_ = BSource::SettingsB;
  int truthSamples_ = 8;  // BSource::GroundTruth: k x k samples per pixel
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
  std::vector<GpuPassTime> passTimes_;
  double renderMs_ = 0.0;
  int frame_ = 0;
  bool quit_ = false;
  bool wantWindowShot_ = false;
  std::string windowShotPath_;
  std::string lastMessage_;
  std::vector<std::string> drops_;
  std::optional<ImVec2> cursorOverride_;  // `cursor x y` command: the lens follows it
  uint64_t unsupportedVersion_ = 0;
  json unsupported_ = json::array();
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
// everything, an environment map is loaded and shown (as image A until "show environment map" is
// switched off) and lights the scene: both settings sets get it as render.environment.map with
// render.environment.lighting on and render.shading = pbr (docs/techniques/
// image-based-lighting.md); the panel's render.environment.lighting fields then tune it.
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
        const std::string abs = fs::absolute(p).string();
        for (nlohmann::json* doc : {&docA_, &docB_}) {
          jsonSet(*doc, "render.environment.map", abs);
          jsonSet(*doc, "render.environment.lighting.enabled", true);
          jsonSet(*doc, "render.shading", "pbr");
        }
        ++docVersion_;
        if (!parseDocs()) throw InputError(p, "render.environment.map", settingsError_);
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
  // Whole frames up to 512 MiB of targets (1080p MSAA 8x): a frame in bands is made on the host
  // and could not be presented from the device; the band budget exists to bound moire render's
  // peak RSS on lavapipe, where an interactive viewer holds the frame anyway.
  gpu_->setFrameBandBudget(uint64_t{512} << 20);
  gpu_->setProfiling(true);  // the panel shows the time of each pass (timestamp queries)
  ctx_ = &GpuRenderer::Internals::context(*gpu_);

  presenter_ = std::make_unique<Presenter>(*ctx_, window_, opt_.presentMode, opt_.vsync);
  presenter_->buildComposite(gpu_->shaderDir(), gpu_->cacheDir());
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
  ii.MinImageCount = std::max(presenter_->minImageCount(), 2u);
  ii.ImageCount = std::max(presenter_->imageCount(), ii.MinImageCount);
  ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  ii.CheckVkResultFn = checkImgui;
  if (!ImGui_ImplVulkan_Init(&ii, presenter_->renderPass()))
    throw DeviceError("Dear ImGui's Vulkan backend failed to initialise");
  imguiReady_ = true;
  presenter_->setImguiReady(true);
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
    presenter_.reset();
    imguiPool_.reset();
  }
  gpu_.reset();
  ctx_ = nullptr;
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

// The image "show environment map" shows (envShow_): the lat-long map, or a map of
// render.environment.lighting's bake for settings set A, resampled to lat-long (cubes) or as it
// is (the table: r = A, g = B, b = the diffuse Fresnel weight; x n.v, y roughness).
ImageF Viewer::envDisplay() {
  const EnvironmentSettings& es = fileA_.settings.environment;
  if (envShow_ == 0 || !es.map) return envImage_;
  const auto m =
      ref::cachedIbl(es.map, es.lighting, static_cast<int>(std::thread::hardware_concurrency()));
  if (envShow_ == 3) return m->lut;
  const EnvMap& cube = envShow_ == 1
                           ? m->irradiance
                           : m->specular[static_cast<size_t>(std::clamp(
                                 envLevel_, 0, static_cast<int>(m->specular.size()) - 1))];
  const int size = std::max(16, cube.faces.front().width);
  return ref::convertEnv(cube, EnvMapType::LatLong, size).faces.front();
}

// (Re)loads the glTF of settings set A; keeps the previous scene on error.
void Viewer::reloadScene() {
  const std::string gltf = fileA_.gltfPath;
  sceneError_.clear();
  if (gltf.empty() || gltf == "-") {
    scene_ = std::make_shared<Scene>();
  } else {
    try {
      scene_ = std::make_shared<Scene>(loadGltf(gltf, fileA_.materials));
    } catch (const std::exception& e) {
      sceneError_ = e.what();
      return;
    }
  }
  loadedGltf_ = gltf;
  loadedMaterials_ = fileA_.materials.json;
  ++sceneLoads_;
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
    // The materials block is applied when the glTF loads: a change there reloads it.
    if (!loadedGltf_.empty() && fileA_.materials.json != loadedMaterials_) reloadScene();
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
        presenter_->buildComposite(gpu_->shaderDir(), gpu_->cacheDir());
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
      // "compare truth [k]": the ground truth, k x k samples per pixel (2 to 16).
      if (rest.rfind("truth", 0) == 0) {
        int k = truthSamples_;
        std::istringstream(rest.substr(5)) >> k;
        if (k != truthSamples_) cpuKey_.clear();
        truthSamples_ = std::clamp(k, 2, 16);
      }
      setBSource(rest == "cpu"                 ? BSource::CpuReference
                 : rest.rfind("truth", 0) == 0 ? BSource::GroundTruth
                                               : BSource::SettingsB);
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
      const std::string want =
          c == "vsync" ? (rest == "off" ? presenter_->noVsyncMode() : "fifo") : rest;
      if (!presenter_->setPresentMode(want))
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
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, static_cast<float>(presenter_->extent().height) /
                                                   ImGui::GetIO().DisplayFramebufferScale.y));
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
    for (const GpuPassTime& p : passTimes_)
      ImGui::Text("  gpu %-14s %7.3f ms", p.pass.c_str(), p.ms);
    ImGui::Text("  gpu %-14s %7.3f ms", "composite+ui", presenter_->compositeMs());
    const VkExtent2D e = presenter_->extent();
    const char* mode = presentModeName(presenter_->presentMode());
    ImGui::Text("present %s, swapchain %ux%u (%d builds)", mode, e.width, e.height,
                presenter_->builds());
    if (ImGui::BeginCombo("present mode", mode)) {
      for (VkPresentModeKHR pm : presenter_->presentModes())
        if (ImGui::Selectable(presentModeName(pm), pm == presenter_->presentMode()))
          presenter_->setPresentMode(presentModeName(pm));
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
    ImGui::RadioButton("ground truth (CPU reference, k x k FSAA)", &b, 2);
    setBSource(static_cast<BSource>(b));
    if (bSource_ == BSource::GroundTruth &&
        ImGui::SliderInt("truth k x k (CPU FSAA)", &truthSamples_, 2, 16))
      cpuKey_.clear();
    if (bSource_ != BSource::SettingsB) {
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
      if (showEnv_ && fileA_.settings.environment.map) {
        if (ImGui::Combo("show", &envShow_,
                         "map\0irradiance (bake)\0specular level (bake)\0split-sum table\0"))
          dirty_ = true;
        if (envShow_ == 2 &&
            ImGui::SliderInt(
                "level", &envLevel_, 0,
                iblSpecularLevels(fileA_.settings.environment.lighting.specularSize) - 1))
          dirty_ = true;
      }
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
    if (ImGui::TreeNode("materials: procedural, relief")) {
      changed |= materialWidgets(doc);
      ImGui::TreePop();
    }
    if (changed) ++docVersion_;
  }
  ImGui::End();
}

// A frame of A, rendered on the device and presented from there. With "render every frame" two
// frames are in flight: this frame renders while the one before it is shown (one frame of
// latency, the device never idle while the host records); otherwise the frame is shown at once.
void Viewer::renderA(const RenderSettings& sa) {
  if (!continuous_ && inFlightA_ != 0) gpu_->waitFrame(std::exchange(inFlightA_, 0));
  const uint64_t id = gpu_->submitFrame(*scene_, sa, false);
  if (!continuous_) {
    showA(gpu_->waitFrame(id));
    return;
  }
  const uint64_t previous = std::exchange(inFlightA_, id);
  if (previous != 0) showA(gpu_->waitFrame(previous));
}

// A completed frame: its pixels when it was made on the host, else the renderer's display image.
void Viewer::showA(ImageF host) {
  if (!host.empty()) {
    imageA_ = std::move(host);
    aOnDevice_ = false;
    presenter_->upload(0, imageA_);
    return;
  }
  const GpuRenderer::Internals::Display d = GpuRenderer::Internals::display(*gpu_);
  if (!d.view) return;
  aOnDevice_ = true;
  imageA_ = ImageF{};
  presenter_->showDevice(0, d.view, d.width, d.height);
}

// render.post.method = taa runs live: every presented frame is the next of the jitter sequence,
// resolved against the history (camera moves are reprojected; an edit of the settings starts a
// new history), so the viewer keeps rendering while it is on.
RenderSettings Viewer::nextTaaFrame(RenderSettings s) {
  if (s.post.method != PostMethod::Taa) return s;
  if (taaDoc_ != docVersion_) taaFrame_ = 0;
  taaDoc_ = docVersion_;
  s.frameIndex = taaFrame_++;
  dirty_ = true;
  return s;
}

void Viewer::renderImages() {
  const bool parsed = parseDocs();
  if (!dirty_ && !continuous_) return;
  dirty_ = false;
  if (!parsed && fileA_.path.empty() && fileA_.gltfPath.empty() && !scene_) return;
  const RenderSettings sa = nextTaaFrame(withCamera(fileA_.settings));
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (showEnv_ && env_) {
      if (inFlightA_ != 0) gpu_->waitFrame(std::exchange(inFlightA_, 0));
      imageA_ = envDisplay();
      aOnDevice_ = false;
      passTimes_.clear();
      presenter_->upload(0, imageA_);
    } else {
      renderA(sa);
      passTimes_ = gpu_->takePassTimes();  // the passes of the frames completed here
    }
    renderError_.clear();
  } catch (const std::exception& e) {
    renderError_ = e.what();
    inFlightA_ = 0;
    return;
  }
  renderMs_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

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
        docA_.dump() + std::to_string(reinterpret_cast<uintptr_t>(scene_.get())) + " " +
        std::to_string(static_cast<int>(bSource_)) + " " + std::to_string(truthSamples_);
    if (key != cpuKey_) {
      if (!cpu_) cpu_ = std::make_unique<CpuWorker>(opt_.cpuThreads);
      cpuKey_ = key;
      cpuJob_ = cpu_->request(scene_, bSource_ == BSource::GroundTruth ? truthSettings(sa) : sa);
      haveB_ = false;
    }
    return;  // B arrives later (renderImages is not waiting for it)
  }
  if (haveB_) presenter_->upload(1, imageB_);
}

// Places the image (right of the panel, 1:1 when it fits, else scaled down to fit), fills the
// composite pass's push constants from the view state and hands the frame to the presenter.
bool Viewer::drawFrame(bool captureWindow) {
  const VkExtent2D extent = presenter_->extent();
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 fbScale = io.DisplayFramebufferScale;  // window -> framebuffer pixels
  const float areaX = opt_.panel ? kPanelWidth * fbScale.x : 0.0f;
  const float areaW = std::max(1.0f, static_cast<float>(extent.width) - areaX);
  const float areaH = static_cast<float>(extent.height);
  const float iw = static_cast<float>(presenter_->imageWidth(0));
  const float ih = static_cast<float>(presenter_->imageHeight(0));
  const float scale = std::min(1.0f, std::min(areaW / iw, areaH / ih));
  imageRect_[2] = std::max(1.0f, std::floor(iw * scale));
  imageRect_[3] = std::max(1.0f, std::floor(ih * scale));
  imageRect_[0] = areaX + std::floor((areaW - imageRect_[2]) * 0.5f);
  imageRect_[1] = std::floor((areaH - imageRect_[3]) * 0.5f);

  CompositePush pc{};
  std::copy(imageRect_, imageRect_ + 4, pc.rect);
  const ImVec2 mouse = cursorOverride_
                           ? *cursorOverride_
                           : ImVec2(io.MousePos.x * fbScale.x, io.MousePos.y * fbScale.y);
  const bool lensOn = lens_ && (cursorOverride_ || !io.WantCaptureMouse) && mouse.x >= 0.0f;
  pc.lens[0] = mouse.x;
  pc.lens[1] = mouse.y;
  pc.lens[2] = lensRadius_;
  pc.lens[3] = lensOn ? static_cast<float>(lensZoom_) : 0.0f;
  const glm::vec4 bg = fileA_.settings.background;
  pc.background[0] = bg.r;
  pc.background[1] = bg.g;
  pc.background[2] = bg.b;
  pc.background[3] = 1.0f;
  const bool bReady = haveB_ && presenter_->holds(1);
  pc.mode[0] = bReady ? static_cast<int32_t>(view_) : 0;
  pc.params[0] = wipe_;
  pc.params[1] = heatScale_;

  ImageF shot;
  if (!presenter_->draw(pc, ImGui::GetDrawData(), captureWindow, &shot)) return false;
  if (captureWindow && shot.width > 0) {
    writeImage(shot, windowShotPath_);
    lastMessage_ = "wrote " + windowShotPath_;
    std::cout << "moire: wrote " << windowShotPath_ << std::endl;
  }
  return true;
}

void Viewer::writeRenderScreenshot(const std::string& path) {
  if (imageA_.width == 0 && !aOnDevice_) {
    std::cerr << "moire: no frame rendered yet; screenshot " << path << " not written" << std::endl;
    return;
  }
  try {
    // A presented from the device has no host copy: the presented image itself, read back (a
    // TAA frame could not be rendered again: that would advance its history).
    const ImageF shot = aOnDevice_ ? GpuRenderer::Internals::readDisplay(*gpu_) : imageA_;
    writeImage(shot, path);  // linear float: EXR exact, PNG the same encode as `moire render`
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
  for (const GpuPassTime& p : passTimes_) passes.push_back({{"pass", p.pass}, {"ms", p.ms}});
  const DeviceMemoryUse dev = liveDeviceMemory();
  json s = {{"frame", frame_},
            {"shader_generation", shaderGeneration_},
            {"shader_error", shaderError_},
            {"scene_error", sceneError_},
            {"settings_error", settingsError_},
            {"render_error", renderError_},
            {"swapchain", {presenter_->extent().width, presenter_->extent().height}},
            {"swapchain_builds", presenter_->builds()},
            {"framebuffer", {fw, fh}},
            {"present_mode", presentModeName(presenter_->presentMode())},
            {"frame_ms", frameMs_.empty() ? 0.0 : frameMs_.back()},
            {"frame_ms_avg", frameAverage()},
            {"render_ms", renderMs_},
            {"composite_ms", presenter_->compositeMs()},
            {"passes", passes},
            {"image", {presenter_->imageWidth(0), presenter_->imageHeight(0)}},
            {"presented_from_device", aOnDevice_},
            {"scene", scenePath_},
            {"scene_reloads", sceneReloads_},
            {"scene_loads", sceneLoads_},
            {"gltf", loadedGltf_},
            {"showing_environment", showEnv_ && env_.has_value()},
            {"camera_eye", {orbit_.eye().x, orbit_.eye().y, orbit_.eye().z}},
            {"cpu_reference_ready", haveB_ && bSource_ == BSource::CpuReference},
            {"ground_truth_ready", haveB_ && bSource_ == BSource::GroundTruth},
            {"truth_samples", truthSamples_},
            {"validation", gpu_->validationEnabled()},
            {"validation_messages", gpu_->validationMessages().size()},
            {"unsupported", unsupported()},
            // The soak (tests/reliability/run_viewer_soak.py) reads these.
            {"rss_bytes", residentBytes()},
            {"device_memory_bytes", dev.bytes},
            {"device_allocations", dev.allocations}};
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
      const VkExtent2D e = presenter_->extent();
      if (fw == w && fh == h && e.width == static_cast<uint32_t>(w) &&
          e.height == static_cast<uint32_t>(h) && !presenter_->rebuildPending())
        break;
    }
    const VkExtent2D e = presenter_->extent();
    const bool ok = e.width == static_cast<uint32_t>(w) && e.height == static_cast<uint32_t>(h);
    std::cout << "resize " << w << "x" << h << ": framebuffer " << fw << "x" << fh << ", swapchain "
              << e.width << "x" << e.height << (ok ? " ok" : " MISMATCH") << std::endl;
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
  std::cout << "resize test: " << presenter_->builds() << " swapchain builds, " << fails
            << " mismatches" << std::endl;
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
      presenter_->upload(1, imageB_);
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
    const bool busy = dirty_ || continuous_ || presenter_->pending() || opt_.frames > 0 ||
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
      if (!event && !dirty_ && !presenter_->pending()) continue;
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

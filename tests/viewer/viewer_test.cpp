// End-to-end runs of `moire view` under X with lavapipe (tools/dev test starts Xvfb when no
// DISPLAY is set). Every run has MOIRE_VALIDATION=1; the validation layer's messages go to stderr,
// and each test checks there are none.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/compare.hpp"
#include "io/image_io.hpp"
#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

// The scene every test views, small so each run takes a second or two on lavapipe.
const std::string kSize = "--set image.width=320 --set image.height=180";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Polls `pred` every 20 ms for up to `seconds` (a bound against hanging, not a speed check).
bool waitFor(const std::function<bool()>& pred, double seconds) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

// `moire ARGS` started in the background in `dir` (MOIRE_VALIDATION=1), stdout/stderr to files.
class Background {
 public:
  Background(const fs::path& dir, const std::string& args) : dir_(dir) {
    pid_ = fork();
    if (pid_ == 0) {
      if (chdir(dir.c_str()) != 0) _exit(127);
      setenv("MOIRE_VALIDATION", "1", 1);
      const std::string cmd =
          "exec '" + std::string(MOIRE_BIN) + "' " + args + " >stdout.txt 2>stderr.txt </dev/null";
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~Background() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  // The exit code, or -1 when it had not exited within `seconds` (then it is killed).
  int wait(double seconds) {
    int status = 0;
    const bool done = waitFor(
        [&] {
          if (exited_) return true;
          const pid_t r = waitpid(pid_, &status, WNOHANG);
          if (r == pid_) {
            exited_ = true;
            code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
          }
          return exited_;
        },
        seconds);
    return done ? code_ : -1;
  }
  json status() const {
    const std::string s = slurp(dir_ / "status.json");
    return json::parse(s, nullptr, false);
  }
  // Waits until the status file satisfies `pred`.
  bool waitStatus(const std::function<bool(const json&)>& pred, double seconds) const {
    return waitFor(
        [&] {
          const json s = status();
          return !s.is_discarded() && s.is_object() && pred(s);
        },
        seconds);
  }
  // Hands the viewer one command line and waits until it has taken it (it deletes the file).
  bool command(const std::string& line) const {
    const fs::path tmp = dir_ / "commands.tmp", f = dir_ / "commands.txt";
    std::ofstream(tmp) << line << "\n";
    fs::rename(tmp, f);
    return waitFor([&] { return !fs::exists(f); }, 20.0);
  }
  std::string err() const { return slurp(dir_ / "stderr.txt"); }
  std::string out() const { return slurp(dir_ / "stdout.txt"); }

 private:
  fs::path dir_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
};

class Viewer : public ::testing::Test {
 protected:
  void SetUp() override {
    // No skip: the suite needs a display; tools/dev test provides one (Xvfb) when DISPLAY is unset.
    const char* d = std::getenv("DISPLAY");
    ASSERT_TRUE(d && *d) << "moire view needs an X display: run the tests with tools/dev test "
                            "(it starts Xvfb) or under xvfb-run";
    dir_ = fs::path(moire::test::testOutputDir(moire::test::currentTestName())) / "work";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    scene_ = moire::test::sourceDir() + "/scenes/default.json";
  }
  moire::test::MoireRun moire(const std::string& args) { return moire::test::runMoire(dir_, args); }
  fs::path dir_;
  std::string scene_;
};

// RGBA8 bytes of pixel (x, y).
std::array<int, 3> rgb(const moire::Image& im, int x, int y) {
  const size_t i =
      (static_cast<size_t>(y) * static_cast<size_t>(im.width) + static_cast<size_t>(x)) * 4;
  return {im.data[i], im.data[i + 1], im.data[i + 2]};
}

int maxByteDiff(std::array<int, 3> a, std::array<int, 3> b) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a[c] - b[c]));
  return d;
}

bool noValidationMessages(const std::string& err) {
  return err.find("[validation]") == std::string::npos &&
         err.find("[performance]") == std::string::npos;
}

}  // namespace

TEST_F(Viewer, ScreenshotMatchesTheHeadlessRender) {
  // The viewer renders N frames through the swapchain and exits; its exact-frame screenshot and
  // the window capture are compared with `moire render` of the same scene.
  auto v = moire("view '" + scene_ + "' " + kSize +
                 " --frames 3 --no-vsync --no-panel --window 320x180"
                 " --screenshot view.exr --screenshot-window window.png");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_TRUE(noValidationMessages(v.err)) << v.err;
  auto r = moire("render '" + scene_ + "' --size 320x180 -o render.exr");
  ASSERT_EQ(r.code, 0) << r.err;
  // The PNG `moire render -o render.png` writes: the same float image through io's PNG writer.
  moire::writeImage(moire::readImageLinear((dir_ / "render.exr").string()),
                    (dir_ / "render.png").string());

  // Exact frame: the same GpuRenderer on the same device with the same settings is
  // deterministic, so the gate is 0 (stricter than the resolve gate of 1 step).
  const moire::ImageF a = moire::readImageLinear((dir_ / "view.exr").string());
  const moire::ImageF b = moire::readImageLinear((dir_ / "render.exr").string());
  const moire::CompareMetrics m = moire::compareImages(a, b, 0.0);
  EXPECT_EQ(m.maxAbs, 0.0) << m.toText();

  // The window: the composite pass encodes sRGB in the shader and the UNORM swapchain rounds,
  // the PNG writer encodes with std::pow and rounds: 1 step apart at most (resolve gate, 1).
  const moire::Image w = moire::readImage8((dir_ / "window.png").string());
  const moire::Image p = moire::readImage8((dir_ / "render.png").string());
  ASSERT_EQ(w.width, p.width);
  ASSERT_EQ(w.height, p.height);
  int worst = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x)
      worst = std::max(worst, maxByteDiff(rgb(w, x, y), rgb(p, x, y)));
  EXPECT_LE(worst, 1);
}

TEST_F(Viewer, ResizeKeepsTheSwapchainInStep) {
  auto v = moire("view '" + scene_ + "' " + kSize + " --no-vsync --resize-test --window 480x300");
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  EXPECT_TRUE(noValidationMessages(v.err)) << v.err;
  EXPECT_EQ(v.out.find("MISMATCH"), std::string::npos) << v.out;
  // Five sizes plus the size after hide/show: six steps, each "ok".
  size_t oks = 0;
  for (size_t at = v.out.find(" ok\n"); at != std::string::npos; at = v.out.find(" ok\n", at + 1))
    ++oks;
  EXPECT_EQ(oks, 6u) << v.out;
  EXPECT_NE(v.out.find("resize 257x511: framebuffer 257x511, swapchain 257x511 ok"),
            std::string::npos)
      << v.out;
}

TEST_F(Viewer, BrokenShaderKeepsTheLastPipelineFixedShaderIsUsed) {
  // A private copy of the shader folder, edited while the viewer runs.
  const fs::path shaders = dir_ / "shaders";
  fs::copy(moire::test::sourceDir() + "/shaders", shaders, fs::copy_options::recursive);
  const fs::path frag = shaders / "mesh.frag";
  const std::string original = slurp(frag);

  Background v(dir_, "view '" + scene_ + "' " + kSize +
                         " --no-vsync --no-panel --window 320x180 --shader-dir shaders"
                         " --status status.json --commands commands.txt --timeout 60");
  ASSERT_TRUE(v.waitStatus([](const json& s) { return s["frame"].get<int>() >= 2; }, 30.0))
      << v.err();
  ASSERT_TRUE(v.command("screenshot before.png"));
  ASSERT_TRUE(waitFor([&] { return fs::exists(dir_ / "before.png"); }, 10.0));

  // Break it: a line that is not GLSL right after `void main() {`.
  const size_t mainAt = original.find("void main() {");
  ASSERT_NE(mainAt, std::string::npos);
  const size_t eol = original.find('\n', mainAt);
  const int badLine = static_cast<int>(std::count(
                          original.begin(), original.begin() + static_cast<long>(eol), '\n')) +
                      2;
  std::ofstream(frag, std::ios::trunc) << original.substr(0, eol + 1) << "  this is not glsl;\n"
                                       << original.substr(eol + 1);
  const std::string where = "mesh.frag:" + std::to_string(badLine) + ":";
  ASSERT_TRUE(v.waitStatus(
      [&](const json& s) {
        return s["shader_error"].get<std::string>().find(where) != std::string::npos;
      },
      10.0))
      << v.status().dump() << v.err();
  EXPECT_NE(v.err().find(where), std::string::npos) << v.err();
  // Still rendering: frames keep coming, with the last good pipelines, generation unchanged.
  const int frameAtError = v.status()["frame"].get<int>();
  ASSERT_TRUE(
      v.waitStatus([&](const json& s) { return s["frame"].get<int>() >= frameAtError + 3; }, 10.0));
  EXPECT_EQ(v.status()["shader_generation"].get<int>(), 0);

  // Fix it with a shader whose every fragment is magenta.
  std::string fixed = original;
  const size_t lastBrace = fixed.rfind('}');
  fixed.insert(lastBrace, "  outColor = vec4(1.0, 0.0, 1.0, 1.0);\n");
  std::ofstream(frag, std::ios::trunc) << fixed;
  ASSERT_TRUE(v.waitStatus(
      [](const json& s) {
        return s["shader_generation"].get<int>() == 1 &&
               s["shader_error"].get<std::string>().empty();
      },
      10.0))
      << v.status().dump();
  ASSERT_TRUE(v.command("screenshot after.png"));
  ASSERT_TRUE(waitFor([&] { return fs::exists(dir_ / "after.png"); }, 10.0));
  ASSERT_TRUE(v.command("quit"));
  EXPECT_EQ(v.wait(20.0), 0) << v.err();
  EXPECT_TRUE(noValidationMessages(v.err())) << v.err();
  EXPECT_EQ(v.status()["validation_messages"].get<int>(), 0);
  EXPECT_TRUE(v.status()["validation"].get<bool>());

  auto magenta = [](const moire::Image& im) {
    long n = 0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        if (rgb(im, x, y) == std::array<int, 3>{255, 0, 255}) ++n;
    return n;
  };
  const moire::Image before = moire::readImage8((dir_ / "before.png").string());
  const moire::Image after = moire::readImage8((dir_ / "after.png").string());
  EXPECT_EQ(magenta(before), 0);
  // The floor, cube and sphere cover well over half of the default view.
  EXPECT_GT(magenta(after), static_cast<long>(after.width) * after.height / 2);
}

TEST_F(Viewer, WipeHeatMapLensAndCpuReference) {
  auto r = moire("render '" + scene_ + "' --size 320x180 -o render.png");
  ASSERT_EQ(r.code, 0) << r.err;
  const moire::Image ref = moire::readImage8((dir_ / "render.png").string());

  Background v(dir_, "view '" + scene_ + "' " + kSize +
                         " --no-vsync --no-panel --window 320x180 --status status.json"
                         " --commands commands.txt --timeout 60 --threads 2");
  ASSERT_TRUE(v.waitStatus([](const json& s) { return s["frame"].get<int>() >= 1; }, 30.0))
      << v.err();
  // B: the same settings with a pure blue background; wipe in the middle.
  ASSERT_TRUE(v.command("setb background=[0,0,1,1]"));
  ASSERT_TRUE(v.command("view wipe"));
  ASSERT_TRUE(v.command("screenshot-window wipe.png"));
  ASSERT_TRUE(waitFor([&] { return fs::exists(dir_ / "wipe.png"); }, 10.0));
  ASSERT_TRUE(v.command("view heat"));
  ASSERT_TRUE(v.command("screenshot-window heat.png"));
  ASSERT_TRUE(waitFor([&] { return fs::exists(dir_ / "heat.png"); }, 10.0));
  ASSERT_TRUE(v.command("view a"));
  ASSERT_TRUE(v.command("lens on"));
  ASSERT_TRUE(v.command("cursor 160 90"));
  ASSERT_TRUE(v.command("screenshot-window lens.png"));
  ASSERT_TRUE(waitFor([&] { return fs::exists(dir_ / "lens.png"); }, 10.0));
  ASSERT_TRUE(v.command("lens off"));
  ASSERT_TRUE(v.command("compare cpu"));
  ASSERT_TRUE(v.command("view heat"));
  // The reference renders on its own thread while frames keep coming.
  ASSERT_TRUE(
      v.waitStatus([](const json& s) { return s["cpu_reference_ready"].get<bool>(); }, 60.0))
      << v.status().dump();
  ASSERT_TRUE(v.command("screenshot-window cpu_heat.png"));
  ASSERT_TRUE(waitFor([&] { return fs::exists(dir_ / "cpu_heat.png"); }, 10.0));
  ASSERT_TRUE(v.command("quit"));
  EXPECT_EQ(v.wait(30.0), 0) << v.err();
  EXPECT_TRUE(noValidationMessages(v.err())) << v.err();

  // Wipe: left of the line is A (the headless render, 1 step as in the test above), right is B.
  const moire::Image wipe = moire::readImage8((dir_ / "wipe.png").string());
  EXPECT_LE(maxByteDiff(rgb(wipe, 5, 5), rgb(ref, 5, 5)), 1);
  EXPECT_EQ(rgb(wipe, 314, 5), (std::array<int, 3>{0, 0, 255}));
  EXPECT_EQ(rgb(wipe, 160, 5), (std::array<int, 3>{255, 255, 255})) << "the wipe line";
  // Heat map: background differs by far more than the scale (white), the geometry not at all.
  const moire::Image heat = moire::readImage8((dir_ / "heat.png").string());
  EXPECT_EQ(rgb(heat, 5, 5), (std::array<int, 3>{255, 255, 255}));
  EXPECT_EQ(rgb(heat, 160, 175), (std::array<int, 3>{0, 0, 0}))
      << "the floor is the same in A and B";
  // Lens, nearest x8 around (160, 90): window pixel 160 + k shows image pixel
  // floor(160 + (k + 0.5) / 8); its rim is yellow.
  const moire::Image lens = moire::readImage8((dir_ / "lens.png").string());
  for (int k = 0; k < 40; ++k) {
    const int src = 160 + static_cast<int>(std::floor((k + 0.5) / 8.0));
    EXPECT_LE(maxByteDiff(rgb(lens, 160 + k, 90), rgb(ref, src, 90)), 1) << "k = " << k;
  }
  EXPECT_EQ(rgb(lens, 160 + 89, 90), (std::array<int, 3>{255, 255, 0})) << "lens rim";
  // GPU vs CPU heat map on the background: both paths clear to the same colour (difference 0).
  const moire::Image cpuHeat = moire::readImage8((dir_ / "cpu_heat.png").string());
  EXPECT_EQ(rgb(cpuHeat, 5, 5), (std::array<int, 3>{0, 0, 0}));
}

TEST_F(Viewer, PanelGreysOutWhatLavapipeCannotDo) {
  auto v = moire("view '" + scene_ + "' " + kSize + " --frames 2 --no-vsync --status status.json");
  ASSERT_EQ(v.code, 0) << v.err;
  const json s = json::parse(slurp(dir_ / "status.json"));
  bool eight = false, centroid = false, csaa = false;
  for (const json& u : s["unsupported"]) {
    const std::string field = u["field"], reason = u["reason"];
    if (field == "render.aa.samples" && u["value"] == 8) {
      eight = true;
      EXPECT_NE(reason.find("supported sample counts: 1, 4"), std::string::npos) << reason;
    }
    if (field == "render.aa.centroid") centroid = true;
    if (field == "render.aa.method" && u["value"] == "csaa") {
      csaa = true;
      // Refused either for its counts (the document's samples is 1) or as CPU-only.
      EXPECT_NE(reason.find("csaa"), std::string::npos) << reason;
    }
    EXPECT_FALSE(field == "render.aa.samples" && u["value"] == 4) << "lavapipe does 4x MSAA";
  }
  EXPECT_TRUE(eight) << s["unsupported"].dump(1);
  EXPECT_FALSE(centroid) << "the GPU path renders centroid";
  EXPECT_TRUE(csaa) << "csaa is CPU-only: " << s["unsupported"].dump(1);
  // GPU timestamps of the renderer's passes were read back (gpu::VkContext pass names).
  std::set<std::string> names;
  for (const json& p : s["passes"]) {
    EXPECT_GE(p["ms"].get<double>(), 0.0);
    names.insert(p["pass"].get<std::string>());
  }
  EXPECT_TRUE(names.count("geometry")) << s["passes"].dump();
  // Presented from the device: the frame is copied into the display image on the device and
  // never read back to the host.
  EXPECT_TRUE(names.count("display")) << s["passes"].dump();
  EXPECT_FALSE(names.count("readback")) << s["passes"].dump();
  EXPECT_TRUE(s["presented_from_device"].get<bool>());
}

TEST_F(Viewer, BadInputIsOneErrorLine) {
  std::ofstream(dir_ / "bad.json") << R"({"gltf": "x.gltf", "render": {"aa": {"samples": 3}}})";
  auto v = moire("view bad.json --frames 1");
  EXPECT_EQ(v.code, 2);
  EXPECT_NE(v.err.find("moire: error: "), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("render.aa.samples"), std::string::npos) << v.err;
}

TEST_F(Viewer, CameraSceneReloadAndDrops) {
  // A scene file of our own (the model by absolute path) that the test rewrites while viewing.
  json doc = json::parse(slurp(scene_));
  doc["gltf"] = (fs::path(scene_).parent_path() / doc["gltf"].get<std::string>()).string();
  const fs::path sceneFile = dir_ / "scene.json";
  std::ofstream(sceneFile) << doc.dump(1);
  auto r = moire("render '" + scene_ + "' --size 128x64 -o env.png");  // a 2:1 lat-long map
  ASSERT_EQ(r.code, 0) << r.err;

  Background v(dir_, "view scene.json " + kSize +
                         " --no-vsync --no-panel --window 320x180 --status status.json"
                         " --commands commands.txt --timeout 60");
  ASSERT_TRUE(v.waitStatus([](const json& s) { return s["frame"].get<int>() >= 1; }, 30.0))
      << v.err();
  auto shot = [&](const std::string& name) {
    EXPECT_TRUE(v.command("screenshot " + name));
    EXPECT_TRUE(waitFor([&] { return fs::exists(dir_ / name); }, 10.0)) << name;
    return moire::readImage8((dir_ / name).string());
  };
  auto differing = [](const moire::Image& a, const moire::Image& b) {
    long n = 0;
    for (size_t i = 0; i < a.data.size(); i += 4)
      if (a.data[i] != b.data[i] || a.data[i + 1] != b.data[i + 1] ||
          a.data[i + 2] != b.data[i + 2])
        ++n;
    return n;
  };
  const moire::Image s0 = shot("s0.png");

  // Orbit (the mouse's function) moves the view; reset brings back the scene's camera exactly.
  ASSERT_TRUE(v.command("orbit 60 0"));
  const moire::Image s1 = shot("s1.png");
  EXPECT_GT(differing(s0, s1), 320L * 180 / 10);
  ASSERT_TRUE(v.command("reset-camera"));
  const moire::Image s2 = shot("s2.png");
  EXPECT_EQ(differing(s0, s2), 0);

  // The scene file edited on disk is reloaded: a red background.
  doc["background"] = {1.0, 0.0, 0.0, 1.0};
  std::ofstream(sceneFile, std::ios::trunc) << doc.dump(1);
  ASSERT_TRUE(v.waitStatus([](const json& s) { return s["scene_reloads"].get<int>() >= 1; }, 10.0))
      << v.status().dump();
  EXPECT_NE(v.out().find("scene file reloaded"), std::string::npos);
  const moire::Image s3 = shot("s3.png");
  EXPECT_EQ(rgb(s3, 5, 5), (std::array<int, 3>{255, 0, 0}));
  // A broken edit is reported (file named) and the last good scene stays on screen.
  std::ofstream(sceneFile, std::ios::trunc) << "{ \"gltf\": ";
  ASSERT_TRUE(v.waitStatus(
      [](const json& s) {
        return s["scene_error"].get<std::string>().find("scene.json") != std::string::npos;
      },
      10.0))
      << v.status().dump();
  const moire::Image s4 = shot("s4.png");
  EXPECT_EQ(rgb(s4, 5, 5), (std::array<int, 3>{255, 0, 0}));

  // Drops (the GLFW drop callback's path): a glTF replaces the model, an environment map is shown.
  const std::string floor = moire::test::sourceDir() + "/scenes/checker_floor/checker_floor.gltf";
  ASSERT_TRUE(v.command("drop " + floor));
  ASSERT_TRUE(v.waitStatus(
      [&](const json& s) {
        return s["gltf"].get<std::string>().find("checker_floor.gltf") != std::string::npos;
      },
      10.0))
      << v.status().dump();
  const moire::Image s5 = shot("s5.png");
  EXPECT_GT(differing(s4, s5), 320L * 180 / 10);
  ASSERT_TRUE(v.command("drop env.png"));
  ASSERT_TRUE(
      v.waitStatus([](const json& s) { return s["showing_environment"].get<bool>(); }, 10.0));
  const moire::Image s6 = shot("s6.png");
  const moire::Image env = moire::readImage8((dir_ / "env.png").string());
  ASSERT_EQ(s6.width, env.width);
  EXPECT_EQ(differing(s6, env), 0) << "a lat-long PNG is shown as it is";

  ASSERT_TRUE(v.command("quit"));
  EXPECT_EQ(v.wait(20.0), 0) << v.err();
  EXPECT_TRUE(noValidationMessages(v.err())) << v.err();
}

TEST_F(Viewer, VsyncAndPresentModesSwitchLive) {
  // Starts with vsync (FIFO, the default), then switches mode by mode; each switch rebuilds the
  // swapchain and the frames keep coming. lavapipe's X11 surface offers all four modes.
  Background v(dir_, "view '" + scene_ + "' " + kSize +
                         " --no-panel --window 320x180 --status status.json --commands commands.txt"
                         " --timeout 60");
  ASSERT_TRUE(v.waitStatus([](const json& s) { return s["frame"].get<int>() >= 2; }, 30.0))
      << v.err();
  EXPECT_EQ(v.status()["present_mode"], "fifo");
  int builds = v.status()["swapchain_builds"].get<int>();
  for (const std::string mode : {"immediate", "mailbox", "fifo_relaxed", "fifo"}) {
    ASSERT_TRUE(v.command("present-mode " + mode));
    ASSERT_TRUE(v.waitStatus(
        [&](const json& s) {
          return s["present_mode"] == mode && s["swapchain_builds"].get<int>() == builds + 1;
        },
        10.0))
        << mode << " " << v.status().dump();
    const int frame = v.status()["frame"].get<int>();
    ASSERT_TRUE(
        v.waitStatus([&](const json& s) { return s["frame"].get<int>() >= frame + 2; }, 10.0));
    ++builds;
  }
  ASSERT_TRUE(v.command("vsync off"));
  ASSERT_TRUE(v.waitStatus([](const json& s) { return s["present_mode"] == "mailbox"; }, 10.0));
  ASSERT_TRUE(v.command("quit"));
  EXPECT_EQ(v.wait(20.0), 0) << v.err();
  EXPECT_TRUE(noValidationMessages(v.err())) << v.err();
}

TEST_F(Viewer, OpensAnEnvironmentMapAsLatLong) {
  // A cube map given on the command line is shown as the CPU reference's lat-long conversion at
  // the cube's face size: exactly what `moire envmap convert --backend cpu` writes.
  MOIRE_REQUIRE_ASSET(cube, "env/openexr-images/WavyLinesCube.exr");
  auto v = moire("view '" + cube + "' --frames 2 --no-vsync --screenshot view.exr");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_TRUE(noValidationMessages(v.err)) << v.err;
  auto c = moire("envmap convert '" + cube + "' --to latlong --size 256 --backend cpu -o ll.exr");
  ASSERT_EQ(c.code, 0) << c.err;
  const moire::ImageF a = moire::readImageLinear((dir_ / "view.exr").string());
  const moire::ImageF b = moire::readImageLinear((dir_ / "ll.exr").string());
  ASSERT_EQ(a.width, 512);
  ASSERT_EQ(a.height, 256);
  const moire::CompareMetrics m = moire::compareImages(a, b, 0.0);
  EXPECT_EQ(m.maxAbs, 0.0) << m.toText();  // same function, same input: identical
}

// render.post.method = taa runs live: every presented frame is the next frame of the sequence
// (docs/techniques/taa.md), so after 6 frames the viewer's exact-frame screenshot is frame 5 of
// `moire render --frames 6` (the same renderer code and device: gate 0), and not frame 4 or 6.
// The debug views (history, motion, rejected) render without a validation message.
TEST_F(Viewer, TaaRunsLiveAndItsDebugViewsRender) {
  const std::string scene = moire::test::sourceDir() + "/scenes/taa_cube.json";
  const std::string still = " --set render.camera_path.type=none";
  auto v = moire("view '" + scene + "'" + still +
                 " --frames 6 --no-vsync --no-panel --screenshot view.exr");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_TRUE(noValidationMessages(v.err)) << v.err;
  const moire::ImageF shot = moire::readImageLinear((dir_ / "view.exr").string());
  for (int frames : {5, 6, 7}) {
    const std::string out = "render" + std::to_string(frames) + ".exr";
    auto r = moire("render '" + scene + "'" + still + " --frames " + std::to_string(frames) +
                   " -o " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const double d =
        moire::compareImages(shot, moire::readImageLinear((dir_ / out).string()), 0.0).maxAbs;
    if (frames == 6)
      EXPECT_EQ(d, 0.0);
    else
      EXPECT_GT(d, 0.1) << "the screenshot is frame " << frames - 1;
  }
  for (const char* view : {"history", "motion", "rejected"}) {
    auto d = moire("view '" + scene + "' --set render.post.taa.debug=" + view +
                   " --frames 3 --no-vsync --no-panel");
    EXPECT_EQ(d.code, 0) << view << ": " << d.err;
    EXPECT_TRUE(noValidationMessages(d.err)) << d.err;
  }
}

// Relief mapping in the viewer (docs/techniques/relief-mapping.md): a live edit of the scene's
// materials block (the floor's self-shadowing off, what the panel's "materials: procedural,
// relief" section writes) reloads the glTF with it, and B = the ground truth of A's settings
// (`compare truth 4`: the CPU reference's 4 x 4 FSAA) is the image `moire render --backend cpu`
// makes with render.aa.method = fsaa, factor 4, and the same edit.
TEST_F(Viewer, ReliefEditAndGroundTruthCompare) {
  const std::string scene = moire::test::sourceDir() + "/scenes/relief.json";
  const std::string size = "--set image.width=160 --set image.height=90";
  auto r = moire("render '" + scene + "' " + size +
                 " --backend cpu --set render.aa.method=fsaa --set render.aa.fsaa_factor=4"
                 " --set materials.floor.relief.shadow=false -o truth.png");
  ASSERT_EQ(r.code, 0) << r.err;
  Background v(dir_, "view '" + scene + "' " + size +
                         " --no-vsync --no-panel --window 160x90 --status status.json"
                         " --commands commands.txt --timeout 60 --threads 2");
  ASSERT_TRUE(v.waitStatus([](const json& s) { return s["frame"].get<int>() >= 1; }, 30.0))
      << v.err();
  const int loads = v.status()["scene_loads"].get<int>();
  ASSERT_TRUE(v.command("set materials.floor.relief.shadow=false"));
  ASSERT_TRUE(
      v.waitStatus([&](const json& s) { return s["scene_loads"].get<int>() > loads; }, 30.0))
      << v.status().dump();
  ASSERT_TRUE(v.command("compare truth 4"));
  ASSERT_TRUE(v.command("view b"));
  ASSERT_TRUE(v.waitStatus([](const json& s) { return s["ground_truth_ready"].get<bool>(); }, 60.0))
      << v.status().dump();
  EXPECT_EQ(v.status()["truth_samples"].get<int>(), 4);
  ASSERT_TRUE(v.command("screenshot-window b.png"));
  ASSERT_TRUE(waitFor([&] { return fs::exists(dir_ / "b.png"); }, 10.0));
  ASSERT_TRUE(v.command("quit"));
  EXPECT_EQ(v.wait(30.0), 0) << v.err();
  EXPECT_TRUE(noValidationMessages(v.err())) << v.err();
  // The composite's sRGB encoding and the PNG writer's differ by 1 step at most (see above).
  const moire::Image w = moire::readImage8((dir_ / "b.png").string());
  const moire::Image t = moire::readImage8((dir_ / "truth.png").string());
  ASSERT_EQ(w.width, t.width);
  ASSERT_EQ(w.height, t.height);
  int worst = 0;
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x)
      worst = std::max(worst, maxByteDiff(rgb(w, x, y), rgb(t, x, y)));
  EXPECT_LE(worst, 1);
}

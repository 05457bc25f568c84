#include "app/view_cmd.hpp"

#include <string>

#include "core/error.hpp"
#include "viewer/viewer.hpp"

namespace moire {

namespace {
viewer::ViewerOptions gOptions;
std::string gSize;
bool gNoVsync = false, gNoPanel = false;
CLI::App* gCommand = nullptr;
}  // namespace

CLI::App* addViewCommand(CLI::App& app) {
  auto* v = app.add_subcommand(
      "view",
      "Interactive viewer: every setting live, A/B and GPU-vs-CPU compare, pixel lens, "
      "shader hot reload");
  viewer::ViewerOptions& o = gOptions;
  v->add_option("input", o.input,
                "Scene file (.json), glTF (.gltf, .glb) or environment map (.hdr, .exr, .png)");
  v->add_option("--set", o.overrides, "Override a scene-file field: key=value (repeatable)");
  v->add_option("--device", o.device, "Vulkan device index (see `moire info`)");
  v->add_option("--shader-dir", o.shaderDir,
                "Shader folder to use and watch (default: the shaders/ moire finds)");
  v->add_option("--window", gSize, "Window size WIDTHxHEIGHT (default: the image + the panel)");
  v->add_flag("--no-panel", gNoPanel, "Start with the panel hidden (F1 toggles it)");
  v->add_flag("--no-vsync", gNoVsync, "Present without waiting for vblank (mailbox/immediate)");
  v->add_option("--present-mode", o.presentMode, "fifo, fifo_relaxed, mailbox or immediate")
      ->check(CLI::IsMember({"fifo", "fifo_relaxed", "mailbox", "immediate"}));
  v->add_option("--frames", o.frames, "Exit after N presented frames (0: when closed)")
      ->check(CLI::NonNegativeNumber);
  v->add_option("--timeout", o.timeoutSeconds, "Fail (exit 2) after this many seconds")
      ->check(CLI::NonNegativeNumber);
  v->add_option("--screenshot", o.screenshot,
                "At exit, write the last rendered frame exactly (.png or .exr)");
  v->add_option("--screenshot-window", o.screenshotWindow,
                "At exit, write the last presented window image, panel included (.png)");
  v->add_option("--status", o.statusFile, "Write a JSON status file after every frame");
  v->add_option("--commands", o.commandFile,
                "Poll this file every frame for commands (docs/techniques/viewer.md)");
  v->add_flag("--resize-test", o.resizeTest,
              "Resize, hide and show the window in a script, check the swapchain, exit");
  v->add_option("--threads", o.cpuThreads, "CPU reference threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  gCommand = v;
  return v;
}

int runViewCommand() {
  if (!gCommand || !*gCommand) return -1;
  viewer::ViewerOptions o = gOptions;
  if (!gSize.empty()) {
    const auto x = gSize.find('x');
    if (x == std::string::npos || x == 0 || x + 1 >= gSize.size() ||
        gSize.find_first_not_of("0123456789x") != std::string::npos)
      throw InputError("", "--window",
                       "'" + gSize + "' is not WIDTHxHEIGHT (for example 1280x720)");
    o.windowWidth = std::stoi(gSize.substr(0, x));
    o.windowHeight = std::stoi(gSize.substr(x + 1));
  }
  o.vsync = !gNoVsync;
  o.panel = !gNoPanel;
  for (const std::string* p : {&o.screenshot, &o.screenshotWindow}) {
    if (p->empty()) continue;
    const auto dot = p->rfind('.');
    const std::string ext = dot == std::string::npos ? "" : p->substr(dot);
    if (ext != ".png" && ext != ".exr")
      throw InputError(*p, "--screenshot", "unsupported format '" + ext + "' (use .png or .exr)");
  }
  return viewer::run(o);
}

}  // namespace moire

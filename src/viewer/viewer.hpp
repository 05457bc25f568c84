#pragma once
// `moire view`: the interactive viewer (GLFW window, Vulkan swapchain, Dear ImGui panel). It
// renders with the same headless GpuRenderer as `moire render` (sharing its device) and shows the
// result through a composite pass; see docs/techniques/viewer.md. This header names
// no GLFW or Vulkan type, so the CLI can call it without seeing either.
#include <optional>
#include <string>
#include <vector>

namespace moire::viewer {

struct ViewerOptions {
  std::string input;                   // scene file, glTF, environment map, or "" (an empty scene)
  std::vector<std::string> overrides;  // --set key=value
  std::optional<int> device;
  std::string shaderDir;                  // --shader-dir; "" as GpuOptions resolves it
  int windowWidth = 0, windowHeight = 0;  // 0: the image size (+ the panel when shown)
  bool panel = true;
  bool vsync = true;
  std::string presentMode;      // fifo, mailbox, immediate, fifo_relaxed; "" from vsync
  int frames = 0;               // exit after this many presented frames (0: when the window closes)
  double timeoutSeconds = 0.0;  // exit with an error after this long (0: never); for tests
  std::string screenshot;       // at exit: the last rendered frame, exactly (PNG or EXR)
  std::string screenshotWindow;  // at exit: the last swapchain image, panel included (PNG)
  std::string statusFile;        // JSON status written after every frame (temp + rename)
  std::string
      commandFile;  // polled every frame: commands, one per line (docs/techniques/viewer.md)
  bool resizeTest = false;  // resize / hide / show the window in a script, then exit
  int cpuThreads = 0;       // CPU reference threads (0: all)
};

// Runs the viewer; returns the exit code. Throws InputError / DeviceError like the other commands.
int run(const ViewerOptions& options);

}  // namespace moire::viewer

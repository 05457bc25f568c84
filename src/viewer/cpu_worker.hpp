#pragma once
// The CPU reference on a background thread, so the window keeps drawing while it works (it takes
// seconds where the GPU takes milliseconds). Jobs are numbered; a newer request replaces a pending
// one, and the viewer shows a result only when its number is the one it asked for last.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/image.hpp"
#include "core/scene.hpp"
#include "core/settings.hpp"

namespace moire::viewer {

class CpuWorker {
 public:
  explicit CpuWorker(int threads);
  ~CpuWorker();
  CpuWorker(const CpuWorker&) = delete;
  CpuWorker& operator=(const CpuWorker&) = delete;

  // Queues a render; returns its job number.
  uint64_t request(std::shared_ptr<const Scene> scene, const RenderSettings& settings);
  struct Result {
    uint64_t job = 0;
    ImageF image;
    std::string error;  // the renderer's InputError / DeviceError message, if it threw
    double ms = 0.0;
  };
  // The newest finished result, once (then empty until the next one finishes).
  std::optional<Result> take();
  bool busy() const;

 private:
  void loop();
  int threads_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  struct Job {
    uint64_t id;
    std::shared_ptr<const Scene> scene;
    RenderSettings settings;
  };
  std::optional<Job> pending_;
  std::optional<Result> done_;
  uint64_t next_ = 0;
  bool running_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace moire::viewer

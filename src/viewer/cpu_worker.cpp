#include "viewer/cpu_worker.hpp"

#include <chrono>

#include "core/error.hpp"
#include "ref/cpu_renderer.hpp"

namespace moire::viewer {

CpuWorker::CpuWorker(int threads) : threads_(threads), thread_([this] { loop(); }) {}

CpuWorker::~CpuWorker() {
  {
    std::lock_guard lock(m_);
    stop_ = true;
    pending_.reset();
  }
  cv_.notify_all();
  thread_.join();  // a render in progress finishes first: the reference cannot be interrupted
}

uint64_t CpuWorker::request(std::shared_ptr<const Scene> scene, const RenderSettings& settings) {
  std::lock_guard lock(m_);
  pending_ = Job{++next_, std::move(scene), settings};
  cv_.notify_all();
  return next_;
}

std::optional<CpuWorker::Result> CpuWorker::take() {
  std::lock_guard lock(m_);
  std::optional<Result> r = std::move(done_);
  done_.reset();
  return r;
}

bool CpuWorker::busy() const {
  std::lock_guard lock(m_);
  return running_ || pending_.has_value();
}

void CpuWorker::loop() {
  std::unique_ptr<Renderer> cpu = makeCpuRenderer(CpuOptions{threads_});
  for (;;) {
    Job job;
    {
      std::unique_lock lock(m_);
      cv_.wait(lock, [&] { return stop_ || pending_.has_value(); });
      if (stop_) return;
      job = std::move(*pending_);
      pending_.reset();
      running_ = true;
    }
    Result r;
    r.job = job.id;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      r.image = cpu->render(*job.scene, job.settings);
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard lock(m_);
    running_ = false;
    done_ = std::move(r);
  }
}

}  // namespace moire::viewer

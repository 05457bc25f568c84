#include "ref/parallel.hpp"

#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace moire::ref {

void runOnThreads(int threads, const std::function<void()>& worker) {
  std::exception_ptr error;
  std::mutex errorMutex;
  auto guarded = [&] {
    try {
      worker();
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!error) error = std::current_exception();
    }
  };
  if (threads <= 1) {
    guarded();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<size_t>(threads));
    for (int i = 0; i < threads; ++i) pool.emplace_back(guarded);
    for (std::thread& th : pool) th.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace moire::ref

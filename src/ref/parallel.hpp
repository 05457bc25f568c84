#pragma once
// The CPU reference's one way to use several cores: `threads` copies of a worker that takes its
// items from a shared atomic counter (the tiles of a frame, the rows of a light-map bake).
#include <functional>

namespace moire::ref {

// Runs `worker` on `threads` threads (on the calling thread when threads <= 1) and waits for all
// of them; the first exception any worker threw is rethrown here, after every thread has joined.
void runOnThreads(int threads, const std::function<void()>& worker);

}  // namespace moire::ref

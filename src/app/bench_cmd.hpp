#pragma once
// `moire bench [SCENE ...] [--config NAME ...] [--frames N] [--json]` (docs/PERFORMANCE.md): for
// each scene, size and configuration, a warm-up frame then N frames on the GPU path (median and
// minimum frame time, every pass from GPU timestamp queries, the wall time including submit and
// wait), the same frame on the CPU reference, device memory and peak resident memory; a memcpy
// bandwidth measured in the same run, each full-screen pass as a multiple of its memory traffic
// at that bandwidth. Optional sections: CPU thread scaling and the cost-vs-pixels x samples fit,
// start-up (cold vs warm caches), peak RSS of `moire render`, mip generation, envmap conversion.
// docs/PERFORMANCE.md shows the numbers and how to reproduce them.
#include <CLI/CLI.hpp>

namespace moire {

CLI::App* addBenchCommand(CLI::App& app);
int runBenchCommand();

}  // namespace moire

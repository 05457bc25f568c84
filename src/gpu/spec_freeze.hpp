#pragma once
// Specialization constants folded into the SPIR-V before the driver sees it. lavapipe 22.3
// translates a pipeline's whole SPIR-V to NIR and optimises it at every vkCreate*Pipelines (its
// VkPipelineCache keeps no code); mesh.frag's module holds every variant's code (78 KB), of which
// one pipeline runs a fraction. SPIRV-Tools sets and freezes the constants and removes the dead
// branches and functions, so the driver gets the variant's code only (docs/PERFORMANCE.md,
// "Start-up"). The constants' meaning is unchanged: the same values a VkSpecializationInfo
// would give (spec "Specialization Constants"), no arithmetic pass runs.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace moire::gpu {

// `spirv` with each (SpecId, 32-bit value) frozen and the code they make dead removed; the
// result is kept in `cacheDir` (keyed by a hash of the module and the values) when it is not
// empty. Throws DeviceError when SPIRV-Tools fails (a module glslang made should not).
std::vector<uint32_t> freezeSpecialization(const std::vector<uint32_t>& spirv,
                                           const std::vector<std::pair<uint32_t, uint32_t>>& values,
                                           const std::string& cacheDir);

}  // namespace moire::gpu

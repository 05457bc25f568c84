#pragma once
// A strict reader of KTX 2.0 cube maps (Khronos, "KTX File Format Specification", version 2.0):
// the uncompressed float cube maps other IBL tools write (the Khronos glTF-IBL-Sampler's output,
// docs/techniques/image-based-lighting.md "Against Khronos's glTF-IBL-Sampler"). Only what such a
// file holds is accepted: vkFormat VK_FORMAT_R32G32B32A32_SFLOAT or R16G16B16A16_SFLOAT, six
// faces, no array layers, no depth, supercompression none. Anything else is an InputError naming
// the file and the header field. Pure CPU: no Vulkan headers (the two format numbers are the
// spec's).
#include <cstdint>
#include <string>
#include <vector>

#include "core/envmap.hpp"

namespace moire {

// VkFormat values (Vulkan spec, "VkFormat"), as KTX2's vkFormat field stores them.
inline constexpr uint32_t kVkFormatR16G16B16A16Sfloat = 97;
inline constexpr uint32_t kVkFormatR32G32B32A32Sfloat = 109;

struct Ktx2Cube {
  uint32_t vkFormat = 0;
  // Mip level 0 first; each an EnvMapType::Cube of six faces in KTX2's face order, which is
  // Vulkan's layer order (+X, -X, +Y, -Y, +Z, -Z), rows top first (the spec's default "rd"
  // orientation, the same as EnvMap's).
  std::vector<EnvMap> levels;
};

// Parses `bytes` (the whole file); `name` is the file named in errors.
Ktx2Cube parseKtx2Cube(const std::vector<uint8_t>& bytes, const std::string& name);
// Reads and parses the file at `path`.
Ktx2Cube readKtx2Cube(const std::string& path);

}  // namespace moire

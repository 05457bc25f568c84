#pragma once
// Sampler state shared by both renderers as a contract (not an algorithm): the fields map one to
// one onto VkSamplerCreateInfo, so the GPU path translates it mechanically and the CPU reference
// implements each field from the Vulkan spec ("Texel Filtering", "Wrapping Operation").
#include <string>

namespace moire {

enum class Filter { Nearest, Linear };      // VkFilter
enum class MipmapMode { Nearest, Linear };  // VkSamplerMipmapMode
enum class AddressMode {                    // VkSamplerAddressMode
  Repeat,
  MirroredRepeat,
  ClampToEdge,
  ClampToBorder,
  MirrorClampToEdge
};
enum class BorderColor { TransparentBlack, OpaqueBlack, OpaqueWhite };  // VkBorderColor (float)

// VK_LOD_CLAMP_NONE
inline constexpr float kLodClampNone = 1000.0f;

struct SamplerDesc {
  Filter magFilter = Filter::Linear;
  Filter minFilter = Filter::Linear;
  MipmapMode mipmapMode = MipmapMode::Linear;
  AddressMode addressModeU = AddressMode::Repeat;
  AddressMode addressModeV = AddressMode::Repeat;
  AddressMode addressModeW = AddressMode::Repeat;
  float mipLodBias = 0.0f;
  bool anisotropyEnable = false;
  float maxAnisotropy = 1.0f;
  float minLod = 0.0f;
  float maxLod = kLodClampNone;
  BorderColor borderColor = BorderColor::TransparentBlack;
  bool unnormalizedCoordinates = false;

  bool operator==(const SamplerDesc&) const = default;
  // Every field, for test failure messages.
  std::string to_string() const;
};

const char* toString(Filter f);
const char* toString(MipmapMode m);
const char* toString(AddressMode a);
const char* toString(BorderColor b);

}  // namespace moire

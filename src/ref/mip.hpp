#pragma once
// Texture images as the CPU reference samples them: texel decoding (UNORM, sRGB, float) and mip
// chains built the way the GPU path builds them, one vkCmdBlitImage with VK_FILTER_LINEAR per
// level from the previous level (Vulkan 1.3 spec, "Copy Commands" > "Image Copies with Scaling").
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "core/image.hpp"
#include "core/texture_settings.hpp"

namespace moire::ref {

// How the stored texels decode (the texture's VkFormat): R8G8B8A8_UNORM, R8G8B8A8_SRGB (alpha is
// always linear) or R32G32B32A32_SFLOAT.
enum class TexelEncoding { Unorm8, Srgb8, Float32 };

// 8-bit sRGB to linear through a 256-entry table of moire::srgbToLinear (spec "Texel Input
// Operations" > "sRGB to Linear Conversion": decode before filtering).
float decodeSrgb8(uint8_t v);
// Linear to 8-bit sRGB / UNORM, round to nearest (spec "Conversion from Floating-Point to
// Normalized Fixed-Point"; ties round up, floor(x + 0.5)). Values are clamped to [0, 1].
uint8_t encodeSrgb8(float linear);
uint8_t encodeUnorm8(float v);

// One mip level: its texels decoded to linear float RGBA for filtering, and for 8-bit encodings
// the stored bytes (what a GPU image would hold: sRGB levels are re-encoded to 8 bits).
struct MipLevel {
  int width = 0;
  int height = 0;
  std::vector<glm::vec4> texels;  // linear, row-major, row 0 first
  std::vector<uint8_t> bytes;     // RGBA8 (empty for Float32)
  const glm::vec4& at(int x, int y) const {
    return texels[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)];
  }
};

struct MipChain {
  TexelEncoding encoding = TexelEncoding::Unorm8;
  std::vector<MipLevel> levels;  // levels[0] is the image itself
  int levelCount() const { return static_cast<int>(levels.size()); }
};

// Spec "Image Miplevel Sizing": level i is max(1, floor(w / 2^i)) x max(1, floor(h / 2^i)); the
// chain ends at 1x1.
int mipLevelCount(int width, int height);
glm::ivec2 mipLevelSize(int width, int height, int level);

// A level from stored texels: RGBA8 bytes (Unorm8 / Srgb8) or RGBA32 floats as bytes (Float32).
MipLevel makeLevel(int width, int height, const uint8_t* data, TexelEncoding enc);
// A level from linear values (tests): 8-bit encodings store the encoded bytes and decode them
// again, so the level holds exactly what a GPU image of that format would.
MipLevel makeLevelLinear(int width, int height, const std::vector<glm::vec4>& linear,
                         TexelEncoding enc);

// vkCmdBlitImage of a whole level onto a dstW x dstH one with VK_FILTER_LINEAR: each destination
// texel centre maps into the source, which is sampled bilinearly, clamped to edge; the result is
// encoded back to the format (sRGB filtered in linear, then re-encoded).
MipLevel blitLinear(const MipLevel& src, int dstW, int dstH, TexelEncoding enc);

// The compute chain's filters (docs/techniques/mip-generation.md; GPU:
// shaders/mip_downsample.comp). Both are separable, work on linear values (sRGB decoded first,
// re-encoded after) and map the destination texel x of a dstW-wide level onto the source interval
// [x*s, (x+1)*s], s = srcW/dstW (s is 1, 2 or 2 + 1/dstW under the spec's max(1, floor(n/2))
// sizing). Box: each source texel j weighs |[j, j+1] ∩ [x*s, (x+1)*s]| / s, the exact area average
// over the destination texel's footprint: 2 taps of 1/2 for an even source, 3 taps
// ((dstW - x), dstW, (x + 1)) / srcW for an odd one (e.g. 1/3 each for 3 -> 1).
MipLevel downsampleBox(const MipLevel& src, int dstW, int dstH, TexelEncoding enc);
// Lanczos-3 (Duchon 1979, "Lanczos Filtering in One and Two Dimensions", J. Appl. Meteor. 18;
// Turkowski 1990, "Filters for Common Resampling Tasks", Graphics Gems I): the kernel
// L(t) = sinc(t) sinc(t/3) for |t| < 3, stretched by s (t = (j + 0.5 - (x + 0.5) s) / s), source
// indices clamped to the edge, weights normalised to sum 1 (so constants stay constant).
MipLevel downsampleLanczos(const MipLevel& src, int dstW, int dstH, TexelEncoding enc);

// The full chain of an image (sRGB when `srgb` and the image is 8-bit), built the way `mip` says:
// blit (blitLinear per level) or compute with its filter. Throws InputError when the image's data
// does not match its size.
MipChain buildMipChain(const Image& image, bool srgb, const MipSpec& mip = {});
// One level of the chain from the previous one, as `mip` builds it (the per-level parity tests
// downsample the GPU's previous level with this).
MipLevel downsampleLevel(const MipLevel& src, int dstW, int dstH, TexelEncoding enc,
                         const MipSpec& mip);

}  // namespace moire::ref

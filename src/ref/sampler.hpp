#pragma once
// The reference texture sampler: SamplerDesc (field for field VkSamplerCreateInfo) applied to a
// MipChain as the Vulkan 1.3 spec's chapter "Image Operations" describes it: LOD from the
// derivatives ("Scale Factor Operation, LOD Operation and Image Level(s) Selection"), texel
// coordinates ("Texel Coordinate Systems"), wrapping ("Wrapping Operation"), NEAREST / LINEAR
// ("Texel Filtering") and the mip blend. Texels are decoded (sRGB to linear) before filtering.
//
// Choices the spec leaves open, and what this reference does:
// - Bilinear weights and the mip blend factor are NOT quantized (the spec allows rounding to
//   subTexelPrecisionBits = 8 and mipmapPrecisionBits = 4). The reference gives the ideal value;
//   lavapipe's float path (sRGB, mirror, border formats) is unquantized too, and the parity gates
//   for its 8-bit fixed-point path allow for the difference.
// - log2 is exact (lavapipe's approximation reads up to ~0.043 low; the LOD envelope covers it).
// - Anisotropic filtering is not implemented (caps report samplerAnisotropy false): with
//   anisotropyEnable the sampler filters isotropically.
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "core/sampler.hpp"
#include "ref/mip.hpp"

namespace moire::ref {

// Spec "Wrapping Operation" on an integer texel coordinate. Returns the wrapped coordinate in
// [0, size), or -1 for a border texel (CLAMP_TO_BORDER outside the image).
int wrapTexel(AddressMode mode, int i, int size);

// The border colour of spec "Texel Replacement" (float border colours).
glm::vec4 borderColor(BorderColor b);

// Filters one level with `filter` at normalized coordinates uv (or texel coordinates when
// desc.unnormalizedCoordinates). Address modes and border colour come from desc.
glm::vec4 sampleLevel(const MipLevel& level, const SamplerDesc& desc, Filter filter, glm::vec2 uv);

// lambda from lambda_base: lambda' = lambda_base + mipLodBias, lambda = clamp(lambda', minLod,
// maxLod). A NaN lambda_base (a broken derivative) is treated as +infinity.
float finalLod(const SamplerDesc& desc, float lambdaBase);
// lambda from texture-coordinate derivatives (ddx, ddy in normalized units) and the level-0 size:
// rho_x = |ddx * (w, h)|, rho_y = |ddy * (w, h)|, rho = max(rho_x, rho_y), lambda_base = log2(rho)
// (isotropic: no anisotropy), then finalLod.
float lodFromDerivatives(const SamplerDesc& desc, glm::vec2 ddx, glm::vec2 ddy, int width,
                         int height);

// Samples the chain at a final lambda (after bias and clamp): magFilter when lambda <= 0, else
// minFilter; NEAREST mipmapMode picks one level, LINEAR blends two.
glm::vec4 sampleAtLod(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv, float lambda);
// textureLod(): an explicit lambda_base (the sampler's bias and clamp still apply, as in SPIR-V's
// Lod operand).
glm::vec4 sampleExplicitLod(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv,
                            float lodBase);
// textureGrad(): LOD from explicit derivatives.
glm::vec4 sampleGrad(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv, glm::vec2 ddx,
                     glm::vec2 ddy);

}  // namespace moire::ref

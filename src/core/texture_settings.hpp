#pragma once
// Texture settings (scene file `render.texture`, or a material's glTF extras
// `"extras": {"moire": {"texture": {...}}}`) and the ONE place that turns them, a glTF texture's
// sampler and the device's limits into the state both renderers sample with (resolveTexture).
// Every field is optional: absent means "as the glTF says" (sampler fields) or the default below,
// so a scene without `render.texture` renders exactly as before.
#include <optional>
#include <string>

#include "core/caps.hpp"
#include "core/sampler.hpp"

namespace moire {

struct Texture;
struct Material;

// How the texture coordinate is interpolated across a triangle: perspective-correct (spec
// "Basic Polygon Rasterization", the default) or affine in screen space (GLSL `noperspective`).
enum class TexInterpolation { Perspective, Affine };
// glTF-style minification filter: the filter within a level and how levels are used.
enum class MinFilterMode {
  Nearest,
  Linear,
  NearestMipNearest,
  LinearMipNearest,
  NearestMipLinear,
  LinearMipLinear
};
// hardware: the VkSampler (SamplerDesc) filters; shader: the filter named by `filter`, written
// with texelFetch and explicit footprint math (GPU: shaders/include/filters.glsl, CPU:
// src/ref/filters.cpp).
enum class FilterImpl { Hardware, Shader };
// AnisotropicLod (filter_impl = shader): the spec's N-probe scheme of Anisotropic with each probe
// one textureLod through the material's VkSampler (its anisotropy turned off) instead of
// texelFetch arithmetic (docs/techniques/anisotropic-filtering.md).
enum class TextureFilter {
  Nearest,
  Bilinear,
  Trilinear,
  Anisotropic,
  Ewa,
  GroundTruth,
  AnisotropicLod
};
enum class TextureDebug { None, MipLevel, Anisotropy, TexelDensity };
// How a texture's mip chain is generated on the GPU (docs/techniques/mip-generation.md): blit is
// the vkCmdBlitImage chain (the default), compute the shaders/mip_downsample.comp chain with the
// filter `MipFilter` (the CPU reference builds the same chains, src/ref/mip.cpp).
enum class MipGeneration { Blit, Compute };
enum class MipFilter { Box, Lanczos };
// The mip settings as both renderers use them (scene-wide: render.texture only).
struct MipSpec {
  MipGeneration generation = MipGeneration::Blit;
  MipFilter filter = MipFilter::Box;
  bool operator==(const MipSpec&) const = default;
};

struct TextureSettings {
  std::optional<TexInterpolation> interpolation;
  std::optional<AddressMode> wrapU, wrapV;
  std::optional<BorderColor> borderColor;
  std::optional<Filter> magFilter;
  std::optional<MinFilterMode> minFilter;
  std::optional<float> lodBias, minLod, maxLod;
  std::optional<int> maxAnisotropy;  // 1..16, 1 = off
  std::optional<FilterImpl> filterImpl;
  std::optional<TextureFilter> filter;
  std::optional<TextureDebug> debug;
  std::optional<MipGeneration> mipGeneration;  // scene-wide (render.texture only)
  std::optional<MipFilter> mipFilter;          // with mipGeneration == Compute

  bool operator==(const TextureSettings&) const = default;
};

// The scene's mip settings (absent: blit; compute without a filter: box).
MipSpec mipSpec(const TextureSettings& scene);

// `over`'s set fields win over `base`'s (a material's overrides over the scene's settings).
TextureSettings overlay(const TextureSettings& base, const TextureSettings& over);

// What a renderer samples one material's texture with.
struct ResolvedTexture {
  SamplerDesc sampler;
  TexInterpolation interpolation = TexInterpolation::Perspective;
  FilterImpl impl = FilterImpl::Hardware;
  TextureFilter filter = TextureFilter::Trilinear;  // used when impl == Shader
  bool groundTruth = false;                         // filter == ground_truth (CPU only)
  TextureDebug debug = TextureDebug::None;
  // The anisotropy limit of the shader-side anisotropic and EWA filters: max_anisotropy, else 16
  // (not limited by the device: the shader does the work).
  float shaderMaxAnisotropy = 16.0f;
  // Non-empty when a setting was changed to fit the device (anisotropy clamped or unsupported);
  // the renderers print it once to stderr as "moire: note: ...".
  std::string note;
};

// The effective state of `material`'s base colour texture `tex` (nullptr: the 1x1 white default):
// scene settings overlaid by material.textureOverrides, sampler fields replacing the glTF
// sampler's, maxAnisotropy clamped to caps.maxSamplerAnisotropy and dropped without
// caps.samplerAnisotropy (VUID-VkSamplerCreateInfo-anisotropyEnable-01070/01071).
ResolvedTexture resolveTexture(const Texture* tex, const Material& material,
                               const TextureSettings& scene, const DeviceCaps& caps);
// Just the sampler, for callers that need nothing else.
SamplerDesc effectiveSampler(const Texture& tex, const Material& material,
                             const TextureSettings& scene, const DeviceCaps& caps);

// Names as the scene file spells them.
const char* toString(TexInterpolation v);
const char* toString(MinFilterMode v);
const char* toString(FilterImpl v);
const char* toString(TextureFilter v);
const char* toString(TextureDebug v);

}  // namespace moire

#include "core/texture_settings.hpp"

#include <algorithm>
#include <cmath>

#include "core/scene.hpp"

namespace moire {

MipSpec mipSpec(const TextureSettings& scene) {
  MipSpec m;
  if (scene.mipGeneration) m.generation = *scene.mipGeneration;
  if (scene.mipFilter) m.filter = *scene.mipFilter;
  return m;
}

TextureSettings overlay(const TextureSettings& base, const TextureSettings& over) {
  TextureSettings r = base;
  auto take = [](auto& dst, const auto& src) {
    if (src) dst = src;
  };
  take(r.interpolation, over.interpolation);
  take(r.wrapU, over.wrapU);
  take(r.wrapV, over.wrapV);
  take(r.borderColor, over.borderColor);
  take(r.magFilter, over.magFilter);
  take(r.minFilter, over.minFilter);
  take(r.lodBias, over.lodBias);
  take(r.minLod, over.minLod);
  take(r.maxLod, over.maxLod);
  take(r.maxAnisotropy, over.maxAnisotropy);
  take(r.filterImpl, over.filterImpl);
  take(r.filter, over.filter);
  take(r.debug, over.debug);
  return r;
}

ResolvedTexture resolveTexture(const Texture* tex, const Material& material,
                               const TextureSettings& scene, const DeviceCaps& caps) {
  const TextureSettings t = overlay(scene, material.textureOverrides);
  ResolvedTexture r;
  if (tex) r.sampler = tex->sampler;
  SamplerDesc& d = r.sampler;
  if (t.wrapU) d.addressModeU = *t.wrapU;
  if (t.wrapV) d.addressModeV = *t.wrapV;
  if (t.borderColor) d.borderColor = *t.borderColor;
  if (t.magFilter) d.magFilter = *t.magFilter;
  if (t.minFilter) {
    // glTF 3.8.4 minification filters onto Vulkan: the non-mipmapped ones become mipmapMode
    // NEAREST with maxLod 0.25 (the mapping VkSamplerCreateInfo's notes give for GL's
    // non-mipmapped filters: only level 0 is used), the mipmapped ones open the chain again.
    const MinFilterMode m = *t.minFilter;
    d.minFilter = (m == MinFilterMode::Nearest || m == MinFilterMode::NearestMipNearest ||
                   m == MinFilterMode::NearestMipLinear)
                      ? Filter::Nearest
                      : Filter::Linear;
    const bool mipmapped = m != MinFilterMode::Nearest && m != MinFilterMode::Linear;
    d.mipmapMode = (m == MinFilterMode::NearestMipLinear || m == MinFilterMode::LinearMipLinear)
                       ? MipmapMode::Linear
                       : MipmapMode::Nearest;
    d.minLod = 0.0f;
    d.maxLod = mipmapped ? kLodClampNone : 0.25f;
  }
  if (t.lodBias) d.mipLodBias = *t.lodBias;
  if (t.minLod) d.minLod = *t.minLod;
  if (t.maxLod) d.maxLod = *t.maxLod;
  if (t.maxAnisotropy) {
    const int want = *t.maxAnisotropy;
    d.anisotropyEnable = want > 1;
    d.maxAnisotropy = static_cast<float>(want);
    if (want > 1 && !caps.samplerAnisotropy) {
      d.anisotropyEnable = false;
      d.maxAnisotropy = 1.0f;
      r.note = "render.texture.max_anisotropy: " + caps.name +
               " lacks samplerAnisotropy; filtering isotropically";
    } else if (want > 1 && static_cast<float>(want) > caps.maxSamplerAnisotropy) {
      d.maxAnisotropy = caps.maxSamplerAnisotropy;
      r.note = "render.texture.max_anisotropy: " + std::to_string(want) + " clamped to " +
               caps.name + "'s maxSamplerAnisotropy of " +
               std::to_string(static_cast<int>(caps.maxSamplerAnisotropy));
    }
  }
  r.interpolation = t.interpolation.value_or(TexInterpolation::Perspective);
  r.impl = t.filterImpl.value_or(FilterImpl::Hardware);
  r.filter = t.filter.value_or(TextureFilter::Trilinear);
  r.groundTruth = t.filter == TextureFilter::GroundTruth;
  if (r.groundTruth) r.impl = FilterImpl::Shader;
  r.debug = t.debug.value_or(TextureDebug::None);
  r.shaderMaxAnisotropy = static_cast<float>(t.maxAnisotropy.value_or(16));
  if (r.impl == FilterImpl::Shader && r.filter == TextureFilter::AnisotropicLod) {
    // The probes are the sampler's isotropic lookups at an explicit LOD; the shader does the
    // anisotropy itself (not limited by the device), so the sampler's own is off.
    d.anisotropyEnable = false;
    d.maxAnisotropy = 1.0f;
    r.note.clear();
  }
  return r;
}

SamplerDesc effectiveSampler(const Texture& tex, const Material& material,
                             const TextureSettings& scene, const DeviceCaps& caps) {
  return resolveTexture(&tex, material, scene, caps).sampler;
}

}  // namespace moire

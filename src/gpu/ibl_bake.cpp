#include "gpu/ibl_bake.hpp"

#include <algorithm>
#include <cmath>

#include <glm/vec4.hpp>

#include "core/error.hpp"
#include "gpu/env_images.hpp"
#include "gpu/vk_check.hpp"

namespace moire::gpu {

namespace {

constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
constexpr VkImageLayout kRead = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
constexpr uint32_t kGroup = 8;  // local_size_x and _y of the per-texel shaders

uint32_t groups(uint32_t n) {
  return (n + kGroup - 1) / kGroup;
}

struct Push4 {
  glm::ivec4 p{0};
  glm::vec4 f{0.0f};
};

OwnedImageView makeView(VkContext& c, VkImage image, VkImageViewType type, uint32_t baseLevel,
                        uint32_t levels, uint32_t layers, const std::string& name) {
  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = image;
  vi.viewType = type;
  vi.format = kEnvFormat;
  vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, baseLevel, levels, 0, layers};
  VkImageView raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateImageView(c.device(), &vi, nullptr, &raw));
  c.name(VK_OBJECT_TYPE_IMAGE_VIEW, raw, name);
  return OwnedImageView(c.device(), raw);
}

KernelBinding sampled(uint32_t binding, VkSampler sampler, VkImageView view) {
  KernelBinding b;
  b.binding = binding;
  b.image = {sampler, view, kRead};
  return b;
}

KernelBinding storage(uint32_t binding, VkImageView view) {
  KernelBinding b;
  b.binding = binding;
  b.image = {VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL};
  return b;
}

// A cube (or, cube = false, a one-layer 2D array) the bake writes by imageStore and the shading
// samples: every level UNDEFINED -> GENERAL for the dispatches.
GpuImage storageTarget(VkContext& c, VkCommandBuffer cmd, uint32_t size, bool cube, uint32_t levels,
                       VkImageUsageFlags extra, const std::string& name) {
  GpuImage im = createLayered(c, size, size, cube ? 6u : 1u, cube,
                              VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                  VK_IMAGE_USAGE_TRANSFER_SRC_BIT | extra,
                              name, levels);
  layersBarrier(cmd, im.image.get(), kCompute, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
                kCompute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL);
  return im;
}

// The dispatches' writes -> the readers (the next pass, then the shading or the readback).
void toRead(VkCommandBuffer cmd, VkImage im, VkPipelineStageFlags2 dstStage) {
  layersBarrier(cmd, im, kCompute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL,
                dstStage | kCompute, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, kRead);
}

}  // namespace

struct IblBake::Impl {
  VkContext& ctx;
  ComputeKernel convert, irradiance, sh, specular, lut;
  OwnedSampler repeatU, clamp;
  GpuImage dummyFlat, dummyCube;
  bool dummiesCleared = false;

  Impl(VkContext& c, const std::string& sd, const std::string& cd)
      : ctx(c),
        convert(c, sd, cd, "envmap_convert.comp",
                {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                 {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                 {2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}},
                sizeof(EnvConvertPush)),
        irradiance(
            c, sd, cd, "ibl_irradiance.comp",
            {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}},
            sizeof(glm::ivec4)),
        sh(c, sd, cd, "ibl_sh.comp",
           {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}},
           sizeof(glm::ivec4)),
        specular(
            c, sd, cd, "ibl_specular.comp",
            {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}, {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}},
            sizeof(Push4)),
        lut(c, sd, cd, "ibl_lut.comp", {{0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}},
            sizeof(glm::ivec4)) {
    // The samplers of environment-maps.md: lat-long REPEAT in u, the rest CLAMP_TO_EDGE (a cube
    // ignores them: seamless); bilinear within a level, LINEAR between levels.
    SamplerDesc d;
    d.magFilter = d.minFilter = Filter::Linear;
    d.mipmapMode = MipmapMode::Linear;
    d.maxLod = 1000.0f;
    d.addressModeU = AddressMode::Repeat;
    d.addressModeV = d.addressModeW = AddressMode::ClampToEdge;
    repeatU = createSampler(c, d, "ibl repeat-u sampler");
    d.addressModeU = AddressMode::ClampToEdge;
    clamp = createSampler(c, d, "ibl clamp sampler");
    const VkImageUsageFlags u = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    dummyFlat = createLayered(c, 1, 1, 1, false, u, "ibl placeholder 2d");
    dummyCube = createLayered(c, 1, 1, 6, true, u, "ibl placeholder cube");
  }

  void recordSource(VkCommandBuffer cmd, const EnvMap& env, const IblSettings& s, GpuIblImages& out,
                    std::vector<Buffer>& staging);
  void recordIrradiance(VkCommandBuffer cmd, const IblSettings& s, GpuIblImages& out);
  void recordSh(VkCommandBuffer cmd, GpuIblImages& out);
  void recordSpecular(VkCommandBuffer cmd, const IblSettings& s, GpuIblImages& out);
  void recordLut(VkCommandBuffer cmd, const IblSettings& s, GpuIblImages& out);
};

void IblBake::Impl::recordSource(VkCommandBuffer cmd, const EnvMap& env, const IblSettings& s,
                                 GpuIblImages& out, std::vector<Buffer>& staging) {
  if (!dummiesCleared) {
    for (VkImage im : {dummyFlat.image.get(), dummyCube.image.get()})
      recordPlaceholderClear(cmd, im, kCompute);
    dummiesCleared = true;
  }
  // The map with its chain when the cube is coarser (core/ibl.hpp iblSourceLod), converted by
  // envmap_convert.comp into level 0 of the source cube, whose chain is then blitted.
  const float lod = iblSourceLod(env, s.sourceSize);
  GpuEnvironment in =
      recordEnvironmentUpload(ctx, cmd, env, lod > 0.0f, kCompute, staging, "ibl environment");
  const auto n = static_cast<uint32_t>(s.sourceSize);
  out.sourceLevels = mipLevelCount(n, n);
  out.source = storageTarget(ctx, cmd, n, true, out.sourceLevels, VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                             "ibl source cube");
  out.storageViews.push_back(makeView(ctx, out.source.image.get(), VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0,
                                      1, 6, "ibl source level 0"));
  const bool cube = env.type == EnvMapType::Cube;
  EnvConvertPush push{};
  push.types = glm::ivec4(envShaderType(env.type), envShaderType(EnvMapType::Cube), int(n), int(n));
  push.srcToViewer = glm::vec4(env.sphere.toViewer, 0.0f);
  push.srcUp = glm::vec4(env.sphere.up, 0.0f);
  push.lod = glm::vec4(lod, 0.0f, 0.0f, 0.0f);
  const VkDescriptorSet set =
      convert.makeSet({sampled(0, env.type == EnvMapType::LatLong ? repeatU.get() : clamp.get(),
                               cube ? dummyFlat.view.get() : in.image.view.get()),
                       sampled(1, clamp.get(), cube ? in.image.view.get() : dummyCube.view.get()),
                       storage(2, out.storageViews.back().get())});
  ctx.passBegin(cmd, "ibl source");
  convert.record(cmd, set, &push, groups(n), groups(n), 6);
  // Level 0's writes -> the blit chain (every other level UNDEFINED -> TRANSFER_DST).
  layersBarrier(cmd, out.source.image.get(), kCompute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_BLIT_BIT,
                VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0, 1);
  if (out.sourceLevels > 1)
    layersBarrier(cmd, out.source.image.get(), kCompute, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_GENERAL,
                  VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, out.sourceLevels - 1);
  recordBlitChain(cmd, out.source.image.get(), n, n, 6, out.sourceLevels, kCompute);
  ctx.passEnd(cmd, "ibl source");
  out.sourceFaces = makeView(ctx, out.source.image.get(), VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0,
                             out.sourceLevels, 6, "ibl source faces");
  out.input = std::move(in);
}

void IblBake::Impl::recordIrradiance(VkCommandBuffer cmd, const IblSettings& s, GpuIblImages& out) {
  const auto n = static_cast<uint32_t>(s.irradianceSize);
  out.irradiance = storageTarget(ctx, cmd, n, true, 1, 0, "ibl irradiance cube");
  out.irradianceFaces = makeView(ctx, out.irradiance.image.get(), VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0, 1,
                                 6, "ibl irradiance faces");
  const int level =
      std::min(iblLevelAtMost(s.sourceSize, s.irradianceSize), int(out.sourceLevels) - 1);
  const glm::ivec4 push(int(n), level, std::max(1, s.sourceSize >> level), 0);
  const VkDescriptorSet set = irradiance.makeSet(
      {sampled(0, clamp.get(), out.sourceFaces.get()), storage(1, out.irradianceFaces.get())});
  ctx.passBegin(cmd, "ibl irradiance");
  irradiance.record(cmd, set, &push, groups(n), groups(n), 6);
  ctx.passEnd(cmd, "ibl irradiance");
}

void IblBake::Impl::recordSh(VkCommandBuffer cmd, GpuIblImages& out) {
  out.sh =
      createBuffer(ctx, 9 * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, "ibl sh9");
  KernelBinding b;
  b.binding = 1;
  b.buffer = {out.sh.buffer.get(), 0, VK_WHOLE_SIZE};
  const glm::ivec4 push(int(out.source.width), 0, 0, 0);
  const VkDescriptorSet set = sh.makeSet({sampled(0, clamp.get(), out.sourceFaces.get()), b});
  ctx.passBegin(cmd, "ibl sh");
  sh.record(cmd, set, &push, 1, 1, 1);
  ctx.passEnd(cmd, "ibl sh");
  transferToHostBarrier(cmd, out.sh.buffer.get());
}

void IblBake::Impl::recordSpecular(VkCommandBuffer cmd, const IblSettings& s, GpuIblImages& out) {
  const auto n = static_cast<uint32_t>(s.specularSize);
  out.specularLevels = static_cast<uint32_t>(iblSpecularLevels(s.specularSize));
  out.specular = storageTarget(ctx, cmd, n, true, out.specularLevels, 0, "ibl specular cube");
  ctx.passBegin(cmd, "ibl specular");
  for (uint32_t l = 0; l < out.specularLevels; ++l) {
    out.storageViews.push_back(makeView(ctx, out.specular.image.get(), VK_IMAGE_VIEW_TYPE_2D_ARRAY,
                                        l, 1, 6, "ibl specular level " + std::to_string(l)));
    const float r = iblLevelRoughness(int(l), int(out.specularLevels));
    Push4 push;
    const uint32_t size = std::max(1u, n >> l);
    push.p = glm::ivec4(int(size), s.specularSamples, s.sourceSize, l == 0 ? 1 : 0);
    push.f = glm::vec4(std::max(r * r, 1e-3f),
                       std::max(0.0f, std::log2(float(s.sourceSize) / float(s.specularSize))), 0.0f,
                       0.0f);
    const VkDescriptorSet set = specular.makeSet({sampled(0, clamp.get(), out.source.view.get()),
                                                  storage(1, out.storageViews.back().get())});
    specular.record(cmd, set, &push, groups(size), groups(size), 6);
  }
  ctx.passEnd(cmd, "ibl specular");
  out.specularFaces = makeView(ctx, out.specular.image.get(), VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0,
                               out.specularLevels, 6, "ibl specular faces");
}

void IblBake::Impl::recordLut(VkCommandBuffer cmd, const IblSettings& s, GpuIblImages& out) {
  const auto n = static_cast<uint32_t>(s.lutSize);
  out.lut = storageTarget(ctx, cmd, n, false, 1, 0, "ibl brdf lut");
  const glm::ivec4 push(int(n), s.lutSamples, 0, 0);
  const VkDescriptorSet set = lut.makeSet({storage(0, out.lut.view.get())});
  ctx.passBegin(cmd, "ibl lut");
  lut.record(cmd, set, &push, groups(n), groups(n), 1);
  ctx.passEnd(cmd, "ibl lut");
}

IblBake::IblBake(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir)
    : impl_(std::make_unique<Impl>(ctx, shaderDir, cacheDir)) {}
IblBake::~IblBake() = default;

GpuIblImages IblBake::record(VkCommandBuffer cmd, const EnvMap& env, const IblSettings& s,
                             VkPipelineStageFlags2 dstStage, std::vector<Buffer>& staging) {
  checkIblSettings(s, "");
  checkEnvMap(env);
  GpuIblImages out;
  impl_->recordSource(cmd, env, s, out, staging);
  // The source cube is read by every pass below (the blit chain left it SHADER_READ_ONLY for the
  // compute stage).
  impl_->recordIrradiance(cmd, s, out);
  impl_->recordSh(cmd, out);
  impl_->recordSpecular(cmd, s, out);
  impl_->recordLut(cmd, s, out);
  for (VkImage im : {out.irradiance.image.get(), out.specular.image.get(), out.lut.image.get()})
    toRead(cmd, im, dstStage);
  // The source cube: compute-readable already; also visible to the shading stage.
  layersBarrier(cmd, out.source.image.get(), kCompute, VK_ACCESS_2_NONE, kRead, dstStage | kCompute,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, kRead);
  return out;
}

void IblBake::resetSets() {
  for (ComputeKernel* k :
       {&impl_->convert, &impl_->irradiance, &impl_->sh, &impl_->specular, &impl_->lut})
    k->resetSets();
}

}  // namespace moire::gpu

#include "gpu/ibl_gpu.hpp"

#include <algorithm>
#include <cstring>

#include "gpu/env_images.hpp"
#include "gpu/ibl_bake.hpp"
#include "gpu/resources.hpp"
#include "gpu/shader_compiler.hpp"
#include "gpu/vk_context.hpp"

namespace moire {

using namespace gpu;

namespace {

// One level of a layered image to read back: where it goes in the readback buffer.
struct LevelCopy {
  VkImage image;
  uint32_t level, layers, size;
  VkDeviceSize offset;
};

VkDeviceSize bytes(const LevelCopy& c) {
  return VkDeviceSize{16} * c.size * c.size * c.layers;
}

std::vector<ImageF> unpack(const LevelCopy& c, const void* base) {
  std::vector<ImageF> out;
  const VkDeviceSize face = VkDeviceSize{16} * c.size * c.size;
  for (uint32_t l = 0; l < c.layers; ++l) {
    ImageF img(int(c.size), int(c.size));
    std::memcpy(img.pixels.data(), static_cast<const char*>(base) + c.offset + l * face, face);
    out.push_back(std::move(img));
  }
  return out;
}

EnvMap cubeOf(std::vector<ImageF> faces) {
  EnvMap m;
  m.type = EnvMapType::Cube;
  m.faces = std::move(faces);
  return m;
}

}  // namespace

struct GpuIblBaker::Impl {
  std::unique_ptr<VkContext> ctx;
  std::unique_ptr<IblBake> bake;

  explicit Impl(const GpuOptions& o) {
    ContextOptions co;
    co.deviceIndex = o.deviceIndex;
    co.validation = o.validation;
    const std::string cacheDir = resolveCacheDir(o.cacheDir);
    co.pipelineCacheFile = pipelineCachePath(cacheDir);
    ctx = std::make_unique<VkContext>(co);
    bake = std::make_unique<IblBake>(*ctx, resolveShaderDir(o.shaderDir), cacheDir);
  }

  IblMaps run(const EnvMap& env, const IblSettings& s) {
    std::vector<Buffer> staging;
    GpuIblImages im;
    ctx->submitNow([&](VkCommandBuffer cmd) {
      im = bake->record(cmd, env, s, VK_PIPELINE_STAGE_2_COPY_BIT, staging);
    });
    bake->resetSets();
    // Every level of the source and specular chains, the irradiance cube and the LUT.
    std::vector<LevelCopy> copies;
    VkDeviceSize total = 0;
    const auto add = [&](const GpuImage& g, uint32_t levels, uint32_t layers) {
      for (uint32_t l = 0; l < levels; ++l) {
        copies.push_back({g.image.get(), l, layers, std::max(1u, g.width >> l), total});
        total += bytes(copies.back());
      }
    };
    add(im.source, im.sourceLevels, 6);
    add(im.irradiance, 1, 6);
    add(im.specular, im.specularLevels, 6);
    add(im.lut, 1, 1);
    Buffer readback =
        createBuffer(*ctx, total, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "ibl readback");
    ctx->submitNow([&](VkCommandBuffer cmd) {
      for (VkImage i : {im.source.image.get(), im.irradiance.image.get(), im.specular.image.get(),
                        im.lut.image.get()})
        layersBarrier(cmd, i, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                      VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
      for (const LevelCopy& c : copies) {
        VkBufferImageCopy r{};
        r.bufferOffset = c.offset;
        r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, c.level, 0, c.layers};
        r.imageExtent = {c.size, c.size, 1};
        vkCmdCopyImageToBuffer(cmd, c.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               readback.buffer.get(), 1, &r);
      }
      transferToHostBarrier(cmd, readback.buffer.get());
    });
    IblMaps out;
    size_t k = 0;
    for (uint32_t l = 0; l < im.sourceLevels; ++l)
      out.source.push_back(cubeOf(unpack(copies[k++], readback.mapped)));
    out.irradiance = cubeOf(unpack(copies[k++], readback.mapped));
    for (uint32_t l = 0; l < im.specularLevels; ++l)
      out.specular.push_back(cubeOf(unpack(copies[k++], readback.mapped)));
    out.lut = unpack(copies[k++], readback.mapped)[0];
    const auto* sh = static_cast<const glm::vec4*>(im.sh.mapped);
    for (size_t i = 0; i < 9; ++i) out.sh[i] = glm::vec3(sh[i]);
    return out;
  }
};

GpuIblBaker::GpuIblBaker(const GpuOptions& options) : impl_(std::make_unique<Impl>(options)) {}
GpuIblBaker::~GpuIblBaker() = default;

IblMaps GpuIblBaker::bake(const EnvMap& env, const IblSettings& settings) {
  return impl_->run(env, settings);
}

void GpuIblBaker::setProfiling(bool on) {
  impl_->ctx->setProfiling(on);
}

std::vector<GpuPassTime> GpuIblBaker::takePassTimes() {
  std::vector<GpuPassTime> out;
  for (const gpu::PassTime& t : impl_->ctx->takePassTimes()) out.push_back({t.pass, t.ms});
  return out;
}

const DeviceCaps& GpuIblBaker::caps() const {
  return impl_->ctx->caps();
}

std::vector<std::string> GpuIblBaker::validationMessages() const {
  return impl_->ctx->messages();
}

}  // namespace moire

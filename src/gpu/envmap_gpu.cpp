#include "gpu/envmap_gpu.hpp"
#include "gpu/shader_module.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>

#include <glm/vec4.hpp>

#include "core/error.hpp"
#include "gpu/env_images.hpp"
#include "gpu/resources.hpp"
#include "gpu/shader_compiler.hpp"
#include "gpu/vk_context.hpp"

namespace fs = std::filesystem;

namespace moire {

using namespace gpu;

namespace {

constexpr uint32_t kGroup = 8;  // local_size_x and _y of envmap_convert.comp

int faceCount(EnvMapType t) {
  return t == EnvMapType::Cube ? 6 : t == EnvMapType::Paraboloid ? 2 : 1;
}

}  // namespace

struct GpuEnvmapConverter::Impl {
  std::unique_ptr<VkContext> ctx;
  std::string shaderDir, cacheDir;
  OwnedSetLayout setLayout;
  OwnedPipelineLayout layout;
  OwnedShaderModule module;
  OwnedPipeline pipeline;
  // Lat-long: REPEAT across the u seam, CLAMP_TO_EDGE at the poles; the others CLAMP_TO_EDGE
  // (the cube's address modes are ignored: seamless filtering, spec 16.5.4). Bilinear within a
  // level, LINEAR between levels (the shader always gives an explicit LOD).
  OwnedSampler repeatU, clamp;
  GpuImage dummyFlat, dummyCube;  // the unused source binding's placeholder (1x1)

  explicit Impl(const GpuOptions& o) {
    ContextOptions co;
    co.deviceIndex = o.deviceIndex;
    co.validation = o.validation;
    cacheDir = resolveCacheDir(o.cacheDir);
    co.pipelineCacheFile = pipelineCachePath(cacheDir);
    ctx = std::make_unique<VkContext>(co);
    shaderDir = resolveShaderDir(o.shaderDir);
    init();
  }

  void init() {
    VkContext& c = *ctx;
    // Linear filtering of R32G32B32A32_SFLOAT is optional (spec 34.3, "Required Format
    // Support"): say so instead of failing validation.
    VkFormatProperties fp{};
    vkGetPhysicalDeviceFormatProperties(c.physicalDevice(), kEnvFormat, &fp);
    const VkFormatFeatureFlags need =
        VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
        VK_FORMAT_FEATURE_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
    if ((fp.optimalTilingFeatures & need) != need)
      throw DeviceError(
          "envmap convert on the GPU needs R32G32B32A32_SFLOAT storage images with linear "
          "filtering, which " +
          c.caps().name + " does not support");
    VkDevice dev = c.device();
    // Bindings 0, 1: the source as a 2D array and as a cube (the unused one a 1x1 placeholder);
    // binding 2: the destination storage image.
    PassLayout cl = createPassLayout(c,
                                     {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                                      {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
                                      {2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}},
                                     sizeof(EnvConvertPush), "envmap convert");
    setLayout = std::move(cl.set);
    layout = std::move(cl.layout);

    module = loadShaderModule(c, shaderDir, cacheDir, "envmap_convert.comp", ShaderStage::Compute);

    VkComputePipelineCreateInfo pci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    pci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    pci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    pci.stage.module = module.get();
    pci.stage.pName = "main";
    pci.layout = layout.get();
    VkPipeline rawPipe = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateComputePipelines(dev, c.pipelineCache(), 1, &pci, nullptr, &rawPipe));
    pipeline = OwnedPipeline(dev, rawPipe);
    c.name(VK_OBJECT_TYPE_PIPELINE, rawPipe, "envmap convert");

    SamplerDesc sd;
    sd.magFilter = sd.minFilter = Filter::Linear;
    sd.mipmapMode = MipmapMode::Linear;
    sd.addressModeU = AddressMode::Repeat;
    sd.addressModeV = sd.addressModeW = AddressMode::ClampToEdge;
    repeatU = createSampler(c, sd, "envmap repeat-u sampler");
    sd.addressModeU = AddressMode::ClampToEdge;
    clamp = createSampler(c, sd, "envmap clamp sampler");

    // Placeholders, cleared once so that they are valid to sample (the shader never reads them
    // on its taken branch, but the descriptors must still be valid: spec 14.2.4).
    dummyFlat = createLayered(c, 1, 1, 1, false,
                              VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                              "envmap placeholder 2d");
    dummyCube = createLayered(c, 1, 1, 6, true,
                              VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                              "envmap placeholder cube");
    c.submitNow([&](VkCommandBuffer cmd) {
      for (VkImage im : {dummyFlat.image.get(), dummyCube.image.get()}) {
        recordPlaceholderClear(cmd, im, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
      }
    });
  }

  EnvMap convert(const EnvMap& in, EnvMapType to, int size, const SphereFrame& frame, float lod,
                 bool manualCube) {
    if (size <= 0) throw InputError("", "--size", "the face size must be positive");
    if (!(lod >= 0.0f)) throw InputError("", "--lod", "the LOD must be zero or positive");
    checkEnvMap(in);
    VkContext& c = *ctx;
    VkDevice dev = c.device();
    const bool srcCube = in.type == EnvMapType::Cube;
    const auto sw = static_cast<uint32_t>(in.faces[0].width);
    const auto sh = static_cast<uint32_t>(in.faces[0].height);
    const uint32_t dw = to == EnvMapType::LatLong ? 2u * uint32_t(size) : uint32_t(size);
    const uint32_t dh = uint32_t(size);
    const auto dLayers = static_cast<uint32_t>(faceCount(to));
    const VkPhysicalDeviceLimits& lim = c.limits();
    const uint32_t maxDim = srcCube ? lim.maxImageDimensionCube : lim.maxImageDimension2D;
    if (sw > maxDim || sh > maxDim || dw > lim.maxImageDimension2D)
      throw InputError("", "--size", "the map is larger than " + c.caps().name + " allows");

    // A mip chain only when a LOD above 0 is asked for: LOD-0 conversions stay one level.
    const bool chain = lod > 0.0f;
    GpuEnvironment src;
    std::vector<Buffer> staging;
    GpuImage dst = createLayered(c, dw, dh, dLayers, false,
                                 VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                 "envmap destination");
    const VkDeviceSize dstFace = VkDeviceSize{16} * dw * dh;
    Buffer readback = createBuffer(c, dstFace * dLayers, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true,
                                   "envmap readback");
    // The source is uploaded (and its chain blitted) in its own submission first, so that its
    // views exist when the descriptors are written below.
    c.submitNow([&](VkCommandBuffer cmd) {
      src = recordEnvironmentUpload(c, cmd, in, chain, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                    staging, "envmap source");
    });
    const VkImageView facesView = srcCube && manualCube ? src.faces.get() : VK_NULL_HANDLE;

    // Descriptors: the source in its own binding, the placeholder in the other.
    const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2},
                                           {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1}};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpci.maxSets = 1;
    dpci.poolSizeCount = 2;
    dpci.pPoolSizes = sizes;
    VkDescriptorPool rawPool = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateDescriptorPool(dev, &dpci, nullptr, &rawPool));
    OwnedDescriptorPool pool(dev, rawPool);
    VkDescriptorSet set = VK_NULL_HANDLE;
    VkDescriptorSetLayout sl = setLayout.get();
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = rawPool;
    dai.descriptorSetCount = 1;
    dai.pSetLayouts = &sl;
    MOIRE_VK_CHECK(vkAllocateDescriptorSets(dev, &dai, &set));
    VkSampler flatSampler = in.type == EnvMapType::LatLong ? repeatU.get() : clamp.get();
    const VkDescriptorImageInfo flatInfo{
        flatSampler,
        srcCube ? (facesView ? facesView : dummyFlat.view.get()) : src.image.view.get(),
        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    const VkDescriptorImageInfo cubeInfo{clamp.get(),
                                         srcCube ? src.image.view.get() : dummyCube.view.get(),
                                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    const VkDescriptorImageInfo dstInfo{VK_NULL_HANDLE, dst.view.get(), VK_IMAGE_LAYOUT_GENERAL};
    const VkDescriptorImageInfo* infos[3] = {&flatInfo, &cubeInfo, &dstInfo};
    VkWriteDescriptorSet w[3]{};
    for (uint32_t i = 0; i < 3; ++i) {
      w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      w[i].dstSet = set;
      w[i].dstBinding = i;
      w[i].descriptorCount = 1;
      w[i].descriptorType =
          i < 2 ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER : VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
      w[i].pImageInfo = infos[i];
    }
    vkUpdateDescriptorSets(dev, 3, w, 0, nullptr);

    EnvConvertPush push{};
    push.types = glm::ivec4(envShaderType(in.type), envShaderType(to), int(dw), int(dh));
    push.srcToViewer = glm::vec4(in.sphere.toViewer, 0.0f);
    push.srcUp = glm::vec4(in.sphere.up, 0.0f);
    push.dstToViewer = glm::vec4(frame.toViewer, 0.0f);
    push.dstUp = glm::vec4(frame.up, 0.0f);
    push.lod = glm::vec4(lod, facesView != VK_NULL_HANDLE ? 1.0f : 0.0f, 0.0f, 0.0f);

    constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    constexpr VkPipelineStageFlags2 kCopy = VK_PIPELINE_STAGE_2_COPY_BIT;
    c.submitNow([&](VkCommandBuffer cmd) {
      // Storage writes need GENERAL (spec 12.4 "Image Layouts").
      layersBarrier(cmd, dst.image.get(), kCompute, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
                    kCompute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.get());
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.get(), 0, 1, &set, 0,
                              nullptr);
      vkCmdPushConstants(cmd, layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
      c.passBegin(cmd, "envmap conversion");
      vkCmdDispatch(cmd, (dw + kGroup - 1) / kGroup, (dh + kGroup - 1) / kGroup, dLayers);
      c.passEnd(cmd, "envmap conversion");
      // The shader's writes -> the readback copy.
      layersBarrier(cmd, dst.image.get(), kCompute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_IMAGE_LAYOUT_GENERAL, kCopy, VK_ACCESS_2_TRANSFER_READ_BIT,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
      VkBufferImageCopy down{};
      down.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, dLayers};
      down.imageExtent = {dw, dh, 1};
      vkCmdCopyImageToBuffer(cmd, dst.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                             readback.buffer.get(), 1, &down);
      transferToHostBarrier(cmd, readback.buffer.get());
    });

    EnvMap out;
    out.type = to;
    out.sphere = frame;
    for (uint32_t l = 0; l < dLayers; ++l) {
      ImageF img(static_cast<int>(dw), static_cast<int>(dh));
      std::memcpy(img.pixels.data(), static_cast<const char*>(readback.mapped) + l * dstFace,
                  dstFace);
      out.faces.push_back(std::move(img));
    }
    return out;
  }
};

GpuEnvmapConverter::GpuEnvmapConverter(const GpuOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
GpuEnvmapConverter::~GpuEnvmapConverter() = default;

EnvMap GpuEnvmapConverter::convert(const EnvMap& in, EnvMapType to, int size,
                                   const SphereFrame& frame, float lod, bool manualCube) {
  return impl_->convert(in, to, size, frame, lod, manualCube);
}

void GpuEnvmapConverter::setProfiling(bool on) {
  impl_->ctx->setProfiling(on);
}

std::vector<GpuPassTime> GpuEnvmapConverter::takePassTimes() {
  std::vector<GpuPassTime> out;
  for (const gpu::PassTime& t : impl_->ctx->takePassTimes()) out.push_back({t.pass, t.ms});
  return out;
}

const DeviceCaps& GpuEnvmapConverter::caps() const {
  return impl_->ctx->caps();
}

std::vector<std::string> GpuEnvmapConverter::validationMessages() const {
  return impl_->ctx->messages();
}

}  // namespace moire

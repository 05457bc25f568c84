#include "gpu/frame_targets.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "gpu/mesh_pipelines.hpp"
#include "gpu/vk_check.hpp"

namespace moire::gpu {

namespace {

// IEEE 754 binary16 -> binary32, exact (every half is a float): sign, 5-bit exponent (bias 15),
// 10-bit fraction; subnormals, infinities and NaNs included.
float halfToFloat(uint16_t v) {
  const uint32_t sign = uint32_t{v & 0x8000u} << 16;
  const uint32_t exp = (v >> 10) & 0x1Fu, frac = v & 0x3FFu;
  float mag;
  if (exp == 0)
    mag = std::ldexp(static_cast<float>(frac), -24);  // subnormal (or zero)
  else if (exp == 31)
    mag = frac ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  else
    mag = std::ldexp(static_cast<float>(frac | 0x400u), static_cast<int>(exp) - 25);
  uint32_t bits = 0;
  std::memcpy(&bits, &mag, 4);
  bits |= sign;
  std::memcpy(&mag, &bits, 4);
  return mag;
}

// Format support for these exact images (vkGetPhysicalDeviceImageFormatProperties): colour
// attachment with blending and transfer source for the float target, depth attachment for D32
// (both required formats, spec "Required Format Support"), and the sample count.
void checkSamples(VkContext& ctx, const TargetSpec& s, VkFormat f, VkImageUsageFlags usage,
                  const char* what, int n) {
  VkImageFormatProperties ip{};
  const VkResult r = vkGetPhysicalDeviceImageFormatProperties(
      ctx.physicalDevice(), f, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL, usage, 0, &ip);
  // Out of memory is reported as such, not as "cannot render" from the zeroed properties.
  if (r != VK_SUCCESS && r != VK_ERROR_FORMAT_NOT_SUPPORTED) MOIRE_VK_CHECK(r);
  if (r == VK_ERROR_FORMAT_NOT_SUPPORTED ||
      !(ip.sampleCounts & static_cast<VkSampleCountFlagBits>(n)) || ip.maxExtent.width < s.width ||
      ip.maxExtent.height < s.height)
    throw DeviceError(std::string("the device cannot render ") + std::to_string(s.width) + "x" +
                      std::to_string(s.height) + " " + what + " images with " + std::to_string(n) +
                      " samples");
}

void makeDepthResolve(VkContext& ctx, Targets& t, ImageDesc d) {
  // Depth resolve in dynamic rendering (Vulkan 1.2 core; VkRenderingAttachmentInfo::resolveMode):
  // the spec requires SAMPLE_ZERO in supportedDepthResolveModes ("Limits",
  // VkPhysicalDeviceDepthStencilResolveProperties); checked anyway so a driver without it fails
  // clearly instead of at validation.
  VkPhysicalDeviceDepthStencilResolveProperties dsr{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DEPTH_STENCIL_RESOLVE_PROPERTIES};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  p2.pNext = &dsr;
  vkGetPhysicalDeviceProperties2(ctx.physicalDevice(), &p2);
  if (!(dsr.supportedDepthResolveModes & VK_RESOLVE_MODE_SAMPLE_ZERO_BIT))
    throw DeviceError(
        "the device offers no SAMPLE_ZERO depth resolve, which SMAA depth edges with MSAA need");
  d.samples = VK_SAMPLE_COUNT_1_BIT;
  d.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  checkSamples(ctx, t.spec, kDepthFormat, d.usage, "D32_SFLOAT (depth resolve)", 1);
  t.depthResolve = createImage(ctx, d, "depth resolve target");
}

}  // namespace

uint64_t targetBytesPerRow(const TargetSpec& s) {
  // The single-sample colour and its readback (16 bytes a texel each), the multisampled colour,
  // the depth (4 bytes a sample), and for SMAA depth edges the depth resolve and its readback.
  const uint64_t texel = s.texelBytes();
  uint64_t perRow = uint64_t{s.width} * (2 * texel + 4 * static_cast<uint64_t>(s.samples));
  if (s.colorSamples > 1)
    perRow += uint64_t{s.width} * texel * static_cast<uint64_t>(s.colorSamples);
  if (s.depthOut) perRow += uint64_t{s.width} * (s.samples > 1 ? 8 : 4);
  return perRow;
}

void releaseTargets(Targets& t) {
  // Move the old targets out and let them die here, each handle before its memory (a
  // member-wise move assignment would free the memory first).
  { Targets old = std::move(t); }
  t = Targets{};
}

void ensureTargets(VkContext& ctx, Targets& t, const TargetSpec& s) {
  const TargetSpec& have = t.spec;
  if (have.width == s.width && have.height == s.height && have.samples == s.samples &&
      have.colorSamples == s.colorSamples && have.customLocations == s.customLocations &&
      have.colorFormat == s.colorFormat && (have.depthOut || !s.depthOut))
    return;
  releaseTargets(t);
  const VkImageUsageFlags colorUsage =
      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  const char* colorName =
      s.colorFormat == kColorFormat16 ? "R16G16B16A16_SFLOAT" : "R32G32B32A32_SFLOAT";
  checkSamples(ctx, s, s.colorFormat, colorUsage, colorName, s.colorSamples);
  // The depth attachment is a transfer source only when it is read back single-sample; the
  // no-depth-output path keeps its usage (and so its layout choices on real hardware) as is.
  const VkImageUsageFlags depthUsage =
      VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT |
      (s.depthOut && s.samples == 1 ? VkImageUsageFlags{VK_IMAGE_USAGE_TRANSFER_SRC_BIT}
                                    : VkImageUsageFlags{0});
  checkSamples(ctx, s, kDepthFormat, depthUsage, "D32_SFLOAT", s.samples);
  if (s.colorSamples > 1)
    checkSamples(ctx, s, s.colorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, colorName,
                 s.colorSamples);
  ImageDesc c;
  c.width = s.width;
  c.height = s.height;
  c.format = s.colorFormat;
  c.usage = colorUsage;
  t.color = createImage(ctx, c, "colour target");
  if (s.colorSamples > 1) {
    c.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    c.samples = static_cast<VkSampleCountFlagBits>(s.colorSamples);
    t.colorMs = createImage(ctx, c, "colour target (multisampled)");
  }
  ImageDesc d;
  d.width = s.width;
  d.height = s.height;
  d.format = kDepthFormat;
  d.usage = depthUsage;
  d.samples = static_cast<VkSampleCountFlagBits>(s.samples);
  d.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
  // A depth attachment rendered with custom sample locations must be made for them
  // (VK_IMAGE_CREATE_SAMPLE_LOCATIONS_COMPATIBLE_DEPTH_BIT_EXT). Its contents are cleared at
  // the start of every band (loadOp CLEAR from UNDEFINED), so no transition needs the locations.
  if (s.customLocations) d.flags |= VK_IMAGE_CREATE_SAMPLE_LOCATIONS_COMPATIBLE_DEPTH_BIT_EXT;
  t.depth = createImage(ctx, d, "depth target");
  if (s.depthOut) {
    if (s.samples > 1) makeDepthResolve(ctx, t, d);
    // The depth aspect of D32_SFLOAT copies as one 32-bit float per texel (spec "Copying Data
    // Between Buffers and Images", depth/stencil aspect copies); a transfer source too, for the
    // temporal AA pass's copy of it on the device (gpu/taa_pass.hpp).
    t.depthReadback =
        createBuffer(ctx, VkDeviceSize{s.width} * s.height * 4,
                     VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true,
                     "depth readback");
  }
  t.readback = createBuffer(ctx, VkDeviceSize{s.width} * s.height * s.texelBytes(),
                            VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "readback");
  t.spec = s;
}

void recordTargetsToAttachments(VkCommandBuffer cmd, const Targets& t) {
  // The previous frame's readback or post input (a copy or, from a 16-bit target, a blit: any
  // transfer) and attachment use are the only earlier accesses; UNDEFINED discards the old
  // contents, which the clear overwrites anyway.
  const VkAccessFlags2 colorRw =
      VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  barrier(cmd, {t.color.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
                VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, colorRw,
                VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
  if (t.spec.colorSamples > 1)
    barrier(cmd, {t.colorMs.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                  VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_NONE,
                  VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                  colorRw, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
  const VkPipelineStageFlags2 fragTests =
      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
  barrier(cmd, {t.depth.image.get(), VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, fragTests, VK_ACCESS_2_NONE,
                VK_IMAGE_LAYOUT_UNDEFINED, fragTests,
                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL});
  if (t.spec.depthOut && t.spec.samples > 1)
    // Resolve writes happen in COLOR_ATTACHMENT_OUTPUT with COLOR_ATTACHMENT_WRITE access,
    // "whether the attachments are color or depth/stencil attachments" (spec "Render Pass",
    // multisample resolve operations).
    barrier(cmd,
            {t.depthResolve.image.get(), VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1,
             VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_NONE,
             VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
             VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL});
}

void recordTargetsReadback(VkCommandBuffer cmd, const Targets& t, uint32_t rows, bool readColor) {
  const uint32_t w = t.spec.width;
  // Colour (or the resolve, written in COLOR_ATTACHMENT_OUTPUT) -> buffer -> host, or to the
  // post pass's copy or blit (any transfer stage).
  barrier(cmd, {t.color.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                readColor ? VK_PIPELINE_STAGE_2_COPY_BIT : VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
  if (readColor) {
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {w, rows, 1};
    vkCmdCopyImageToBuffer(cmd, t.color.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           t.readback.buffer.get(), 1, &copy);
    transferToHostBarrier(cmd, t.readback.buffer.get());
  }
  if (!t.spec.depthOut) return;
  // Depth: the attachment (written in the fragment tests) or its resolve (written in
  // COLOR_ATTACHMENT_OUTPUT) -> buffer -> host.
  const bool msaaDepth = t.spec.samples > 1;
  const GpuImage& src = msaaDepth ? t.depthResolve : t.depth;
  const VkPipelineStageFlags2 fragTests =
      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
  barrier(cmd, {src.image.get(), VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1,
                msaaDepth ? VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT : fragTests,
                msaaDepth ? VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT
                          : VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
  VkBufferImageCopy dc{};
  dc.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
  dc.imageExtent = {w, rows, 1};
  vkCmdCopyImageToBuffer(cmd, src.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                         t.depthReadback.buffer.get(), 1, &dc);
  transferToHostBarrier(cmd, t.depthReadback.buffer.get());
}

void copyBandToHost(const Targets& t, uint32_t y0, uint32_t rows, int down, ImageF& out,
                    ImageF* depth) {
  // Vulkan's image row 0 is framebuffer y = 0, the top row: the copy is already in ImageF order,
  // band row r is frame row y0 + r.
  const uint32_t w = t.spec.width;
  const auto* z = depth ? static_cast<const float*>(t.depthReadback.mapped) : nullptr;
  const bool half = t.spec.colorFormat == kColorFormat16;
  const auto* h = static_cast<const uint16_t*>(t.readback.mapped);
  if (down == 1) {
    const size_t first = size_t{y0} * w, n = size_t{rows} * w;
    if (half)
      for (size_t i = 0; i < 4 * n; ++i) out.pixels[4 * first + i] = halfToFloat(h[i]);
    else
      std::memcpy(out.pixels.data() + 4 * first, t.readback.mapped, 4 * n * sizeof(float));
    if (z)
      for (size_t i = 0; i < n; ++i) depth->pixels[4 * (first + i)] = z[i];
    return;
  }
  const int k = down;
  const float inv = 1.0f / static_cast<float>(k * k);
  const auto* c = static_cast<const glm::vec4*>(t.readback.mapped);
  const auto texel = [&](size_t i) {
    if (!half) return c[i];
    return glm::vec4(halfToFloat(h[4 * i]), halfToFloat(h[4 * i + 1]), halfToFloat(h[4 * i + 2]),
                     halfToFloat(h[4 * i + 3]));
  };
  for (int oy = static_cast<int>(y0) / k; oy < static_cast<int>(y0 + rows) / k; ++oy) {
    const size_t by = static_cast<size_t>(oy * k) - y0;  // the block's first row in the band
    for (int x = 0; x < out.width; ++x) {
      glm::vec4 sum(0.0f);
      for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i)
          sum += texel((by + static_cast<size_t>(j)) * w + static_cast<size_t>(x * k + i));
      out.set(x, oy, sum * inv);
      if (z) depth->pixels[4 * (static_cast<size_t>(oy) * out.width + x)] = z[by * w + x * k];
    }
  }
}

}  // namespace moire::gpu

#include "gpu/display_image.hpp"

#include <cstring>
#include <utility>

#include "gpu/vk_check.hpp"

namespace moire::gpu {

void recordToDisplay(VkContext& ctx, VkCommandBuffer cmd, VkImage src, VkFormat srcFormat,
                     uint32_t w, uint32_t h, GpuImage& display) {
  if (!display.image || display.width != w || display.height != h) {
    // A presenter may still be sampling the old image in a submission that has not completed:
    // a size change (rare) waits for the device before it goes.
    if (display.image) MOIRE_VK_CHECK(vkDeviceWaitIdle(ctx.device()));
    { GpuImage old = std::move(display); }
    ImageDesc d;
    d.width = w;
    d.height = h;
    d.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    // TRANSFER_SRC: readDisplay (screenshots of the presented frame).
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
              VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    display = createImage(ctx, d, "display image");
  }
  // Earlier: a presenter sampled it (FRAGMENT_SHADER reads: WAR) or a frame copied into it
  // (transfer writes: WAW). UNDEFINED: its old contents are not needed.
  barrier(cmd, {display.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
  recordCopyImage(cmd, src, srcFormat, display, w, h);  // a 16-bit target widened exactly
  barrier(cmd, {display.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
}

ImageF readDisplay(VkContext& ctx, const GpuImage& display) {
  ImageF out(static_cast<int>(display.width), static_cast<int>(display.height));
  const VkDeviceSize bytes = out.pixels.size() * sizeof(float);
  Buffer rb = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "display readback");
  ctx.submitNow([&](VkCommandBuffer cmd) {
    // After the copy that filled it and a presenter's sampled reads (earlier submissions).
    barrier(cmd, {display.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                  VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {display.width, display.height, 1};
    vkCmdCopyImageToBuffer(cmd, display.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           rb.buffer.get(), 1, &copy);
    transferToHostBarrier(cmd, rb.buffer.get());
    barrier(cmd, {display.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1,
                  VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_NONE,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
  });
  std::memcpy(out.pixels.data(), rb.mapped, bytes);
  return out;
}

}  // namespace moire::gpu

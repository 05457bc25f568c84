#pragma once
// The geometry pass's render targets (colour, multisampled colour, depth, the SMAA depth
// resolve) and their readback buffers, kept across frames of the same shape; the barriers that
// take them into a band's rendering and out to the host; the copy of a band into the caller's
// image (FSAA's k x k box filter on the way).
#include <cstdint>

#include "core/image.hpp"
#include "gpu/resources.hpp"

namespace moire::gpu {

// What the targets are made for. Targets able to hand out depth serve a frame that needs none.
struct TargetSpec {
  uint32_t width = 0, height = 0;  // one band's
  int samples = 1;                 // rasterization and depth
  int colorSamples = 1;            // the colour attachment: fewer than samples only for csaa
  bool customLocations = false;    // depth made SAMPLE_LOCATIONS_COMPATIBLE
  bool depthOut = false;           // the depth of sample 0 is read back (SMAA depth edges)
  VkFormat colorFormat = VK_FORMAT_R32G32B32A32_SFLOAT;  // or R16G16B16A16_SFLOAT
  uint32_t texelBytes() const { return colorFormat == VK_FORMAT_R16G16B16A16_SFLOAT ? 8 : 16; }
};

struct Targets {
  TargetSpec spec;
  GpuImage color;    // single-sample float image read back (the resolve target under MSAA)
  GpuImage colorMs;  // multisampled colour (colorSamples > 1 only)
  GpuImage depth;
  Buffer readback;
  // SMAA depth edges only: the depth read back, from `depth` itself when single-sample, else
  // from a SAMPLE_ZERO resolve into `depthResolve`.
  GpuImage depthResolve;
  Buffer depthReadback;
  bool made() const { return spec.width != 0; }
};

// Makes `t` fit `spec` (nothing when it already does); throws DeviceError when the device cannot
// make the images at that size and sample count.
void ensureTargets(VkContext& ctx, Targets& t, const TargetSpec& spec);
// Frees them, each handle before its memory.
void releaseTargets(Targets& t);
// Bytes per row of the targets ensureTargets makes (the band budget is counted in these).
uint64_t targetBytesPerRow(const TargetSpec& spec);

// Before a band's rendering: the attachments to their attachment layouts (contents discarded,
// the clear overwrites them).
void recordTargetsToAttachments(VkCommandBuffer cmd, const Targets& t);
// After it: the colour (or its resolve) and, with depthOut, the depth of sample 0 copied to the
// readback buffers and made visible to the host. `rows` of the band were rendered. Without
// `readColor` the colour stays on the device, in TRANSFER_SRC_OPTIMAL with its writes available
// to COPY (the post pass copies it from there).
void recordTargetsReadback(VkCommandBuffer cmd, const Targets& t, uint32_t rows,
                           bool readColor = true);
// The band's rows (frame rows y0 .. y0 + rows - 1 at the targets' width) from the readback
// buffers into `out` (and the depth's red channel), box-filtered down by `down` (FSAA; 1: a
// copy). Each output pixel of FSAA is the mean of its k x k block, rows j then columns i; its
// depth the block's top-left texel's (core smaaFsaaDepth's rule).
void copyBandToHost(const Targets& t, uint32_t y0, uint32_t rows, int down, ImageF& out,
                    ImageF* depth);

}  // namespace moire::gpu

#pragma once
// Records one band of the geometry pass: the attachments cleared, the environment background,
// every draw of the order with its pipeline, cull state and material set, the MSAA resolve at
// the end of rendering, and the readback copies.
#include <vector>

#include "gpu/frame_targets.hpp"
#include "gpu/gpu_layout.hpp"
#include "gpu/mesh_pipelines.hpp"

namespace moire::gpu {

// A draw of the order, as the command buffer needs it.
struct DrawCall {
  uint32_t firstIndex = 0, indexCount = 0;
  int32_t vertexOffset = 0;
  bool mirrored = false;  // a mirrored world matrix flips the winding
  VkDescriptorSet materialSet = VK_NULL_HANDLE;
};

struct GeometryPass {
  const Targets* targets = nullptr;
  uint32_t width = 0, height = 0;  // the whole frame's
  glm::vec4 clear{0.0f};
  bool background = false;  // render.environment.background: drawn first, under everything
  MeshPipelines* pipelines = nullptr;
  const MeshPipeKey* key = nullptr;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkDescriptorSet frameSet = VK_NULL_HANDLE;
  VkDescriptorSet firstMaterialSet = VK_NULL_HANDLE;  // the background binds it with set 0
  VkBuffer vertices = VK_NULL_HANDLE, indices = VK_NULL_HANDLE;
  const std::vector<DrawData>* draws = nullptr;
  const std::vector<DrawCall>* calls = nullptr;
  // false: the colour stays on the device for the post pass (recordTargetsReadback).
  bool readColor = true;
};

// Rows y0 .. y0 + rows - 1 of the frame into the targets (rows high), then read back.
void recordGeometryBand(VkContext& ctx, VkCommandBuffer cmd, const GeometryPass& p, uint32_t y0,
                        uint32_t rows);

}  // namespace moire::gpu

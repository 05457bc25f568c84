#include "gpu/geometry_pass.hpp"

namespace moire::gpu {

namespace {

// Dynamic rendering's attachments (spec "vkCmdBeginRendering"). Under MSAA the multisampled
// colour is resolved with AVERAGE into the float image at the end of rendering
// (VkRenderingAttachmentInfo::resolveMode); with SMAA depth edges the depth of sample 0 is
// resolved with SAMPLE_ZERO.
struct Attachments {
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  Attachments(const Targets& t, const glm::vec4& clear) {
    const bool msaa = t.spec.colorSamples > 1, msaaDepth = t.spec.samples > 1;
    const bool depthOut = t.spec.depthOut;
    color.imageView = msaa ? t.colorMs.view.get() : t.color.view.get();
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    if (msaa) {
      color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
      color.resolveImageView = t.color.view.get();
      color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    }
    color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    color.storeOp = msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
    color.clearValue.color = {{clear.r, clear.g, clear.b, clear.a}};
    depth.imageView = t.depth.view.get();
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    // Read back single-sample: STORE; under MSAA the SAMPLE_ZERO resolve writes the copy source
    // and the multisampled depth itself is still not needed after the pass.
    depth.storeOp =
        depthOut && !msaaDepth ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE;
    depth.clearValue.depthStencil = {1.0f, 0};
    if (depthOut && msaaDepth) {
      depth.resolveMode = VK_RESOLVE_MODE_SAMPLE_ZERO_BIT;
      depth.resolveImageView = t.depthResolve.view.get();
      depth.resolveImageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    }
  }
};

BlendKind blendKind(const DrawData& d) {
  if (d.alphaMode == MOIRE_ALPHA_BLEND) return BlendKind::Blend;
  return (d.flags & MOIRE_FLAG_ALPHA_TO_COVERAGE) != 0u ? BlendKind::AlphaToCoverage
                                                        : BlendKind::Opaque;
}

void recordDraws(VkCommandBuffer cmd, const GeometryPass& p) {
  const std::vector<DrawCall>& calls = *p.calls;
  if (calls.empty()) return;
  const VkDeviceSize zero = 0;
  vkCmdBindVertexBuffers(cmd, 0, 1, &p.vertices, &zero);
  vkCmdBindIndexBuffer(cmd, p.indices, 0, VK_INDEX_TYPE_UINT32);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout, MOIRE_SET_FRAME, 1,
                          &p.frameSet, 0, nullptr);
  VkPipeline bound = VK_NULL_HANDLE;
  VkDescriptorSet boundSet = VK_NULL_HANDLE;
  for (size_t k = 0; k < calls.size(); ++k) {
    const DrawCall& c = calls[k];
    if (c.indexCount == 0) continue;
    const DrawData& d = (*p.draws)[k];
    VkPipeline want = p.pipelines->mesh(*p.key, blendKind(d), drawVariant(d));
    if (want != bound) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, want);
      bound = want;
    }
    // glTF front faces are counter-clockwise; a mirrored world matrix flips the winding
    // (glTF 2.0 3.7.4), and the y-flipped projection keeps Vulkan's sign (spec "Basic Polygon
    // Rasterization").
    vkCmdSetCullMode(
        cmd, (d.flags & MOIRE_FLAG_DOUBLE_SIDED) ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
    vkCmdSetFrontFace(cmd, c.mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
    // Consecutive draws of one material share its set: bound once (binding a set is not free on
    // llvmpipe, and pipelines of one layout keep compatible sets bound, spec "Pipeline Layout
    // Compatibility").
    if (c.materialSet != boundSet) {
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout, MOIRE_SET_MATERIAL, 1,
                              &c.materialSet, 0, nullptr);
      boundSet = c.materialSet;
    }
    const PushConstants pc{static_cast<uint32_t>(k)};
    vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof pc, &pc);
    vkCmdDrawIndexed(cmd, c.indexCount, 1, c.firstIndex, c.vertexOffset, 0);
  }
}

}  // namespace

void recordGeometryBand(VkContext& ctx, VkCommandBuffer cmd, const GeometryPass& p, uint32_t y0,
                        uint32_t rows) {
  const Targets& t = *p.targets;
  recordTargetsToAttachments(cmd, t);
  const Attachments att(t, p.clear);
  ctx.passBegin(cmd, "geometry");
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {p.width, rows}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &att.color;
  ri.pDepthAttachment = &att.depth;
  vkCmdBeginRendering(cmd, &ri);
  // The full frame's viewport moved up by the band's first row (viewport y = -y0, spec
  // "Controlling the Viewport": every framebuffer position is the full frame's minus y0),
  // clipped by the scissor and the render area to the band. The projection already flips y.
  const VkViewport viewport{0.0f,
                            -static_cast<float>(y0),
                            static_cast<float>(p.width),
                            static_cast<float>(p.height),
                            0.0f,
                            1.0f};
  const VkRect2D scissor{{0, 0}, {p.width, rows}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  if (p.background) {
    // render.environment.background: drawn first, under everything (env_background.frag).
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.pipelines->background(*p.key));
    const VkDescriptorSet sets[2] = {p.frameSet, p.firstMaterialSet};
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout, MOIRE_SET_FRAME, 2,
                            sets, 0, nullptr);
    vkCmdDraw(cmd, 3, 1, 0, 0);
  }
  recordDraws(cmd, p);
  // The resolve happens at the end of the render pass instance: timestamps around
  // vkCmdEndRendering measure it (on a tiler such as llvmpipe the rasterization of the last
  // bins may land there too; docs/PERFORMANCE.md says what lavapipe shows).
  ctx.passEnd(cmd, "geometry");
  const bool msaa = t.spec.colorSamples > 1;
  if (msaa) ctx.passBegin(cmd, "resolve");
  vkCmdEndRendering(cmd);
  if (msaa) ctx.passEnd(cmd, "resolve");
  if (!p.readColor) {
    recordTargetsReadback(cmd, t, rows, false);
    return;
  }
  ctx.passBegin(cmd, "readback");
  recordTargetsReadback(cmd, t, rows);
  ctx.passEnd(cmd, "readback");
}

}  // namespace moire::gpu

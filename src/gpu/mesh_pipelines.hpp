#pragma once
// The pipeline cache of the geometry pass: mesh.vert / mesh.frag pipelines by the frame's
// multisample state (MeshPipeKey) and the draw's shader variant, and the environment
// background's full-screen pipelines; each made on first use and kept until the shaders change.
#include <array>
#include <compare>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "gpu/gpu_layout.hpp"
#include "gpu/mixed_samples_vk.hpp"
#include "gpu/shader_compiler.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

// The geometry pass's attachments: linear float colour (32-bit, the parity contract's precision,
// or 16-bit, render.target_format) and a 32-bit float depth (all required formats, spec
// "Required Format Support").
constexpr VkFormat kColorFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kColorFormat16 = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// mesh.frag's optional features, each behind a specialization constant (spec "Specialization
// Constants") so that a draw that does not use one does not pay for it: llvmpipe executes both
// sides of a branch on a flat input for every pixel (docs/PERFORMANCE.md). A pipeline is made
// per variant on first use.
enum Variant : uint32_t {
  kVarShaderPaths = 1u,    // constant_id 0: shader filters and texture debug views
  kVarLightmap = 2u,       // constant_id 13: light maps
  kVarMapping = 4u,        // constant_id 11: projection mappings and the heat map
  kVarEnv = 8u,            // constant_id 10: reflection and environment background
  kVarSpecial = 16u,       // constant_id 12: 1D/3D textures, classification
  kVarMask = 256u,         // constant_id 15: alphaMode MASK's discard (without alpha to coverage)
  kVarAffine = 512u,       // constant_id 16: render.texture.interpolation = affine
  kVarEmissive = 1024u,    // constant_id 17: emissive materials
  kVarPbr = 2048u,         // constant_id 18: render.shading = pbr
  kVarProcedural = 4096u,  // constant_id 19: procedural textures (procedural_texture.glsl)
  // Relief mapping (relief.glsl): constant_id 20, and the mesh.frag module with MOIRE_RELIEF
  // (it writes FragDepth); 21 pom instead of binary refinement, 22 self-shadowing, 23 the
  // silhouette discard.
  kVarRelief = 8192u,
  kVarReliefPom = 16384u,
  kVarReliefShadow = 32768u,
  kVarReliefSilhouette = 65536u,
  kVarNormalMap = 131072u,  // constant_id 24: normal mapping (normal_map.glsl)
};
// Bits 5-7: the shader filter (moire::TextureFilter + 1) that mesh.frag's kShaderFilter
// (constant_id 14) compiles in alone; 0: chosen per draw at run time (the other filters'
// masked-off code cost the anisotropic filters most of their time on llvmpipe).
constexpr uint32_t kVarFilterShift = 5u;
// The variant a draw needs, from what its DrawData asks of mesh.frag.
uint32_t drawVariant(const DrawData& d);

// The frame's multisample state, shared by every draw of the frame.
struct MeshPipeKey {
  int samples = 1;                // rasterization (and depth) samples
  float minSampleShading = 0.0f;  // 0: sample shading off
  bool atCentre = false;          // an emulated pass shaded at the pixel centre (kAtCentre)
  // VK_EXT_sample_locations positions (x0, y0, x1, ...); empty: the standard locations.
  std::vector<float> locations;
  int colorSamples = 1;   // the colour attachment's count: below samples only for csaa
  bool centroid = false;  // render.aa.centroid under MSAA (kCentroid)
  VkFormat colorFormat = kColorFormat;  // render.target_format
  auto operator<=>(const MeshPipeKey&) const = default;
};

enum class BlendKind { Opaque, Blend, AlphaToCoverage };

class MeshPipelines {
 public:
  MeshPipelines(VkContext& ctx, std::string shaderDir, std::string cacheDir,
                VkPipelineLayout layout);
  // The pipeline of a draw: OPAQUE / MASK without blending and with depth writes, BLEND with
  // src*a + dst*(1-a) and no depth writes, MASK with render.aa.alpha_to_coverage.
  VkPipeline mesh(const MeshPipeKey& key, BlendKind kind, uint32_t variant);
  // render.environment.background: one full-viewport triangle drawn first.
  VkPipeline background(const MeshPipeKey& key);
  // Compiles mesh.vert / mesh.frag (and the background shaders once used) from the files again
  // and drops every pipeline. Throws ShaderError and changes nothing when a file does not
  // compile. The caller makes sure the device no longer uses the old pipelines.
  void reload();

 private:
  struct Set {
    std::map<uint32_t, OwnedPipeline> opaque, blend, a2c;  // by variant
  };
  OwnedPipeline make(const MeshPipeKey& key, BlendKind kind, uint32_t variant);
  OwnedPipeline makeBackground(int samples, int colorSamples, VkFormat colorFormat);
  OwnedShaderModule load(const std::string& file, ShaderStage stage,
                         const std::string& preamble = "");

  VkContext& ctx_;
  std::string shaderDir_, cacheDir_;
  VkPipelineLayout layout_;
  OwnedShaderModule vert_, frag_;
  // mesh.frag's other modules, made on first use, by `which`: bit 0 MOIRE_PER_SAMPLE (inputs at
  // gl_SampleID's position, for sample shading), bit 1 MOIRE_RELIEF (writes FragDepth); 0 is
  // frag_.
  VkShaderModule fragModule(int which);
  std::array<OwnedShaderModule, 4> fragVariant_;
  std::array<std::vector<uint32_t>, 4> fragVariantSpirv_;
  OwnedShaderModule bgVert_, bgFrag_;
  // mesh.frag with a pipeline's specialization constants frozen into it (gpu/spec_freeze.hpp),
  // by [which module, the constants' values]; $MOIRE_SPEC_FREEZE=0 passes them as a
  // VkSpecializationInfo instead.
  VkShaderModule frozenFrag(int which, const std::vector<std::pair<uint32_t, uint32_t>>& v);
  std::map<std::vector<uint32_t>, OwnedShaderModule> frozen_;
  std::vector<uint32_t> fragSpirv_;  // the SPIR-V of frag_
  std::map<MeshPipeKey, Set> pipelines_;
  std::map<std::tuple<int, int, VkFormat>, OwnedPipeline> background_;
};

// csaa on a mixed-sample device (colorSamples < samples): the plan's structures chained into
// the pipeline (gpu/mixed_samples_vk.hpp); nothing otherwise. `mixed` must outlive creation.
void attachMixedSamples(VkContext& ctx, int samples, int colorSamples, MixedSampleState& mixed,
                        VkGraphicsPipelineCreateInfo& ci, VkPipelineMultisampleStateCreateInfo& ms);

}  // namespace moire::gpu

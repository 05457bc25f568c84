#include "gpu/mesh_pipelines.hpp"

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/mixed_samples.hpp"
#include "gpu/fullscreen_pipeline.hpp"
#include "gpu/shader_module.hpp"
#include "gpu/spec_freeze.hpp"
#include "gpu/vk_check.hpp"

namespace moire::gpu {

namespace {

// A draw's extra texture slot (emissive, metallic-roughness; `textured` its w flag, `mode` its
// DrawData mode): the shader paths when its texture is shader-filtered; kShaderFilter keeps one
// filter only when every shader-filtered slot has that one, else the filter is chosen at run
// time (bits 5-7 zero).
uint32_t slotVariant(float textured, const glm::uvec4& mode, uint32_t variant) {
  if (textured == 0.0f || (mode.y & MOIRE_TEX_SHADER) == 0u) return variant;
  const uint32_t mine = (((mode.y >> MOIRE_TEX_FILTER_SHIFT) & 15u) + 1u) << kVarFilterShift;
  const uint32_t filterMask = 7u << kVarFilterShift;
  if ((variant & kVarShaderPaths) == 0u) return variant | kVarShaderPaths | mine;
  return (variant & filterMask) == mine ? variant : variant & ~filterMask;
}

// Relief mapping: the method, shadow and silhouette compiled in (constant_ids 20-23).
uint32_t reliefVariant(const DrawData& d) {
  if (d.reliefMode.x == 0u) return 0u;
  uint32_t v = kVarRelief;
  if (d.reliefMode.x == 2u) v |= kVarReliefPom;
  if (d.reliefMode.y != 0u) v |= kVarReliefShadow;
  if (d.reliefMode.z != 0u) v |= kVarReliefSilhouette;
  return v;
}

}  // namespace

uint32_t drawVariant(const DrawData& d) {
  const uint32_t debugOrShader = MOIRE_TEX_SHADER | 15u << MOIRE_TEX_DEBUG_SHIFT;
  // The shader filters and debug views live only in the kShaderPaths variant.
  uint32_t variant = (d.texMode.x & debugOrShader) != 0u ? kVarShaderPaths : 0u;
  // The shader filter compiled in alone (kShaderFilter), when there is no debug view.
  if ((d.texMode.x & debugOrShader) == MOIRE_TEX_SHADER)
    variant |= (((d.texMode.x >> MOIRE_TEX_FILTER_SHIFT) & 15u) + 1u) << kVarFilterShift;
  if ((d.flags & MOIRE_FLAG_LIGHTMAP) != 0u) variant |= kVarLightmap;
  // Projection mappings and the heat map.
  if (d.mapMode.x != MOIRE_MAP_UV || d.mapMode.y != 0u) variant |= kVarMapping;
  if ((d.flags & MOIRE_FLAG_SPECIAL) != 0u) variant |= kVarSpecial;
  // Reflective materials: mesh.frag constant_id 10.
  if ((d.flags & MOIRE_FLAG_REFLECTIVE) != 0u) variant |= kVarEnv;
  if (d.alphaMode == MOIRE_ALPHA_MASK && (d.flags & MOIRE_FLAG_ALPHA_TO_COVERAGE) == 0u)
    variant |= kVarMask;
  if ((d.texMode.x & MOIRE_TEX_AFFINE) != 0u) variant |= kVarAffine;
  if ((d.flags & MOIRE_FLAG_EMISSIVE) != 0u)
    variant = slotVariant(d.emissive.w, d.emissiveMode, variant | kVarEmissive);
  if ((d.flags & MOIRE_FLAG_PBR) != 0u) {
    variant = slotVariant(d.pbr.w, d.pbrMode, variant | kVarPbr);
    variant = slotVariant(d.occlusionMode.w != 0u ? 1.0f : 0.0f, d.occlusionMode, variant);
  }
  if (d.procedural.x != MOIRE_PROC_NONE) variant |= kVarProcedural;
  if (d.normalMode.w != 0u) variant = slotVariant(1.0f, d.normalMode, variant | kVarNormalMap);
  return variant | reliefVariant(d);
}

void attachMixedSamples(VkContext& ctx, int samples, int colorSamples, MixedSampleState& mixed,
                        VkGraphicsPipelineCreateInfo& ci,
                        VkPipelineMultisampleStateCreateInfo& ms) {
  if (colorSamples == samples) return;
  AaSettings csaa;
  csaa.method = AaMethod::Csaa;
  csaa.samples = samples;
  csaa.colorSamples = colorSamples;
  const MixedSamplesPlan plan = planMixedSamples(csaa, ctx.caps());
  if (!plan.ok()) throw InputError("", "render.aa.method", plan.whyNot);
  mixed.fill(plan);
  mixed.attach(ci, ms);
}

MeshPipelines::MeshPipelines(VkContext& ctx, std::string shaderDir, std::string cacheDir,
                             VkPipelineLayout layout)
    : ctx_(ctx), shaderDir_(std::move(shaderDir)), cacheDir_(std::move(cacheDir)), layout_(layout) {
  vert_ = load("mesh.vert", ShaderStage::Vertex);
  fragSpirv_ = loadShaderSpirv(shaderDir_, cacheDir_, "mesh.frag", ShaderStage::Fragment);
  frag_ = createShaderModule(ctx_, fragSpirv_, "mesh.frag");
}

OwnedShaderModule MeshPipelines::load(const std::string& file, ShaderStage stage,
                                      const std::string& preamble) {
  return loadShaderModule(ctx_, shaderDir_, cacheDir_, file, stage, preamble);
}

VkPipeline MeshPipelines::mesh(const MeshPipeKey& key, BlendKind kind, uint32_t variant) {
  Set& set = pipelines_[key];
  OwnedPipeline& p = kind == BlendKind::Blend             ? set.blend[variant]
                     : kind == BlendKind::AlphaToCoverage ? set.a2c[variant]
                                                          : set.opaque[variant];
  if (!p) p = make(key, kind, variant);
  return p.get();
}

VkPipeline MeshPipelines::background(const MeshPipeKey& key) {
  OwnedPipeline& p = background_[{key.samples, key.colorSamples, key.colorFormat}];
  if (!p) p = makeBackground(key.samples, key.colorSamples, key.colorFormat);
  return p.get();
}

void MeshPipelines::reload() {
  // Everything compiles before anything is replaced, so a ShaderError leaves the old state.
  OwnedShaderModule v = load("mesh.vert", ShaderStage::Vertex);
  std::vector<uint32_t> fs =
      loadShaderSpirv(shaderDir_, cacheDir_, "mesh.frag", ShaderStage::Fragment);
  OwnedShaderModule f = createShaderModule(ctx_, fs, "mesh.frag");
  OwnedShaderModule bv, bf;
  if (bgVert_) bv = load("env_background.vert", ShaderStage::Vertex);
  if (bgFrag_) bf = load("env_background.frag", ShaderStage::Fragment);
  vert_ = std::move(v);
  frag_ = std::move(f);
  fragSpirv_ = std::move(fs);
  for (int i = 1; i < 4; ++i) {
    fragVariant_[i] = OwnedShaderModule{};
    fragVariantSpirv_[i].clear();
  }
  if (bv) bgVert_ = std::move(bv);
  if (bf) bgFrag_ = std::move(bf);
  pipelines_.clear();
  background_.clear();
  frozen_.clear();
}

VkShaderModule MeshPipelines::fragModule(int which) {
  if (which == 0) return frag_.get();
  if (!fragVariant_[which]) {
    // Separate modules: any static use of SampleId forces sample shading (spec "Sample
    // Shading"), and a static write of FragDepth gives the module DepthReplacing, which costs
    // every draw llvmpipe's early depth test, whether or not a specialization removes the write.
    const std::string preamble = std::string((which & 1) ? "#define MOIRE_PER_SAMPLE 1\n" : "") +
                                 ((which & 2) ? "#define MOIRE_RELIEF 1\n" : "");
    fragVariantSpirv_[which] =
        loadShaderSpirv(shaderDir_, cacheDir_, "mesh.frag", ShaderStage::Fragment, preamble);
    fragVariant_[which] =
        createShaderModule(ctx_, fragVariantSpirv_[which],
                           (which & 2) ? "mesh.frag (relief)" : "mesh.frag (per sample)");
  }
  return fragVariant_[which].get();
}

VkShaderModule MeshPipelines::frozenFrag(int which,
                                         const std::vector<std::pair<uint32_t, uint32_t>>& v) {
  std::vector<uint32_t> key{static_cast<uint32_t>(which)};
  for (const auto& [id, value] : v) key.insert(key.end(), {id, value});
  OwnedShaderModule& m = frozen_[key];
  // From the SPIR-V of the modules in use: a shader file edited since is not read here.
  if (!m)
    m = createShaderModule(
        ctx_,
        freezeSpecialization(which == 0 ? fragSpirv_ : fragVariantSpirv_[which], v, cacheDir_),
        "mesh.frag (frozen)");
  return m.get();
}

// The background pass (render.environment.background): one full-viewport triangle without
// vertex input, no culling, depth test and writes off (it is drawn first, on the cleared
// attachments), the draws' sample count, no sample shading (shaded at the pixel centre).
OwnedPipeline MeshPipelines::makeBackground(int samples, int colorSamples, VkFormat colorFormat) {
  if (!bgVert_) bgVert_ = load("env_background.vert", ShaderStage::Vertex);
  if (!bgFrag_) bgFrag_ = load("env_background.frag", ShaderStage::Fragment);
  FullscreenPipelineDesc d;
  d.vert = bgVert_.get();
  d.frag = bgFrag_.get();
  d.layout = layout_;
  d.samples = static_cast<VkSampleCountFlagBits>(samples);
  // The mesh pass's attachments; no depth test or writes: drawn first, under everything.
  d.colorFormats = &colorFormat;
  d.depthFormat = kDepthFormat;
  d.cache = ctx_.pipelineCache();
  // csaa on a mixed-sample device: the same attachment sample counts as the mesh pipelines.
  MixedSampleState mixed;
  d.adjust = [&](VkGraphicsPipelineCreateInfo& ci, VkPipelineMultisampleStateCreateInfo& ms) {
    attachMixedSamples(ctx_, samples, colorSamples, mixed, ci, ms);
  };
  d.name = "environment background x" + std::to_string(samples);
  return createFullscreenPipeline(ctx_, d);
}

namespace {

// mesh.frag's specialization constants (spec "Specialization Constants"): constant_id 0
// kShaderPaths, 1 kAtCentre, 13 kLightmap, 11 kMapping, 10 kEnv, 12 kSpecial (VkBool32 each),
// 14 kShaderFilter (uint32; 15: run-time dispatch), 2 kCentroid, 15 kAlphaMask, 16 kAffine,
// 17 kEmissive, 18 kPbr, 19 kProcedural, 20 kRelief, 21 kReliefPom, 22 kReliefShadow,
// 23 kReliefSilhouette, 24 kNormalMap.
struct FragSpecialization {
  static constexpr uint32_t kCount = 18;
  uint32_t values[kCount];
  VkSpecializationMapEntry entries[kCount];
  VkSpecializationInfo info{};
  FragSpecialization(const MeshPipeKey& key, uint32_t variant) {
    const auto on = [&](uint32_t bit) { return (variant & bit) != 0u ? VK_TRUE : VK_FALSE; };
    const uint32_t filterBits = (variant >> kVarFilterShift) & 7u;  // bits 5-7
    const uint32_t v[kCount] = {on(kVarShaderPaths),
                                key.atCentre ? VK_TRUE : VK_FALSE,
                                on(kVarLightmap),
                                on(kVarMapping),
                                on(kVarEnv),
                                on(kVarSpecial),
                                filterBits == 0u ? 15u : filterBits - 1u,
                                key.centroid ? VK_TRUE : VK_FALSE,
                                on(kVarMask),
                                on(kVarAffine),
                                on(kVarEmissive),
                                on(kVarPbr),
                                on(kVarProcedural),
                                on(kVarRelief),
                                on(kVarReliefPom),
                                on(kVarReliefShadow),
                                on(kVarReliefSilhouette),
                                on(kVarNormalMap)};
    static_assert(sizeof(VkBool32) == sizeof(uint32_t));
    constexpr uint32_t ids[kCount] = {0,  1,  13, 11, 10, 12, 14, 2,  15,
                                      16, 17, 18, 19, 20, 21, 22, 23, 24};
    for (uint32_t i = 0; i < kCount; ++i) {
      values[i] = v[i];
      entries[i] = {ids[i], i * 4u, 4u};
    }
    info.mapEntryCount = kCount;
    info.pMapEntries = entries;
    info.dataSize = sizeof values;
    info.pData = values;
  }
  FragSpecialization(const FragSpecialization&) = delete;
};

// render.aa.sample_locations = extension: the pattern as static pipeline state
// (VK_EXT_sample_locations, spec "Custom Sample Locations"). A 1 x 1 pixel grid (every
// maxSampleLocationGridSize allows it), the same positions in every pixel, in [0, 1] from the
// pixel's top-left corner like the CPU reference's; core/settings extensionLimitation has
// already checked the count against sampleLocationSampleCounts and each position against
// sampleLocationCoordinateRange and the sampleLocationSubPixelBits grid. Static state, set once
// per pipeline, so variableSampleLocations = false is no restriction: nothing changes the
// locations inside a rendering instance.
struct SampleLocationState {
  std::vector<VkSampleLocationEXT> locations;
  VkPipelineSampleLocationsStateCreateInfoEXT info{
      VK_STRUCTURE_TYPE_PIPELINE_SAMPLE_LOCATIONS_STATE_CREATE_INFO_EXT};
  SampleLocationState(const MeshPipeKey& key, VkPipelineMultisampleStateCreateInfo& ms) {
    if (key.locations.empty()) return;
    for (size_t i = 0; i + 1 < key.locations.size(); i += 2)
      locations.push_back({key.locations[i], key.locations[i + 1]});
    info.sampleLocationsEnable = VK_TRUE;
    info.sampleLocationsInfo.sType = VK_STRUCTURE_TYPE_SAMPLE_LOCATIONS_INFO_EXT;
    info.sampleLocationsInfo.sampleLocationsPerPixel =
        static_cast<VkSampleCountFlagBits>(key.samples);
    info.sampleLocationsInfo.sampleLocationGridSize = {1, 1};
    info.sampleLocationsInfo.sampleLocationsCount = static_cast<uint32_t>(locations.size());
    info.sampleLocationsInfo.pSampleLocations = locations.data();
    ms.pNext = &info;
  }
  SampleLocationState(const SampleLocationState&) = delete;
};

// BLEND: colour = src.rgb * src.a + dst.rgb * (1 - src.a); alpha = src.a + dst.a * (1 - src.a)
// (spec "Blend Factors").
VkPipelineColorBlendAttachmentState blendState(bool blend) {
  VkPipelineColorBlendAttachmentState att{};
  att.blendEnable = blend ? VK_TRUE : VK_FALSE;
  att.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
  att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  att.colorBlendOp = VK_BLEND_OP_ADD;
  att.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
  att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  att.alphaBlendOp = VK_BLEND_OP_ADD;
  att.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                       VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  return att;
}

std::string pipelineName(const MeshPipeKey& key, BlendKind kind, uint32_t variant) {
  const char* what = kind == BlendKind::Blend             ? "mesh blend"
                     : kind == BlendKind::AlphaToCoverage ? "mesh a2c"
                                                          : "mesh opaque";
  return std::string(what) + " x" + std::to_string(key.samples) +
         (key.colorSamples != key.samples ? " csaa colour x" + std::to_string(key.colorSamples)
                                          : "") +
         (key.colorFormat == kColorFormat16 ? " rgba16f" : "") + " variant " +
         std::to_string(variant);
}

}  // namespace

OwnedPipeline MeshPipelines::make(const MeshPipeKey& key, BlendKind kind, uint32_t variant) {
  const bool blend = kind == BlendKind::Blend;
  // Sample shading that shades more than once per pixel (ceil(N * minSampleShading) > 1, spec
  // "Sample Shading") takes the per-sample variant of mesh.frag: without the Sample decoration
  // or interpolateAtSample the spec lets inputs be interpolated anywhere in the pixel, and
  // lavapipe takes the centre for every sample, which makes the N shadings identical.
  const bool perSample = key.minSampleShading > 0.0f &&
                         std::ceil(static_cast<float>(key.samples) * key.minSampleShading) > 1.0f;
  // Relief mapping writes FragDepth: its own module (fragModule).
  const int which = (perSample ? 1 : 0) | ((variant & kVarRelief) != 0u ? 2 : 0);
  fragModule(which);
  const FragSpecialization spec(key, variant);
  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vert_.get();
  stages[0].pName = "main";
  stages[1] = stages[0];
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fragModule(which);
  stages[1].pSpecializationInfo = &spec.info;
  static const bool freeze = [] {
    const char* e = std::getenv("MOIRE_SPEC_FREEZE");
    return !(e && std::string(e) == "0");
  }();
  if (freeze) {
    std::vector<std::pair<uint32_t, uint32_t>> values;
    for (uint32_t i = 0; i < FragSpecialization::kCount; ++i)
      values.emplace_back(spec.entries[i].constantID, spec.values[i]);
    stages[1].module = frozenFrag(which, values);
    stages[1].pSpecializationInfo = nullptr;
  }

  const VkVertexInputBindingDescription binding{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
  const VkVertexInputAttributeDescription attrs[6] = {
      {MOIRE_LOC_POSITION, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
      {MOIRE_LOC_NORMAL, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
      {MOIRE_LOC_UV0, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv0)},
      {MOIRE_LOC_UV1, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv1)},
      {MOIRE_LOC_COLOR, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, color)},
      {MOIRE_LOC_TANGENT, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, tangent)},
  };
  VkPipelineVertexInputStateCreateInfo vi{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vi.vertexBindingDescriptionCount = 1;
  vi.pVertexBindingDescriptions = &binding;
  vi.vertexAttributeDescriptionCount = 6;
  vi.pVertexAttributeDescriptions = attrs;
  VkPipelineInputAssemblyStateCreateInfo ia{
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  // Viewport and scissor are dynamic so one pipeline serves every image size.
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  // Clipping against 0 <= z <= w stays on (depthClampEnable false, spec "Primitive Clipping").
  // cullMode / frontFace are dynamic (VK_DYNAMIC_STATE_CULL_MODE / FRONT_FACE, core 1.3) and
  // set per draw; the values here are ignored.
  VkPipelineRasterizationStateCreateInfo rs{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_BACK_BIT;
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.0f;
  // MSAA: coverage and depth per sample, shading once per pixel unless render.aa.sample_shading
  // (minSampleShading > 0 here) asks for ceil(samples * minSampleShading) invocations per pixel,
  // spec "Multisampling" / "Sample Shading".
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = static_cast<VkSampleCountFlagBits>(key.samples);
  ms.sampleShadingEnable = key.minSampleShading > 0.0f ? VK_TRUE : VK_FALSE;
  ms.minSampleShading = key.minSampleShading;
  // render.aa.alpha_to_coverage: the coverage mask from alpha is implementation-dependent (spec
  // "Multisample Coverage"); on lavapipe sample s stays covered iff alpha > s / N.
  ms.alphaToCoverageEnable = kind == BlendKind::AlphaToCoverage ? VK_TRUE : VK_FALSE;
  const SampleLocationState locations(key, ms);
  VkPipelineDepthStencilStateCreateInfo ds{
      VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = VK_TRUE;
  ds.depthWriteEnable = blend ? VK_FALSE : VK_TRUE;
  ds.depthCompareOp = VK_COMPARE_OP_LESS;
  const VkPipelineColorBlendAttachmentState att = blendState(blend);
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &att;
  const VkDynamicState dyn[4] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR,
                                 VK_DYNAMIC_STATE_CULL_MODE, VK_DYNAMIC_STATE_FRONT_FACE};
  VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dy.dynamicStateCount = 4;
  dy.pDynamicStates = dyn;
  // Dynamic rendering: the attachment formats replace a render pass
  // (VkPipelineRenderingCreateInfo).
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  ri.colorAttachmentCount = 1;
  ri.pColorAttachmentFormats = &key.colorFormat;
  ri.depthAttachmentFormat = kDepthFormat;

  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
  // render.aa.method = csaa on a mixed-sample device: a colour attachment with fewer samples
  // than the rasterizer and the depth (core/mixed_samples.hpp's plan, gpu/mixed_samples_vk.hpp).
  // Written to the spec; no device this project runs on has either extension.
  MixedSampleState mixed;
  attachMixedSamples(ctx_, key.samples, key.colorSamples, mixed, ci, ms);
  ci.stageCount = 2;
  ci.pStages = stages;
  ci.pVertexInputState = &vi;
  ci.pInputAssemblyState = &ia;
  ci.pViewportState = &vp;
  ci.pRasterizationState = &rs;
  ci.pMultisampleState = &ms;
  ci.pDepthStencilState = &ds;
  ci.pColorBlendState = &cb;
  ci.pDynamicState = &dy;
  ci.layout = layout_;
  VkPipeline raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(
      vkCreateGraphicsPipelines(ctx_.device(), ctx_.pipelineCache(), 1, &ci, nullptr, &raw));
  ctx_.name(VK_OBJECT_TYPE_PIPELINE, raw, pipelineName(key, kind, variant));
  return OwnedPipeline(ctx_.device(), raw);
}

}  // namespace moire::gpu

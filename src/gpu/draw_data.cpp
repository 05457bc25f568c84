#include "gpu/draw_data.hpp"

#include <cmath>

#include <glm/common.hpp>
#include "core/environment.hpp"
#include "core/mapping.hpp"
#include "core/relief_mapping.hpp"

namespace moire::gpu {

namespace {

glm::mat4 mat4FromMat3(const glm::mat3& m) {
  glm::mat4 out(0.0f);
  for (int c = 0; c < 3; ++c) out[c] = glm::vec4(m[c], 0.0f);
  out[3][3] = 1.0f;
  return out;
}

// The texture modes of a draw with a base colour texture (shared.h texMode, texLod).
void fillTexture(DrawData& d, const ResolvedTexture& r) {
  const SamplerDesc& sd = r.sampler;
  d.texMode.x = (r.interpolation == TexInterpolation::Affine ? MOIRE_TEX_AFFINE : 0u) |
                (r.impl == FilterImpl::Shader ? MOIRE_TEX_SHADER : 0u) |
                static_cast<uint32_t>(r.filter) << MOIRE_TEX_FILTER_SHIFT |
                static_cast<uint32_t>(r.debug) << MOIRE_TEX_DEBUG_SHIFT;
  d.texMode.y = static_cast<uint32_t>(sd.addressModeU) |
                static_cast<uint32_t>(sd.addressModeV) << 4 |
                static_cast<uint32_t>(sd.borderColor) << 8;
  d.texLod = glm::vec4(sd.mipLodBias, sd.minLod, sd.maxLod, r.shaderMaxAnisotropy);
}

// A texture slot besides the base colour's (emissive, metallic-roughness): its coordinate set,
// transform and the modes its slot resolved to (render.texture through its own glTF sampler).
void fillSlot(const TextureRef& ref, const ResolvedTexture& r, glm::uvec4& mode, glm::vec4& lod,
              glm::mat4& uv) {
  DrawData t{};
  fillTexture(t, r);
  mode = glm::uvec4(ref.texCoord == 1 ? 1u : 0u, t.texMode.x, t.texMode.y, 0u);
  lod = t.texLod;
  uv = mat4FromMat3(ref.transform.matrix());
}

// Emissive materials (emissive.glsl): the emission and its texture.
void fillEmissive(DrawData& d, const Material& m, const MaterialPlan& plan, size_t k) {
  d.flags |= MOIRE_FLAG_EMISSIVE;
  d.emissive = glm::vec4(m.emission(), 0.0f);
  const size_t slot = plan.drawEmissiveSlot[k];
  if (slot == 0) return;
  d.emissive.w = 1.0f;
  fillSlot(m.emissiveTexture, plan.slotResolved[slot - 1], d.emissiveMode, d.emissiveLod,
           d.emissiveUv);
}

// render.shading = pbr (pbr.glsl): metallic and roughness, occlusion, and their textures.
void fillPbr(DrawData& d, const Material& m, const MaterialPlan& plan, size_t k) {
  d.flags |= MOIRE_FLAG_PBR;
  d.pbr = glm::vec4(m.metallicFactor, m.roughnessFactor, m.occlusionStrength, 0.0f);
  if (const size_t slot = plan.drawMetalRoughSlot[k]; slot > 0) {
    d.pbr.w = 1.0f;
    fillSlot(m.metallicRoughnessTexture, plan.slotResolved[slot - 1], d.pbrMode, d.pbrLod, d.pbrUv);
  }
  if (const size_t slot = plan.drawOcclusionSlot[k]; slot > 0) {
    fillSlot(m.occlusionTexture, plan.slotResolved[slot - 1], d.occlusionMode, d.occlusionLod,
             d.occlusionUv);
    d.occlusionMode.w = 1u;
  }
}

// The material's slots besides the base colour: emission, render.shading = pbr's inputs, and
// the normal texture (planMaterials gives it a slot under either shading model).
void fillMaterialSlots(DrawData& d, const Material& m, const MaterialPlan& plan, size_t k,
                       const RenderSettings& s) {
  if (m.emissive()) fillEmissive(d, m, plan, k);
  if (s.shading == ShadingModel::Pbr && !m.unlit) fillPbr(d, m, plan, k);
  if (const size_t slot = plan.drawNormalSlot[k]; slot > 0) {
    d.normalMap = glm::vec4(m.normalScale, 0.0f, 0.0f, 0.0f);
    fillSlot(m.normalTexture, plan.slotResolved[slot - 1], d.normalMode, d.normalLod, d.normalUv);
    d.normalMode.w = 1u;
  }
}

// Special texture maps: the parameters the shaders read (shared.h DrawData).
void fillSpecial(DrawData& d, const SpecialMaps& sm) {
  d.flags |= MOIRE_FLAG_SPECIAL;
  d.special = glm::uvec4(static_cast<uint32_t>(sm.mode), sm.space == HeightSpace::World ? 1u : 0u,
                         static_cast<uint32_t>(sm.scalar), 0u);
  // Normalised here, as ref::makeSpecialState does it (axis / |axis|), so both paths use the
  // same float axis.
  d.specialAxis = glm::vec4(sm.axis / glm::length(sm.axis), sm.spacing);
  d.specialRange = glm::vec4(sm.offset, sm.range.x, sm.range.y, 0.0f);
  d.specialBoxMin = glm::vec4(sm.boxMin, 0.0f);
  d.specialBoxMax = glm::vec4(sm.boxMax, 0.0f);
}

// Relief mapping: the march's parameters (shared.h DrawData::relief, reliefMode); the height
// map is the draw's material set binding MOIRE_BINDING_HEIGHT.
void fillRelief(DrawData& d, const ReliefMapping& r, const Primitive& p, const Material& m,
                const DrawItem& it) {
  const float worldPerUv = reliefWorldPerUv(p, m.baseColorTexture.texCoord,
                                            m.baseColorTexture.transform.matrix(), it.world);
  d.relief = glm::uvec4(static_cast<uint32_t>(r.linearSteps), static_cast<uint32_t>(r.binarySteps),
                        glm::floatBitsToUint(r.scale), glm::floatBitsToUint(worldPerUv));
  d.reliefMode =
      glm::uvec4(static_cast<uint32_t>(r.method), r.shadow ? 1u : 0u, r.silhouette ? 1u : 0u, 0u);
}

// Procedural textures: the block's parameters (shared.h DrawData::procedural...).
void fillProcedural(DrawData& d, const ProceduralTexture& p) {
  d.procedural =
      glm::uvec4(static_cast<uint32_t>(p.pattern), p.filter == ProceduralFilter::Analytic ? 1u : 0u,
                 p.space == ProceduralSpace::Object ? 1u : 0u, static_cast<uint32_t>(p.octaves));
  d.proceduralParams = glm::vec4(p.scale, p.duty, p.lacunarity, p.gain);
  d.proceduralOffset = glm::vec4(p.offset, static_cast<float>(p.seed));
  d.proceduralColorA = glm::vec4(p.colorA, 0.0f);
  d.proceduralColorB = glm::vec4(p.colorB, 0.0f);
}

// mesh.frag's material blocks beside the texture slots: the procedural pattern, relief mapping.
void fillShaderBlocks(DrawData& d, const Material& m, const Primitive& p, const DrawItem& it) {
  if (m.procedural.enabled()) fillProcedural(d, m.procedural);
  if (m.relief.enabled()) fillRelief(d, m.relief, p, m, it);
}

// The reflection of a reflective material: the file environment's LOD rule, or the probe cube
// (its own LOD rule input, intensity 1 since it holds scene radiance already, z = 1, w = the
// manual face lookup of render.environment.cube_lookup = faces).
void fillReflection(DrawData& d, const Material& m, const EnvMap& envMap, const RenderSettings& s,
                    int probe) {
  d.flags |= MOIRE_FLAG_REFLECTIVE;
  d.envReflect =
      glm::vec4(m.reflection.factor, reflectionLod(envMap, m.reflection.roughness), 0, 0);
  if (probe < 0) return;
  const EnvMap& cube = *s.probe.captures[static_cast<size_t>(probe)].cube;
  d.envReflect = glm::vec4(m.reflection.factor, reflectionLod(cube, m.reflection.roughness), 1.0f,
                           s.environment.cubeLookup == CubeLookup::Faces ? 1.0f : 0.0f);
}

}  // namespace

std::vector<DrawData> buildDrawData(const Scene& scene, const std::vector<DrawItem>& items,
                                    const std::vector<int>& order, const MaterialPlan& plan,
                                    const FrameGeometry& geometry, const RenderSettings& s,
                                    const EnvMap* envMap, const std::vector<int>& probeOfDraw) {
  std::vector<DrawData> draws;
  draws.reserve(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    const DrawItem& it = items[static_cast<size_t>(order[k])];
    const Primitive& p =
        scene.meshes[static_cast<size_t>(it.mesh)].primitives[static_cast<size_t>(it.primitive)];
    const Material& m = materialOf(scene, p);
    DrawData d{};
    d.world = it.world;
    d.normalMatrix = mat4FromMat3(it.normalMatrix);
    d.uvTransform = mat4FromMat3(m.baseColorTexture.transform.matrix());
    d.baseColorFactor = m.baseColorFactor;
    d.texCoord = m.baseColorTexture.texCoord == 1 ? 1u : 0u;
    d.alphaMode = static_cast<uint32_t>(m.alphaMode);
    d.alphaCutoff = m.alphaCutoff;
    d.flags = (m.unlit ? MOIRE_FLAG_UNLIT : 0u) | (m.doubleSided ? MOIRE_FLAG_DOUBLE_SIDED : 0u);
    // Alpha to coverage needs more than one sample; with one it stays the alphaCutoff discard.
    if (m.alphaMode == AlphaMode::Mask && s.aa.alphaToCoverage && s.aa.rasterSamples() > 1)
      d.flags |= MOIRE_FLAG_ALPHA_TO_COVERAGE;
    if (m.lightmap.enabled) {  // DrawData::lightmap and flag bits 24-27
      d.flags |= MOIRE_FLAG_LIGHTMAP |
                 static_cast<uint32_t>(m.lightmap.mode) << MOIRE_LIGHTMAP_MODE_SHIFT |
                 (m.lightmap.texcoord == 1 ? MOIRE_FLAG_LIGHTMAP_UV1 : 0u);
      d.lightmap = glm::vec4(m.lightmap.intensity, 0.0f, 0.0f, 0.0f);
    }
    const size_t slot = plan.drawSlot[k];
    if (slot > 0 && plan.slotTexture[slot - 1] >= 0) fillTexture(d, plan.slotResolved[slot - 1]);
    // Projection mappings and the heat map: the shared proxy (core resolveMapping).
    const ResolvedMapping rm = resolveMapping(m.mapping, p.bounds, it.world);
    d.mapMatrix = rm.toProxy;
    const Range& range = geometry.range(it);
    d.mapMode = glm::uvec4(static_cast<uint32_t>(rm.type), static_cast<uint32_t>(s.debug),
                           range.heatOffset, static_cast<uint32_t>(range.vertexOffset));
    d.mapParams = glm::vec4(rm.repeat, rm.uPeriod, 0.0f);
    if (m.reflection.reflective()) fillReflection(d, m, *envMap, s, probeOfDraw[k]);
    if (m.special.mode != SpecialMode::None) fillSpecial(d, m.special);
    fillMaterialSlots(d, m, plan, k, s);
    fillShaderBlocks(d, m, p, it);
    draws.push_back(d);
  }
  return draws;
}

FrameData buildFrameData(const ViewSetup& view, const RenderSettings& s, PassShift pass,
                         const EnvMap* envMap, uint32_t envLevels) {
  FrameData frame{};
  // Emulated sample locations (docs/RENDERING.md): x_fb = (x_clip / w + 1) * W / 2, so adding
  // -2 dx / W times w_clip to x_clip moves the scene by -dx px and the pixel centre samples the
  // scene at centre + dx; likewise y (the projection already points y down). Identity otherwise.
  glm::mat4 offset(1.0f);
  offset[3][0] = -2.0f * pass.offset.x / static_cast<float>(s.width);
  offset[3][1] = -2.0f * pass.offset.y / static_cast<float>(s.height);
  frame.viewProj = offset * view.proj * view.view;
  frame.aaOffset = glm::vec4(-pass.offset, pass.atCentre ? 1.0f : 0.0f,
                             s.aa.centroid && s.aa.rasterSamples() > 1 ? 1.0f : 0.0f);
  frame.lightDirection = glm::vec4(s.light.direction, s.light.enabled ? 1.0f : 0.0f);
  frame.lightColor = glm::vec4(s.light.color, s.light.intensity);
  // render.shading reaches the shader per draw (MOIRE_FLAG_PBR), not through the frame.
  frame.lightAmbient = glm::vec4(s.light.ambient, 0.0f, 0.0f, 0.0f);
  frame.eye = glm::vec4(view.eye, view.orthographic ? 0.0f : 1.0f);
  // The camera looks down its -z (glTF 3.10.1): the third row of the world -> camera rotation.
  frame.viewForward = glm::vec4(-glm::vec3(glm::transpose(view.view)[2]), 0.0f);
  frame.invViewProj = glm::inverse(view.proj * view.view);
  if (envMap) {
    const EnvironmentSettings& es = s.environment;
    // MOIRE_ENV_* (envmap.glsl) are the EnvMapType values in order.
    frame.envParams =
        glm::vec4(static_cast<float>(static_cast<int>(envMap->type)), es.intensity,
                  envMap->type == EnvMapType::Cube && es.cubeLookup == CubeLookup::Faces,
                  static_cast<float>(envLevels));
    frame.envSphereToViewer = glm::vec4(envMap->sphere.toViewer, 0.0f);
    frame.envSphereUp = glm::vec4(envMap->sphere.up, 0.0f);
  }
  frame.envViewport = glm::vec4(static_cast<float>(s.width), static_cast<float>(s.height), 0, 0);
  return frame;
}

void setIblFrameData(FrameData& frame, const IblSettings& s, uint32_t specularLevels,
                     const glm::vec4* sh) {
  frame.iblParams = glm::vec4(1.0f, s.intensity, static_cast<float>(specularLevels) - 1.0f,
                              s.irradiance == IrradianceMode::Sh9 ? 1.0f : 0.0f);
  const double t = static_cast<double>(s.rotationDeg) * 3.14159265358979323846 / 180.0;
  frame.iblRotation =
      glm::vec4(static_cast<float>(std::cos(t)), static_cast<float>(std::sin(t)), 0.0f, 0.0f);
  for (int k = 0; k < 9; ++k) frame.iblSh[k] = sh[k];
}

}  // namespace moire::gpu

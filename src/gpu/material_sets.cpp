#include "gpu/material_sets.hpp"

#include "core/error.hpp"
#include "gpu/vk_check.hpp"
#include "shared.h"

namespace moire::gpu {

namespace {

const Primitive& primitiveOf(const Scene& scene, const DrawItem& it) {
  return scene.meshes[static_cast<size_t>(it.mesh)].primitives[static_cast<size_t>(it.primitive)];
}

void checkTexture(const Scene& scene, const Primitive& p, int t, const char* what) {
  if (t >= static_cast<int>(scene.textures.size()) ||
      scene.textures[static_cast<size_t>(t)].image < 0 ||
      scene.textures[static_cast<size_t>(t)].image >= static_cast<int>(scene.images.size()))
    throw InputError(scene.sourcePath, "materials[" + std::to_string(p.material) + "]",
                     std::string(what) + " texture " + std::to_string(t) + " does not exist");
}

// The slot of (scene texture t or -1 for the white texture, material), added when new.
size_t slotFor(MaterialPlan& plan, std::map<std::pair<int, int>, size_t>& slots, int t,
               const Primitive& p, const Material& m, const ImageF* lm, const Scene& scene,
               const TextureSettings& texture, const DeviceCaps& caps) {
  auto [pos, added] = slots.emplace(std::make_pair(t, p.material), plan.slotTexture.size() + 1);
  if (!added) return pos->second;
  plan.slotTexture.push_back(t);
  plan.slotLightmap.push_back(lm);
  if (t < 0) {
    plan.slotImage.emplace_back(-1, false);
    plan.slotResolved.emplace_back();
    return pos->second;
  }
  const Texture& tex = scene.textures[static_cast<size_t>(t)];
  plan.slotImage.emplace_back(tex.image, tex.srgb);
  ResolvedTexture r = resolveTexture(&tex, m, texture, caps);
  if (r.groundTruth)
    throw InputError(
        "",
        p.material >= 0 && m.textureOverrides.filter
            ? "materials[" + std::to_string(p.material) + "].extras.moire.texture.filter"
            : "render.texture.filter",
        "ground_truth is the CPU reference's supersampled ideal; the GPU path "
        "cannot render it (use --backend cpu)");
  if (!r.note.empty()) plan.notes.insert(r.note);
  plan.slotResolved.push_back(std::move(r));
  return pos->second;
}

// What slotFor needs besides the texture, for the extra slots.
struct SlotContext {
  MaterialPlan& plan;
  std::map<std::pair<int, int>, size_t>& slots;
  const Primitive& p;
  const Material& m;
  const ImageF* lm;
  const Scene& scene;
  const TextureSettings& texture;
  const DeviceCaps& caps;
};

// The slot of a material's emissive or metallic-roughness texture; 0 (white) when the material
// does not use it (`used` false or no texture).
size_t extraSlot(const SlotContext& c, bool used, const TextureRef& ref, const char* what) {
  if (!used || !ref.valid()) return 0;
  checkTexture(c.scene, c.p, ref.texture, what);
  return slotFor(c.plan, c.slots, ref.texture, c.p, c.m, c.lm, c.scene, c.texture, c.caps);
}

}  // namespace

MaterialPlan planMaterials(const Scene& scene, const std::vector<DrawItem>& items,
                           const std::vector<int>& order, const TextureSettings& texture,
                           const DeviceCaps& caps, bool pbr, bool normalMaps) {
  MaterialPlan plan;
  std::map<std::pair<int, int>, size_t> slots;  // (scene texture, material) -> slot
  for (int i : order) {
    const Primitive& p = primitiveOf(scene, items[static_cast<size_t>(i)]);
    const Material& m = materialOf(scene, p);
    size_t slot = 0;
    // Light maps are in the material set too: a material with one gets its own set even without
    // a base colour texture (scene texture -1: the white texture).
    const ImageF* lm = m.lightmap.enabled ? &m.lightmap.require() : nullptr;
    if (!m.baseColorTexture.valid() && lm)
      slot = slotFor(plan, slots, -1, p, m, lm, scene, texture, caps);
    if (m.baseColorTexture.valid()) {
      checkTexture(scene, p, m.baseColorTexture.texture, "base colour");
      slot = slotFor(plan, slots, m.baseColorTexture.texture, p, m, lm, scene, texture, caps);
    }
    plan.drawSlot.push_back(slot);
    // The emissive and metallic-roughness textures are slots like the base colour's, through the
    // same render.texture resolution (each its own glTF sampler), so the filtering settings apply
    // to them too.
    const SlotContext c{plan, slots, p, m, lm, scene, texture, caps};
    plan.drawEmissiveSlot.push_back(extraSlot(c, m.emissive(), m.emissiveTexture, "emissive"));
    plan.drawMetalRoughSlot.push_back(
        extraSlot(c, pbr && !m.unlit, m.metallicRoughnessTexture, "metallic-roughness"));
    plan.drawOcclusionSlot.push_back(
        extraSlot(c, pbr && !m.unlit, m.occlusionTexture, "occlusion"));
    TextureRef height;  // relief mapping's height map (its UNORM twin)
    height.texture = m.relief.heightTexture;
    plan.drawHeightSlot.push_back(extraSlot(c, m.relief.enabled(), height, "relief height"));
    // Normal mapping under either shading model; a relief's height field gives the normal instead.
    plan.drawNormalSlot.push_back(
        extraSlot(c, normalMaps && !m.unlit && !m.relief.enabled(), m.normalTexture, "normal"));
  }
  std::map<MaterialPlan::SetKey, uint32_t> setOf;
  for (size_t k = 0; k < order.size(); ++k) {
    const Primitive& p = primitiveOf(scene, items[static_cast<size_t>(order[k])]);
    const Material& m = materialOf(scene, p);
    const int sm = m.special.mode != SpecialMode::None ? p.material : -1;
    if (sm >= 0) plan.specialOf[sm] = &m.special;
    const MaterialPlan::SetKey key{plan.drawSlot[k],          sm,
                                   plan.drawEmissiveSlot[k],  plan.drawMetalRoughSlot[k],
                                   plan.drawOcclusionSlot[k], plan.drawHeightSlot[k],
                                   plan.drawNormalSlot[k]};
    auto [pos, added] = setOf.emplace(key, static_cast<uint32_t>(plan.setKeys.size()));
    if (added) plan.setKeys.push_back(key);
    plan.drawSet.push_back(pos->second);
  }
  // A frame without draws still binds one material set (the environment background reads its
  // environment views): the white texture and no special maps.
  if (plan.setKeys.empty()) plan.setKeys.push_back({});
  return plan;
}

OwnedDescriptorPool createFramePool(VkContext& ctx, uint32_t materialSets, uint32_t probeSets) {
  const VkDescriptorPoolSize sizes[3] = {
      {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
      {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2},
      // base colour, 1D, 3D, light map, the two environment views, emissive, metallic-roughness,
      // occlusion, height, normal; and set 0's three image-based-lighting maps
      {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 11 * (materialSets + probeSets) + 3}};
  VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pci.maxSets = 1 + materialSets + probeSets;
  pci.poolSizeCount = 3;
  pci.pPoolSizes = sizes;
  VkDescriptorPool raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateDescriptorPool(ctx.device(), &pci, nullptr, &raw));
  ctx.name(VK_OBJECT_TYPE_DESCRIPTOR_POOL, raw, "frame descriptor pool");
  return OwnedDescriptorPool(ctx.device(), raw);
}

namespace {

// Collects writes whose infos live in the SetBindings / the caller's arrays until the update.
struct Writes {
  std::vector<VkWriteDescriptorSet> list;
  VkWriteDescriptorSet& add(VkDescriptorSet set, uint32_t binding, VkDescriptorType type) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.dstBinding = binding;
    w.descriptorCount = 1;
    w.descriptorType = type;
    return list.emplace_back(w);
  }
  void image(VkDescriptorSet set, uint32_t binding, const VkDescriptorImageInfo* info) {
    add(set, binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER).pImageInfo = info;
  }
  void buffer(VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
              const VkDescriptorBufferInfo* info) {
    add(set, binding, type).pBufferInfo = info;
  }
};

}  // namespace

std::vector<VkDescriptorSet> writeFrameSets(VkDevice dev, VkDescriptorPool pool,
                                            VkDescriptorSetLayout frameLayout,
                                            VkDescriptorSetLayout materialLayout,
                                            const MaterialPlan& plan, const SetBindings& b) {
  const size_t nSets = plan.setKeys.size(), nProbes = b.probes.size();
  std::vector<VkDescriptorSetLayout> layouts(1 + nSets + nProbes, materialLayout);
  layouts[0] = frameLayout;
  std::vector<VkDescriptorSet> sets(layouts.size());
  VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dai.descriptorPool = pool;
  dai.descriptorSetCount = static_cast<uint32_t>(layouts.size());
  dai.pSetLayouts = layouts.data();
  MOIRE_VK_CHECK(vkAllocateDescriptorSets(dev, &dai, sets.data()));

  // Descriptor writes may happen while recording: the sets are not bound yet and are consumed
  // only at submission (spec "Descriptor Set Updates" allows updates until bound).
  const VkDescriptorBufferInfo ubo{b.frameUbo, 0, VK_WHOLE_SIZE};
  const VkDescriptorBufferInfo ssbo{b.drawSsbo, 0, VK_WHOLE_SIZE};
  const VkDescriptorBufferInfo heat{b.heatSsbo, 0, VK_WHOLE_SIZE};
  Writes w;
  w.buffer(sets[0], MOIRE_BINDING_FRAME_UBO, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &ubo);
  w.buffer(sets[0], MOIRE_BINDING_DRAW_SSBO, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &ssbo);
  w.buffer(sets[0], MOIRE_BINDING_DISTORTION_SSBO, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &heat);
  w.image(sets[0], MOIRE_BINDING_IBL_IRRADIANCE, &b.ibl[0]);
  w.image(sets[0], MOIRE_BINDING_IBL_SPECULAR, &b.ibl[1]);
  w.image(sets[0], MOIRE_BINDING_IBL_LUT, &b.ibl[2]);
  // Bindings 1 and 2 (special maps) of every set: the material's images or the dummies.
  std::vector<VkDescriptorImageInfo> special(2 * nSets);
  for (size_t j = 0; j < nSets; ++j) {
    const SpecialTextures& st = *b.special[j];
    special[2 * j] = {st.sampler1d.get(), st.tex1d.view.get(),
                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    special[2 * j + 1] = {st.sampler3d.get(), st.tex3d.view.get(),
                          VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  }
  for (size_t j = 0; j < nSets; ++j) {
    const size_t slot = plan.setKeys[j].slot;
    VkDescriptorSet set = sets[1 + j];
    w.image(set, MOIRE_BINDING_BASE_COLOR, &b.baseColor[slot]);
    w.image(set, MOIRE_BINDING_EMISSIVE, &b.baseColor[plan.setKeys[j].emissive]);
    w.image(set, MOIRE_BINDING_METAL_ROUGH, &b.baseColor[plan.setKeys[j].metalRough]);
    w.image(set, MOIRE_BINDING_OCCLUSION, &b.baseColor[plan.setKeys[j].occlusion]);
    w.image(set, MOIRE_BINDING_HEIGHT, &b.baseColor[plan.setKeys[j].height]);
    w.image(set, MOIRE_BINDING_NORMAL, &b.baseColor[plan.setKeys[j].normal]);
    w.image(set, MOIRE_BINDING_TEX1D, &special[2 * j]);
    w.image(set, MOIRE_BINDING_TEX3D, &special[2 * j + 1]);
    w.image(set, MOIRE_BINDING_LIGHTMAP, &b.lightmap[slot]);
    // The environment in every material set: the cube view of a cube map and the 2D-array view
    // of every map, placeholders where unused.
    w.image(set, MOIRE_BINDING_ENV, &b.env[0]);
    w.image(set, MOIRE_BINDING_ENV_FLAT, &b.env[1]);
  }
  // The probe draws' sets: the draw's own texture, light map and special maps, and its object's
  // probe cube (the cube view and the six faces as a 2D array).
  for (size_t j = 0; j < nProbes; ++j) {
    const size_t k = b.probes[j].draw;
    VkDescriptorSet set = sets[1 + nSets + j];
    w.image(set, MOIRE_BINDING_BASE_COLOR, &b.baseColor[plan.drawSlot[k]]);
    w.image(set, MOIRE_BINDING_EMISSIVE, &b.baseColor[plan.drawEmissiveSlot[k]]);
    w.image(set, MOIRE_BINDING_METAL_ROUGH, &b.baseColor[plan.drawMetalRoughSlot[k]]);
    w.image(set, MOIRE_BINDING_OCCLUSION, &b.baseColor[plan.drawOcclusionSlot[k]]);
    w.image(set, MOIRE_BINDING_HEIGHT, &b.baseColor[plan.drawHeightSlot[k]]);
    w.image(set, MOIRE_BINDING_NORMAL, &b.baseColor[plan.drawNormalSlot[k]]);
    w.image(set, MOIRE_BINDING_LIGHTMAP, &b.lightmap[plan.drawSlot[k]]);
    w.image(set, MOIRE_BINDING_TEX1D, &special[2 * plan.drawSet[k]]);
    w.image(set, MOIRE_BINDING_TEX3D, &special[2 * plan.drawSet[k] + 1]);
    w.image(set, MOIRE_BINDING_ENV, &b.probes[j].env[0]);
    w.image(set, MOIRE_BINDING_ENV_FLAT, &b.probes[j].env[1]);
  }
  vkUpdateDescriptorSets(dev, static_cast<uint32_t>(w.list.size()), w.list.data(), 0, nullptr);
  return sets;
}

}  // namespace moire::gpu

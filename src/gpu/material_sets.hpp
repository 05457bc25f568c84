#pragma once
// The frame's material descriptor sets (set 1 of mesh.vert / mesh.frag): which texture slot,
// sampler and special maps each draw binds, planned on the host from the draw order, then
// allocated and written once the images are known.
#include <array>
#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/caps.hpp"
#include "core/scene.hpp"
#include "core/texture_settings.hpp"
#include "gpu/resources.hpp"
#include "gpu/special_maps_gpu.hpp"

namespace moire::gpu {

// Slot 0 is the white texture; slot k + 1 one (scene texture, material) pair: render.texture
// overrides may differ per material (core resolveTexture), so each pair has its own sampler.
struct MaterialPlan {
  std::vector<std::pair<int, bool>> slotImage;  // slot - 1 -> (scene image, srgb); -1: white
  std::vector<int> slotTexture;                 // slot - 1 -> scene texture; -1: white
  std::vector<ResolvedTexture> slotResolved;    // slot - 1 -> its sampler and modes
  std::vector<const ImageF*> slotLightmap;      // slot - 1 -> the material's light map or null
  std::set<std::string> notes;                  // "moire: note:" lines of resolveTexture
  std::vector<size_t> drawSlot;                 // per draw k of the order
  std::vector<size_t> drawEmissiveSlot;         // per draw k: its emissive texture's slot (0: none)
  std::vector<size_t> drawMetalRoughSlot;       // per draw k: render.shading = pbr's texture slot
  std::vector<size_t> drawOcclusionSlot;        // per draw k: render.shading = pbr's occlusion
  std::vector<size_t> drawHeightSlot;           // per draw k: relief mapping's height map
  std::vector<size_t> drawNormalSlot;           // per draw k: its normal texture's slot
  // One set per (texture slot, material with a special block or -1, emissive slot): the special
  // maps' 1D / 3D images are per material.
  struct SetKey {
    size_t slot = 0;
    int special = -1;
    size_t emissive = 0;
    size_t metalRough = 0;
    size_t occlusion = 0;
    size_t height = 0;
    size_t normal = 0;
    auto operator<=>(const SetKey&) const = default;
  };
  std::vector<SetKey> setKeys;
  std::vector<uint32_t> drawSet;                // per draw k: its index in setKeys
  std::map<int, const SpecialMaps*> specialOf;  // material index -> its special block
};

// Throws InputError for a base colour or emissive texture that does not exist, and for filter =
// ground_truth (the CPU reference's supersampled ideal).
// `pbr`: render.shading = pbr (lit materials then sample their metallic-roughness texture);
// `normalMaps`: render.normal_maps (lit materials sample their normal texture).
MaterialPlan planMaterials(const Scene& scene, const std::vector<DrawItem>& items,
                           const std::vector<int>& order, const TextureSettings& texture,
                           const DeviceCaps& caps, bool pbr, bool normalMaps);

// Everything the descriptor writes point at, resolved by the frame.
struct SetBindings {
  VkBuffer frameUbo = VK_NULL_HANDLE, drawSsbo = VK_NULL_HANDLE, heatSsbo = VK_NULL_HANDLE;
  // Per slot (0: the white texture): the base colour (or emissive) image and sampler, and the
  // light map.
  std::vector<VkDescriptorImageInfo> baseColor, lightmap;
  // Per set of MaterialPlan::setKeys: its special maps (the dummies for -1).
  std::vector<const SpecialTextures*> special;
  // The environment's cube view and 2D-array view (placeholders where unused).
  std::array<VkDescriptorImageInfo, 2> env{};
  // render.environment.lighting's irradiance cube, specular cube and table (set 0).
  std::array<VkDescriptorImageInfo, 3> ibl{};
  // Draws with a probe cube (render.environment.source = probe) get sets of their own, in
  // order after the material sets: per probe set, its draw k and the cube's two views.
  struct Probe {
    size_t draw = 0;
    std::array<VkDescriptorImageInfo, 2> env{};
  };
  std::vector<Probe> probes;
};

// Set 0 (frame UBO, draw SSBO, distortion SSBO) then one material set per plan.setKeys, then one
// per bindings.probes, all allocated from `pool` and written here.
std::vector<VkDescriptorSet> writeFrameSets(VkDevice dev, VkDescriptorPool pool,
                                            VkDescriptorSetLayout frameLayout,
                                            VkDescriptorSetLayout materialLayout,
                                            const MaterialPlan& plan, const SetBindings& b);
// The pool one frame's sets need: 1 + material sets + probe sets.
OwnedDescriptorPool createFramePool(VkContext& ctx, uint32_t materialSets, uint32_t probeSets);

}  // namespace moire::gpu

// render.texture in the scene file, the glTF material extension that overrides it, and the one
// place both renderers resolve the effective sampler (core resolveTexture).
#include <gtest/gtest.h>

#include "core/scene.hpp"
#include "core/texture_settings.hpp"
#include "expect_input_error.hpp"
#include "gltf_test_util.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "io_test_util.hpp"

namespace moire {
namespace {

using test::json;

SceneFile parse(const std::string& text, const std::vector<std::string>& o = {}) {
  return parseSceneFile(text, "s.json", o);
}

TEST(IoTextureSettings, AbsentMeansUnset) {
  const SceneFile f = parse(R"({"gltf": "m.gltf"})");
  EXPECT_EQ(f.settings.texture, TextureSettings{});
}

TEST(IoTextureSettings, EveryFieldParses) {
  const SceneFile f = parse(R"({"gltf": "m.gltf", "render": {"texture": {
      "interpolation": "affine", "wrap_u": "clamp_to_border", "wrap_v": "mirror_clamp_to_edge",
      "border_color": "opaque_white", "mag_filter": "nearest", "min_filter": "linear_mip_nearest",
      "lod_bias": -1.5, "min_lod": 1, "max_lod": 3, "max_anisotropy": 8, "filter_impl": "shader",
      "filter": "ewa", "debug": "texel_density"}}})");
  const TextureSettings& t = f.settings.texture;
  EXPECT_EQ(t.interpolation, TexInterpolation::Affine);
  EXPECT_EQ(t.wrapU, AddressMode::ClampToBorder);
  EXPECT_EQ(t.wrapV, AddressMode::MirrorClampToEdge);
  EXPECT_EQ(t.borderColor, BorderColor::OpaqueWhite);
  EXPECT_EQ(t.magFilter, Filter::Nearest);
  EXPECT_EQ(t.minFilter, MinFilterMode::LinearMipNearest);
  EXPECT_EQ(t.lodBias, -1.5f);
  EXPECT_EQ(t.minLod, 1.0f);
  EXPECT_EQ(t.maxLod, 3.0f);
  EXPECT_EQ(t.maxAnisotropy, 8);
  EXPECT_EQ(t.filterImpl, FilterImpl::Shader);
  EXPECT_EQ(t.filter, TextureFilter::Ewa);
  EXPECT_EQ(t.debug, TextureDebug::TexelDensity);
}

TEST(IoTextureSettings, OverridesAndBadValues) {
  const SceneFile f = parse(R"({"gltf": "m.gltf"})", {"render.texture.filter=ground_truth"});
  EXPECT_EQ(f.settings.texture.filter, TextureFilter::GroundTruth);
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "m.gltf"})", {"render.texture.wrap_u=clamp"}),
                     "render.texture.wrap_u", "allowed: one of repeat, mirrored_repeat");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "m.gltf"})", {"render.texture.max_anisotropy=17"}),
                     "render.texture.max_anisotropy", "out of range");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "m.gltf", "render": {"texture": {"wrap": "repeat"}}})"),
                     "render.texture.wrap", "unknown field");
  EXPECT_INPUT_ERROR(
      parse(R"({"gltf": "m.gltf", "render": {"texture": {"min_lod": 4, "max_lod": 2}}})"),
      "render.texture.max_lod", "must be >= render.texture.min_lod");
}

TEST(IoTextureSettings, MaterialExtrasOverrideAndNameTheMaterial) {
  test::TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  doc["materials"] = {
      {{"name", "floor"},
       {"extras",
        {{"moire", {{"texture", {{"wrap_u", "clamp_to_edge"}, {"max_anisotropy", 4}}}}},
         {"author", "ignored"}}}}};
  test::writeText(dir.file("m.gltf"), doc.dump());
  const Scene s = loadGltf(dir.file("m.gltf"));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].textureOverrides.wrapU, AddressMode::ClampToEdge);
  EXPECT_EQ(s.materials[0].textureOverrides.maxAnisotropy, 4);
  EXPECT_FALSE(s.materials[0].textureOverrides.wrapV);

  doc["materials"][0]["extras"]["moire"]["texture"]["wrap_u"] = "sideways";
  test::writeText(dir.file("bad.gltf"), doc.dump());
  EXPECT_INPUT_ERROR(loadGltf(dir.file("bad.gltf")), "materials[0].extras.moire.texture.wrap_u",
                     "is not allowed");
  doc["materials"][0]["extras"]["moire"]["texture"] = {{"colour", 1}};
  test::writeText(dir.file("bad2.gltf"), doc.dump());
  EXPECT_INPUT_ERROR(loadGltf(dir.file("bad2.gltf")), "materials[0].extras.moire.texture.colour",
                     "unknown field");
}

DeviceCaps capsWith(bool aniso, float maxAniso) {
  DeviceCaps c;
  c.name = "dev";
  c.samplerAnisotropy = aniso;
  c.maxSamplerAnisotropy = maxAniso;
  return c;
}

TEST(CoreResolveTexture, NothingSetKeepsTheGltfSampler) {
  Texture tex;
  tex.sampler.magFilter = Filter::Nearest;
  tex.sampler.addressModeU = AddressMode::MirroredRepeat;
  tex.sampler.maxLod = 0.25f;
  const ResolvedTexture r = resolveTexture(&tex, Material{}, {}, capsWith(true, 16));
  EXPECT_EQ(r.sampler, tex.sampler) << r.sampler.to_string();
  EXPECT_EQ(r.interpolation, TexInterpolation::Perspective);
  EXPECT_EQ(r.impl, FilterImpl::Hardware);
  EXPECT_TRUE(r.note.empty());
}

TEST(CoreResolveTexture, MaterialWinsOverSceneAndMinFilterMapsLikeGltf) {
  Texture tex;
  tex.sampler.maxLod = 0.25f;  // a glTF LINEAR (non-mipmapped) minFilter
  TextureSettings scene;
  scene.wrapU = AddressMode::ClampToEdge;
  scene.minFilter = MinFilterMode::NearestMipLinear;
  Material m;
  m.textureOverrides.wrapU = AddressMode::ClampToBorder;
  const SamplerDesc d = effectiveSampler(tex, m, scene, capsWith(true, 16));
  EXPECT_EQ(d.addressModeU, AddressMode::ClampToBorder);
  EXPECT_EQ(d.minFilter, Filter::Nearest);
  EXPECT_EQ(d.mipmapMode, MipmapMode::Linear);
  EXPECT_EQ(d.maxLod, kLodClampNone);  // mip-mapped again
  scene.minFilter = MinFilterMode::Linear;
  EXPECT_EQ(effectiveSampler(tex, m, scene, capsWith(true, 16)).maxLod, 0.25f);
}

TEST(CoreResolveTexture, AnisotropyIsClampedToTheDeviceAndSaysSo) {
  Texture tex;
  TextureSettings t;
  t.maxAnisotropy = 16;
  ResolvedTexture r = resolveTexture(&tex, Material{}, t, capsWith(true, 8));
  EXPECT_TRUE(r.sampler.anisotropyEnable);
  EXPECT_EQ(r.sampler.maxAnisotropy, 8.0f);
  EXPECT_NE(r.note.find("clamped to dev's maxSamplerAnisotropy of 8"), std::string::npos) << r.note;
  r = resolveTexture(&tex, Material{}, t, capsWith(false, 1));
  EXPECT_FALSE(r.sampler.anisotropyEnable);
  EXPECT_NE(r.note.find("lacks samplerAnisotropy"), std::string::npos) << r.note;
  t.maxAnisotropy = 1;
  r = resolveTexture(&tex, Material{}, t, capsWith(true, 16));
  EXPECT_FALSE(r.sampler.anisotropyEnable);
  EXPECT_TRUE(r.note.empty());
}

}  // namespace
}  // namespace moire

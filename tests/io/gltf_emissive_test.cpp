// The glTF loader's emissive fields (glTF 2.0 5.19 material.emissiveFactor / emissiveTexture,
// KHR_materials_emissive_strength) and the `emissive` material block
// (docs/techniques/pbr-materials.md): what is read, and one clear error per bad field.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "expect_input_error.hpp"
#include "gltf_test_util.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "io_test_util.hpp"
#include "tiny_png.hpp"

namespace moire {
namespace {

using test::json;
using test::TempDir;

// The triangle with one material that emits through a 1x1 texture on TEXCOORD_0.
json emissiveDoc() {
  json doc = test::triangleDoc("tri.bin");
  doc["images"] = {{{"uri", "img.png"}}};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"] = {
      {{"name", "glow"},
       {"emissiveFactor", {0.25, 0.5, 1.0}},
       {"emissiveTexture", {{"index", 0}}},
       {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}}}}}};
  doc["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  return doc;
}

std::string write(const TempDir& dir, const json& doc) {
  test::writeBytes(dir.file("model/tri.bin"), test::triangleBin());
  test::writeBytes(dir.file("model/img.png"), test::encodePng(1, 1, 2, 8, {1, 2, 3}));
  const std::string path = dir.file("model/m.gltf");
  test::writeText(path, doc.dump(1));
  return path;
}

TEST(IoGltfEmissive, FactorTextureAndStrength) {
  TempDir dir;
  const Scene s = loadGltf(write(dir, emissiveDoc()));
  ASSERT_EQ(s.materials.size(), 1u);
  const Material& m = s.materials[0];
  EXPECT_EQ(m.emissiveFactor, glm::vec3(0.25f, 0.5f, 1.0f));
  EXPECT_EQ(m.emissiveStrength, 4.0f);
  EXPECT_EQ(m.emission(), glm::vec3(1.0f, 2.0f, 4.0f));
  EXPECT_EQ(m.emissiveTexture.texture, 0);
  EXPECT_TRUE(s.textures[0].srgb);  // 3.9.2: the emissive texture is sRGB-encoded
}

TEST(IoGltfEmissive, DefaultsEmitNothing) {
  TempDir dir;
  json doc = emissiveDoc();
  doc["materials"][0].erase("emissiveFactor");
  doc["materials"][0].erase("extensions");
  const Scene s = loadGltf(write(dir, doc));
  // 5.19: emissiveFactor defaults to [0, 0, 0], so a texture alone emits nothing.
  EXPECT_EQ(s.materials[0].emissiveFactor, glm::vec3(0.0f));
  EXPECT_EQ(s.materials[0].emissiveStrength, 1.0f);
  EXPECT_FALSE(s.materials[0].emissive());
}

TEST(IoGltfEmissive, BadFieldsNameTheField) {
  TempDir dir;
  json doc = emissiveDoc();
  doc["materials"][0]["emissiveFactor"] = {1.5, 0, 0};
  EXPECT_INPUT_ERROR(loadGltf(write(dir, doc)), "materials[0].emissiveFactor",
                     "each component must be in [0, 1]");
  doc = emissiveDoc();
  doc["materials"][0]["emissiveFactor"] = {1, 0};
  // tinygltf checks the length itself; its message names the parameter (the field is "").
  EXPECT_INPUT_ERROR(loadGltf(write(dir, doc)), "",
                     "Array length of `emissiveFactor` parameter in material must be 3");
  doc = emissiveDoc();
  doc["materials"][0]["emissiveTexture"]["index"] = 7;
  EXPECT_INPUT_ERROR(loadGltf(write(dir, doc)), "materials[0].emissiveTexture.index",
                     "texture 7 does not exist");
  doc = emissiveDoc();
  doc["materials"][0]["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] = -1;
  EXPECT_INPUT_ERROR(loadGltf(write(dir, doc)),
                     "materials[0].extensions.KHR_materials_emissive_strength.emissiveStrength",
                     "expected a finite number >= 0");
  doc = emissiveDoc();
  doc["materials"][0]["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] = "x";
  EXPECT_INPUT_ERROR(loadGltf(write(dir, doc)),
                     "materials[0].extensions.KHR_materials_emissive_strength.emissiveStrength",
                     "expected a finite number >= 0");
}

// TEXCOORD_3 is valid glTF that moire cannot read: the emissive texture is left out (with a
// warning) and the factor kept, so a valid asset renders (Corpus.GltfValidator).
TEST(IoGltfEmissive, UnreadableTexCoordDropsTheTexture) {
  TempDir dir;
  json doc = emissiveDoc();
  doc["materials"][0]["emissiveTexture"]["texCoord"] = 3;
  const Scene s = loadGltf(write(dir, doc));
  EXPECT_FALSE(s.materials[0].emissiveTexture.valid());
  EXPECT_EQ(s.materials[0].emissiveFactor, glm::vec3(0.25f, 0.5f, 1.0f));
}

// The emissive texture's image is sampled: when it cannot be decoded the load fails (an image
// no material samples would only warn).
TEST(IoGltfEmissive, UndecodableEmissiveImageFails) {
  TempDir dir;
  const std::string path = write(dir, emissiveDoc());
  test::writeText(dir.file("model/img.png"), "not a PNG");
  EXPECT_INPUT_ERROR(loadGltf(path), "images[0]", "cannot decode image 0");
}

TEST(IoGltfEmissive, SceneFileBlockReplacesFactorAndStrength) {
  TempDir dir;
  const std::string gltf = write(dir, emissiveDoc());
  const std::string scene = dir.file("s.json");
  test::writeText(
      scene,
      json{{"gltf", gltf}, {"materials", {{"glow", {{"emissive", {{"strength", 2}}}}}}}}.dump());
  Scene s = loadSceneGltf(loadSceneFile(scene));
  EXPECT_EQ(s.materials[0].emissiveFactor, glm::vec3(0.25f, 0.5f, 1.0f));  // kept
  EXPECT_EQ(s.materials[0].emissiveStrength, 2.0f);
  // --set reaches the block's fields.
  s = loadSceneGltf(loadSceneFile(scene, {"materials.glow.emissive.factor=[0,1,0]"}));
  EXPECT_EQ(s.materials[0].emissiveFactor, glm::vec3(0.0f, 1.0f, 0.0f));
  EXPECT_INPUT_ERROR(
      loadSceneGltf(loadSceneFile(scene, {"materials.glow.emissive.factor=[0,2,0]"})),
      "materials.glow.emissive.factor", "");
  EXPECT_INPUT_ERROR(loadSceneGltf(loadSceneFile(scene, {"materials.glow.emissive.glow=1"})),
                     "materials.glow.emissive.glow", "");
}

// Occlusion (5.23): the texture is read as linear data (a UNORM twin), strength in [0, 1].
TEST(IoGltfPbr, OcclusionTextureAndStrength) {
  TempDir dir;
  json doc = emissiveDoc();
  doc["materials"][0]["occlusionTexture"] = {{"index", 0}, {"strength", 0.25}};
  const Scene s = loadGltf(write(dir, doc));
  const Material& m = s.materials[0];
  ASSERT_TRUE(m.occlusionTexture.valid());
  EXPECT_EQ(m.occlusionStrength, 0.25f);
  EXPECT_FALSE(s.textures[static_cast<size_t>(m.occlusionTexture.texture)].srgb);
  EXPECT_TRUE(s.textures[static_cast<size_t>(m.emissiveTexture.texture)].srgb);  // same image
  doc["materials"][0]["occlusionTexture"]["strength"] = 1.5;
  EXPECT_INPUT_ERROR(loadGltf(write(dir, doc)), "materials[0].occlusionTexture.strength",
                     "must be in [0, 1]");
  doc["materials"][0]["occlusionTexture"] = {{"index", 0}};
  doc["materials"][0]["pbrMetallicRoughness"] = {{"roughnessFactor", -0.5}};
  EXPECT_INPUT_ERROR(loadGltf(write(dir, doc)), "materials[0].pbrMetallicRoughness.roughnessFactor",
                     "must be in [0, 1]");
}

// Normal textures (5.24): read as linear data (a UNORM twin) with scale and texCoord; a
// primitive without TANGENT gets generated tangents (3.7.2.1), an unlit material none (it is not
// normal mapped); a dangling index and a texCoord moire does not read are reported by field.
TEST(IoGltfPbr, NormalTextureScaleAndTangents) {
  TempDir dir;
  json doc = emissiveDoc();
  doc["materials"][0]["normalTexture"] = {{"index", 0}, {"scale", -0.5}, {"texCoord", 1}};
  Scene s = loadGltf(write(dir, doc));
  const Material& m = s.materials[0];
  ASSERT_TRUE(m.normalTexture.valid());
  EXPECT_EQ(m.normalScale, -0.5f);
  EXPECT_EQ(m.normalTexture.texCoord, 1);
  EXPECT_FALSE(s.textures[static_cast<size_t>(m.normalTexture.texture)].srgb);
  EXPECT_TRUE(s.textures[static_cast<size_t>(m.emissiveTexture.texture)].srgb);  // same image
  EXPECT_TRUE(s.meshes[0].primitives[0].hasTangents);
  for (const Vertex& v : s.meshes[0].primitives[0].vertices) {
    EXPECT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-5f);  // finite, unit
    EXPECT_EQ(std::abs(v.tangent.w), 1.0f);
  }
  doc["materials"][0]["normalTexture"].erase("scale");
  s = loadGltf(write(dir, doc));
  EXPECT_EQ(s.materials[0].normalScale, 1.0f);  // 5.24: scale defaults to 1
  doc["materials"][0]["extensions"]["KHR_materials_unlit"] = json::object();
  doc["extensionsUsed"].push_back("KHR_materials_unlit");
  EXPECT_FALSE(loadGltf(write(dir, doc)).meshes[0].primitives[0].hasTangents);
  doc = emissiveDoc();
  doc["materials"][0]["normalTexture"] = {{"index", 3}};
  EXPECT_INPUT_ERROR(loadGltf(write(dir, doc)), "materials[0].normalTexture.index",
                     "does not exist");
  doc["materials"][0]["normalTexture"] = {{"index", 0}, {"texCoord", 2}};
  EXPECT_FALSE(loadGltf(write(dir, doc)).materials[0].normalTexture.valid());
}

}  // namespace
}  // namespace moire

// The scene file's materials block (docs/SCENE_FORMAT.md "Per-material settings"): blocks given
// there replace the glTF material's extras.moire.<block>, for a named material or for "*".
#include <gtest/gtest.h>

#include "core/scene.hpp"
#include "expect_input_error.hpp"
#include "gltf_test_util.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "io_test_util.hpp"

namespace moire {
namespace {

using test::json;

// Two materials, "floor" (with a glTF-side texture block) and "wall" (without).
std::string writeModel(test::TempDir& dir) {
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  doc["materials"] = {
      {{"name", "floor"}, {"extras", {{"moire", {{"texture", {{"wrap_u", "clamp_to_edge"}}}}}}}},
      {{"name", "wall"}}};
  const std::string path = dir.file("m.gltf");
  test::writeText(path, doc.dump());
  return path;
}

SceneFile sceneWith(const std::string& gltf, const std::string& materials,
                    const std::vector<std::string>& o = {}) {
  return parseSceneFile(R"({"gltf": ")" + gltf + R"(", "materials": )" + materials + "}", "s.json",
                        o);
}

TEST(IoMaterialBlock, AbsentKeepsTheGltfExtras) {
  test::TempDir dir;
  const std::string gltf = writeModel(dir);
  const SceneFile sf = parseSceneFile(R"({"gltf": ")" + gltf + R"("})", "s.json");
  EXPECT_TRUE(sf.materials.json.empty());
  const Scene s = loadSceneGltf(sf);
  EXPECT_EQ(s.materials[0].textureOverrides.wrapU, AddressMode::ClampToEdge);
  EXPECT_FALSE(s.materials[1].textureOverrides.wrapU);
}

TEST(IoMaterialBlock, NamedBlockReplacesTheGltfBlockAndStarAppliesToAll) {
  test::TempDir dir;
  const std::string gltf = writeModel(dir);
  // "*" gives every material wrap_v; "floor"'s own block then replaces the whole texture block
  // (blocks replace, fields do not merge), so floor loses the glTF's wrap_u and the star's wrap_v.
  const Scene s = loadSceneGltf(sceneWith(gltf, R"({"*": {"texture": {"wrap_v": "mirrored_repeat"}},
      "floor": {"texture": {"max_anisotropy": 8}}})"));
  EXPECT_FALSE(s.materials[0].textureOverrides.wrapU);
  EXPECT_FALSE(s.materials[0].textureOverrides.wrapV);
  EXPECT_EQ(s.materials[0].textureOverrides.maxAnisotropy, 8);
  EXPECT_EQ(s.materials[1].textureOverrides.wrapV, AddressMode::MirroredRepeat);
  // The index as text selects a material too.
  const Scene t = loadSceneGltf(sceneWith(gltf, R"({"1": {"texture": {"wrap_u": "repeat"}}})"));
  EXPECT_EQ(t.materials[1].textureOverrides.wrapU, AddressMode::Repeat);
}

TEST(IoMaterialBlock, SetOverridesReachTheBlock) {
  test::TempDir dir;
  const std::string gltf = writeModel(dir);
  const Scene s = loadSceneGltf(sceneWith(gltf, "{}", {"materials.wall.texture.max_anisotropy=4"}));
  EXPECT_EQ(s.materials[1].textureOverrides.maxAnisotropy, 4);
  EXPECT_INPUT_ERROR(sceneWith(gltf, "{}", {"materials.wall.texture"}), "materials.wall.texture",
                     "expected key=value");
  EXPECT_INPUT_ERROR(sceneWith(gltf, "{}", {"materials.wall=1"}), "materials.wall",
                     "materials.NAME.BLOCK.FIELD=value");
}

TEST(IoMaterialBlock, ErrorsNameTheSceneFileAndField) {
  test::TempDir dir;
  const std::string gltf = writeModel(dir);
  EXPECT_INPUT_ERROR(sceneWith(gltf, "[]"), "materials", "expected an object");
  EXPECT_INPUT_ERROR(sceneWith(gltf, R"({"floor": 3})"), "materials.floor",
                     "expected an object of blocks");
  EXPECT_INPUT_ERROR(sceneWith(gltf, R"({"floor": {"textur": {}}})"), "materials.floor.textur",
                     "unknown block; known blocks: texture");
  EXPECT_INPUT_ERROR(sceneWith(gltf, R"({"floor": {"texture": 1}})"), "materials.floor.texture",
                     "expected an object");
  // Field errors inside a block name the scene file's path, not the glTF's.
  try {
    (void)loadSceneGltf(sceneWith(gltf, R"({"floor": {"texture": {"wrap_u": "sideways"}}})"));
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "materials.floor.texture.wrap_u");
    EXPECT_NE(std::string(e.what()).find("s.json"), std::string::npos) << e.what();
  }
  EXPECT_INPUT_ERROR(loadSceneGltf(sceneWith(gltf, R"({"celing": {"texture": {}}})")),
                     "materials.celing", "its materials: floor, wall");
}

// Found by the CI fuzz run of the scene-file target: a --set key with bytes that are not UTF-8
// made the block's JSON dump throw nlohmann's type_error instead of an InputError.
TEST(IoMaterialBlock, InvalidUtf8InAnOverrideIsAnInputError) {
  test::TempDir dir;
  const std::string gltf = writeModel(dir);
  EXPECT_INPUT_ERROR(sceneWith(gltf, "{}", {"materials.\x89\x89.texture.wrap_u=repeat"}),
                     "materials", "not valid UTF-8");
  EXPECT_INPUT_ERROR(sceneWith(gltf, "{}", {"materials.wall.texture.wrap_u=\x89"}), "materials",
                     "not valid UTF-8");
}

TEST(IoMaterialBlock, UnknownBlockInGltfExtrasIsAnError) {
  test::TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["materials"] = {{{"name", "m"}, {"extras", {{"moire", {{"reflexion", {{"factor", 1}}}}}}}}};
  test::writeText(dir.file("b.gltf"), doc.dump());
  EXPECT_INPUT_ERROR(loadGltf(dir.file("b.gltf")), "materials[0].extras.moire.reflexion",
                     "unknown block");
}

}  // namespace
}  // namespace moire

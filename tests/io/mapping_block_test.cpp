// The material block `mapping` (docs/techniques/projection-mappings.md): values land in
// MappingSettings, and every bad value is an InputError naming the file and the field.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/scene.hpp"
#include "io/expect_input_error.hpp"
#include "io/gltf_loader.hpp"
#include "io/gltf_test_util.hpp"
#include "io/io_test_util.hpp"
#include "io/mapping_block.hpp"
#include "io/scene_file.hpp"

namespace moire {
namespace {

using json = nlohmann::json;

MappingSettings parse(const std::string& text) {
  return parseMappingBlock(json::parse(text), "scene.json", "materials.ball.mapping");
}

TEST(MappingBlock, ReadsEveryField) {
  const MappingSettings m = parse(R"({"type": "cylinder", "axis": [1, 0, 0], "origin": [0, 1, 2],
      "size": [1, 2, 3], "repeat": [4, 2]})");
  EXPECT_EQ(m.type, MappingType::Cylinder);
  EXPECT_EQ(*m.axis, glm::vec3(1, 0, 0));
  EXPECT_EQ(*m.origin, glm::vec3(0, 1, 2));
  EXPECT_EQ(*m.size, glm::vec3(1, 2, 3));
  EXPECT_EQ(m.repeat, glm::vec2(4, 2));
  const MappingSettings p = parse(R"({"type": "projective", "projector": {"position": [0, 2, 4],
      "target": [0, 0, 0], "up": [0, 1, 0], "fov": 40, "aspect": 1.5}})");
  EXPECT_EQ(p.type, MappingType::Projective);
  EXPECT_EQ(p.projector.position, glm::vec3(0, 2, 4));
  EXPECT_FLOAT_EQ(p.projector.fovDegrees, 40.0f);
  EXPECT_FLOAT_EQ(p.projector.aspect, 1.5f);
  const MappingSettings d = parse("{}");  // defaults: uv, everything from the bounds
  EXPECT_EQ(d.type, MappingType::Uv);
  EXPECT_FALSE(d.axis.has_value());
  EXPECT_EQ(d.repeat, glm::vec2(1.0f));
}

TEST(MappingBlock, BadValuesNameTheField) {
  EXPECT_INPUT_ERROR(parse(R"({"type": "conical"})"), "materials.ball.mapping.type",
                     "allowed: one of uv, planar, cylinder, sphere, cube, projective");
  EXPECT_INPUT_ERROR(parse(R"({"axis": [0, 0, 0]})"), "materials.ball.mapping.axis", "non-zero");
  EXPECT_INPUT_ERROR(parse(R"({"axis": [0, 1]})"), "materials.ball.mapping.axis", "3 numbers");
  EXPECT_INPUT_ERROR(parse(R"({"size": [1, 0, 1]})"), "materials.ball.mapping.size", "> 0");
  EXPECT_INPUT_ERROR(parse(R"({"repeat": [1, "x"]})"), "materials.ball.mapping.repeat", "numbers");
  EXPECT_INPUT_ERROR(parse(R"({"scale": 2})"), "materials.ball.mapping.scale", "unknown field");
  EXPECT_INPUT_ERROR(parse(R"({"type": "projective"})"), "materials.ball.mapping.projector",
                     "required");
  EXPECT_INPUT_ERROR(parse(R"({"projector": {"position": [0, 0, 1], "fov": 180}})"),
                     "materials.ball.mapping.projector.fov", "(0, 180)");
  EXPECT_INPUT_ERROR(parse(R"({"projector": {"position": [0, 0, 0]}})"),
                     "materials.ball.mapping.projector.target", "must differ");
  EXPECT_INPUT_ERROR(parse(R"({"projector": {"position": [0, 5, 0]}})"),
                     "materials.ball.mapping.projector.up", "parallel");
  EXPECT_INPUT_ERROR(parse(R"({"projector": {"lens": 1}})"),
                     "materials.ball.mapping.projector.lens", "unknown field");
  EXPECT_INPUT_ERROR(parse(R"("planar")"), "materials.ball.mapping", "expected an object");
}

// Through the loader: the glTF's extras.moire.mapping, replaced by the scene file's block, and
// an error in the glTF's block names the glTF and the material.
TEST(MappingBlock, FromTheGltfAndTheSceneFile) {
  test::TempDir dir;
  test::json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  doc["materials"] = {
      {{"name", "ball"}, {"extras", {{"moire", {{"mapping", {{"type", "sphere"}}}}}}}}};
  const std::string gltf = dir.file("m.gltf");
  test::writeText(gltf, doc.dump());
  EXPECT_EQ(loadGltf(gltf).materials[0].mapping.type, MappingType::Sphere);
  const SceneFile sf = parseSceneFile(
      R"({"gltf": ")" + gltf + R"(", "materials": {"ball": {"mapping": {"type": "cube"}}}})",
      "s.json");
  EXPECT_EQ(loadSceneGltf(sf).materials[0].mapping.type, MappingType::Cube);
  doc["materials"][0]["extras"]["moire"]["mapping"]["repeat"] = {1, -1};
  test::writeText(gltf, doc.dump());
  EXPECT_INPUT_ERROR(loadGltf(gltf), "materials[0].extras.moire.mapping.repeat", "each > 0");
}

}  // namespace
}  // namespace moire

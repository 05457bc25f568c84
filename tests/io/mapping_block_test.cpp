// The material block `mapping` (issue 7): values land in MappingSettings, and every bad value
// is an InputError naming the file and the field.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/expect_input_error.hpp"
#include "io/mapping_block.hpp"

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

}  // namespace
}  // namespace moire

// The material block `special` (docs/techniques/special-maps.md): parsing, defaults by mode, and
// the errors that name the field; the docs table is the generated one.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "expect_input_error.hpp"
#include "io/special_block.hpp"
#include "support/test_env.hpp"

namespace moire {
namespace {

using json = nlohmann::json;

SpecialMaps parse(const std::string& text) {
  return parseSpecialBlock(json::parse(text), "m.gltf", "materials[0].extras.moire.special");
}

TEST(IoSpecialBlock, DefaultsByMode) {
  const SpecialMaps iso = parse(R"({"mode": "isophote"})");
  EXPECT_EQ(iso.mode, SpecialMode::Isophote);
  EXPECT_EQ(iso.size, 256);
  EXPECT_TRUE(iso.mipmaps);
  EXPECT_EQ(parse(R"({"mode": "wood"})").size, 64);
  const SpecialMaps c = parse(
      R"({"mode": "contour", "space": "world", "spacing": 0.5, "axis": [0, 0, 2], "size": 64})");
  EXPECT_EQ(c.space, HeightSpace::World);
  EXPECT_FLOAT_EQ(c.spacing, 0.5f);
  EXPECT_EQ(c.axis, glm::vec3(0, 0, 2));
  EXPECT_EQ(c.size, 64);
  const SpecialMaps k = parse(
      R"({"mode": "post_classification", "scalar": "radius", "range": [1, 2], "stripes": 3})");
  EXPECT_EQ(k.scalar, ScalarSource::Radius);
  EXPECT_EQ(k.range, glm::vec2(1, 2));
  EXPECT_EQ(k.stripes, 3);
}

TEST(IoSpecialBlock, ErrorsNameTheField) {
  const std::string f = "materials[0].extras.moire.special";
  EXPECT_INPUT_ERROR(parse(R"({})"), f + ".mode", "required");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "marble"})"), f + ".mode", "not allowed");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "toon", "stepz": 3})"), f + ".stepz", "unknown field");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "toon", "steps": 0})"), f + ".steps", "out of range");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "toon", "steps": 2.5})"), f + ".steps", "integer");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "isophote", "size": 100})"), f + ".size", "power of two");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "wood", "size": 200})"), f + ".size", "[4, 128]");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "contour", "spacing": 0})"), f + ".spacing", "> 0");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "contour", "axis": [0, 0, 0]})"), f + ".axis", "[0, 0, 0]");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "contour", "color_b": [2, 0, 0]})"), f + ".color_b",
                     "[0, 1]");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "toon", "spacing": 1})"), f + ".spacing",
                     "not used by mode toon");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "post_classification", "range": [1, 1]})"), f + ".range",
                     "range[1]");
  EXPECT_INPUT_ERROR(parse(R"({"mode": "wood", "box_min": [0, 0, 0], "box_max": [1, 0, 1]})"),
                     f + ".box_max", "component 1");
  EXPECT_INPUT_ERROR(parse(R"([1])"), f, "expected an object");
}

// docs/SCENE_FORMAT.md holds the generated table of the block (tools/update_scene_format.sh
// rewrites it with MOIRE_UPDATE_DOCS=1, like the scene-file table).
TEST(IoSpecialBlock, DocsContainGeneratedTable) {
  const std::string path = test::sourceDir() + "/docs/SCENE_FORMAT.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "docs/SCENE_FORMAT.md missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::string table = specialBlockMarkdownTable();
  if (std::getenv("MOIRE_UPDATE_DOCS") && text.str().find(table) == std::string::npos) {
    std::string doc = text.str();
    const size_t b = doc.find("| Field | Type | Default | Allowed | Used by |");
    ASSERT_NE(b, std::string::npos) << "docs/SCENE_FORMAT.md lacks the special block's table";
    const size_t e = doc.find("\n\n", b);
    doc.replace(b, e == std::string::npos ? std::string::npos : e + 1 - b, table);
    std::ofstream(path) << doc;
    GTEST_SKIP() << "docs/SCENE_FORMAT.md rewritten (MOIRE_UPDATE_DOCS)";
  }
  EXPECT_NE(text.str().find(table), std::string::npos)
      << "docs/SCENE_FORMAT.md is out of date; replace the special block's table with:\n"
      << table;
}

}  // namespace
}  // namespace moire

// The material block `procedural` (docs/techniques/procedural-textures.md): parsing, defaults,
// the errors that name the field, the scene-file and glTF routes; the docs table is the
// generated one.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "expect_input_error.hpp"
#include "io/procedural_block.hpp"
#include "support/test_env.hpp"

namespace moire {
namespace {

using json = nlohmann::json;

ProceduralTexture parse(const std::string& text) {
  return parseProceduralBlock(json::parse(text), "m.gltf", "materials[0].extras.moire.procedural");
}

TEST(IoProceduralBlock, Defaults) {
  const ProceduralTexture c = parse(R"({"pattern": "checker"})");
  EXPECT_EQ(c.pattern, ProceduralPattern::Checker);
  EXPECT_EQ(c.filter, ProceduralFilter::None);
  EXPECT_EQ(c.space, ProceduralSpace::Uv);
  EXPECT_FLOAT_EQ(c.scale, 8.0f);
  const ProceduralTexture n = parse(
      R"({"pattern": "noise", "filter": "analytic", "space": "object", "octaves": 3,
          "lacunarity": 2.5, "gain": 0.6, "seed": 7, "offset": [0.5, 0, 0]})");
  EXPECT_EQ(n.filter, ProceduralFilter::Analytic);
  EXPECT_EQ(n.space, ProceduralSpace::Object);
  EXPECT_EQ(n.octaves, 3);
  EXPECT_FLOAT_EQ(n.lacunarity, 2.5f);
  EXPECT_FLOAT_EQ(n.gain, 0.6f);
  EXPECT_EQ(n.seed, 7u);
  EXPECT_EQ(n.offset, glm::vec3(0.5f, 0.0f, 0.0f));
  EXPECT_FLOAT_EQ(parse(R"({"pattern": "stripes", "duty": 0.2})").duty, 0.2f);
}

TEST(IoProceduralBlock, ErrorsNameTheField) {
  const std::string f = "materials[0].extras.moire.procedural";
  EXPECT_INPUT_ERROR(parse(R"({})"), f + ".pattern", "required");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "marble"})"), f + ".pattern", "not allowed");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "checker", "filter": "box"})"), f + ".filter",
                     "not allowed");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "checker", "scale": 0})"), f + ".scale", "out of range");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "checker", "scael": 2})"), f + ".scael", "unknown field");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "stripes", "duty": 1})"), f + ".duty", "out of range");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "noise", "octaves": 2.5})"), f + ".octaves", "integer");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "noise", "octaves": 13})"), f + ".octaves",
                     "out of range");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "checker", "octaves": 3})"), f + ".octaves",
                     "not used by pattern checker");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "noise", "duty": 0.3})"), f + ".duty",
                     "not used by pattern noise");
  EXPECT_INPUT_ERROR(parse(R"({"pattern": "checker", "color_a": [2, 0, 0]})"), f + ".color_a",
                     "[0, 1]");
  EXPECT_INPUT_ERROR(parse(R"([1])"), f, "expected an object");
}

// docs/SCENE_FORMAT.md holds the generated table (MOIRE_UPDATE_DOCS=1 rewrites it, as the other
// blocks' tests do), the one after the heading "Material block `procedural`".
TEST(IoProceduralBlock, DocsContainGeneratedTable) {
  const std::string path = test::sourceDir() + "/docs/SCENE_FORMAT.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "docs/SCENE_FORMAT.md missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::string table = proceduralBlockMarkdownTable();
  if (std::getenv("MOIRE_UPDATE_DOCS") && text.str().find(table) == std::string::npos) {
    std::string doc = text.str();
    const size_t h = doc.find("## Material block `procedural`");
    ASSERT_NE(h, std::string::npos) << "docs/SCENE_FORMAT.md lacks the procedural block";
    const size_t b = doc.find("| Field | Type | Default | Allowed | Used by |", h);
    ASSERT_NE(b, std::string::npos) << "docs/SCENE_FORMAT.md lacks the procedural block's table";
    const size_t e = doc.find("\n\n", b);
    doc.replace(b, e == std::string::npos ? std::string::npos : e + 1 - b, table);
    std::ofstream(path) << doc;
    GTEST_SKIP() << "docs/SCENE_FORMAT.md rewritten (MOIRE_UPDATE_DOCS)";
  }
  EXPECT_NE(text.str().find(table), std::string::npos)
      << "docs/SCENE_FORMAT.md is out of date; replace the procedural block's table with:\n"
      << table;
}

}  // namespace
}  // namespace moire

// The scene file: defaults, every kind of rejection naming its field, --set overrides, and the
// generated field table in docs/SCENE_FORMAT.md.
#include "io/scene_file.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "expect_input_error.hpp"
#include "io_test_util.hpp"

namespace moire {
namespace {

using test::TempDir;

SceneFile parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return parseSceneFile(text, "scenes/s.json", overrides);
}

TEST(IoSceneFile, DefaultsMatchRenderSettings) {
  const SceneFile f = parse(R"({"gltf": "box.gltf"})");
  const RenderSettings d;  // the struct's own defaults must agree with the documented ones
  EXPECT_EQ(f.settings.width, 800);
  EXPECT_EQ(f.settings.height, 600);
  EXPECT_EQ(f.settings.width, d.width);
  EXPECT_EQ(f.settings.height, d.height);
  EXPECT_EQ(f.settings.background, glm::vec4(0.05f, 0.06f, 0.08f, 1.0f));
  EXPECT_EQ(f.settings.background, d.background);
  EXPECT_FALSE(f.settings.camera.index);
  EXPECT_FALSE(f.settings.camera.position);
  EXPECT_FALSE(f.settings.camera.znear);
  EXPECT_FALSE(f.settings.camera.zfar);
  EXPECT_EQ(f.settings.camera.target, glm::vec3(0.0f));
  EXPECT_EQ(f.settings.camera.up, glm::vec3(0.0f, 1.0f, 0.0f));
  EXPECT_EQ(f.settings.camera.fovDegrees, 45.0f);
  EXPECT_EQ(f.settings.camera.fovDegrees, d.camera.fovDegrees);
  EXPECT_TRUE(f.settings.light.enabled);
  EXPECT_EQ(f.settings.light.direction, glm::vec3(-0.4f, -1.0f, -0.5f));
  EXPECT_EQ(f.settings.light.direction, d.light.direction);
  EXPECT_EQ(f.settings.light.color, glm::vec3(1.0f));
  EXPECT_EQ(f.settings.light.intensity, 1.0f);
  EXPECT_EQ(f.settings.light.ambient, 0.25f);
  EXPECT_EQ(f.settings.light.ambient, d.light.ambient);
  EXPECT_EQ(f.settings.aa.samples, 1);
  EXPECT_EQ(f.path, "scenes/s.json");
  EXPECT_EQ(f.gltfPath, "scenes/box.gltf");  // relative to the scene file's folder
}

TEST(IoSceneFile, EveryFieldIsRead) {
  const SceneFile f = parse(R"({
    "gltf": "/abs/model.glb",
    "image": {"width": 320, "height": 200},
    "background": [0, 0.5, 1, 0.25],
    "camera": {"index": 2, "position": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1],
               "fov": 60, "near": 0.5, "far": 50},
    "light": {"enabled": false, "direction": [0, -1, 0], "color": [1, 0.5, 0.25],
              "intensity": 2, "ambient": 0},
    "render": {"aa": {"samples": 8}}
  })");
  EXPECT_EQ(f.gltfPath, "/abs/model.glb");
  EXPECT_EQ(f.settings.width, 320);
  EXPECT_EQ(f.settings.height, 200);
  EXPECT_EQ(f.settings.background, glm::vec4(0.0f, 0.5f, 1.0f, 0.25f));
  EXPECT_EQ(f.settings.camera.index, 2);
  EXPECT_EQ(f.settings.camera.position, glm::vec3(1, 2, 3));
  EXPECT_EQ(f.settings.camera.target, glm::vec3(0, 1, 0));
  EXPECT_EQ(f.settings.camera.up, glm::vec3(0, 0, 1));
  EXPECT_EQ(f.settings.camera.fovDegrees, 60.0f);
  EXPECT_EQ(f.settings.camera.znear, 0.5f);
  EXPECT_EQ(f.settings.camera.zfar, 50.0f);
  EXPECT_FALSE(f.settings.light.enabled);
  EXPECT_EQ(f.settings.light.direction, glm::vec3(0, -1, 0));
  EXPECT_EQ(f.settings.light.color, glm::vec3(1, 0.5f, 0.25f));
  EXPECT_EQ(f.settings.light.intensity, 2.0f);
  EXPECT_EQ(f.settings.light.ambient, 0.0f);
  EXPECT_EQ(f.settings.aa.samples, 8);
}

TEST(IoSceneFile, UnknownFieldsNamed) {
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a.gltf", "colour": 1})"), "colour",
                     "known fields here: gltf, image, background, camera, light, render");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a.gltf", "camera": {"fovy": 1}})"), "camera.fovy",
                     "unknown field; known fields here: index, position, target, up, fov");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a.gltf", "render": {"aa": {"sample": 4}}})"),
                     "render.aa.sample", "known fields here: samples");
  // A dotted key at the top level is not a way to spell a nested field.
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a.gltf", "camera.fov": 30})"), "camera.fov",
                     "unknown field");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a.gltf", "camera": 3})"), "camera", "expected an object");
}

TEST(IoSceneFile, WrongTypesNamed) {
  EXPECT_INPUT_ERROR(parse(R"({"gltf": 5})"), "gltf", "expected a string, got 5");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "image": {"width": "wide"}})"), "image.width",
                     "expected an integer, got \"wide\"");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "image": {"width": 10.5}})"), "image.width",
                     "expected an integer");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "light": {"enabled": 1}})"), "light.enabled",
                     "expected true or false");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "camera": {"position": [1, 2]}})"), "camera.position",
                     "expected an array of 3 numbers, got [1, 2]");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "background": [1, 1, "x", 1]})"), "background",
                     "array of 4 numbers");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "camera": {"fov": null}})"), "camera.fov",
                     "expected a finite number");
}

TEST(IoSceneFile, OutOfRangeNamedWithValueAndRange) {
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "image": {"width": 0}})"), "image.width",
                     "value 0 is out of range; allowed: [1, 16384]");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "image": {"height": 16385}})"), "image.height",
                     "value 16385 is out of range; allowed: [1, 16384]");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "camera": {"fov": 180}})"), "camera.fov",
                     "allowed: (0, 180)");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "camera": {"fov": 0}})"), "camera.fov",
                     "allowed: (0, 180)");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "camera": {"index": -1}})"), "camera.index",
                     "allowed: >= 0");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "camera": {"near": 0}})"), "camera.near",
                     "allowed: > 0");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "camera": {"near": 2, "far": 1}})"), "camera.far",
                     "must be greater than camera.near");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "camera": {"up": [0, 0, 0]}})"), "camera.up",
                     "must be non-zero");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "light": {"direction": [0, 0, 0]}})"),
                     "light.direction", "non-zero");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "light": {"ambient": 1.5}})"), "light.ambient",
                     "value 1.5 is out of range; allowed: [0, 1]");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "light": {"color": [1, -1, 1]}})"), "light.color",
                     "each >= 0");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "background": [0, 0, 0, -0.5]})"), "background",
                     "out of range");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "render": {"aa": {"samples": 3}}})"),
                     "render.aa.samples", "value 3 is not allowed; allowed: one of 1, 2, 4, 8");
}

TEST(IoSceneFile, RequiredAndSyntax) {
  EXPECT_INPUT_ERROR(parse(R"({})"), "gltf", "required field is missing");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": ""})"), "gltf", "must not be empty");
  EXPECT_INPUT_ERROR(parse("[1, 2]"), "", "JSON object");
  // Line 3, column 3 is where the parser meets the stray '}' after the trailing comma.
  EXPECT_INPUT_ERROR(parse("{\n  \"gltf\": \"a\",\n  }\n"), "", "line 3, column 3");
}

TEST(IoSceneFile, FilesOnDisk) {
  TempDir dir;
  EXPECT_INPUT_ERROR(loadSceneFile(dir.file("nope.json")), "", "file not found");
  test::writeText(dir.file("s.json"), R"({"gltf": "models/m.gltf", "image": {"width": 64}})");
  const SceneFile f = loadSceneFile(dir.file("s.json"));
  EXPECT_EQ(f.gltfPath, (dir.path() / "models/m.gltf").string());
  EXPECT_EQ(f.settings.width, 64);
  try {
    test::writeText(dir.file("bad.json"), "{\"gltf\": 1}");
    loadSceneFile(dir.file("bad.json"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("bad.json"));
  }
}

TEST(IoSceneFile, SceneOrGltfByExtension) {
  TempDir dir;
  test::writeText(dir.file("s.JSON"), R"({"gltf": "m.glb"})");
  EXPECT_EQ(loadSceneOrGltf(dir.file("s.JSON")).gltfPath, dir.file("m.glb"));
  const SceneFile g = loadSceneOrGltf("some/where/model.gltf", {"image.width=10"});
  EXPECT_EQ(g.path, "");
  EXPECT_EQ(g.gltfPath, "some/where/model.gltf");
  EXPECT_EQ(g.settings.width, 10);
  EXPECT_EQ(loadSceneOrGltf("m.glb").gltfPath, "m.glb");
  EXPECT_INPUT_ERROR(loadSceneOrGltf("model.obj"), "", "unsupported input");
}

TEST(IoSceneFile, OverridesApplyBeforeValidation) {
  const SceneFile f = parse(
      R"({"gltf": "a.gltf", "camera": {"fov": 30}})",
      {"camera.fov=90", "camera.position=1,2,3", "light.enabled=false", "background=[0,0,0,0]",
       "render.aa.samples=4", "camera.target=[4, 5, 6]", "camera.up= 0 , 0 , 1 "});
  EXPECT_EQ(f.settings.camera.fovDegrees, 90.0f);
  EXPECT_EQ(f.settings.camera.position, glm::vec3(1, 2, 3));
  EXPECT_EQ(f.settings.camera.target, glm::vec3(4, 5, 6));
  EXPECT_EQ(f.settings.camera.up, glm::vec3(0, 0, 1));
  EXPECT_FALSE(f.settings.light.enabled);
  EXPECT_EQ(f.settings.background, glm::vec4(0.0f));
  EXPECT_EQ(f.settings.aa.samples, 4);
  // Override-given paths are command-line paths: not relative to the scene file's folder.
  EXPECT_EQ(parse(R"({"gltf": "a.gltf"})", {"gltf=b.gltf"}).gltfPath, "b.gltf");
  EXPECT_EQ(parse(R"({"gltf": "a.gltf"})", {"gltf=\"c.gltf\""}).gltfPath, "c.gltf");
  EXPECT_EQ(parse(R"({"gltf": "a.gltf"})", {"gltf=42"}).gltfPath, "42");
  // The CLI's --size WxH becomes these two.
  const SceneFile s = sceneFileForGltf("m.gltf", {"image.width=1024", "image.height=768"});
  EXPECT_EQ(s.settings.width, 1024);
  EXPECT_EQ(s.settings.height, 768);
}

TEST(IoSceneFile, BadOverridesNamed) {
  EXPECT_INPUT_ERROR(sceneFileForGltf("m.gltf", {"camera.fovy=3"}), "camera.fovy",
                     "unknown field (from --set camera.fovy=3)");
  EXPECT_INPUT_ERROR(sceneFileForGltf("m.gltf", {"camera=3"}), "camera", "unknown field");
  EXPECT_INPUT_ERROR(sceneFileForGltf("m.gltf", {"camera.fov"}), "camera.fov",
                     "expected key=value");
  EXPECT_INPUT_ERROR(sceneFileForGltf("m.gltf", {"camera.fov=wide"}), "camera.fov",
                     "expected a finite number, got \"wide\" (from --set camera.fov=wide)");
  EXPECT_INPUT_ERROR(sceneFileForGltf("m.gltf", {"image.width=0"}), "image.width",
                     "value 0 is out of range; allowed: [1, 16384] (from --set image.width=0)");
  EXPECT_INPUT_ERROR(sceneFileForGltf("m.gltf", {"camera.position=1,x,3"}), "camera.position",
                     "expected an array of 3 numbers");
  EXPECT_INPUT_ERROR(sceneFileForGltf("m.gltf", {"render.aa.samples=5"}), "render.aa.samples",
                     "from --set render.aa.samples=5");
  // The file's own error is reported even when an override touches the same group.
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "camera": 1})", {"camera.fov=10"}), "camera",
                     "expected an object");
}

TEST(IoSceneFile, FieldPathsListSchema) {
  const std::vector<std::string> paths = sceneFieldPaths();
  ASSERT_GE(paths.size(), 17u);
  EXPECT_EQ(paths.front(), "gltf");
  EXPECT_NE(std::find(paths.begin(), paths.end(), "render.aa.samples"), paths.end());
}

// docs/SCENE_FORMAT.md holds the generated table verbatim, so the docs cannot drift from the
// parser.
TEST(IoSceneFile, DocsContainGeneratedTable) {
  std::ifstream in(test::sourceDir() + "/docs/SCENE_FORMAT.md");
  ASSERT_TRUE(in) << "docs/SCENE_FORMAT.md missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::string table = sceneFormatMarkdownTable();
  // MOIRE_UPDATE_DOCS=1 (tools/update_scene_format.sh) rewrites the table in place instead: the
  // lines from the table's header to the first blank line after it.
  if (std::getenv("MOIRE_UPDATE_DOCS") && text.str().find(table) == std::string::npos) {
    std::string doc = text.str();
    const size_t b = doc.find("| Field | Type |");
    ASSERT_NE(b, std::string::npos);
    const size_t e = doc.find("\n\n", b);
    doc.replace(b, e == std::string::npos ? std::string::npos : e + 1 - b, table);
    std::ofstream(test::sourceDir() + "/docs/SCENE_FORMAT.md") << doc;
    GTEST_SKIP() << "docs/SCENE_FORMAT.md rewritten (MOIRE_UPDATE_DOCS)";
  }
  EXPECT_NE(text.str().find(table), std::string::npos)
      << "docs/SCENE_FORMAT.md is out of date; replace its field table with:\n"
      << table;
  for (const std::string& p : sceneFieldPaths())
    EXPECT_NE(table.find("| `" + p + "` |"), std::string::npos) << p;
}

// The example scene in the docs parses.
TEST(IoSceneFile, DocsExampleParses) {
  std::ifstream in(test::sourceDir() + "/docs/SCENE_FORMAT.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const size_t b = s.find("```json\n");
  ASSERT_NE(b, std::string::npos);
  const size_t e = s.find("```", b + 8);
  ASSERT_NE(e, std::string::npos);
  const SceneFile f = parse(s.substr(b + 8, e - b - 8));
  EXPECT_EQ(f.settings.aa.samples, 4);
}

}  // namespace
}  // namespace moire

namespace moire {
namespace {
// Found by the scene-file fuzzer (tests/fuzz): an override whose value is not valid UTF-8 made
// the error message itself throw json::type_error (terminate). It is one InputError naming the
// field.
TEST(IoSceneFile, InvalidUtf8InAnOverrideIsAnInputError) {
  try {
    parseSceneFile(R"({"gltf": "a.gltf"})", "s.json", {"camera.far=\xff\xff\xff|"});
    ADD_FAILURE() << "parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "camera.far") << e.what();
  }
}
// Also the scene-file fuzzer: a number beyond double's range is nlohmann's out_of_range.406,
// not a parse_error; it is the same kind of InputError.
TEST(IoSceneFile, NumberOutOfRangeIsAnInputError) {
  try {
    parseSceneFile(R"({"gltf": "a.gltf", "image": {"width": 1E400}})", "s.json", {});
    ADD_FAILURE() << "parsed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos) << e.what();
  }
}
}  // namespace
}  // namespace moire

namespace moire {
namespace {

// render.post.method = taa and render.camera_path (docs/techniques/taa.md): the fields reach the
// settings; bad values name the file and the field.
TEST(IoSceneFile, TaaAndCameraPath) {
  const SceneFile f = parse(R"({"gltf": "a.gltf", "render": {"post": {"method": "taa",
      "taa": {"alpha": 0.2, "clip": "clamp", "color_space": "rgb", "sequence": "pattern",
              "pattern": "rgss", "length": 4, "debug": "motion"}},
      "camera_path": {"type": "orbit", "radius": 2.5, "degrees_per_frame": 3}}})");
  const TaaSettings& t = f.settings.post.taa;
  EXPECT_EQ(f.settings.post.method, PostMethod::Taa);
  EXPECT_FLOAT_EQ(t.alpha, 0.2f);
  EXPECT_EQ(t.clip, TaaClip::Clamp);
  EXPECT_EQ(t.space, TaaSpace::Rgb);
  EXPECT_EQ(t.sequence, TaaSequence::Pattern);
  EXPECT_EQ(t.length, 4);
  EXPECT_EQ(t.debug, TaaDebug::Motion);
  EXPECT_EQ(f.settings.cameraPath.type, CameraPathType::Orbit);
  EXPECT_FLOAT_EQ(f.settings.cameraPath.radius, 2.5f);
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "render": {"post": {"taa": {"alpha": 0}}}})"),
                     "render.post.taa.alpha", "");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "render": {"post": {"taa": {"clip": "box"}}}})"),
                     "render.post.taa.clip", "");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "render": {"post": {"taa": {"sequence": "pattern",
                         "pattern": "queens8", "length": 4}}}})"),
                     "render.post.taa.pattern", "length = 4");
  EXPECT_INPUT_ERROR(parse(R"({"gltf": "a", "render": {"camera_path": {"type": "spiral"}}})"),
                     "render.camera_path.type", "");
}

}  // namespace
}  // namespace moire

// Tangent frames (core/tangents.hpp, docs/techniques/relief-mapping.md "Tangent frames"): glTF
// TANGENT read as given, generated where a relief material needs one and the asset has none,
// finite on degenerate UVs, and a bad TANGENT accessor refused naming the field. The relief
// block's own errors (bad scale, unknown method, missing or absent height texture) name the
// file and field. Expected values are written out from the geometry, never from the loader.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/tangents.hpp"
#include "expect_input_error.hpp"
#include "gltf_test_util.hpp"
#include "io/gltf_loader.hpp"
#include "io/relief_block.hpp"
#include "io_test_util.hpp"
#include "support/test_env.hpp"
#include "tiny_png.hpp"

namespace moire {
namespace {

using test::json;
using test::TempDir;

// A unit quad in z = 0, normal +z, two triangles; uv = (x, y) unless `mirrorU` (uv = (1 - x, y)).
// Byte layout: positions 0 (48), normals 48 (48), uvs 96 (32), tangents 128 (64), indices 192.
std::vector<uint8_t> quadBin(bool mirrorU) {
  test::Bin b;
  b.add<float>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  b.add<float>({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
  if (mirrorU)
    b.add<float>({1, 0, 0, 0, 0, 1, 1, 1});
  else
    b.add<float>({0, 0, 1, 0, 1, 1, 0, 1});
  b.add<float>({0, 1, 0, -1, 0, 1, 0, -1, 0, 1, 0, -1, 0, 1, 0, -1});  // a TANGENT to read back
  b.add<uint16_t>({0, 1, 2, 0, 2, 3});
  return b.bytes;
}

json quadDoc(bool withTangent, const std::string& tangentType = "VEC4") {
  json attrs = {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}};
  if (withTangent) attrs["TANGENT"] = 3;
  return json{
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", attrs}, {"indices", 4}, {"material", 0}}}}}}},
      {"materials", {{{"extras", {{"moire", {{"relief", {{"height_texture", 0}}}}}}}}}},
      {"images", {{{"uri", "h.png"}}}},
      {"textures", {{{"source", 0}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
        {{"bufferView", 3}, {"componentType", 5126}, {"count", 4}, {"type", tangentType}},
        {{"bufferView", 4}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 32}},
        {{"buffer", 0}, {"byteOffset", 128}, {"byteLength", 64}},
        {{"buffer", 0}, {"byteOffset", 192}, {"byteLength", 12}}}},
      {"buffers", {{{"uri", "q.bin"}, {"byteLength", 204}}}},
  };
}

std::string write(const TempDir& dir, const json& doc, bool mirrorU = false) {
  test::writeBytes(dir.file("q.bin"), quadBin(mirrorU));
  test::writeBytes(dir.file("h.png"), test::encodePng(1, 1, 0, 8, {128}));
  const std::string path = dir.file("q.gltf");
  test::writeText(path, doc.dump(1));
  return path;
}

const Primitive& prim(const Scene& s) {
  return s.meshes.at(0).primitives.at(0);
}

TEST(IoGltfTangent, TangentAttributeIsReadAsGiven) {
  TempDir dir;
  const Scene s = loadGltf(write(dir, quadDoc(true)));
  ASSERT_TRUE(prim(s).hasTangents);
  ASSERT_EQ(prim(s).vertices.size(), 4u);  // given tangents: no generation, no split
  for (const Vertex& v : prim(s).vertices) EXPECT_EQ(v.tangent, glm::vec4(0, 1, 0, -1));
}

TEST(IoGltfTangent, GeneratedOnAQuad) {
  TempDir dir;
  // uv = (x, y): dP/du = +x, dP/dv = +y, and cross(N, T) = cross(+z, +x) = +y. glTF's
  // bitangent w cross(N, T) points toward -v (MikkTSpace's, as the shipped assets hold): w = -1.
  Scene s = loadGltf(write(dir, quadDoc(false)));
  ASSERT_TRUE(prim(s).hasTangents);
  ASSERT_EQ(prim(s).vertices.size(), 4u);
  for (const Vertex& v : prim(s).vertices) {
    EXPECT_NEAR(v.tangent.x, 1.0f, 1e-6f);
    EXPECT_NEAR(v.tangent.y, 0.0f, 1e-6f);
    EXPECT_NEAR(v.tangent.z, 0.0f, 1e-6f);
    EXPECT_EQ(v.tangent.w, -1.0f);
  }
  // u mirrored (uv = (1 - x, y)): T = dP/du = -x, cross(N, T) = -y = -dP/dv: w = +1.
  s = loadGltf(write(dir, quadDoc(false), true));
  for (const Vertex& v : prim(s).vertices) {
    EXPECT_NEAR(v.tangent.x, -1.0f, 1e-6f);
    EXPECT_EQ(v.tangent.w, 1.0f);
  }
}

// A vertex whose triangles disagree on handedness (a UV mirror seam) is split, one copy per sign.
TEST(IoGltfTangent, MirrorSeamSplitsTheVertex) {
  Primitive p;
  // Two triangles sharing edge 0-2 (x = 0); the right one maps u = x, the left one u = -x.
  auto vert = [](float x, float y, float u) {
    Vertex v;
    v.position = {x, y, 0};
    v.normal = {0, 0, 1};
    v.uv0 = {u, y};
    return v;
  };
  p.vertices = {vert(0, 0, 0), vert(1, 0, 1), vert(0, 1, 0), vert(-1, 0, 1)};
  p.indices = {0, 1, 2, 0, 2, 3};
  generateTangents(p);
  ASSERT_EQ(p.vertices.size(), 6u) << "vertices 0 and 2 are shared by both handednesses";
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(p.vertices[p.indices[i]].tangent.w, -1.0f);
  for (size_t i = 3; i < 6; ++i) EXPECT_EQ(p.vertices[p.indices[i]].tangent.w, 1.0f);
  EXPECT_NEAR(p.vertices[p.indices[0]].tangent.x, 1.0f, 1e-6f);
  EXPECT_NEAR(p.vertices[p.indices[3]].tangent.x, -1.0f, 1e-6f);
}

TEST(IoGltfTangent, DegenerateUvsGiveFiniteUnitTangents) {
  Primitive p;
  Vertex a, b, c;
  a.position = {0, 0, 0};
  b.position = {1, 0, 0};
  c.position = {0, 1, 0};
  a.normal = b.normal = c.normal = {0, 0, 1};
  a.uv0 = b.uv0 = c.uv0 = {0.5f, 0.5f};  // every corner at one texel: no UV derivative
  p.vertices = {a, b, c};
  p.indices = {0, 1, 2};
  generateTangents(p);
  for (const Vertex& v : p.vertices) {
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(std::isfinite(v.tangent[i]));
    EXPECT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(glm::vec3(v.tangent), v.normal), 0.0f, 1e-6f);
  }
}

TEST(IoGltfTangent, BadTangentAccessorNamesTheField) {
  TempDir dir;
  EXPECT_INPUT_ERROR(loadGltf(write(dir, quadDoc(true, "VEC3"))),
                     "meshes[0].primitives[0].attributes.TANGENT", "unsupported type");
}

TEST(IoGltfTangent, ReliefBlockErrorsNameFileAndField) {
  const std::string f = "materials[0].extras.moire.relief";
  auto parse = [&](const char* text) { return parseReliefBlock(json::parse(text), "m.gltf", f); };
  EXPECT_INPUT_ERROR(parse(R"({"height_texture": 0, "scale": 0})"), f + ".scale", "out of range");
  EXPECT_INPUT_ERROR(parse(R"({"height_texture": 0, "scale": -1})"), f + ".scale", "out of range");
  EXPECT_INPUT_ERROR(parse(R"({"height_texture": 0, "method": "steep"})"), f + ".method",
                     "not allowed");
  EXPECT_INPUT_ERROR(parse(R"({})"), f + ".height_texture", "required");
  EXPECT_INPUT_ERROR(parse(R"({"height_texture": 0, "method": "pom", "binary_steps": 4})"),
                     f + ".binary_steps", "not used by method pom");
  const ReliefMapping r = parse(R"({"height_texture": 2, "method": "pom", "shadow": true})");
  EXPECT_EQ(r.method, ReliefMethod::Pom);
  EXPECT_EQ(r.heightTexture, 2);
  EXPECT_TRUE(r.shadow);
  EXPECT_EQ(r.linearSteps, 32);
  // Through the loader: a height texture the glTF does not have, in the file that names it.
  TempDir dir;
  json doc = quadDoc(false);
  doc["materials"][0]["extras"]["moire"]["relief"]["height_texture"] = 3;
  const std::string path = write(dir, doc);
  EXPECT_INPUT_ERROR(loadGltf(path), f + ".height_texture", "texture 3 does not exist");
  try {
    loadGltf(path);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("q.gltf"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace moire

namespace moire {
namespace {

// docs/SCENE_FORMAT.md holds the generated table (MOIRE_UPDATE_DOCS=1 rewrites it), the one
// after the heading "Material block `relief`".
TEST(IoReliefBlock, DocsContainGeneratedTable) {
  const std::string path = test::sourceDir() + "/docs/SCENE_FORMAT.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "docs/SCENE_FORMAT.md missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::string table = reliefBlockMarkdownTable();
  if (std::getenv("MOIRE_UPDATE_DOCS") && text.str().find(table) == std::string::npos) {
    std::string doc = text.str();
    const size_t h = doc.find("## Material block `relief`");
    ASSERT_NE(h, std::string::npos) << "docs/SCENE_FORMAT.md lacks the relief block";
    const size_t b = doc.find("| Field | Type | Default | Allowed | Used by |", h);
    ASSERT_NE(b, std::string::npos) << "docs/SCENE_FORMAT.md lacks the relief block's table";
    const size_t e = doc.find("\n\n", b);
    doc.replace(b, e == std::string::npos ? std::string::npos : e + 1 - b, table);
    std::ofstream(path) << doc;
    GTEST_SKIP() << "docs/SCENE_FORMAT.md rewritten (MOIRE_UPDATE_DOCS)";
  }
  EXPECT_NE(text.str().find(table), std::string::npos)
      << "docs/SCENE_FORMAT.md is out of date; replace the relief block's table with:\n"
      << table;
}

}  // namespace
}  // namespace moire

namespace moire {
namespace {

// How close generateTangents comes to the tangents two Khronos sample models ship (both
// exported with MikkTSpace-generated TANGENT, the glTF 2.0 3.7.2.1 recommendation): the angle
// between the shipped and the generated tangent per vertex, and the handedness agreement. A
// measurement (docs/techniques/relief-mapping.md "Tangent frames"), with a loose bound that a
// wrong frame (swapped axes, a wrong sign convention) would fail by far.
TEST(IoGltfTangent, CloseToTheShippedMikkTSpaceTangents) {
  for (const char* rel :
       {"models/Avocado/glTF/Avocado.gltf", "models/WaterBottle/glTF/WaterBottle.gltf"}) {
    MOIRE_REQUIRE_ASSET(path, rel);
    const Scene s = loadGltf(path);
    std::vector<float> angles;
    size_t signs = 0, n = 0;
    for (const Mesh& m : s.meshes)
      for (const Primitive& given : m.primitives) {
        ASSERT_TRUE(given.hasTangents) << rel;
        Primitive gen = given;
        generateTangents(gen);
        // Generation may split vertices; compare each corner's vertex.
        for (size_t i = 0; i < given.indices.size(); ++i) {
          const glm::vec4 a = given.vertices[given.indices[i]].tangent;
          const glm::vec4 b = gen.vertices[gen.indices[i]].tangent;
          const glm::vec3 nrm = glm::normalize(given.vertices[given.indices[i]].normal);
          // The shipped tangent projected into the tangent plane as the shader does.
          const glm::vec3 ta = glm::normalize(glm::vec3(a) - nrm * glm::dot(nrm, glm::vec3(a)));
          const float c = std::clamp(glm::dot(ta, glm::vec3(b)), -1.0f, 1.0f);
          angles.push_back(std::acos(c) * 57.29578f);
          signs += (a.w < 0.0f) == (b.w < 0.0f);
          ++n;
        }
      }
    ASSERT_GT(n, 0u);
    std::sort(angles.begin(), angles.end());
    const float median = angles[angles.size() / 2], p95 = angles[angles.size() * 95 / 100];
    std::printf(
        "[tangents] %s: %zu corners, median %.3f deg, 95th %.3f deg, max %.2f deg, "
        "handedness agrees %.2f %%\n",
        rel, n, median, p95, angles.back(), 100.0 * static_cast<double>(signs) / n);
    EXPECT_LT(median, 2.0f) << rel;
    EXPECT_GT(static_cast<double>(signs) / n, 0.95) << rel;
  }
}

}  // namespace
}  // namespace moire

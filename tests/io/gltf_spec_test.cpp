// What glTF 2.0 allows and the loader once refused (found by the Khronos glTF-Validator's own
// test assets, tests/reliability/run_gltf_validator.py): accessors without a buffer view,
// textures without a source, buffers without a uri, integers written as 1.0, KHR_mesh_quantization,
// GLB chunks of unknown types, optional and required extensions, unused cameras. Expected values
// are the spec's, written out by hand.
#include <algorithm>

#include <gtest/gtest.h>

#include "expect_input_error.hpp"
#include "gltf_test_util.hpp"
#include "io/gltf_loader.hpp"
#include "io_test_util.hpp"

namespace moire {
namespace {

using test::json;
using test::TempDir;

std::string writeDoc(const TempDir& dir, const json& doc) {
  const std::string path = dir.file("m.gltf");
  test::writeText(path, doc.dump(1));
  return path;
}

// Loads `doc` and returns what the loader printed on stderr.
std::string loadQuietly(const TempDir& dir, const json& doc, Scene* out = nullptr) {
  const std::string path = writeDoc(dir, doc);
  testing::internal::CaptureStderr();
  try {
    Scene s = loadGltf(path);
    if (out) *out = std::move(s);
  } catch (...) {
    testing::internal::GetCapturedStderr();
    throw;
  }
  return testing::internal::GetCapturedStderr();
}

// The triangle with one more accessor as TEXCOORD_0.
json withTexcoord(json doc, const json& accessor) {
  doc["accessors"].push_back(accessor);
  doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2;
  return doc;
}

// glTF 2.0 §5.1 accessor.bufferView: "When undefined, the accessor MUST be initialized with zeros".
TEST(IoGltfSpec, AccessorWithoutBufferViewIsZeros) {
  TempDir dir;
  const json doc = withTexcoord(test::triangleDoc(test::dataUri(test::triangleBin())),
                                {{"componentType", 5126}, {"count", 3}, {"type", "VEC2"}});
  Scene s;
  EXPECT_EQ(loadQuietly(dir, doc, &s), "");
  const Primitive& p = s.meshes.at(0).primitives.at(0);
  ASSERT_EQ(p.vertices.size(), 3u);
  for (const Vertex& v : p.vertices) EXPECT_EQ(v.uv0, glm::vec2(0.0f, 0.0f));
}

// §3.6.2.3 Sparse Accessors: zeros, then the listed elements replaced.
TEST(IoGltfSpec, SparseAccessorWithoutBufferViewReplacesZeros) {
  TempDir dir;
  test::Bin b;
  b.bytes = test::triangleBin();                     // 42 bytes
  const size_t idxAt = b.add<uint8_t>({2});          // 44
  const size_t valAt = b.add<float>({0.5f, 0.25f});  // 48
  json doc = test::triangleDoc(test::dataUri(b.bytes));
  doc["buffers"][0]["byteLength"] = b.bytes.size();
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", idxAt}, {"byteLength", 1}});
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", valAt}, {"byteLength", 8}});
  doc = withTexcoord(doc, {{"componentType", 5126},
                           {"count", 3},
                           {"type", "VEC2"},
                           {"sparse",
                            {{"count", 1},
                             {"indices", {{"bufferView", 2}, {"componentType", 5121}}},
                             {"values", {{"bufferView", 3}}}}}});
  Scene s;
  loadQuietly(dir, doc, &s);
  const Primitive& p = s.meshes.at(0).primitives.at(0);
  ASSERT_EQ(p.vertices.size(), 3u);
  EXPECT_EQ(p.vertices[0].uv0, glm::vec2(0.0f, 0.0f));
  EXPECT_EQ(p.vertices[1].uv0, glm::vec2(0.0f, 0.0f));
  EXPECT_EQ(p.vertices[2].uv0, glm::vec2(0.5f, 0.25f));
}

// §5.29 texture.source is optional: the material renders without the texture.
TEST(IoGltfSpec, TextureWithoutSourceIsLeftOut) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["textures"] = {json::object()};
  doc["materials"] = {
      {{"pbrMetallicRoughness",
        {{"baseColorFactor", {1.0, 0.5, 0.25, 1.0}}, {"baseColorTexture", {{"index", 0}}}}}}};
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  Scene s;
  EXPECT_EQ(loadQuietly(dir, doc, &s), "");
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].image, -1);
  EXPECT_FALSE(s.materials.at(0).baseColorTexture.valid());
  EXPECT_EQ(s.materials[0].baseColorFactor, glm::vec4(1.0f, 0.5f, 0.25f, 1.0f));
}

// §5.10 buffer.uri: only a GLB's first buffer may omit it. Another one without a uri holds no
// data of its own: fine while nothing reads it; the validator accepts accessors that read one
// (the application may supply it), so a read gets zeros and one warning naming the buffer.
TEST(IoGltfSpec, BufferWithoutUriIsZerosWhenRead) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["buffers"].push_back({{"byteLength", 24}});
  EXPECT_EQ(loadQuietly(dir, doc), "");
  doc["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 24}});
  doc = withTexcoord(doc,
                     {{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}});
  Scene s;
  EXPECT_EQ(loadQuietly(dir, doc, &s),
            "moire: warning: " + dir.file("m.gltf") +
                ": buffers[1]: no uri and no GLB BIN chunk (glTF 2.0 §5.10 buffer.uri): its 24 "
                "bytes are read as zeros\n");
  for (const Vertex& v : s.meshes.at(0).primitives.at(0).vertices)
    EXPECT_EQ(v.uv0, glm::vec2(0.0f, 0.0f));
}

// A URI with a scheme is never fetched: an error when the data is read, a warning when not.
TEST(IoGltfSpec, SchemeUriRefusedOnlyWhenRead) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["buffers"].push_back({{"byteLength", 24}, {"uri", "http://example.com/b.bin"}});
  EXPECT_EQ(loadQuietly(dir, doc), "");
  doc["buffers"][0]["uri"] = "http://example.com/a.bin";
  EXPECT_INPUT_ERROR(loadGltf(writeDoc(dir, doc)), "buffers[0].uri", "has a scheme");
}

// RFC 2397 data URIs without ";base64", and media types tinygltf does not know.
TEST(IoGltfSpec, DataUrisOfEveryForm) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["buffers"].push_back({{"byteLength", 3}, {"uri", "data:application/gltf-buffer,a%20b"}});
  doc["buffers"].push_back({{"byteLength", 3}, {"uri", "data:text/x-made-up;base64,AAAA"}});
  EXPECT_EQ(loadQuietly(dir, doc), "");
}

// JSON Schema's "integer" (glTF 2.0 §5) counts 1.0 as an integer.
TEST(IoGltfSpec, IntegersWrittenAsFloats) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["scene"] = 0.0;
  doc["accessors"][0]["count"] = 3.0;
  doc["accessors"][1]["componentType"] = 5123.0;
  doc["meshes"][0]["primitives"][0]["indices"] = 1.0;
  doc["buffers"][0]["byteLength"] = 42.0;
  ASSERT_NE(doc.dump().find("\"count\":3.0"), std::string::npos);  // really written as 3.0
  Scene s;
  loadQuietly(dir, doc, &s);
  EXPECT_EQ(s.meshes.at(0).primitives.at(0).indices, (std::vector<uint32_t>{0, 1, 2}));
}

// KHR_mesh_quantization: POSITION as (unnormalized) short, NORMAL as normalized byte, TEXCOORD as
// unsigned byte, read as they are (the node transform dequantizes).
json quantizedDoc() {
  test::Bin b;
  const size_t pos = b.add<int16_t>({0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0});  // stride 8
  const size_t nrm = b.add<int8_t>({0, 0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0});
  const size_t uv = b.add<uint8_t>({2, 3, 0, 0, 4, 5, 0, 0, 6, 7, 0, 0});
  json doc = test::triangleDoc(test::dataUri(b.bytes));
  doc["buffers"][0]["byteLength"] = b.bytes.size();
  doc["bufferViews"] = {{{"buffer", 0}, {"byteOffset", pos}, {"byteLength", 24}, {"byteStride", 8}},
                        {{"buffer", 0}, {"byteOffset", nrm}, {"byteLength", 12}, {"byteStride", 4}},
                        {{"buffer", 0}, {"byteOffset", uv}, {"byteLength", 12}, {"byteStride", 4}}};
  doc["accessors"] = {{{"bufferView", 0}, {"componentType", 5122}, {"count", 3}, {"type", "VEC3"}},
                      {{"bufferView", 1},
                       {"componentType", 5120},
                       {"normalized", true},
                       {"count", 3},
                       {"type", "VEC3"}},
                      {{"bufferView", 2}, {"componentType", 5121}, {"count", 3}, {"type", "VEC2"}}};
  doc["meshes"][0]["primitives"][0] = {
      {"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}}};
  doc["nodes"][0]["scale"] = {0.5, 0.5, 0.5};
  doc["extensionsUsed"] = {"KHR_mesh_quantization"};
  doc["extensionsRequired"] = {"KHR_mesh_quantization"};
  return doc;
}

TEST(IoGltfSpec, MeshQuantization) {
  TempDir dir;
  Scene s;
  EXPECT_EQ(loadQuietly(dir, quantizedDoc(), &s), "");
  const Primitive& p = s.meshes.at(0).primitives.at(0);
  ASSERT_EQ(p.vertices.size(), 3u);
  EXPECT_EQ(p.vertices[1].position, glm::vec3(2, 0, 0));
  EXPECT_EQ(p.vertices[2].position, glm::vec3(0, 2, 0));
  EXPECT_EQ(p.vertices[0].normal, glm::vec3(0, 0, 1));  // 127 / 127 (§3.11)
  EXPECT_EQ(p.vertices[2].uv0, glm::vec2(6, 7));
}

TEST(IoGltfSpec, QuantizedTypesNeedTheExtension) {
  TempDir dir;
  json doc = quantizedDoc();
  doc.erase("extensionsUsed");
  doc.erase("extensionsRequired");
  EXPECT_INPUT_ERROR(loadGltf(writeDoc(dir, doc)), "meshes[0].primitives[0].attributes.POSITION",
                     "KHR_mesh_quantization");
}

// §3.12: an optional extension moire lacks is ignored with one note; a required one refuses the
// asset with one error and nothing else.
TEST(IoGltfSpec, UnsupportedExtensions) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["extensionsUsed"] = {"KHR_lights_punctual", "EXT_made_up"};
  const std::string path = dir.file("m.gltf");
  EXPECT_EQ(loadQuietly(dir, doc), "moire: note: " + path +
                                       ": extensionsUsed: not implemented, ignored: "
                                       "KHR_lights_punctual, EXT_made_up\n");
  doc["extensionsRequired"] = {"EXT_made_up"};
  testing::internal::CaptureStderr();
  EXPECT_INPUT_ERROR(loadGltf(writeDoc(dir, doc)), "extensionsRequired[0]", "EXT_made_up");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

// §4.4.3.1: chunks of unknown types are ignored.
TEST(IoGltfSpec, GlbChunkOfUnknownTypeIsIgnored) {
  TempDir dir;
  std::vector<uint8_t> glb = test::makeGlb(test::triangleDoc(""), test::triangleBin());
  const std::vector<uint8_t> chunk = {4, 0, 0, 0, 'X', 'Y', 'Z', 'W', 1, 2, 3, 4};
  glb.insert(glb.end(), chunk.begin(), chunk.end());
  const uint32_t total = static_cast<uint32_t>(glb.size());
  for (int k = 0; k < 4; ++k)
    glb[8 + static_cast<size_t>(k)] = static_cast<uint8_t>(total >> (8 * k));
  const std::string path = dir.file("m.glb");
  test::writeBytes(path, glb);
  EXPECT_EQ(loadGltf(path).meshes.at(0).primitives.at(0).vertices.size(), 3u);
}

// 5.10 asks byteLength >= 1; a buffer of 0 is read as empty, with one warning, whatever the GLB's
// BIN chunk holds (a fuzz finding: tinygltf indexed the first byte of the empty buffer and threw
// std::out_of_range). A view into it then fails on its range.
TEST(IoGltfSpec, ZeroLengthGlbBufferIsReadAsEmpty) {
  TempDir dir;
  const json doc = {{"asset", {{"version", "2.0"}}}, {"buffers", {{{"byteLength", 0}}}}};
  const std::string path = dir.file("m.glb");
  test::writeBytes(path, test::makeGlb(doc, {0xff, 0xff, 0xff, 0xff}));
  testing::internal::CaptureStderr();
  const Scene s = loadGltf(path);
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "moire: warning: " + path +
                ": buffers[0].byteLength: 0 is below the minimum 1 (5.10); read as empty\n");
  EXPECT_TRUE(s.meshes.empty());
  json withView = test::triangleDoc("");
  withView["buffers"][0]["byteLength"] = 0;
  test::writeBytes(path, test::makeGlb(withView, test::triangleBin()));
  testing::internal::CaptureStderr();
  EXPECT_INPUT_ERROR(loadGltf(path), "bufferViews[0]", "exceeds buffers[0].byteLength 0");
  testing::internal::GetCapturedStderr();
}

// A camera no node uses cannot change the image: its error is a warning. One a node uses with
// yfov >= pi (a SHOULD of §5.13.1, so valid) is clamped to 170 degrees, with a warning.
TEST(IoGltfSpec, CameraErrorsAndEdges) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["cameras"] = {
      {{"type", "orthographic"},
       {"orthographic", {{"xmag", 0.0}, {"ymag", 1.0}, {"znear", 0.0}, {"zfar", 1.0}}}}};
  const std::string path = dir.file("m.gltf");
  EXPECT_EQ(loadQuietly(dir, doc), "moire: warning: " + path +
                                       ": cameras[0].orthographic: xmag and ymag must be finite "
                                       "and non-zero; no node uses this camera: ignored\n");
  doc["nodes"].push_back({{"camera", 0}});
  doc["scenes"][0]["nodes"].push_back(1);
  EXPECT_INPUT_ERROR(loadGltf(writeDoc(dir, doc)), "cameras[0].orthographic", "non-zero");
  doc["cameras"][0] = {{"type", "perspective"}, {"perspective", {{"yfov", 3.5}, {"znear", 0.1}}}};
  Scene s;
  EXPECT_NE(loadQuietly(dir, doc, &s).find("cameras[0].perspective.yfov"), std::string::npos);
  EXPECT_NEAR(s.cameras.at(0).yfov, 170.0 * 3.14159265358979 / 180.0, 1e-5);
}

// Warnings are one line each, at most 20, then one line counting the rest.
TEST(IoGltfSpec, ManyWarningsAreCounted) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  json prims = json::array();
  for (int i = 0; i < 30; ++i) prims.push_back({{"attributes", {{"POSITION", 0}}}, {"mode", 0}});
  doc["meshes"][0]["primitives"] = prims;
  const std::string err = loadQuietly(dir, doc);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 21);
  EXPECT_NE(err.find("meshes[0].primitives[19]: mode 0 (POINTS)"), std::string::npos);
  EXPECT_EQ(err.find("meshes[0].primitives[20]"), std::string::npos);
  EXPECT_NE(err.find(": 10 more warnings not shown\n"), std::string::npos);
}

}  // namespace
}  // namespace moire

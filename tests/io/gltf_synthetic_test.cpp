// The glTF loader on small hand-built inputs: GLB with an embedded image, data URIs, topology
// conversion, flat normals, normalized and sparse accessors, samplers, cameras and transforms.
#include <cmath>

#include <gtest/gtest.h>

#include "expect_input_error.hpp"
#include "gltf_test_util.hpp"
#include "io/gltf_loader.hpp"
#include "io_test_util.hpp"
#include "tiny_png.hpp"

namespace moire {
namespace {

using test::json;
using test::TempDir;

Scene loadDoc(const TempDir& dir, const json& doc, const std::string& name = "m.gltf") {
  const std::string path = dir.file(name);
  test::writeText(path, doc.dump(1));
  return loadGltf(path);
}

TEST(IoGltfSynthetic, GlbWithEmbeddedImage) {
  TempDir dir;
  test::Bin bin;
  bin.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});  // positions at 0
  bin.add<uint16_t>({0, 1, 2});                 // indices at 36
  const std::vector<uint8_t> png = test::encodePng(2, 1, 6, 8, {255, 0, 0, 255, 0, 0, 255, 128});
  const size_t pngAt = bin.addBytes(png);  // 44 (42 rounded up to 4)
  ASSERT_EQ(pngAt, 44u);
  json doc = test::triangleDoc("");
  doc["buffers"][0]["byteLength"] = bin.bytes.size();
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", pngAt}, {"byteLength", png.size()}});
  doc["images"] = {{{"bufferView", 2}, {"mimeType", "image/png"}, {"name", "embedded"}}};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"] = {
      {{"name", "M"},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", {0.5, 0.25, 1.0, 0.75}}, {"baseColorTexture", {{"index", 0}}}}}}};
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  const std::string path = dir.file("box.glb");
  test::writeBytes(path, test::makeGlb(doc, bin.bytes));
  const Scene s = loadGltf(path);
  ASSERT_EQ(s.meshes.size(), 1u);
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(p.vertices[1].position, glm::vec3(1, 0, 0));
  // No NORMAL: the flat normal of a counter-clockwise triangle in the xy plane is +z.
  for (const Vertex& v : p.vertices) EXPECT_EQ(v.normal, glm::vec3(0, 0, 1));
  EXPECT_EQ(p.bounds.min, glm::vec3(0, 0, 0));
  EXPECT_EQ(p.bounds.max, glm::vec3(1, 1, 0));
  ASSERT_EQ(s.images.size(), 1u);
  EXPECT_EQ(s.images[0].name, "embedded");
  EXPECT_EQ(s.images[0].width, 2);
  EXPECT_EQ(s.images[0].data, (std::vector<uint8_t>{255, 0, 0, 255, 0, 0, 255, 128}));
  EXPECT_EQ(s.materials[0].baseColorFactor, glm::vec4(0.5f, 0.25f, 1.0f, 0.75f));
  EXPECT_EQ(s.materials[0].baseColorTexture.texture, 0);
  EXPECT_EQ(s.roots, std::vector<int>{0});
}

TEST(IoGltfSynthetic, DataUriBufferAndImage) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["images"] = {
      {{"uri", "data:image/png;base64," + test::base64(test::encodePng(1, 1, 0, 8, {77}))}}};
  const Scene s = loadDoc(dir, doc);
  EXPECT_EQ(s.meshes[0].primitives[0].vertices.size(), 3u);
  EXPECT_EQ(s.images[0].data, (std::vector<uint8_t>{77, 77, 77, 255}));
  EXPECT_EQ(s.images[0].name, "images[0]");
}

TEST(IoGltfSynthetic, PercentEncodedUri) {
  TempDir dir;
  test::writeBytes(dir.file("my buf.bin"), test::triangleBin());
  EXPECT_EQ(loadDoc(dir, test::triangleDoc("my%20buf.bin")).meshes[0].primitives[0].vertices.size(),
            3u);
}

// Four vertices of the unit square: v0 (0,0), v1 (1,0), v2 (0,1), v3 (1,1).
json squareDoc(int mode, bool withNormals) {
  test::Bin b;
  b.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
  b.add<float>({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
  json doc = test::triangleDoc(test::dataUri(b.bytes));
  doc["buffers"][0]["byteLength"] = b.bytes.size();
  doc["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}}};
  doc["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
                      {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}}};
  json& prim = doc["meshes"][0]["primitives"][0];
  prim.erase("indices");
  prim["mode"] = mode;
  if (withNormals) prim["attributes"]["NORMAL"] = 1;
  return doc;
}

TEST(IoGltfSynthetic, TriangleStripNonIndexed) {
  TempDir dir;
  // glTF 2.0 3.7.2.1: strip triangle i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}: (0,1,2), (1,3,2).
  const Scene s = loadDoc(dir, squareDoc(5, true));
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.vertices.size(), 4u);
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
  // Without normals: de-indexed, the same corners in the same order, face normals +z.
  const Scene flat = loadDoc(dir, squareDoc(5, false));
  const Primitive& f = flat.meshes[0].primitives[0];
  ASSERT_EQ(f.vertices.size(), 6u);
  EXPECT_EQ(f.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(f.vertices[3].position, glm::vec3(1, 0, 0));
  EXPECT_EQ(f.vertices[4].position, glm::vec3(1, 1, 0));
  EXPECT_EQ(f.vertices[5].position, glm::vec3(0, 1, 0));
  for (const Vertex& v : f.vertices) {
    EXPECT_EQ(v.normal, glm::vec3(0, 0, 1));
    EXPECT_EQ(v.color, glm::vec4(1.0f));
  }
}

TEST(IoGltfSynthetic, TriangleFan) {
  TempDir dir;
  // Fan triangle i = {v_{i+1}, v_{i+2}, v_0}: (1,2,0), (2,3,0).
  const Scene s = loadDoc(dir, squareDoc(6, true));
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0}));
}

TEST(IoGltfSynthetic, LinesAreSkipped) {
  TempDir dir;
  const Scene s = loadDoc(dir, squareDoc(1, true));
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_TRUE(s.meshes[0].primitives.empty());
}

TEST(IoGltfSynthetic, NormalizedAttributesAndStride) {
  TempDir dir;
  test::Bin b;
  b.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});  // 0: positions
  // 36: COLOR_0 VEC3 ubyte normalized, stride 4: (255,51,0) (0,255,102) (0,0,0)
  b.add<uint8_t>({255, 51, 0, 9, 0, 255, 102, 9, 0, 0, 0, 9});
  // 48: TEXCOORD_0 VEC2 ushort normalized: (65535,0) (0,65535) (32768,0)
  b.add<uint16_t>({65535, 0, 0, 65535, 32768, 0});
  // 60: TEXCOORD_1 VEC2 ubyte normalized, stride 4: (255,0) (51,102) (0,255)
  b.add<uint8_t>({255, 0, 7, 7, 51, 102, 7, 7, 0, 255, 7, 7});
  // 72: COLOR_0 alternative, VEC4 ushort normalized, one per vertex
  json doc = test::triangleDoc(test::dataUri(b.bytes));
  doc["buffers"][0]["byteLength"] = b.bytes.size();
  doc["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                        {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 12}, {"byteStride", 4}},
                        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 12}},
                        {{"buffer", 0}, {"byteOffset", 60}, {"byteLength", 12}, {"byteStride", 4}}};
  doc["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
                      {{"bufferView", 1},
                       {"componentType", 5121},
                       {"normalized", true},
                       {"count", 3},
                       {"type", "VEC3"}},
                      {{"bufferView", 2},
                       {"componentType", 5123},
                       {"normalized", true},
                       {"count", 3},
                       {"type", "VEC2"}},
                      {{"bufferView", 3},
                       {"componentType", 5121},
                       {"normalized", true},
                       {"count", 3},
                       {"type", "VEC2"}}};
  json& prim = doc["meshes"][0]["primitives"][0];
  prim.erase("indices");
  prim["attributes"] = {
      {"POSITION", 0}, {"COLOR_0", 1}, {"TEXCOORD_0", 2}, {"TEXCOORD_1", 3}, {"NORMAL", 0}};
  const Scene s = loadDoc(dir, doc);
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.vertices.size(), 3u);
  EXPECT_EQ(p.vertices[0].color, glm::vec4(1.0f, 0.2f, 0.0f, 1.0f));
  EXPECT_EQ(p.vertices[1].color, glm::vec4(0.0f, 1.0f, 0.4f, 1.0f));
  EXPECT_EQ(p.vertices[0].uv0, glm::vec2(1.0f, 0.0f));
  EXPECT_EQ(p.vertices[1].uv0, glm::vec2(0.0f, 1.0f));
  EXPECT_FLOAT_EQ(p.vertices[2].uv0.x, 32768.0f / 65535.0f);
  EXPECT_EQ(p.vertices[0].uv1, glm::vec2(1.0f, 0.0f));
  EXPECT_EQ(p.vertices[1].uv1, glm::vec2(0.2f, 0.4f));
  EXPECT_EQ(p.vertices[2].uv1, glm::vec2(0.0f, 1.0f));
}

TEST(IoGltfSynthetic, SparseAccessor) {
  TempDir dir;
  test::Bin b;
  b.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});  // 0: base positions
  b.add<uint16_t>({0, 1, 2});                 // 36: indices
  b.add<uint8_t>({1});                        // 44: sparse index: vertex 1
  b.add<float>({5, 6, 7});                    // 48: sparse value
  json doc = test::triangleDoc(test::dataUri(b.bytes));
  doc["buffers"][0]["byteLength"] = b.bytes.size();
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 44}, {"byteLength", 1}});
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 12}});
  doc["accessors"][0]["sparse"] = {{"count", 1},
                                   {"indices", {{"bufferView", 2}, {"componentType", 5121}}},
                                   {"values", {{"bufferView", 3}}}};
  const Scene s = loadDoc(dir, doc);
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.vertices[0].position, glm::vec3(0, 0, 0));
  EXPECT_EQ(p.vertices[1].position, glm::vec3(5, 6, 7));
  EXPECT_EQ(p.vertices[2].position, glm::vec3(0, 1, 0));
  EXPECT_EQ(p.bounds.max, glm::vec3(5, 6, 7));
}

TEST(IoGltfSynthetic, SamplersTexCoordOverrideAndUnlit) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["images"] = {
      {{"uri", "data:image/png;base64," + test::base64(test::encodePng(1, 1, 0, 8, {1}))}}};
  doc["samplers"] = {{{"magFilter", 9728}, {"minFilter", 9728}, {"wrapS", 33648}},
                     {{"minFilter", 9984}},
                     {{"minFilter", 9985}, {"wrapT", 33071}},
                     {{"minFilter", 9986}},
                     json::object()};
  doc["textures"] = {{{"source", 0}, {"sampler", 0}},
                     {{"source", 0}, {"sampler", 1}},
                     {{"source", 0}, {"sampler", 2}},
                     {{"source", 0}, {"sampler", 3}},
                     {{"source", 0}, {"sampler", 4}}};
  doc["extensionsUsed"] = {"KHR_texture_transform", "KHR_materials_unlit"};
  doc["extensionsRequired"] = {"KHR_materials_unlit"};
  json transform = {
      {"offset", {0.25, 0.5}}, {"rotation", 0.125}, {"scale", {2, 3}}, {"texCoord", 1}};
  json texInfo = {
      {"index", 2}, {"texCoord", 0}, {"extensions", {{"KHR_texture_transform", transform}}}};
  json masked = {{"alphaMode", "MASK"},
                 {"alphaCutoff", 0.3},
                 {"doubleSided", true},
                 {"extensions", {{"KHR_materials_unlit", json::object()}}},
                 {"pbrMetallicRoughness", {{"baseColorTexture", texInfo}}}};
  doc["materials"] = json::array({masked, json::object()});
  const Scene s = loadDoc(dir, doc);
  auto sd = [&](size_t t) { return s.textures[t].sampler; };
  EXPECT_EQ(sd(0).magFilter, Filter::Nearest);
  EXPECT_EQ(sd(0).minFilter, Filter::Nearest);
  EXPECT_EQ(sd(0).mipmapMode, MipmapMode::Nearest);
  EXPECT_EQ(sd(0).maxLod, 0.25f);
  EXPECT_EQ(sd(0).addressModeU, AddressMode::MirroredRepeat);
  EXPECT_EQ(sd(0).addressModeV, AddressMode::Repeat);
  EXPECT_EQ(sd(1).magFilter, Filter::Linear);  // absent: LINEAR
  EXPECT_EQ(sd(1).minFilter, Filter::Nearest);
  EXPECT_EQ(sd(1).mipmapMode, MipmapMode::Nearest);
  EXPECT_EQ(sd(1).maxLod, kLodClampNone);
  EXPECT_EQ(sd(2).minFilter, Filter::Linear);
  EXPECT_EQ(sd(2).mipmapMode, MipmapMode::Nearest);
  EXPECT_EQ(sd(2).addressModeV, AddressMode::ClampToEdge);
  EXPECT_EQ(sd(3).minFilter, Filter::Nearest);
  EXPECT_EQ(sd(3).mipmapMode, MipmapMode::Linear);
  EXPECT_EQ(sd(4), SamplerDesc{});  // empty sampler: trilinear, repeat (= SamplerDesc defaults)
  const Material& m = s.materials[0];
  EXPECT_TRUE(m.unlit);
  EXPECT_TRUE(m.doubleSided);
  EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
  EXPECT_FLOAT_EQ(m.alphaCutoff, 0.3f);
  EXPECT_EQ(m.baseColorTexture.texture, 2);
  EXPECT_EQ(m.baseColorTexture.texCoord, 1);  // the extension's texCoord wins
  EXPECT_EQ(m.baseColorTexture.transform.offset, glm::vec2(0.25f, 0.5f));
  EXPECT_EQ(m.baseColorTexture.transform.rotation, 0.125f);
  EXPECT_EQ(m.baseColorTexture.transform.scale, glm::vec2(2.0f, 3.0f));
  // An empty material has glTF's defaults.
  const Material& d = s.materials[1];
  EXPECT_EQ(d.baseColorFactor, glm::vec4(1.0f));
  EXPECT_FALSE(d.baseColorTexture.valid());
  EXPECT_EQ(d.alphaMode, AlphaMode::Opaque);
  EXPECT_FLOAT_EQ(d.alphaCutoff, 0.5f);
  EXPECT_FALSE(d.unlit);
  EXPECT_EQ(s.meshes[0].primitives[0].material, -1);  // no material: glTF's default
}

TEST(IoGltfSynthetic, CamerasNodesAndScenes) {
  TempDir dir;
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["cameras"] = {
      {{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.05}}}},
      {{"type", "orthographic"},
       {"orthographic", {{"xmag", 2.0}, {"ymag", 1.5}, {"znear", 0.0}, {"zfar", 10.0}}}}};
  // Node 0: T(1,0,0) * R(90 deg about z) * S(2,1,1); node 1: a camera under node 0;
  // node 2: a column-major matrix translating by (0,0,-3).
  const double h = std::sqrt(0.5);
  doc["nodes"] = {{{"mesh", 0},
                   {"translation", {1, 0, 0}},
                   {"rotation", {0, 0, h, h}},
                   {"scale", {2, 1, 1}},
                   {"children", {1}}},
                  {{"camera", 1}},
                  {{"camera", 0}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -3, 1}}}};
  doc.erase("scene");
  doc["scenes"] = {{{"nodes", {0}}}, {{"nodes", {2}}}};
  Scene s = loadDoc(dir, doc);
  EXPECT_EQ(s.roots, std::vector<int>{0});  // no "scene": scene 0
  ASSERT_EQ(s.cameras.size(), 2u);
  EXPECT_FLOAT_EQ(s.cameras[0].yfov, 0.7f);
  EXPECT_FLOAT_EQ(s.cameras[0].znear, 0.05f);
  EXPECT_FALSE(s.cameras[0].zfar);
  EXPECT_FALSE(s.cameras[0].aspectRatio);
  EXPECT_EQ(s.cameras[1].type, Camera::Type::Orthographic);
  EXPECT_FLOAT_EQ(s.cameras[1].xmag, 2.0f);
  EXPECT_FLOAT_EQ(s.cameras[1].ymag, 1.5f);
  EXPECT_FLOAT_EQ(*s.cameras[1].zfar, 10.0f);
  // (1,0,0): scaled to (2,0,0), rotated to (0,2,0), translated to (1,2,0).
  const glm::vec4 p = s.nodes[0].local * glm::vec4(1, 0, 0, 1);
  EXPECT_NEAR(p.x, 1.0f, 1e-6f);
  EXPECT_NEAR(p.y, 2.0f, 1e-6f);
  EXPECT_NEAR(p.z, 0.0f, 1e-6f);
  EXPECT_EQ(s.nodes[2].local[3], glm::vec4(0, 0, -3, 1));
  EXPECT_EQ(s.nodes[0].children, std::vector<int>{1});

  doc["scene"] = 1;
  EXPECT_EQ(loadDoc(dir, doc).roots, std::vector<int>{2});
  doc.erase("scene");
  doc.erase("scenes");
  EXPECT_EQ(loadDoc(dir, doc).roots, (std::vector<int>{0, 2}));  // no scenes: every root node
}

}  // namespace
}  // namespace moire

// The glTF loader refusing bad input: each error is an InputError naming the field. URIs that
// leave the glTF's folder are refused before the outside file is ever opened (checked with
// inotify, which sees every open of the watched file).
#include <sys/inotify.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/limits.hpp"
#include "expect_input_error.hpp"
#include "gltf_test_util.hpp"
#include "io/gltf_loader.hpp"
#include "io_test_util.hpp"
#include "tiny_png.hpp"

namespace moire {
namespace {

using test::json;
using test::TempDir;

// Writes `doc` as model/m.gltf with the triangle's buffer beside it; returns the glTF path.
std::string writeModel(const TempDir& dir, const json& doc, const std::string& name = "m.gltf") {
  test::writeBytes(dir.file("model/tri.bin"), test::triangleBin());
  const std::string path = dir.file("model/" + name);
  test::writeText(path, doc.dump(1));
  return path;
}

// Fails the test if any watched file is opened or read while `fn` runs.
class OpenWatch {
 public:
  OpenWatch() : fd_(inotify_init1(IN_NONBLOCK)) {}
  ~OpenWatch() { ::close(fd_); }
  void watch(const std::string& path) {
    ASSERT_GE(inotify_add_watch(fd_, path.c_str(), IN_OPEN | IN_ACCESS), 0) << path;
  }
  bool touched() const {
    alignas(inotify_event) char buf[4096];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    return n > 0;  // -1 with EAGAIN: no event
  }

 private:
  int fd_;
};

TEST(IoGltfBad, MissingFile) {
  TempDir dir;
  EXPECT_INPUT_ERROR(loadGltf(dir.file("nope.gltf")), "", "file not found");
}

TEST(IoGltfBad, TruncatedJson) {
  TempDir dir;
  const std::string text = test::triangleDoc("tri.bin").dump();
  test::writeText(dir.file("t.gltf"), text.substr(0, text.size() / 2));
  // The offset is where the JSON stops: the end of the cut text.
  EXPECT_INPUT_ERROR(loadGltf(dir.file("t.gltf")), "",
                     "invalid JSON at byte " + std::to_string(text.size() / 2));
  test::writeText(dir.file("e.gltf"), "");
  EXPECT_THROW(loadGltf(dir.file("e.gltf")), InputError);
}

TEST(IoGltfBad, BrokenGlb) {
  TempDir dir;
  test::writeText(dir.file("junk.glb"), "JUNKJUNKJUNKJUNKJUNK");
  EXPECT_INPUT_ERROR(loadGltf(dir.file("junk.glb")), "", "not a GLB file");
  std::vector<uint8_t> glb = test::makeGlb(test::triangleDoc(""), test::triangleBin());
  glb.resize(glb.size() - 30);  // cut into the BIN chunk
  test::writeBytes(dir.file("cut.glb"), glb);
  // The header's length field (byte 8) still counts the 30 bytes cut off.
  EXPECT_INPUT_ERROR(loadGltf(dir.file("cut.glb")), "",
                     "GLB header length " + std::to_string(glb.size() + 30) + " at byte 8");
}

json withImage(json doc, const std::string& uri) {
  doc["images"] = {{{"uri", uri}}};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  return doc;
}

TEST(IoGltfBad, ImageThatFailsToDecode) {
  TempDir dir;
  test::writeText(dir.file("model/bad.png"), "this is not a PNG at all");
  const std::string path = writeModel(dir, withImage(test::triangleDoc("tri.bin"), "bad.png"));
  EXPECT_INPUT_ERROR(loadGltf(path), "images[0]", "cannot decode image 0 (\"bad.png\")");
}

TEST(IoGltfBad, MissingImageAndBufferFiles) {
  TempDir dir;
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, withImage(test::triangleDoc("tri.bin"), "no.png"))),
                     "images[0].uri", "file not found: \"no.png\"");
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, test::triangleDoc("gone.bin"))), "buffers[0].uri",
                     "file not found");
}

// Layout: <dir>/secret.bin and <dir>/secret.png outside, <dir>/model/m.gltf inside. The secret
// buffer holds a valid triangle, so only the refusal can stop the load.
class IoGltfEscape : public ::testing::Test {
 protected:
  void SetUp() override {
    test::writeBytes(dir.file("secret.bin"), test::triangleBin());
    test::writeBytes(dir.file("secret.png"), test::encodePng(1, 1, 2, 8, {1, 2, 3}));
    watch.watch(dir.file("secret.bin"));
    watch.watch(dir.file("secret.png"));
  }
  void expectRefused(const std::string& uri, const std::string& field, const std::string& msg,
                     bool image = false) {
    const json doc = image ? withImage(test::triangleDoc("tri.bin"), uri) : test::triangleDoc(uri);
    EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), field, msg);
    EXPECT_FALSE(watch.touched()) << "the outside file was opened for " << uri;
  }
  TempDir dir;
  OpenWatch watch;
};

// The watch itself works: reading the outside file is seen (so the checks below are not vacuous).
TEST_F(IoGltfEscape, WatchSeesOpens) {
  EXPECT_FALSE(watch.touched());
  EXPECT_EQ(test::readBytes(dir.file("secret.bin")).size(), 42u);
  EXPECT_TRUE(watch.touched());
}

TEST_F(IoGltfEscape, DotDot) {
  expectRefused("../secret.bin", "buffers[0].uri", "resolves outside the glTF's folder");
  expectRefused("sub/../../secret.bin", "buffers[0].uri", "outside");
  expectRefused("%2e%2e/secret.bin", "buffers[0].uri", "outside");  // percent-encoded ".."
  expectRefused("../secret.png", "images[0].uri", "outside", true);
}

TEST_F(IoGltfEscape, AbsolutePath) {
  expectRefused(dir.file("secret.bin"), "buffers[0].uri", "absolute path");
  expectRefused(dir.file("secret.png"), "images[0].uri", "absolute path", true);
  expectRefused("file://" + dir.file("secret.bin"), "buffers[0].uri", "scheme");
}

TEST_F(IoGltfEscape, SymlinkPointingOut) {
  std::filesystem::create_directories(dir.file("model"));
  std::filesystem::create_symlink(dir.file("secret.bin"), dir.file("model/link.bin"));
  std::filesystem::create_symlink(dir.file("secret.png"), dir.file("model/link.png"));
  std::filesystem::create_directory_symlink(dir.path(), dir.file("model/up"));
  expectRefused("link.bin", "buffers[0].uri", "outside");
  expectRefused("link.png", "images[0].uri", "outside", true);
  expectRefused("up/secret.bin", "buffers[0].uri", "outside");
}

TEST_F(IoGltfEscape, InsideIsFine) {
  // A symlink that stays inside and a harmless "..": both resolve into the folder.
  test::writeBytes(dir.file("model/sub/real.bin"), test::triangleBin());
  std::filesystem::create_symlink("sub/real.bin", dir.file("model/inner.bin"));
  EXPECT_NO_THROW(loadGltf(writeModel(dir, test::triangleDoc("inner.bin"))));
  EXPECT_NO_THROW(loadGltf(writeModel(dir, test::triangleDoc("sub/../tri.bin"))));
  EXPECT_FALSE(watch.touched());
}

// --allow-external-uris (LoadLimits::allowExternalUris): the same URIs load, and the outside
// file is then read (so the refusals above are the flag's doing, not an accident).
TEST_F(IoGltfEscape, AllowExternalUrisLetsThemThrough) {
  LoadLimits l;
  l.allowExternalUris = true;
  const ScopedLoadLimits scoped(l);
  EXPECT_NO_THROW(loadGltf(writeModel(dir, test::triangleDoc("../secret.bin"))));
  EXPECT_TRUE(watch.touched());
  // Absolute paths and schemes stay refused: the flag widens where relative URIs may lead, not
  // what a URI may be (glTF 2.0, 3.3: relative references or data: URIs).
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, test::triangleDoc(dir.file("secret.bin")))),
                     "buffers[0].uri", "absolute path");
  EXPECT_INPUT_ERROR(
      loadGltf(writeModel(dir, test::triangleDoc("file://" + dir.file("secret.bin")))),
      "buffers[0].uri", "scheme");
}

// The load limits: each is checked before the allocation it guards, and names its flag.
TEST(IoGltfLimits, BufferImageAndAssetLimits) {
  TempDir dir;
  const std::string tri = writeModel(dir, test::triangleDoc("tri.bin"));
  EXPECT_NO_THROW(loadGltf(tri));
  {
    LoadLimits l;
    l.maxBufferBytes = test::triangleBin().size() - 1;
    const ScopedLoadLimits scoped(l);
    EXPECT_INPUT_ERROR(loadGltf(tri), "buffers[0].byteLength", "over --max-buffer-bytes");
  }
  {
    LoadLimits l;
    l.maxAssetMemory = test::triangleBin().size();  // the buffer fits, the decoded vertices not
    const ScopedLoadLimits scoped(l);
    EXPECT_INPUT_ERROR(loadGltf(tri), "meshes[0].primitives[0].attributes.POSITION",
                       "over --max-asset-memory");
  }
  test::writeBytes(dir.file("model/tex.png"),
                   test::encodePng(4, 2, 2, 8, std::vector<uint16_t>(24, 7)));
  const std::string textured =
      writeModel(dir, withImage(test::triangleDoc("tri.bin"), "tex.png"), "t.gltf");
  EXPECT_NO_THROW(loadGltf(textured));
  {
    LoadLimits l;
    l.maxImageSize = 3;  // the texture is 4 x 2
    const ScopedLoadLimits scoped(l);
    EXPECT_INPUT_ERROR(loadGltf(textured), "images[0]", "4 x 2, larger than --max-image-size 3");
  }
}

TEST(IoGltfBad, IndexOutOfRange) {
  TempDir dir;
  test::Bin b;
  b.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.add<uint16_t>({0, 1, 3});
  test::writeBytes(dir.file("model/idx.bin"), b.bytes);
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, test::triangleDoc("idx.bin"))),
                     "meshes[0].primitives[0].indices",
                     "index 3 at position 2 is out of range: the primitive has 3 vertices");
}

TEST(IoGltfBad, AccessorOutsideItsBufferView) {
  TempDir dir;
  json doc = test::triangleDoc("tri.bin");
  doc["accessors"][0]["count"] = 4;  // 48 bytes from a 36-byte view
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "meshes[0].primitives[0].attributes.POSITION",
                     "exceed bufferViews[0] (36 bytes)");
  doc = test::triangleDoc("tri.bin");
  doc["accessors"][1]["byteOffset"] = 2;  // 3 indices from byte 2 of a 6-byte view
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "meshes[0].primitives[0].indices", "exceed");
  doc = test::triangleDoc("tri.bin");
  doc["bufferViews"][1]["byteLength"] = 600;
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "bufferViews[1]",
                     "exceeds buffers[0].byteLength 42");
  doc = test::triangleDoc("tri.bin");
  doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7;
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "meshes[0].primitives[0].attributes.POSITION",
                     "accessor 7 does not exist");
}

TEST(IoGltfBad, NonFinitePosition) {
  TempDir dir;
  test::Bin b;
  b.add<float>({0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 1, 0});
  b.add<uint16_t>({0, 1, 2});
  test::writeBytes(dir.file("model/nan.bin"), b.bytes);
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, test::triangleDoc("nan.bin"))),
                     "meshes[0].primitives[0].attributes.POSITION", "vertex 1 has a non-finite");
  test::Bin c;
  c.add<float>({0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::infinity(), 0});
  c.add<uint16_t>({0, 1, 2});
  test::writeBytes(dir.file("model/inf.bin"), c.bytes);
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, test::triangleDoc("inf.bin"))),
                     "meshes[0].primitives[0].attributes.POSITION", "vertex 2");
}

TEST(IoGltfBad, UnsupportedRequiredExtension) {
  TempDir dir;
  json doc = test::triangleDoc("tri.bin");
  doc["extensionsUsed"] = {"KHR_texture_transform", "KHR_draco_mesh_compression"};
  doc["extensionsRequired"] = {"KHR_texture_transform", "KHR_draco_mesh_compression"};
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "extensionsRequired[1]",
                     "KHR_draco_mesh_compression is not supported");
}

TEST(IoGltfBad, DanglingReferences) {
  TempDir dir;
  json doc = test::triangleDoc("tri.bin");
  doc["meshes"][0]["primitives"][0]["material"] = 3;
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "meshes[0].primitives[0].material",
                     "material 3 does not exist");
  doc = withImage(test::triangleDoc("tri.bin"), "img.png");
  test::writeBytes(dir.file("model/img.png"), test::encodePng(1, 1, 2, 8, {1, 2, 3}));
  doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = 5;
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)),
                     "materials[0].pbrMetallicRoughness.baseColorTexture.index",
                     "texture 5 does not exist");
  doc = withImage(test::triangleDoc("tri.bin"), "img.png");
  doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 2;
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)),
                     "materials[0].pbrMetallicRoughness.baseColorTexture.texCoord",
                     "TEXCOORD_2 is not supported");
  doc = test::triangleDoc("tri.bin");
  doc["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}};
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "nodes[0]", "the node hierarchy has a cycle");
  doc["nodes"] = {{{"children", {1}}}, {{"children", {2}}}, {{"children", {1}}}};
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "nodes[2].children", "more than one parent");
  doc["nodes"] = {{{"mesh", 4}}};
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "nodes[0].mesh", "mesh 4 does not exist");
}

TEST(IoGltfBad, AttributeCountMismatchAndBadSampler) {
  TempDir dir;
  json doc = test::triangleDoc("tri.bin");
  // NORMAL reuses the 36-byte view but claims 2 elements.
  doc["accessors"].push_back(
      {{"bufferView", 0}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}});
  doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 2;
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "meshes[0].primitives[0].attributes.NORMAL",
                     "has 2 elements but POSITION has 3");
  doc = withImage(test::triangleDoc("tri.bin"), "img.png");
  test::writeBytes(dir.file("model/img.png"), test::encodePng(1, 1, 2, 8, {1, 2, 3}));
  doc["samplers"] = {{{"wrapS", 1234}}};
  doc["textures"][0]["sampler"] = 0;
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "samplers[0].wrapS", "unknown wrap mode 1234");
}

TEST(IoGltfBad, BadCamera) {
  TempDir dir;
  json doc = test::triangleDoc("tri.bin");
  doc["cameras"] = {
      {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 2.0}, {"zfar", 1.0}}}}};
  // Used by a node (an unused camera's errors are warnings: tests/io/gltf_spec_test.cpp).
  doc["nodes"][0]["camera"] = 0;
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, doc)), "cameras[0].perspective.zfar",
                     "greater than znear");
}

}  // namespace
}  // namespace moire

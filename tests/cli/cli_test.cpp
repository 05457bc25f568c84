// End-to-end tests of the `moire` binary: every bad input gives one clear message naming the file
// and field, exit code 2, no crash, and no output file (not even a partial or temporary one).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace {

using ProcResult = moire::test::MoireRun;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(moire::test::testOutputDir(moire::test::currentTestName())) / "work";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // Runs `moire ARGS` in dir_ with extra environment assignments (VAR=value ...).
  ProcResult moire(const std::string& args, const std::string& env = "") {
    return moire::test::runMoire(dir_, args, env);
  }

  void write(const std::string& name, const std::string& text) {
    fs::create_directories((dir_ / name).parent_path());
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }

  // Nothing but the inputs the test wrote: no output image, no temporary file.
  void expectNoOutputs(const std::set<std::string>& inputs) {
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      if (!e.is_regular_file()) continue;
      const std::string rel = fs::relative(e.path(), dir_).string();
      EXPECT_TRUE(inputs.count(rel)) << "unexpected file left behind: " << rel;
    }
  }

  // One clear message: a single "moire: error:" line naming what is given.
  void expectError(const ProcResult& r, std::initializer_list<std::string> mentions) {
    EXPECT_FALSE(r.signalled) << "crashed";
    EXPECT_EQ(r.code, 2) << r.err;
    std::string err = r.err;
#if defined(__SANITIZE_ADDRESS__)
    // Only under the ASan preset: moire's decoders drop libpng's own "libpng error: ..." line
    // (src/io/image_io.cpp StderrCapture), except in sanitized builds, where the capture is off
    // so that a sanitizer report from inside a decoder is not lost. That line is libpng's, not
    // moire's message; the release build, where the capture is on, checks the message as written.
    if (err.rfind("libpng error: ", 0) == 0 && err.find('\n') != std::string::npos)
      err = err.substr(err.find('\n') + 1);
#endif
    EXPECT_EQ(err.rfind("moire: error: ", 0), 0u) << r.err;
    for (const std::string& m : mentions)
      EXPECT_NE(r.err.find(m), std::string::npos) << "message lacks '" << m << "': " << r.err;
  }

  fs::path dir_;
};

// A one-triangle glTF, optionally textured with `imageUri`, buffer at `bufferUri` (a data URI by
// default).
std::string triangleGltf(const std::string& bufferUri = "", const std::string& imageUri = "") {
  // 3 float3 positions (36 bytes) + 3 float2 texcoords (24 bytes), base64 of the 60 bytes below.
  const std::string data =
      "data:application/octet-stream;base64,"
      "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/";
  std::string j =
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)";
  j += R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1})";
  if (!imageUri.empty()) j += R"(,"material":0)";
  j += "}]}],";
  j +=
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)";
  j += R"({"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"}],)";
  j +=
      R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24}],)";
  j += R"("buffers":[{"byteLength":60,"uri":")" + (bufferUri.empty() ? data : bufferUri) + "\"}]";
  if (!imageUri.empty())
    j +=
        R"(,"materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],"textures":[{"source":0}],"images":[{"uri":")" +
        imageUri + "\"}]";
  return j + "}";
}

TEST(CliData, TriangleBufferDecodes) {
  // Guards the hand-made base64 above: 60 bytes = 15 floats.
  const std::string b64 =
      "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/";
  EXPECT_EQ(b64.size() / 4 * 3, 60u);
}

TEST_F(Cli, RendersTheDefaultSceneOnBothBackends) {
  const std::string scene = moire::test::sourceDir() + "/scenes/default.json";
  ProcResult r = moire("render '" + scene + "' -o gpu.png --size 160x90");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "") << "a clean render prints nothing on stderr (validation is on)";
  EXPECT_NE(r.out.find("gpu.png"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "gpu.png"));
  r = moire("render '" + scene + "' -o cpu.exr --size 160x90 --backend cpu");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::exists(dir_ / "cpu.exr"));
  // The same picture: compare exits 0 within a loose gate (the parity suite has the tight ones).
  r = moire("compare gpu.png cpu.exr --max-abs 0.1 --max-fail-percent 1 --json");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 160);
  EXPECT_TRUE(j["pass"].get<bool>());
}

TEST_F(Cli, RendersAGltfDirectlyWithSetOverrides) {
  MOIRE_REQUIRE_ASSET(model, "models/BoxTextured/glTF/BoxTextured.gltf");
  ProcResult r = moire("render '" + model +
                       "' -o box.png --size 64x48 --set camera.fov=40 --set light.enabled=false");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "") << "a clean render prints nothing on stderr (validation is on)";
  EXPECT_TRUE(fs::exists(dir_ / "box.png"));
}

TEST_F(Cli, CompareExitCodesAndHeatmap) {
  const std::string scene = moire::test::sourceDir() + "/scenes/default.json";
  ASSERT_EQ(moire("render '" + scene + "' -o a.png --size 64x36 --backend cpu").code, 0);
  ASSERT_EQ(
      moire("render '" + scene + "' -o b.png --size 64x36 --backend cpu --set camera.fov=60").code,
      0);
  ASSERT_EQ(moire("render '" + scene + "' -o c.png --size 32x18 --backend cpu").code, 0);
  EXPECT_EQ(moire("compare a.png a.png").code, 0);
  ProcResult r = moire("compare a.png b.png --heatmap d.png");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "d.png"));
  EXPECT_EQ(moire("compare a.png b.png --max-abs 1").code, 0);
  r = moire("compare a.png c.png");
  expectError(r, {"c.png", "differs"});
  r = moire("compare a.png missing.png");
  expectError(r, {"missing.png"});
}

TEST_F(Cli, InfoListsLavapipe) {
  ProcResult r = moire("info --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["devices"].empty());
  bool lavapipe = false;
  for (const auto& d : j["devices"])
    if (d["name"].get<std::string>().find("llvmpipe") != std::string::npos) {
      lavapipe = true;
      EXPECT_EQ(d["color_sample_counts"], nlohmann::json::array({1, 4}));
      EXPECT_EQ(d["sample_locations"], false);
      EXPECT_EQ(d["sub_pixel_precision_bits"], 8);
      EXPECT_EQ(d["mipmap_precision_bits"], 4);
    }
  EXPECT_TRUE(lavapipe);
  r = moire("info");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("subTexelPrecisionBits"), std::string::npos);
}

TEST_F(Cli, MissingFile) {
  expectError(moire("render nope.json -o out.png"), {"nope.json", "not found"});
  expectNoOutputs({});
}

TEST_F(Cli, CorruptGltf) {
  write("bad.gltf", R"({"asset": {"version": "2.0"}, "meshes": [ )");
  expectError(moire("render bad.gltf -o out.png"), {"bad.gltf"});
  expectNoOutputs({"bad.gltf"});
}

TEST_F(Cli, ImageThatFailsToDecode) {
  write("m/tri.gltf", triangleGltf("", "broken.png"));
  write("m/broken.png", "\x89PNG\r\n\x1a\nthis is not a png at all");
  expectError(moire("render m/tri.gltf -o out.png"), {"tri.gltf", "broken.png"});
  expectNoOutputs({"m/tri.gltf", "m/broken.png"});
}

TEST_F(Cli, UriOutsideTheGltfFolderIsRefused) {
  write("outside.bin", std::string(60, '\0'));
  write("m/tri.gltf", triangleGltf("../outside.bin"));
  expectError(moire("render m/tri.gltf -o out.png"), {"tri.gltf", "buffers[0]"});
  write("m/abs.gltf", triangleGltf((dir_ / "outside.bin").string()));
  expectError(moire("render m/abs.gltf -o out.png"), {"abs.gltf", "buffers[0]"});
  expectNoOutputs({"outside.bin", "m/tri.gltf", "m/abs.gltf"});
}

TEST_F(Cli, InvalidSceneFields) {
  write("tri.gltf", triangleGltf());
  write("neg.json", R"({"gltf": "tri.gltf", "image": {"width": -5, "height": 10}})");
  expectError(moire("render neg.json -o out.png"), {"neg.json", "image.width"});
  write("unknown.json", R"({"gltf": "tri.gltf", "camra": {}})");
  expectError(moire("render unknown.json -o out.png"), {"unknown.json", "camra"});
  write("type.json", R"({"gltf": "tri.gltf", "light": {"enabled": "yes"}})");
  expectError(moire("render type.json -o out.png"), {"type.json", "light.enabled"});
  expectError(moire("render tri.gltf -o out.png --set camera.fov=500"), {"camera.fov"});
  expectError(moire("render tri.gltf -o out.png --set no.such.field=1"), {"no.such.field"});
  expectNoOutputs({"tri.gltf", "neg.json", "unknown.json", "type.json"});
}

TEST_F(Cli, GlslCompileErrorNamesFileAndLine) {
  // A copy of the shaders with a syntax error on a known line of mesh.frag.
  const fs::path shaders = dir_ / "shaders";
  fs::copy(moire::test::sourceDir() + "/shaders", shaders, fs::copy_options::recursive);
  std::string frag = slurp(shaders / "mesh.frag");
  int line = 1;
  size_t pos = 0;
  // Break the line holding "void main": count the lines before it.
  const size_t at = frag.find("void main");
  ASSERT_NE(at, std::string::npos);
  for (; pos < at; ++pos)
    if (frag[pos] == '\n') ++line;
  frag.insert(at, "this is not glsl;\n");
  std::ofstream(shaders / "mesh.frag", std::ios::binary) << frag;
  write("tri.gltf", triangleGltf());
  const ProcResult r = moire("render tri.gltf -o out.png", "MOIRE_SHADER_DIR='" + shaders.string() +
                                                               "' XDG_CACHE_HOME='" +
                                                               (dir_ / "cache").string() + "'");
  expectError(r, {"mesh.frag:" + std::to_string(line), "this is not glsl"});
  EXPECT_FALSE(fs::exists(dir_ / "out.png"));
}

TEST_F(Cli, UnsupportedSampleCountListsTheSupportedOnes) {
  write("tri.gltf", triangleGltf());
  const ProcResult r = moire("render tri.gltf -o out.png --set render.aa.samples=8");
  expectError(r, {"tri.gltf", "render.aa.samples", "1, 4"});
  expectNoOutputs({"tri.gltf"});
}

TEST_F(Cli, NoVulkanDeviceSaysWhatToInstall) {
  write("tri.gltf", triangleGltf());
  const std::string noIcd =
      "VK_DRIVER_FILES=/nonexistent/icd.json VK_ICD_FILENAMES=/nonexistent/icd.json";
  expectError(moire("render tri.gltf -o out.png", noIcd), {"mesa-vulkan-drivers"});
  expectError(moire("info", noIcd), {"mesa-vulkan-drivers"});
  expectNoOutputs({"tri.gltf"});
  // The CPU reference needs no device.
  EXPECT_EQ(moire("render tri.gltf -o cpu.png --backend cpu --size 16x16", noIcd).code, 0);
}

TEST_F(Cli, BadOutputPathsAndFlags) {
  write("tri.gltf", triangleGltf());
  expectError(moire("render tri.gltf -o no/such/dir/out.png"), {"no/such/dir"});
  expectError(moire("render tri.gltf -o out.bmp"), {"out.bmp", ".bmp"});
  expectError(moire("render tri.gltf -o out.png --size 12by4"), {"--size"});
  expectError(moire("render tri.gltf -o out.png --bogus"), {"--bogus"});
  expectError(moire("render tri.gltf"), {"--output"});
  expectError(moire("render tri.gltf -o out.png --backend metal"), {"metal"});
  expectNoOutputs({"tri.gltf"});
}

}  // namespace

namespace {

// A render whose only images are PNG never loads the OpenImageIO module (docs/ARCHITECTURE.md,
// "The OpenImageIO module"): with $MOIRE_OIIO_MODULE naming nothing it still renders and writes
// its PNG, while what does need the module (an OpenEXR output, `moire compare`) stops with one
// clear message naming the module, the file and dlopen's reason, and leaves no file.
TEST_F(Cli, PngRenderNeedsNoOpenImageIOAndTheModuleErrorIsClear) {
  const std::string scene = moire::test::sourceDir() + "/scenes/checker_floor.json";
  const std::string noModule = "MOIRE_OIIO_MODULE=/nonexistent/libmoire_oiio.so";
  ProcResult r = moire("render '" + scene + "' -o a.png --size 16x16 --backend cpu", noModule);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::exists(dir_ / "a.png"));
  r = moire("render '" + scene + "' -o a.exr --size 16x16 --backend cpu", noModule);
  expectError(r, {"a.exr", "libmoire_oiio.so", "/nonexistent/libmoire_oiio.so"});
  EXPECT_FALSE(fs::exists(dir_ / "a.exr"));
  r = moire("compare a.png a.png", noModule);
  expectError(r, {"a.png", "comparing images needs moire's OpenImageIO module"});
}

// The mesh pipelines get mesh.frag with their specialization constants frozen into the SPIR-V
// (gpu/spec_freeze); $MOIRE_SPEC_FREEZE=0 passes them as a VkSpecializationInfo as before. Both
// must draw the same pixels, for the hardware-sampler variant, MSAA, and a shader filter.
TEST_F(Cli, FrozenSpecializationDrawsTheSameImages) {
  const std::string scene = moire::test::sourceDir() + "/scenes/default.json";
  int k = 0;
  for (const std::string& set : {std::string(), std::string("--set render.aa.samples=4"),
                                 std::string("--set render.texture.filter_impl=shader")}) {
    const std::string a = "frozen" + std::to_string(k) + ".png";
    const std::string b = "spec" + std::to_string(k++) + ".png";
    ProcResult r = moire("render '" + scene + "' -o " + a + " --size 64x36 " + set);
    ASSERT_EQ(r.code, 0) << r.err;
    r = moire("render '" + scene + "' -o " + b + " --size 64x36 " + set, "MOIRE_SPEC_FREEZE=0");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(dir_ / a), slurp(dir_ / b)) << set;
  }
}

}  // namespace

// The run-time GLSL compiler: error messages with file:line and the source line (also inside
// included files), the SPIR-V cache (hit on the second compile, corrupt files recovered, include
// edits invalidate), and the shader-folder resolution.
#include <filesystem>
#include <fstream>

#include "gpu/shader_compiler.hpp"
#include "gpu/shader_module.hpp"
#include "gpu/spec_freeze.hpp"
#include "gpu_test_util.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace moire::gputest {
namespace {

using gpu::compileShaderFile;
using gpu::ShaderCompileOptions;
using gpu::ShaderError;
using gpu::ShaderStage;

// A fresh folder under the build tree's test-output for the current test.
fs::path freshDir() {
  const fs::path d = fs::path(test::testOutputDir(test::currentTestName()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

const char* kGoodFrag =
    "#version 460\n"
    "#extension GL_GOOGLE_include_directive : require\n"
    "#include \"colour.glsl\"\n"
    "layout(location = 0) out vec4 o;\n"
    "void main() { o = colour(); }\n";

TEST(GpuShader, ErrorNamesFileLineAndSourceLine) {
  const fs::path d = freshDir();
  write(d / "broken.frag",
        "#version 460\n"
        "layout(location = 0) out vec4 o;\n"
        "void main() {\n"
        "  o = vec4(1.0);\n"
        "  o.x = undefinedThing * 2.0;\n"
        "}\n");
  try {
    compileShaderFile((d / "broken.frag").string(), ShaderStage::Fragment, {});
    FAIL() << "compiled a broken shader";
  } catch (const ShaderError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((d / "broken.frag").string() + ":5: error: "), std::string::npos) << m;
    EXPECT_NE(m.find("undefinedThing"), std::string::npos) << m;
    EXPECT_NE(m.find("  o.x = undefinedThing * 2.0;"), std::string::npos) << m;
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(m.rfind((d / "broken.frag").string() + ":5: error: ", 0), 0u) << m;
  }
}

TEST(GpuShader, ErrorInsideAnIncludedFile) {
  const fs::path d = freshDir();
  write(d / "inc" / "bad.glsl",
        "// helper\n"
        "vec4 colour() {\n"
        "  return vec4(notDeclared);\n"
        "}\n");
  write(d / "main.frag",
        "#version 460\n"
        "#extension GL_GOOGLE_include_directive : require\n"
        "\n"
        "#include \"bad.glsl\"\n"
        "layout(location = 0) out vec4 o;\n"
        "void main() { o = colour(); }\n");
  ShaderCompileOptions o;
  o.includeDirs = {(d / "inc").string()};
  try {
    compileShaderFile((d / "main.frag").string(), ShaderStage::Fragment, o);
    FAIL() << "compiled a shader with a broken include";
  } catch (const ShaderError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind((d / "inc" / "bad.glsl").string() + ":3: error: ", 0), 0u) << m;
    EXPECT_NE(m.find("  return vec4(notDeclared);"), std::string::npos) << m;
    EXPECT_EQ(e.file(), (d / "inc" / "bad.glsl").string());
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(GpuShader, MissingIncludeNamesTheIncludingLine) {
  const fs::path d = freshDir();
  write(d / "main.frag", kGoodFrag);  // colour.glsl does not exist
  try {
    compileShaderFile((d / "main.frag").string(), ShaderStage::Fragment, {});
    FAIL() << "compiled with a missing include";
  } catch (const ShaderError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((d / "main.frag").string() + ":3: error: "), std::string::npos) << m;
    EXPECT_NE(m.find("#include \"colour.glsl\""), std::string::npos) << m;
  }
}

TEST(GpuShader, TheShippedShadersCompile) {
  ShaderCompileOptions o;
  o.includeDirs = {test::sourceDir() + "/shaders/include"};
  for (auto [file, stage] : {std::pair{"mesh.vert", ShaderStage::Vertex},
                             std::pair{"mesh.frag", ShaderStage::Fragment}}) {
    const auto c = compileShaderFile(test::sourceDir() + "/shaders/" + file, stage, o);
    ASSERT_FALSE(c.spirv.empty()) << file;
    EXPECT_EQ(c.spirv[0], 0x07230203u) << file;  // SPIR-V magic number
  }
}

// mesh.frag with one pipeline's specialization constants frozen (gpu/spec_freeze): no SpecId
// is left, most of the module goes (the other variants' code), the result is kept in the cache
// folder, and a corrupt cache file is replaced by the same result. That the frozen modules draw
// what the VkSpecializationInfo pipelines drew is Cli.FrozenSpecializationDrawsTheSameImages.
TEST(GpuShader, FrozenSpecializationKeepsOneVariant) {
  const fs::path d = freshDir();
  const std::vector<uint32_t> spirv = gpu::loadShaderSpirv(
      test::sourceDir() + "/shaders", (d / "spirv").string(), "mesh.frag", ShaderStage::Fragment);
  // The hardware-sampler variant of an opaque draw (mesh_pipelines.cpp FragSpecialization).
  const std::vector<std::pair<uint32_t, uint32_t>> values = {
      {0, 0},  {1, 1},  {13, 0}, {11, 0}, {10, 0}, {12, 0}, {14, 15}, {2, 1},  {15, 0},
      {16, 0}, {17, 0}, {18, 0}, {19, 0}, {20, 0}, {21, 0}, {22, 0},  {23, 0}, {24, 0}};
  const fs::path cache = d / "frozen";
  const std::vector<uint32_t> frozen = gpu::freezeSpecialization(spirv, values, cache.string());
  ASSERT_GT(frozen.size(), 5u);
  EXPECT_EQ(frozen[0], 0x07230203u);
  EXPECT_LT(frozen.size() * 2, spirv.size()) << "the other variants' code is gone";
  // SPIR-V 2.3: each instruction's first word is (word count << 16) | opcode; OpDecorate (71)
  // with Decoration SpecId (1) marks a specialization constant.
  const auto specIds = [](const std::vector<uint32_t>& w) {
    int n = 0;
    for (size_t i = 5; i < w.size() && (w[i] >> 16) > 0; i += w[i] >> 16)
      if ((w[i] & 0xFFFFu) == 71u && i + 2 < w.size() && w[i + 2] == 1u) ++n;
    return n;
  };
  EXPECT_GE(specIds(spirv), 10);
  EXPECT_EQ(specIds(frozen), 0);
  std::string file;
  for (const auto& e : fs::directory_iterator(cache)) file = e.path().string();
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(gpu::freezeSpecialization(spirv, values, cache.string()), frozen);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x5a');
  }
  EXPECT_EQ(gpu::freezeSpecialization(spirv, values, cache.string()), frozen);
  EXPECT_EQ(gpu::freezeSpecialization(spirv, values, ""), frozen);  // no cache folder
}

TEST(GpuShader, CacheHitsCorruptionAndIncludeEdits) {
  const fs::path d = freshDir();
  write(d / "inc" / "colour.glsl", "vec4 colour() { return vec4(0.25); }\n");
  write(d / "main.frag", kGoodFrag);
  ShaderCompileOptions o;
  o.includeDirs = {(d / "inc").string()};
  o.cacheDir = (d / "cache").string();
  const std::string path = (d / "main.frag").string();

  gpu::resetShaderCacheStats();
  const auto first = compileShaderFile(path, ShaderStage::Fragment, o);
  EXPECT_FALSE(first.cacheHit);
  ASSERT_TRUE(fs::exists(first.cacheFile)) << first.cacheFile;
  EXPECT_EQ(fs::path(first.cacheFile).parent_path(), fs::path(o.cacheDir));

  const auto second = compileShaderFile(path, ShaderStage::Fragment, o);
  EXPECT_TRUE(second.cacheHit);
  EXPECT_EQ(second.spirv, first.spirv);
  EXPECT_EQ(second.cacheFile, first.cacheFile);

  // A comment-only edit leaves the preprocessed text, and so the key, unchanged.
  write(d / "main.frag", std::string(kGoodFrag) + "// trailing comment\n");
  EXPECT_TRUE(compileShaderFile(path, ShaderStage::Fragment, o).cacheHit);

  // Corrupt the file in three ways: garbage, truncated, one payload bit flipped.
  const std::string good = [&] {
    std::ifstream in(first.cacheFile, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  std::string flipped = good;
  flipped[flipped.size() - 5] = static_cast<char>(flipped[flipped.size() - 5] ^ 0x10);
  for (const std::string& bad :
       {std::string("not spir-v at all"), good.substr(0, good.size() / 2), flipped}) {
    write(first.cacheFile, bad);
    const auto again = compileShaderFile(path, ShaderStage::Fragment, o);
    EXPECT_FALSE(again.cacheHit);
    EXPECT_TRUE(again.cacheRejected);
    EXPECT_EQ(again.spirv, first.spirv);
    EXPECT_TRUE(compileShaderFile(path, ShaderStage::Fragment, o).cacheHit) << "not rewritten";
  }

  // Editing the included file changes the key: a miss, a different cache file.
  write(d / "inc" / "colour.glsl", "vec4 colour() { return vec4(0.5); }\n");
  const auto edited = compileShaderFile(path, ShaderStage::Fragment, o);
  EXPECT_FALSE(edited.cacheHit);
  EXPECT_NE(edited.cacheFile, first.cacheFile);
  EXPECT_NE(edited.spirv, first.spirv);

  // The same source for another stage is another entry (here: an error, as the vertex stage
  // has no fragment outputs... it compiles, but must not hit the fragment entry).
  const gpu::ShaderCacheStats st = gpu::shaderCacheStats();
  EXPECT_EQ(st.hits, 5);
  EXPECT_EQ(st.rejected, 3);
  EXPECT_EQ(st.misses, 5);
  EXPECT_EQ(st.writes, 5);
  // No temp files are left behind by the atomic writes.
  for (const auto& e : fs::directory_iterator(o.cacheDir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

// The manifest (shader_compiler.cpp): a warm compile finds the SPIR-V without glslang while
// no file the preprocessor read has changed, and falls back to the preprocessed key otherwise.
TEST(GpuShader, ManifestSkipsPreprocessingOnlyWhileTheIncludesAreUnchanged) {
  const fs::path d = freshDir();
  const std::string inc = "vec4 colour() { return vec4(0.25); }\n";
  write(d / "inc" / "colour.glsl", inc);
  write(d / "main.frag", kGoodFrag);
  ShaderCompileOptions o;
  o.includeDirs = {(d / "inc").string()};
  o.cacheDir = (d / "cache").string();
  const std::string path = (d / "main.frag").string();
  const auto first = compileShaderFile(path, ShaderStage::Fragment, o);
  EXPECT_FALSE(first.cacheHit);
  std::vector<fs::path> manifests;
  for (const auto& e : fs::directory_iterator(o.cacheDir))
    if (e.path().extension() == ".manifest") manifests.push_back(e.path());
  ASSERT_EQ(manifests.size(), 1u);

  const auto warm = compileShaderFile(path, ShaderStage::Fragment, o);
  EXPECT_TRUE(warm.cacheHit && warm.manifestHit);
  EXPECT_EQ(warm.spirv, first.spirv);

  // An edited include: the manifest no longer holds, a real miss with new SPIR-V.
  write(d / "inc" / "colour.glsl", "vec4 colour() { return vec4(0.5); }\n");
  const auto edited = compileShaderFile(path, ShaderStage::Fragment, o);
  EXPECT_FALSE(edited.cacheHit || edited.manifestHit);
  EXPECT_NE(edited.spirv, first.spirv);
  EXPECT_TRUE(compileShaderFile(path, ShaderStage::Fragment, o).manifestHit);

  // Back to the original text: the preprocessed key finds the first entry, the manifest is
  // rewritten to it, and the next compile skips preprocessing again.
  write(d / "inc" / "colour.glsl", inc);
  const auto back = compileShaderFile(path, ShaderStage::Fragment, o);
  EXPECT_TRUE(back.cacheHit);
  EXPECT_FALSE(back.manifestHit);
  EXPECT_EQ(back.spirv, first.spirv);
  const auto again = compileShaderFile(path, ShaderStage::Fragment, o);
  EXPECT_TRUE(again.manifestHit);
  EXPECT_EQ(again.spirv, first.spirv);

  // A corrupt manifest, or one naming a missing entry, is ignored and rewritten.
  for (const std::string& bad :
       {std::string("garbage"), std::string("moire-spirv-manifest 1\nnone.frag.spv 1 2\n")}) {
    write(manifests[0], bad);
    const auto c = compileShaderFile(path, ShaderStage::Fragment, o);
    EXPECT_TRUE(c.cacheHit);
    EXPECT_FALSE(c.manifestHit);
    EXPECT_EQ(c.spirv, first.spirv);
    EXPECT_TRUE(compileShaderFile(path, ShaderStage::Fragment, o).manifestHit);
  }
}

TEST(GpuShader, RendererUsesTheCacheDirectory) {
  const fs::path d = freshDir();
  GpuOptions o;
  o.validation = true;
  o.cacheDir = (d / "spirv").string();
  gpu::resetShaderCacheStats();
  {
    GpuRenderer r(o);
    EXPECT_EQ(r.cacheDir(), o.cacheDir);
    EXPECT_TRUE(r.validationMessages().empty());
  }
  EXPECT_EQ(gpu::shaderCacheStats().misses, 2);
  {
    GpuRenderer r(o);
    EXPECT_TRUE(r.validationMessages().empty());
  }
  EXPECT_EQ(gpu::shaderCacheStats().hits, 2);
}

TEST(GpuShader, CacheDirectoryResolution) {
  EXPECT_EQ(gpu::resolveCacheDir("/x/y"), "/x/y");
  const char* oldXdg = std::getenv("XDG_CACHE_HOME");
  const std::string keep = oldXdg ? oldXdg : "";
  ::setenv("XDG_CACHE_HOME", "/tmp/moire-xdg", 1);
  EXPECT_EQ(gpu::resolveCacheDir(""), "/tmp/moire-xdg/moire/spirv");
  ::unsetenv("XDG_CACHE_HOME");
  if (const char* home = std::getenv("HOME")) {
    EXPECT_EQ(gpu::resolveCacheDir(""), std::string(home) + "/.cache/moire/spirv");
  }
  if (oldXdg) ::setenv("XDG_CACHE_HOME", keep.c_str(), 1);
}

TEST(GpuShader, ShaderDirectoryResolution) {
  // Beside the test binary: <build>/tests/gpu/../../shaders is the build's copy.
  const std::string found = gpu::resolveShaderDir("");
  EXPECT_TRUE(fs::exists(fs::path(found) / "mesh.vert")) << found;
  EXPECT_TRUE(fs::exists(fs::path(found) / "include" / "shared.h")) << found;
  try {
    gpu::resolveShaderDir("/nonexistent/moire-shaders");
    FAIL() << "accepted a folder without shaders";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/moire-shaders"), std::string::npos);
  }
}

}  // namespace
}  // namespace moire::gputest

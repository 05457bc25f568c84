// `moire render A B ... -o FOLDER/`: a batch on one renderer. Each image is the one the
// single-scene render writes; each bad scene is one error line naming its file and field, and
// the others are still written; nothing partial is left.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "io/compare.hpp"
#include "io/image_io.hpp"
#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace {

class Batch : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = moire::test::freshWorkDir(); }
  moire::test::MoireRun moire(const std::string& args) { return moire::test::runMoire(dir_, args); }
  // A shipped scene, quoted for the shell (appended in steps: GCC 12's -Wrestrict misreads
  // "'" + std::string at -O3).
  static std::string scene(const std::string& name) {
    std::string s = "'";
    s += moire::test::sourceDir();
    s += "/scenes/" + name + ".json'";
    return s;
  }
  // Every file under dir_, relative.
  std::set<std::string> files() const {
    std::set<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir_).string());
    return out;
  }
  static std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream s(text);
    for (std::string l; std::getline(s, l);) out.push_back(l);
    return out;
  }
  fs::path dir_;
};

double maxAbs(const std::string& a, const std::string& b) {
  return moire::compareImages(moire::readImageLinear(a), moire::readImageLinear(b), 0.0).maxAbs;
}

TEST_F(Batch, EachImageIsTheSingleRendersOnBothBackends) {
  for (const char* backend : {"gpu", "cpu"}) {
    SCOPED_TRACE(backend);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string common = std::string(" --size 32x16 --backend ") + backend;
    // Two textured scenes in turn: the second finds the first's textures in the cache.
    auto r = moire("render " + scene("checker_floor") + " " + scene("special_wood") + " -o out/" +
                   common);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "") << "validation is on: a clean batch prints nothing on stderr";
    EXPECT_EQ(lines(r.out),
              (std::vector<std::string>{"out/checker_floor.png", "out/special_wood.png"}));
    for (const char* name : {"checker_floor", "special_wood"}) {
      ASSERT_EQ(moire("render " + scene(name) + " -o single.png" + common).code, 0);
      // Bit for bit: the renderer kept across scenes carries nothing of one into the next.
      EXPECT_EQ(maxAbs((dir_ / "single.png").string(),
                       (dir_ / "out" / (std::string(name) + ".png")).string()),
                0.0)
          << name;
    }
  }
}

TEST_F(Batch, ABadSceneIsOneLineAndTheOthersAreWritten) {
  std::ofstream(dir_ / "bad_field.json")
      << R"({"gltf": ")" << moire::test::sourceDir() << R"(/scenes/aa_wheel/aa_wheel.gltf",
    "render": {"aa": {"samples": 3}}})";
  std::ofstream(dir_ / "bad_json.json") << "{\"gltf\": ";
  auto r = moire("render " + scene("aa_wheel") + " bad_field.json missing.gltf bad_json.json " +
                 scene("checker_floor") + " -o out/ --size 32x16");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(r.signalled);
  const auto err = lines(r.err);
  ASSERT_EQ(err.size(), 4u) << r.err;
  EXPECT_EQ(err[0].rfind("moire: error: bad_field.json: render.aa.samples: ", 0), 0u) << err[0];
  EXPECT_EQ(err[1].rfind("moire: error: missing.gltf: ", 0), 0u) << err[1];
  EXPECT_EQ(err[2].rfind("moire: error: bad_json.json: invalid JSON", 0), 0u) << err[2];
  EXPECT_EQ(err[3], "moire: 3 of 5 scenes failed");
  EXPECT_EQ(files(), (std::set<std::string>{"bad_field.json", "bad_json.json", "out/aa_wheel.png",
                                            "out/checker_floor.png"}));
}

TEST_F(Batch, SameNamesFormatAndFolderErrors) {
  const std::string wheel =
      R"({"gltf": ")" + moire::test::sourceDir() + R"(/scenes/aa_wheel/aa_wheel.gltf"})";
  for (const char* sub : {"a", "b"}) {
    fs::create_directories(dir_ / sub);
    std::ofstream(dir_ / sub / "wheel.json") << wheel;
  }
  // Two scenes with one output name: the second is an error, the first is written.
  auto r = moire("render a/wheel.json b/wheel.json -o out/ --size 16x8 --format exr");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "out/wheel.exr\n");
  EXPECT_EQ(lines(r.err).size(), 2u) << r.err;
  EXPECT_EQ(
      r.err.rfind("moire: error: b/wheel.json: its output out/wheel.exr is also a/wheel.json's", 0),
      0u)
      << r.err;
  EXPECT_EQ(files(), (std::set<std::string>{"a/wheel.json", "b/wheel.json", "out/wheel.exr"}));

  // Several scenes and -o naming a file: one error, nothing rendered.
  fs::remove_all(dir_ / "out");
  std::ofstream(dir_ / "taken.png") << "x";
  r = moire("render a/wheel.json " + scene("aa_wheel") + " -o taken.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "moire: error: taken.png: -o: is a file; with several scenes -o names a folder\n");
  // Several scenes and -o naming neither a folder nor one to make (no trailing '/').
  r = moire("render a/wheel.json b/wheel.json -o out.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("moire: error: out.png: -o: with several scenes -o names a folder", 0), 0u)
      << r.err;
  // --format belongs to batches; one scene to one file keeps its extension's format.
  r = moire("render a/wheel.json -o one.png --format exr");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--format"), std::string::npos) << r.err;
  EXPECT_EQ(files(), (std::set<std::string>{"a/wheel.json", "b/wheel.json", "taken.png"}));
}

}  // namespace

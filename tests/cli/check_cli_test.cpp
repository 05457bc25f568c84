// `moire check`: goldens written by --update from the entry's golden_from backend, cases judged
// against the tolerance, the JUnit XML well-formed and counting what happened, and bad
// manifests rejected with one line naming the manifest and the field, before anything is made.
#include <cstdlib>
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

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string scenePath(const std::string& name) {
  return moire::test::sourceDir() + "/scenes/" + name + ".json";
}

// One entry of the wheel scene at 32x16, on `backends`, with `extra` fields appended.
std::string wheelManifest(const std::string& backends, const std::string& extra = "") {
  return R"({"moire_check": 1, "entries": [{"name": "wheel", "scene": ")" + scenePath("aa_wheel") +
         R"(", "golden": "goldens/wheel.png", "backends": )" + backends +
         R"J(, "golden_from": "cpu", "size": "32x16",
     "tolerance": {"max_abs": 0.01, "reason": "untextured: the same coverage rule on both paths; each image's 8-bit sRGB storage rounds by up to half a code (1.1/255 linear at white)"})J" +
         extra + "}]}";
}

class Check : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = moire::test::freshWorkDir(); }
  moire::test::MoireRun moire(const std::string& args) { return moire::test::runMoire(dir_, args); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }
  // The JUnit file parses as XML (Python's expat) and has these counts.
  void expectJunit(int tests, int failures, int errors) {
    const std::string xml = (dir_ / "out/junit.xml").string();
    const std::string py =
        "import sys, xml.etree.ElementTree as E; r = E.parse(sys.argv[1]).getroot(); "
        "s = r.find('testsuite'); print(s.get('tests'), s.get('failures'), s.get('errors'), "
        "len(s.findall('testcase/failure')), len(s.findall('testcase/error')))";
    const fs::path out = dir_ / "junit_counts.txt";
    ASSERT_EQ(
        std::system(("python3 -c \"" + py + "\" '" + xml + "' > '" + out.string() + "'").c_str()),
        0)
        << "junit.xml is not well-formed XML";
    std::ostringstream want;
    want << tests << " " << failures << " " << errors << " " << failures << " " << errors << "\n";
    EXPECT_EQ(slurp(out), want.str());
    fs::remove(out);
  }
  fs::path dir_;
};

TEST_F(Check, UpdateWritesTheCpuRenderAndEveryBackendIsJudgedAgainstIt) {
  write("m.json", wheelManifest(R"(["gpu", "cpu"])"));
  // No golden yet: each case is an error naming the golden; the reports are still written.
  auto r = moire("check m.json -o out");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_EQ(r.err,
            "moire: error: wheel [gpu]: goldens/wheel.png: golden image not found (moire check "
            "--update writes it)\nmoire: error: wheel [cpu]: goldens/wheel.png: golden image not "
            "found (moire check --update writes it)\n");
  expectJunit(2, 0, 2);

  r = moire("check m.json -o out --update");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "") << "validation is on";
  EXPECT_NE(r.out.find("updated goldens/wheel.png (wheel, cpu)\nPASS wheel [gpu]"),
            std::string::npos)
      << r.out;
  // The golden is what `moire render --backend cpu` writes, bit for bit.
  ASSERT_EQ(
      moire("render '" + scenePath("aa_wheel") + "' --backend cpu --size 32x16 -o ref.png").code,
      0);
  EXPECT_EQ(slurp(dir_ / "goldens/wheel.png"), slurp(dir_ / "ref.png"));

  r = moire("check m.json -o out");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  expectJunit(2, 0, 0);
  for (const char* f : {"out/report.html", "out/images/wheel.gpu.png",
                        "out/images/wheel.gpu.heat.png", "out/images/wheel.cpu.png"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  // The CPU render against its own golden: nothing differs (same code, same 8-bit storage).
  EXPECT_NE(r.out.find("PASS wheel [cpu]: max abs 0, 0 % over"), std::string::npos) << r.out;
}

TEST_F(Check, AChangedRenderFailsAndASceneErrorStopsNothing) {
  write("m.json", wheelManifest(R"(["gpu"])"));
  ASSERT_EQ(moire("check m.json -o out --update").code, 0);
  // The same entry with a brighter background: outside 0.01 nearly everywhere. FLIP is judged
  // too (mean over 0.05). A second entry whose scene is bad: an error, and the first still runs.
  write("bad.json", R"({"gltf": ")" + moire::test::sourceDir() +
                        R"(/scenes/aa_wheel/aa_wheel.gltf", "render": {"aa": {"samples": 3}}})");
  std::string m = wheelManifest(R"(["gpu"])", R"(, "set": ["background=[0.3, 0.3, 0.3, 1]"])");
  m.replace(m.find("\"reason\""), 0, "\"max_flip\": 0.05, ");
  m.insert(m.rfind(']'), R"(, {"scene": "bad.json", "golden": "goldens/wheel.png"})");
  write("m.json", m);
  const auto r = moire("check m.json -o out");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL wheel [gpu]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("% of pixels differ by more than 0.01 (allowed 0 %)"), std::string::npos);
  EXPECT_NE(r.out.find("mean FLIP"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.rfind("moire: error: bad [gpu]: bad.json: render.aa.samples: ", 0), 0u) << r.err;
  expectJunit(2, 1, 1);
  // Without the bad entry the exit code says "mismatch" (1), not "error" (2).
  m.erase(m.find(R"(, {"scene": "bad.json")"), std::string::npos);
  write("m.json", m + "]}");
  EXPECT_EQ(moire("check m.json -o out").code, 1);
}

TEST_F(Check, ExrGoldensAreComparedInFloat) {
  std::string m = wheelManifest(R"(["cpu"])");
  m.replace(m.find("goldens/wheel.png"), 17, "goldens/wheel.exr");
  write("m.json", m);
  const auto r = moire("check m.json -o out --update");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("PASS wheel [cpu]: max abs 0, 0 % over"), std::string::npos) << r.out;
  // The float render is the golden; PNGs of both are made for the report.
  for (const char* f : {"out/images/wheel.cpu.exr", "out/images/wheel.cpu.png",
                        "out/images/wheel.cpu.golden.png", "out/images/wheel.cpu.heat.png"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  ASSERT_EQ(
      moire("render '" + scenePath("aa_wheel") + "' --backend cpu --size 32x16 -o ref.exr").code,
      0);
  EXPECT_EQ(moire::compareImages(moire::readImageLinear((dir_ / "goldens/wheel.exr").string()),
                                 moire::readImageLinear((dir_ / "ref.exr").string()), 0.0)
                .maxAbs,
            0.0);
}

TEST_F(Check, BadManifestsAreOneLineNamingTheField) {
  const std::string scene = scenePath("aa_wheel");
  const std::string entry =
      R"({"moire_check": 1, "entries": [{"scene": ")" + scene + R"(", "golden": "g.png")";
  const std::pair<std::string, std::string> cases[] = {
      {"{", "m.json: invalid JSON"},
      {R"({"entries": []})", "m.json: moire_check: required"},
      {R"({"moire_check": 1, "entries": []})", "m.json: entries: required"},
      {entry + R"(, "tolerance": {"max_abs": -1}}]})",
       "m.json: entries[0].tolerance.max_abs: must be at least 0, not -1"},
      {entry + R"(, "tolerance": {"max_abs": 0.1}}]})",
       "m.json: entries[0].tolerance.reason: required"},
      {entry + R"(, "backends": ["gpu", "vulkan"]}]})", "m.json: entries[0].backends[1]: must be"},
      {entry + R"(, "tolerence": {}}]})", "m.json: entries[0].tolerence: unknown field"},
      {entry + R"(, "size": "64"}]})", "m.json: entries[0].size: '64' is not WIDTHxHEIGHT"},
      {entry + "}, " + entry.substr(entry.find("{\"scene")) + "}]}",
       "m.json: entries[1].name: \"aa_wheel\" is used by an earlier entry"},
      {R"({"moire_check": 1, "entries": [{"scene": "nope.json", "golden": "g.png"}]})",
       "m.json: entries[0].scene: \"nope.json\": file not found"},
      {R"({"moire_check": 1, "entries": [{"scene": ")" + scene + R"(", "golden": "g.jpg"}]})",
       "m.json: entries[0].golden: unsupported format '.jpg'"},
      {R"({"moire_check": 1, "defaults": {"scene": "x"}, "entries": []})",
       "m.json: defaults.scene: unknown field"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    write("m.json", text);
    const auto r = moire("check m.json -o out");
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind("moire: error: " + message, 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing is made for a bad manifest";
  }
}

}  // namespace

// Geometry AA from the command line (docs/techniques/msaa-and-sample-patterns.md): `moire
// aa-quality --geometry --json` end to end on a shipped scene, `moire patterns`, and custom sample
// locations through --set.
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

using Result = moire::test::MoireRun;

Result run(const fs::path& dir, const std::string& args) {
  return moire::test::runMoire(dir, args);
}

}  // namespace

TEST(AaCli, GeometryQualityJson) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/aa_near_horizontal.json";
  const Result r =
      run(dir, "aa-quality --geometry --json --geometry-runs 1 --truth-samples 16 '" + scene + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["scenes"].size(), 1u);
  // The truth converges: from 16 x 16 it doubles while its own error (its distance to the k/2
  // truth) is within 10 dB of the best method (CPU MSAA 16, ~47 dB): 16 -> 32 (7 dB) -> 64,
  // where it equals the 32 x 32 truth bit for bit (measured).
  const nlohmann::json& sc = j["scenes"][0];
  EXPECT_EQ(sc["truth_samples"], 64);
  EXPECT_GE(sc["truth_margin_db"].get<double>(), 10.0);
  double none = 0, msaa = 0, ordered = 0, rgss = 0, msaa16 = 0, csaa4 = 0, csaa2 = 0;
  for (const auto& m : j["scenes"][0]["methods"]) {
    const std::string name = m["method"];
    if (name == "none") none = m["psnr_cpu_db"];
    if (name.rfind("msaa 4", 0) == 0) msaa = m["psnr_cpu_db"];
    if (name == "emulated ordered_grid 4") {
      ordered = m["psnr_cpu_db"];
      EXPECT_EQ(m["edge_grey_levels_cpu"], 1);
      EXPECT_EQ(m["edge_grey_levels_gpu"], 1);
    }
    if (name == "emulated rgss 4") {
      rgss = m["psnr_cpu_db"];
      EXPECT_EQ(m["edge_grey_levels_cpu"], 3);
    }
    if (name == "msaa 16 (cpu)") msaa16 = m["psnr_cpu_db"];
    if (name == "csaa 16/4 (cpu)") csaa4 = m["psnr_cpu_db"];
    if (name == "csaa 16/2 (cpu)") csaa2 = m["psnr_cpu_db"];
    // FLIP (tools/dev installs it; CI has it): a number in [0, 1] on each path that has one.
    EXPECT_TRUE(m["flip_cpu"].is_number()) << name;
    if (m["flip_cpu"].is_number()) {
      EXPECT_GE(m["flip_cpu"].get<double>(), 0.0);
      EXPECT_LE(m["flip_cpu"].get<double>(), 1.0);
    }
    if (m["gpu_ms"].is_null()) {  // CPU-only rows (csaa): no GPU columns
      EXPECT_TRUE(m["parity_max_steps"].is_null()) << name;
      continue;
    }
    EXPECT_LT(m["parity_max_steps"].get<double>(), 1.0) << name;
  }
  // CSAA: the scene's pixels hold at most three surfaces (background, and the two triangles
  // of a quad along its diagonal), so 16 coverage samples with 4 stored colours equal MSAA 16,
  // which beats MSAA 4; with 2 colours the diagonal loses coverage, the edge keeps it: still
  // better than MSAA 4 (measured 43.5 dB vs 47.2 for MSAA 16 and 41.0 for MSAA 4).
  EXPECT_GT(msaa16, msaa + 3.0);
  EXPECT_DOUBLE_EQ(csaa4, msaa16);
  EXPECT_GT(csaa2, msaa);
  EXPECT_LT(csaa2, msaa16);
  // FLIP agrees with PSNR on the ordering of no AA and MSAA 4 on this edge.
  double flipNone = 1, flipMsaa = 1;
  for (const auto& m : j["scenes"][0]["methods"]) {
    if (!m["flip_cpu"].is_number()) continue;
    if (m["method"] == "none") flipNone = m["flip_cpu"];
    if (m["method"] == "msaa 4 (hardware, standard)") flipMsaa = m["flip_cpu"];
  }
  EXPECT_LT(flipMsaa, flipNone);
  // The course's claims on a near-horizontal edge: any AA beats none, RGSS beats the grid.
  EXPECT_GT(msaa, none + 6.0);
  EXPECT_GT(rgss, ordered + 3.0);
}

TEST(AaCli, PatternsAndEmulatedRender) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  fs::remove(dir / "patterns.png");
  const Result p = run(dir, "patterns -o patterns.png");
  EXPECT_EQ(p.code, 0) << p.err;
  EXPECT_TRUE(fs::exists(dir / "patterns.png"));
  const std::string scene = moire::test::sourceDir() + "/scenes/aa_wheel.json";
  fs::remove(dir / "wheel.png");
  const Result e =
      run(dir, "render '" + scene +
                   "' -o wheel.png --set render.aa.samples=4 "
                   "--set render.aa.pattern=rgss --set render.aa.sample_locations=emulated");
  EXPECT_EQ(e.code, 0) << e.err;
  EXPECT_EQ(e.err, "");
  EXPECT_TRUE(fs::exists(dir / "wheel.png"));
  // lavapipe has no VK_EXT_sample_locations: asking for it is one clear message, no output.
  fs::remove(dir / "ext.png");
  const Result x =
      run(dir, "render '" + scene +
                   "' -o ext.png --set render.aa.samples=4 "
                   "--set render.aa.pattern=rgss --set render.aa.sample_locations=extension");
  EXPECT_EQ(x.code, 2);
  EXPECT_NE(x.err.find("render.aa.sample_locations"), std::string::npos) << x.err;
  EXPECT_FALSE(fs::exists(dir / "ext.png"));
  // CSAA is CPU-only: the GPU backend says so, the CPU backend renders it.
  fs::remove(dir / "csaa.png");
  const std::string csaa =
      " --set render.aa.method=csaa --set render.aa.samples=16 "
      "--set render.aa.color_samples=4";
  const Result g = run(dir, "render '" + scene + "' -o csaa.png" + csaa);
  EXPECT_EQ(g.code, 2);
  EXPECT_NE(g.err.find("CPU reference only"), std::string::npos) << g.err;
  EXPECT_FALSE(fs::exists(dir / "csaa.png"));
  const Result c = run(dir, "render '" + scene + "' -o csaa.png --backend cpu" + csaa);
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_TRUE(fs::exists(dir / "csaa.png"));
}

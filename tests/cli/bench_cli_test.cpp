// `moire bench --json` on a tiny configuration, so the benchmark cannot rot: it runs end to end
// on both paths and every section, and its JSON keeps the structure docs/PERFORMANCE.md and
// scripts read. Timings are never asserted (speed is measured by the bench, not by tests); only
// that they are numbers, non-negative, and consistent in kind (a minimum is not above its median).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void expectStats(const json& s, const std::string& what) {
  ASSERT_TRUE(s.is_object()) << what << ": " << s.dump();
  ASSERT_TRUE(s["median"].is_number()) << what;
  ASSERT_TRUE(s["min"].is_number()) << what;
  EXPECT_GE(s["min"].get<double>(), 0.0) << what;
  EXPECT_LE(s["min"].get<double>(), s["median"].get<double>()) << what;
}

}  // namespace

TEST(BenchCli, TinyJsonHasTheDocumentedStructure) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/default.json";
  const auto r =
      moire::test::runMoire(dir,
                            "bench '" + scene +
                                "' --json --size 48x32 --frames 2 --throughput-frames 3 --config "
                                "none_bilinear --config msaa4_fxaa "
                                "--config msaa8 --triangles 1 --triangles 2 --all --startup-runs 1 "
                                "--startup-warm-runs 2 "
                                "--rss-size 48x32 --mip-size 64 --envmap-size 16",
                            "XDG_CACHE_HOME=" + (dir / "cache").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);

  EXPECT_EQ(j["moire_bench"], 1);
  EXPECT_TRUE(j["machine"]["hardware_threads"].is_number());
  EXPECT_TRUE(j["machine"]["load_average"].is_array());
  EXPECT_TRUE(j["device"]["name"].is_string());
  EXPECT_TRUE(j["device"]["timestamps"].is_boolean());
  EXPECT_TRUE(j["device"]["timestamp_period_ns"].is_number());
  EXPECT_GT(j["bandwidth"]["gb_per_s"].get<double>(), 0.0);
  EXPECT_EQ(j["frames"], 2);

  // 2 triangle factors x 1 size x 3 configurations, in that order.
  ASSERT_EQ(j["results"].size(), 6u);
  for (const json& res : j["results"]) {
    const std::string what =
        res["config"].get<std::string>() + " x" + std::to_string(res["triangle_factor"].get<int>());
    EXPECT_EQ(res["scene"], "default") << what;
    EXPECT_EQ(res["width"], 48) << what;
    EXPECT_EQ(res["height"], 32) << what;
    EXPECT_TRUE(res["set"].is_array()) << what;
    if (res["status"] == "skipped") {
      // msaa8 on a device without 8 samples (lavapipe: 1 and 4) says why.
      EXPECT_EQ(res["config"], "msaa8") << what;
      EXPECT_NE(res["reason"].get<std::string>().find("samples"), std::string::npos) << what;
      continue;
    }
    ASSERT_EQ(res["status"], "ok") << what;
    const json& g = res["gpu"];
    EXPECT_EQ(g["frames"], 2) << what;
    expectStats(g["frame_ms"], what + " frame_ms");
    expectStats(g["wall_ms"], what + " wall_ms");
    expectStats(g["latency_ms"], what + " latency_ms");
    // Frames in flight: the count asked for, two in flight, a rate.
    EXPECT_EQ(g["throughput"]["frames"], 3) << what;
    EXPECT_EQ(g["throughput"]["in_flight"], 2) << what;
    EXPECT_GT(g["throughput"]["frames_per_s"].get<double>(), 0.0) << what;
    EXPECT_GT(g["device_memory_peak_bytes"].get<double>(), 0.0) << what;
    EXPECT_GT(g["peak_rss_bytes"].get<double>(), 0.0) << what;
    if (j["device"]["timestamps"].get<bool>()) {
      EXPECT_TRUE(g["passes"].contains("submission")) << what;
      EXPECT_TRUE(g["passes"].contains("geometry")) << what;
      EXPECT_TRUE(g["passes"].contains("mip generation")) << what;
      if (res["config"] == "msaa4_fxaa") {
        EXPECT_TRUE(g["passes"].contains("resolve")) << what;
        EXPECT_TRUE(g["passes"].contains("fxaa")) << what;
        EXPECT_TRUE(g["bandwidth_bound"]["fxaa"]["multiple"].is_number()) << what;
        EXPECT_TRUE(g["bandwidth_bound"]["resolve"]["multiple"].is_number()) << what;
        EXPECT_EQ(res["samples_per_pixel"], 4) << what;
      } else {
        EXPECT_FALSE(g["passes"].contains("resolve")) << what;
        EXPECT_FALSE(g["passes"].contains("fxaa")) << what;
      }
    }
    expectStats(res["cpu"]["ms"], what + " cpu ms");
    EXPECT_TRUE(res["cpu_over_gpu_wall"].is_number()) << what;
  }
  // The x2 rows draw twice the triangles of the x1 rows.
  EXPECT_EQ(j["results"][3]["triangles"].get<size_t>(),
            2 * j["results"][0]["triangles"].get<size_t>());

  const json& sc = j["cpu_scaling"];
  ASSERT_EQ(sc["threads"].size(), 2u);
  EXPECT_TRUE(sc["speedup_2_over_1"].is_number());
  ASSERT_EQ(sc["fit"]["points"].size(), 4u);
  EXPECT_TRUE(sc["fit"]["ns_per_pixel_sample"].is_number());
  EXPECT_TRUE(sc["fit"]["r2"].is_number());

  expectStats(j["startup"]["cold_ms"], "startup cold");
  expectStats(j["startup"]["warm_ms"], "startup warm");
  expectStats(j["startup"]["spirv_cache_only_ms"], "startup spirv only");
  EXPECT_TRUE(j["startup"]["pipeline_cache_written"].get<bool>());
  for (const char* k : {"cold", "warm", "spirv_cache_only"})
    for (const char* phase :
         {"main", "scene_loaded", "renderer_ready", "image_rendered", "image_written", "exit"})
      expectStats(j["startup"][k]["phases_ms"][phase], std::string(k) + " " + phase);
  EXPECT_TRUE(j["startup"]["cold_over_warm_main_to_image"].is_number());
  EXPECT_EQ(j["startup"]["warm_runs"], 2);
  EXPECT_EQ(j["startup"]["target_warm_ms"], 250.0);
  EXPECT_TRUE(j["startup"]["warm_meets_target"].is_boolean());
  // Phases are timed from the fork: each one after the one before, all within the wall time.
  const json& wp = j["startup"]["warm"]["phases_ms"];
  EXPECT_LT(wp["main"]["median"].get<double>(), wp["image_written"]["median"].get<double>());
  EXPECT_LT(wp["image_written"]["median"].get<double>(),
            j["startup"]["warm_ms"]["median"].get<double>());

  EXPECT_GT(j["render_rss"]["gpu"]["peak_rss_bytes"].get<double>(), 0.0);
  EXPECT_GT(j["render_rss"]["cpu"]["peak_rss_bytes"].get<double>(), 0.0);
  EXPECT_EQ(j["mip_generation"]["size"], 64);
  expectStats(j["mip_generation"]["blit"]["ms"], "mip blit");
  expectStats(j["mip_generation"]["compute_box"]["ms"], "mip compute");
  expectStats(j["envmap"]["ms"], "envmap");
}

TEST(BenchCli, UnknownConfigIsAnInputError) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/default.json";
  const auto r = moire::test::runMoire(dir, "bench '" + scene + "' --config nope --no-cpu");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("moire: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--config"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

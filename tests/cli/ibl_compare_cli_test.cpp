// `moire envmap ibl-compare` end to end (docs/techniques/image-based-lighting.md "Against Khronos's
// glTF-IBL-Sampler"), against KTX2 files written here from closed forms:
//  - a constant environment L: every prefiltered level is L and the Lambertian cube L (E / pi =
//    L), so each reported error is ~0 on both paths; a level scaled by 1.1 reports the closed
//    form's relative RMSE, mean ratio 1 / 1.1 and largest difference;
//  - L = 1 + x / 2: the mirror level matches a file holding the sampler's convention (its cube at
//    R_y(90 deg) d holds moire's d, so the file holds 1 - z / 2) and not the unturned one;
//  - a file whose level count is not moire's is refused naming the file and levelCount.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "core/envmap.hpp"
#include "io/envmap_io.hpp"
#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace {

using Radiance = std::function<glm::vec3(int level, glm::vec3 dir)>;

// The direction of texel (x, y) of cube face f of size n, from the Vulkan spec's face table
// ("Cube Map Face Selection"): face (sc, tc, ma) = +X (-z, -y, x), -X (z, -y, x), +Y (x, z, y),
// -Y (x, -z, y), +Z (x, -y, z), -Z (-x, -y, z), sc = 2 s - 1, tc = 2 t - 1 at the texel centre.
glm::vec3 faceDir(int f, int x, int y, int n) {
  const float a = 2.0f * (float(x) + 0.5f) / float(n) - 1.0f;
  const float b = 2.0f * (float(y) + 0.5f) / float(n) - 1.0f;
  const glm::vec3 d[6] = {{1, -b, -a}, {-1, -b, a}, {a, 1, b},
                          {a, -1, -b}, {a, -b, 1},  {-a, -b, -1}};
  return glm::normalize(d[f]);
}

void put(std::vector<uint8_t>& b, size_t at, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) b[at + size_t(i)] = uint8_t(v >> (8 * i));
}

// An R32G32B32A32_SFLOAT KTX2 cube (KTX 2.0 section 3: identifier, header, index, level index,
// levels from the smallest, 16-byte aligned) of `levels` levels from face size n.
void writeKtx2(const fs::path& path, int n, int levels, const Radiance& radiance) {
  const uint8_t id[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
  std::vector<uint8_t> b(80 + 24 * size_t(levels));
  std::memcpy(b.data(), id, 12);
  const uint32_t header[9] = {109, 4, uint32_t(n), uint32_t(n), 0, 0, 6, uint32_t(levels), 0};
  for (int i = 0; i < 9; ++i) put(b, 12 + 4 * size_t(i), header[i], 4);
  for (int l = levels - 1; l >= 0; --l) {
    while (b.size() % 16) b.push_back(0);
    const size_t at = b.size();
    const int s = n >> l;
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < s; ++y)
        for (int x = 0; x < s; ++x) {
          const glm::vec3 c = radiance(l, faceDir(f, x, y, s));
          const float texel[4] = {c.x, c.y, c.z, 1.0f};
          const auto* p = reinterpret_cast<const uint8_t*>(texel);
          b.insert(b.end(), p, p + 16);
        }
    put(b, 80 + 24 * size_t(l), at, 8);
    put(b, 80 + 24 * size_t(l) + 8, b.size() - at, 8);
    put(b, 80 + 24 * size_t(l) + 16, b.size() - at, 8);
  }
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

// A 64 x 32 lat-long map of L(d) at its texel centres (moire's convention, core/envmap.hpp:
// u = 1/2 - atan2(x, z) / 2 pi, v = 1/2 - asin(y) / pi).
void writeLatLong(const fs::path& path, const std::function<glm::vec3(glm::vec3)>& radiance) {
  moire::EnvMap env;
  env.type = moire::EnvMapType::LatLong;
  moire::ImageF img(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const double phi = (0.5 - (x + 0.5) / 64.0) * 2.0 * M_PI,
                   theta = (0.5 - (y + 0.5) / 32.0) * M_PI;
      const glm::vec3 d(float(std::cos(theta) * std::sin(phi)), float(std::sin(theta)),
                        float(std::cos(theta) * std::cos(phi)));
      img.set(x, y, glm::vec4(radiance(d), 1.0f));
    }
  env.faces.push_back(img);
  moire::writeEnvMap(env, path.string());
}

const glm::vec3 kL(0.5f, 1.0f, 2.0f);

}  // namespace

TEST(IblCompareCli, ConstantEnvironmentMatchesAndAPerturbedLevelGivesItsKnownError) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  writeLatLong(dir / "const.exr", [](glm::vec3) { return kL; });
  // 16^2 faces: levels 16, 8, 4 (moire's chain stops at 4 x 4).
  writeKtx2(dir / "spec.ktx2", 16, 3, [](int, glm::vec3) { return kL; });
  writeKtx2(dir / "lambert.ktx2", 8, 1, [](int, glm::vec3) { return kL; });
  writeKtx2(dir / "perturbed.ktx2", 16, 3,
            [](int l, glm::vec3) { return l == 1 ? 1.1f * kL : kL; });

  const auto r = moire::test::runMoire(
      dir,
      "envmap ibl-compare const.exr --ktx2 spec.ktx2 --lambertian lambert.ktx2 "
      "--irradiance-size 8 --samples 16 --path both --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // MOIRE_VALIDATION=1: the GPU bake reports nothing
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["specular"].size(), 3u);
  for (const auto& row : j["specular"])
    for (const char* path : {"cpu", "gpu"}) {
      EXPECT_LT(row[path]["rel_rmse"].get<double>(), 1e-5) << row.dump();
      EXPECT_NEAR(row[path]["mean_ratio"].get<double>(), 1.0, 1e-5) << row.dump();
      EXPECT_LT(row[path]["max_rel"].get<double>(), 1e-5) << row.dump();
    }
  EXPECT_DOUBLE_EQ(j["specular"][2]["roughness"].get<double>(), 1.0);
  ASSERT_EQ(j["lambertian"].size(), 2u);  // the cube and SH9
  // The irradiance cube's quadrature is within 5.2e-4 of pi L (tests/ref/ibl_test.cpp), SH9 exact.
  for (const auto& row : j["lambertian"])
    for (const char* path : {"cpu", "gpu"}) {
      EXPECT_NEAR(row[path]["mean_ratio"].get<double>(), 1.0, 1e-3) << row.dump();
      EXPECT_LT(row[path]["rel_rmse"].get<double>(), 1e-3) << row.dump();
    }

  const auto p = moire::test::runMoire(
      dir, "envmap ibl-compare const.exr --ktx2 perturbed.ktx2 --samples 16 --path cpu --json");
  ASSERT_EQ(p.code, 0) << p.err;
  const nlohmann::json k = nlohmann::json::parse(p.out);
  const auto& lvl1 = k["specular"][1]["cpu"];
  // The file's level 1 is 1.1 L, L = (0.5, 1, 2): per channel the difference is -0.1 L_c, so over
  // the other's mean 1.1 mean(L) the RMS is 0.1 sqrt(mean(L_c^2)) and the largest 0.1 max(L_c).
  const double meanL = (0.5 + 1.0 + 2.0) / 3.0, rmsL = std::sqrt((0.25 + 1.0 + 4.0) / 3.0);
  EXPECT_NEAR(lvl1["rel_rmse"].get<double>(), 0.1 * rmsL / (1.1 * meanL), 1e-5);
  EXPECT_NEAR(lvl1["mean_ratio"].get<double>(), 1.0 / 1.1, 1e-5);
  EXPECT_NEAR(lvl1["max_rel"].get<double>(), 0.1 * 2.0 / (1.1 * meanL), 1e-5);
  EXPECT_LT(k["specular"][0]["cpu"]["rel_rmse"].get<double>(), 1e-5);
}

TEST(IblCompareCli, TheSamplersTurnIsNinetyDegreesAboutY) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  writeLatLong(dir / "ramp.exr", [](glm::vec3 d) { return glm::vec3(1.0f + 0.5f * d.x); });
  // The sampler's cube at R_y(90) d = (d.z, d.y, -d.x) holds moire's 1 + d.x / 2: at its own
  // direction e that is 1 - e.z / 2.
  writeKtx2(dir / "turned.ktx2", 16, 3,
            [](int, glm::vec3 e) { return glm::vec3(1.0f - 0.5f * e.z); });
  const auto turned = moire::test::runMoire(
      dir, "envmap ibl-compare ramp.exr --ktx2 turned.ktx2 --samples 16 --path cpu --json");
  ASSERT_EQ(turned.code, 0) << turned.err;
  const double good =
      nlohmann::json::parse(turned.out)["specular"][0]["cpu"]["rel_rmse"].get<double>();
  EXPECT_LT(good, 0.01);
  const auto unturned = moire::test::runMoire(
      dir,
      "envmap ibl-compare ramp.exr --ktx2 turned.ktx2 --rotate 0 --samples 16 --path cpu "
      "--json");
  ASSERT_EQ(unturned.code, 0) << unturned.err;
  // Unturned, moire's 1 + x / 2 meets 1 - z / 2: the RMS of (x + z) / 2 over the sphere is
  // sqrt(2 / 3) / 2 = 0.41.
  EXPECT_GT(nlohmann::json::parse(unturned.out)["specular"][0]["cpu"]["rel_rmse"].get<double>(),
            0.3);
}

TEST(IblCompareCli, RefusesAFileWithAnotherLevelCount) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  writeLatLong(dir / "const.exr", [](glm::vec3) { return kL; });
  writeKtx2(dir / "two.ktx2", 16, 2, [](int, glm::vec3) { return kL; });
  const auto r =
      moire::test::runMoire(dir, "envmap ibl-compare const.exr --ktx2 two.ktx2 --path cpu");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("two.ktx2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("levelCount"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-mipLevelCount 3"), std::string::npos) << r.err;
}

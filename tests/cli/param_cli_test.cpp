// `moire param stats` and `moire param solve` end to end (docs/techniques/parameterizations.md) on
// the procedural meshes of tools/make_param_meshes.py (scenes/param/). Expected values are derived
// by hand in comments.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string mesh(const std::string& name) {
  // Appended piecewise: GCC 12's -Wrestrict misfires on "'" + std::string (GCC bug 105329).
  std::string quoted(1, '\'');
  quoted += moire::test::sourceDir();
  quoted += "/scenes/param/";
  quoted += name;
  quoted += ".gltf'";
  return quoted;
}

json parse(const moire::test::MoireRun& r) {
  EXPECT_EQ(r.code, 0) << r.err;
  return json::parse(r.out);
}

}  // namespace

TEST(ParamCli, StatsShowSphereAndPlanarMappingDistortion) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  // Latitude-longitude UVs (u = phi/2pi, v = theta/pi) on the unit sphere: the surface moves
  // 2pi sin(theta) per unit u and pi per unit v, so the angle distortion is 2 sin(theta) or its
  // inverse: 1 only at theta = 30 and 150 degrees, ~2 at the equator (the triangles next to it
  // have sin(theta) >= sin(78.75 deg) = 0.98), and area shrinks to ~0 at the poles. No UV set of a
  // sphere is free of distortion (Gauss's theorema egregium); this one is far from it.
  const json s = parse(moire::test::runMoire(
      dir, "param stats " + mesh("sphere") + " --json --heatmap sphere_angle.png"));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_GT(s[0]["angle_max"].get<double>(), 1.9);
  EXPECT_GT(s[0]["angle_mean"].get<double>(), 1.2);
  // Every latitude band gets the same texture area while its surface area is proportional to
  // sin(theta): area distortion ~ (2/pi) / sin(theta), so 2/pi = 0.64 at the equator (the bands
  // next to it and the normalisation without the 64 degenerate pole triangles move it a few
  // percent) and growing toward the poles.
  EXPECT_GT(s[0]["area_min"].get<double>(), 0.6);
  EXPECT_LT(s[0]["area_min"].get<double>(), 0.75);
  EXPECT_GT(s[0]["area_max"].get<double>(), 3.0);
  EXPECT_EQ(s[0]["degenerate"].get<int>(), 64);
  EXPECT_GT(s[0]["stretch_l2"].get<double>(), 1.05);
  EXPECT_TRUE(fs::exists(dir / "sphere_angle.png"));
  // Planar UVs on a height field z = f(x, y): the metric is I + grad f grad f^T, eigenvalues 1
  // and 1 + |grad f|^2, so the angle distortion is sqrt(1 + |grad f|^2). On the bump
  // f = 0.6 exp(-5 r^2), |grad f| peaks at r = 1/sqrt(10): 6/sqrt(10) e^(-1/2) = 1.151, angle
  // distortion 1.524 on that ring and 1 on the flat rim. A triangle's gradient combines edge slopes
  // taken at different points, so on the 24x24 grid the maximum lands near, not exactly on, 1.524:
  // between 1.4 and 1.7.
  const json b =
      parse(moire::test::runMoire(dir, "param stats " + mesh("bumpy_patch") + " --json"));
  EXPECT_GT(b[0]["angle_max"].get<double>(), 1.4);
  EXPECT_LT(b[0]["angle_max"].get<double>(), 1.7);
  EXPECT_EQ(b[0]["flipped"].get<int>(), 0);
}

TEST(ParamCli, SolveLowersDistortionAndWritesALoadableGltf) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  json after;
  for (const std::string method : {"tutte", "harmonic", "lscm"}) {
    const json r =
        parse(moire::test::runMoire(dir, "param solve " + mesh("hemisphere") + " --method " +
                                             method + " --json -o " + method + ".gltf"));
    ASSERT_EQ(r.size(), 1u);
    // The seam column (13 vertices) and 32 of the 33 pole copies join: 13 * 33 - 385 = 44.
    EXPECT_EQ(r[0]["welded_vertices"].get<int>(), 44);
    EXPECT_EQ(r[0]["vertices"].get<int>(), 385);
    after[method] = r[0]["after"];
    EXPECT_EQ(r[0]["after"]["flipped"].get<int>(), 0) << method;
    EXPECT_EQ(r[0]["after"]["degenerate"].get<int>(), 0) << method;
    // The input is the spherical mapping, ~1.5 mean angle distortion (the pole fans make it
    // worse); every solver does better.
    EXPECT_LT(r[0]["after"]["angle_mean"].get<double>(), r[0]["before"]["angle_mean"].get<double>())
        << method;
    EXPECT_TRUE(fs::exists(dir / (method + ".gltf")));
    EXPECT_TRUE(fs::exists(dir / (method + ".bin")));
    // moire's own loader reads what was written, and measures what the solve printed.
    const json back = parse(moire::test::runMoire(dir, "param stats " + method + ".gltf --json"));
    EXPECT_NEAR(back[0]["angle_mean"].get<double>(), r[0]["after"]["angle_mean"].get<double>(),
                // float32 storage of positions and uvs: relative error ~1e-7 per coordinate.
                1e-4);
  }
  EXPECT_LT(after["lscm"]["angle_mean"].get<double>(), after["tutte"]["angle_mean"].get<double>());
  // The written glTF renders (CPU reference, so no device is needed here), also with the
  // --checker texture it references.
  const auto render =
      moire::test::runMoire(dir, "render lscm.gltf --backend cpu --size 32x32 -o lscm.png");
  EXPECT_EQ(render.code, 0) << render.err;
  const auto checker = moire::test::runMoire(
      dir, "param solve " + mesh("bumpy_patch") + " --method lscm --checker 8 -o bump.gltf");
  EXPECT_EQ(checker.code, 0) << checker.err;
  EXPECT_TRUE(fs::exists(dir / "bump_checker.png"));
  const auto renderChecker =
      moire::test::runMoire(dir, "render bump.gltf --backend cpu --size 32x32 -o bump.png");
  EXPECT_EQ(renderChecker.code, 0) << renderChecker.err;
}

TEST(ParamCli, SolveRefusesMeshesThatAreNotDisks) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  struct Case {
    std::string name, reason;
  };
  for (const Case& c : {Case{"sphere", "no boundary: a closed surface of genus 0"},
                        Case{"annulus", "2 boundary loops"}}) {
    const auto r =
        moire::test::runMoire(dir, "param solve " + mesh(c.name) + " --method lscm -o out.gltf");
    EXPECT_EQ(r.code, 2) << c.name;
    EXPECT_EQ(r.err.rfind("moire: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.name + ".gltf: meshes[0].primitives[0]: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.reason), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.gltf"));
    EXPECT_FALSE(fs::exists(dir / "out.bin"));
  }
  // The .gltf cannot be written (a folder has its name): its .bin and checker are removed again.
  fs::create_directories(dir / "taken.gltf");
  const auto taken = moire::test::runMoire(
      dir, "param solve " + mesh("hemisphere") + " --method tutte --checker 4 -o taken.gltf");
  EXPECT_EQ(taken.code, 2);
  EXPECT_NE(taken.err.find("taken.gltf"), std::string::npos) << taken.err;
  EXPECT_FALSE(fs::exists(dir / "taken.bin"));
  EXPECT_FALSE(fs::exists(dir / "taken_checker.png"));
  EXPECT_FALSE(fs::exists(dir / "taken.gltf.tmp"));
  const auto missing = moire::test::runMoire(dir, "param stats nothere.gltf");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nothere.gltf"), std::string::npos) << missing.err;
}

// A real model: ToyCar's "Fabric" primitive (meshes[1], 17605 triangles) is a disk once its seam
// duplicates are welded: the file's 14, and 12 more that the loader makes (the material is
// normal-mapped and the primitive has no TANGENT, so generateTangents splits the vertices whose
// corners disagree on handedness, core/tangents.hpp; the same positions, welded again here).
// LSCM is near conformal on it (a conformal map gives exactly 1; the triangulation leaves a few
// percent) and beats the artist's UVs, which have one flipped triangle.
TEST(ParamCli, LscmOnARealModel) {
  MOIRE_REQUIRE_ASSET(model, "models/ToyCar/glTF/ToyCar.gltf");
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const json r = parse(moire::test::runMoire(
      dir, "param solve '" + model + "' --mesh 1 --method lscm --json -o fabric.gltf"));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0]["welded_vertices"].get<int>(), 14 + 12);
  EXPECT_EQ(r[0]["before"]["flipped"].get<int>(), 1);
  EXPECT_EQ(r[0]["after"]["flipped"].get<int>(), 0);
  EXPECT_LT(r[0]["after"]["angle_mean"].get<double>(), 1.1);
  EXPECT_LT(r[0]["after"]["angle_mean"].get<double>(), r[0]["before"]["angle_mean"].get<double>());
  EXPECT_LT(r[0]["after"]["stretch_l2"].get<double>(), r[0]["before"]["stretch_l2"].get<double>());
  // Mesh 0 of the same file is not a disk: two fans of triangles meet at 13 of its vertices.
  const auto body =
      moire::test::runMoire(dir, "param solve '" + model + "' --mesh 0 --method lscm -o body.gltf");
  EXPECT_EQ(body.code, 2);
  EXPECT_NE(body.err.find("meshes[0].primitives[0]: 13 non-manifold vertex"), std::string::npos)
      << body.err;
}

// `moire envmap ibl-study MAP... [--size N] [--roughness R,R,...] [--converged-samples K]
//  [--json]`: per map, the irradiance (SH9 and cube) and the lit sphere per material and roughness
// against the brute-force integral (ref/ibl_study.hpp; docs/techniques/image-based-lighting.md).
#include "app/ibl_study_cmd.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/envmap_io.hpp"
#include "ref/ibl_study.hpp"

namespace moire {

namespace {

struct Args {
  std::vector<std::string> maps;
  int size = 32;
  std::vector<float> roughness{0.25f, 0.5f, 0.75f, 1.0f};
  int converged = 1024;
  bool json = false;
};
Args g_args;
CLI::App* g_cmd = nullptr;

nlohmann::json toJson(const ref::IblStudyResult& r) {
  nlohmann::json cells = nlohmann::json::array();
  for (const ref::IblStudyCell& c : r.cells)
    cells.push_back({{"material", c.material},
                     {"roughness", c.roughness},
                     {"truth_own", c.truthOwn},
                     {"ibl_sh9", c.ibl},
                     {"ibl_cube", c.iblCube},
                     {"split_sum_converged", c.converged},
                     {"split_sum_rim", c.convergedRim},
                     {"split_sum_centre", c.convergedCentre}});
  return {{"map", r.map},
          {"bake_seconds", r.bakeSeconds},
          {"irradiance",
           {{"sh9_rms", r.irradiance.sh9},
            {"sh9_max", r.irradiance.sh9Max},
            {"cube_rms", r.irradiance.cube},
            {"cube_max", r.irradiance.cubeMax}}},
          {"cells", cells}};
}

void printTable(const ref::IblStudyResult& r) {
  std::printf("%s (CPU bake %.1f s)\n", r.map.c_str(), r.bakeSeconds);
  std::printf(
      "  irradiance vs brute force: SH9 %.2f %% RMS (%.2f %% max), cube %.3f %% RMS "
      "(%.3f %% max)\n",
      100 * r.irradiance.sh9, 100 * r.irradiance.sh9Max, 100 * r.irradiance.cube,
      100 * r.irradiance.cubeMax);
  std::printf("  %-10s %5s %9s %9s %9s %9s %9s %9s\n", "material", "rough", "truth", "SH9", "cube",
              "split", "rim", "centre");
  for (const ref::IblStudyCell& c : r.cells)
    std::printf("  %-10s %5.2f %8.2f%% %8.2f%% %8.2f%% %8.2f%% %8.2f%% %8.2f%%\n",
                c.material.c_str(), c.roughness, 100 * c.truthOwn, 100 * c.ibl, 100 * c.iblCube,
                100 * c.converged, 100 * c.convergedRim, 100 * c.convergedCentre);
}

}  // namespace

void addEnvmapIblStudy(CLI::App* envmap) {
  auto* c = envmap->add_subcommand(
      "ibl-study",
      "Precomputed environment lighting (render.environment.lighting) vs a brute-force integral "
      "of the rendering equation over the map, on a sphere per material and roughness");
  c->add_option("maps", g_args.maps, "Environment maps (any type readEnvMap reads)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--size", g_args.size, "The sphere image is N x N (default 32)")
      ->check(CLI::Range(4, 512));
  c->add_option("--roughness", g_args.roughness, "Roughness values, comma separated")
      ->delimiter(',')
      ->check(CLI::Range(0.05, 1.0));
  c->add_option("--converged-samples", g_args.converged,
                "GGX samples of the converged split sum (its approximation alone; default 1024)")
      ->check(CLI::Range(1, 65536));
  c->add_flag("--json", g_args.json, "Print the tables as JSON");
  g_cmd = c;
}

bool envmapIblStudySelected() {
  return g_cmd && *g_cmd;
}

int runEnvmapIblStudy() {
  ref::IblStudyOptions o;
  o.size = g_args.size;
  o.roughness = g_args.roughness;
  o.convergedSamples = g_args.converged;
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& path : g_args.maps) {
    const EnvMap env = readEnvMap(path);
    const ref::IblStudyResult r =
        ref::runIblStudy(env, std::filesystem::path(path).filename().string(), o);
    if (g_args.json)
      out.push_back(toJson(r));
    else
      printTable(r);
  }
  if (g_args.json) std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace moire

// `moire envmap ibl-compare MAP --ktx2 SPECULAR.ktx2 [--lambertian DIFFUSE.ktx2]
//  [--path cpu|gpu|both] [--samples N] [--source-size N] [--irradiance-size N] [--rotate DEG]
//  [--flip-y] [--orientations] [--json]`: bakes MAP with moire (core/ibl.hpp) at the other tool's
// face size and level count, and prints per mip level the difference of moire's specular level
// from the file's level (docs/techniques/image-based-lighting.md "Against Khronos's
// glTF-IBL-Sampler"); with --lambertian, moire's irradiance (cube and SH9) over pi against the
// file's diffuse cube.
#include "app/ibl_compare_cmd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/ibl.hpp"
#include "gpu/ibl_gpu.hpp"
#include "io/envmap_io.hpp"
#include "io/ktx2_reader.hpp"
#include "ref/envmap.hpp"
#include "ref/ibl.hpp"

namespace moire {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Args {
  std::string map, ktx2, lambertian, path = "both";
  int samples = 128;
  int sourceSize = 0;  // 0: the file's face size (the sampler filters a source of its output size)
  int irradianceSize = 32;
  // The glTF-IBL-Sampler's lat-long convention puts the panorama's centre column at +x where
  // moire's is at +z (docs/techniques/image-based-lighting.md): its cube at R_y(90 deg) d holds
  // what moire's holds at d. Measured by --orientations on the Poly Haven maps.
  float rotateDeg = 90.0f;
  bool flipY = false;
  bool orientations = false;
  bool json = false;
};
Args g_args;
CLI::App* g_cmd = nullptr;

// The direction of the other tool's cube that corresponds to moire's direction d: turned by
// `deg` about +y (right-handed: +z goes to +x at 90), then y negated when `flipY`.
glm::vec3 toOther(glm::vec3 d, float deg, bool flipY) {
  const double t = double(deg) * kPi / 180.0;
  const float c = float(std::cos(t)), s = float(std::sin(t));
  glm::vec3 r(c * d.x + s * d.z, d.y, -s * d.x + c * d.z);
  if (flipY) r.y = -r.y;
  return r;
}

// The texel of `cube` whose square holds `dir` (no filtering: a 90-degree turn or a flip maps a
// cube's texel centres onto texel centres, so equal sizes compare texel by texel).
glm::vec4 nearestTexel(const EnvMap& cube, glm::vec3 dir) {
  const ref::CubeCoord c = ref::cubeCoord(dir);
  const int n = cube.faces[0].width;
  const int x = std::clamp(int(std::floor(c.st.x * float(n))), 0, n - 1);
  const int y = std::clamp(int(std::floor(c.st.y * float(n))), 0, n - 1);
  return cube.faces[static_cast<size_t>(c.face)].at(x, y);
}

// One level's difference, every texel weighted by its solid angle (an integral over the sphere,
// not over the faces' texels). relRmse: the RMS of the per-channel difference over the other's
// mean; meanRatio: moire's mean over the other's; maxRel: the largest per-channel |difference|
// over the other's mean.
struct Diff {
  double relRmse = 0.0, meanRatio = 0.0, maxRel = 0.0;
};

Diff compareCube(const EnvMap& mine, const EnvMap& other, double scale, bool nearest) {
  const int n = mine.faces[0].width;
  const bool sameSize = other.faces[0].width == n;
  double w = 0.0, sq = 0.0, sumMine = 0.0, sumOther = 0.0, maxAbs = 0.0;
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const glm::vec3 d = ref::envTexelDir(EnvMapType::Cube, f, x, y, {n, n}, {});
        const glm::vec3 od = toOther(d, g_args.rotateDeg, g_args.flipY);
        const glm::vec4 o =
            nearest && sameSize ? nearestTexel(other, od) : ref::sampleEnv(other, od);
        const glm::vec4 m = mine.faces[static_cast<size_t>(f)].at(x, y) * float(scale);
        const double omega = ref::cubeTexelSolidAngle(x, y, n);
        for (int c = 0; c < 3; ++c) {
          const double diff = double(m[c]) - double(o[c]);
          sq += omega * diff * diff;
          sumMine += omega * m[c];
          sumOther += omega * o[c];
          maxAbs = std::max(maxAbs, std::abs(diff));
        }
        w += 3.0 * omega;
      }
  const double meanOther = sumOther / w;
  return {std::sqrt(sq / w) / meanOther, sumMine / sumOther, maxAbs / meanOther};
}

// The SH9 irradiance as a cube of `size`, to compare as a map.
EnvMap shCube(const std::array<glm::vec3, 9>& sh, int size) {
  EnvMap out;
  out.type = EnvMapType::Cube;
  out.faces.assign(6, ImageF(size, size));
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        out.faces[static_cast<size_t>(f)].set(
            x, y,
            glm::vec4(ref::shIrradiance(
                          sh, ref::envTexelDir(EnvMapType::Cube, f, x, y, {size, size}, {})),
                      1.0f));
  return out;
}

// The solid-angle weighted mean radiance (rgb averaged) of a lat-long or cube map: what every
// prefiltered level keeps (a normalized filter moves energy, it does not make or lose it). A
// lat-long row spans latitudes theta0..theta1, solid angle (sin theta1 - sin theta0) dphi.
std::optional<double> mapMean(const EnvMap& env) {
  if (env.type != EnvMapType::LatLong && env.type != EnvMapType::Cube) return std::nullopt;
  double sum = 0.0, w = 0.0;
  for (size_t f = 0; f < env.faces.size(); ++f) {
    const ImageF& img = env.faces[f];
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const double omega = env.type == EnvMapType::Cube
                                 ? ref::cubeTexelSolidAngle(x, y, img.width)
                                 : std::sin(kPi * (0.5 - double(y) / img.height)) -
                                       std::sin(kPi * (0.5 - double(y + 1) / img.height));
        const glm::vec4 c = img.at(x, y);
        sum += omega * (double(c.x) + c.y + c.z) / 3.0;
        w += omega;
      }
  }
  return sum / w;
}

nlohmann::json toJson(const Diff& d) {
  return {{"rel_rmse", d.relRmse}, {"mean_ratio", d.meanRatio}, {"max_rel", d.maxRel}};
}

std::string cell(const std::optional<Diff>& d) {
  if (!d) return "| — | — | — ";
  char buf[96];
  std::snprintf(buf, sizeof buf, "| %.2f %% | %.4f | %.1f %% ", 100 * d->relRmse, d->meanRatio,
                100 * d->maxRel);
  return buf;
}

const char* formatName(uint32_t f) {
  return f == kVkFormatR32G32B32A32Sfloat ? "R32G32B32A32_SFLOAT" : "R16G16B16A16_SFLOAT";
}

struct Bakes {
  std::optional<IblMaps> cpu, gpu;
};

Bakes bake(const EnvMap& env, const IblSettings& s) {
  Bakes b;
  if (g_args.path != "gpu")
    b.cpu = ref::bakeIbl(env, s, int(std::max(1u, std::thread::hardware_concurrency())));
  if (g_args.path != "cpu") {
    GpuIblBaker gpu;
    b.gpu = gpu.bake(env, s);
  }
  return b;
}

// --orientations: level 0 (the mirror level: the source itself) and the last level of moire's
// CPU bake against the file under the four turns about +y, with and without a y flip; the
// convention is the one with the smallest difference.
void printOrientations(const IblMaps& m, const Ktx2Cube& k, nlohmann::json& out) {
  const Args saved = g_args;
  for (int flip = 0; flip < 2; ++flip)
    for (int deg = 0; deg < 360; deg += 90) {
      g_args.rotateDeg = float(deg);
      g_args.flipY = flip != 0;
      const Diff d0 = compareCube(m.specular[0], k.levels[0], 1.0, true);
      const Diff dl = compareCube(m.specular.back(), k.levels.back(), 1.0, true);
      if (g_args.json)
        out["orientations"].push_back({{"rotate_deg", deg},
                                       {"flip_y", flip != 0},
                                       {"level0", toJson(d0)},
                                       {"last_level", toJson(dl)}});
      else
        std::printf("| %3d | %-3s | %.2f %% | %.2f %% |\n", deg, flip ? "yes" : "no",
                    100 * d0.relRmse, 100 * dl.relRmse);
    }
  g_args = saved;
}

}  // namespace

void addEnvmapIblCompare(CLI::App* envmap) {
  auto* c = envmap->add_subcommand(
      "ibl-compare",
      "Precomputed environment lighting (render.environment.lighting) against another tool's "
      "prefiltered KTX2 cube maps (the Khronos glTF-IBL-Sampler's), per mip level");
  c->add_option("map", g_args.map, "Environment map (any type readEnvMap reads)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--ktx2", g_args.ktx2,
                "The other tool's specular (GGX) cube: KTX2, R32G32B32A32_SFLOAT or "
                "R16G16B16A16_SFLOAT, its face size and level count are moire's settings")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--lambertian", g_args.lambertian,
                "The other tool's diffuse (Lambertian) cube, compared with moire's irradiance / pi")
      ->check(CLI::ExistingFile);
  c->add_option("--path", g_args.path, "cpu, gpu or both (default)")
      ->check(CLI::IsMember({"cpu", "gpu", "both"}));
  c->add_option("--samples", g_args.samples, "moire's GGX samples per texel (default 128)")
      ->check(CLI::Range(1, 65536));
  c->add_option("--source-size", g_args.sourceSize,
                "moire's source cube face size (default: the file's face size)")
      ->check(CLI::Range(4, 4096));
  c->add_option("--irradiance-size", g_args.irradianceSize,
                "moire's irradiance cube face size (default 32)")
      ->check(CLI::Range(1, 1024));
  c->add_option("--rotate", g_args.rotateDeg,
                "Compare moire's direction d with the file's R_y(DEG) d (default 90: the "
                "sampler's panorama convention)");
  c->add_flag("--flip-y", g_args.flipY, "Also negate y when reading the file");
  c->add_flag("--orientations", g_args.orientations,
              "Only print level 0 and the last level under the 8 turns/flips (CPU bake)");
  c->add_flag("--json", g_args.json, "Print the table as JSON");
  g_cmd = c;
}

bool envmapIblCompareSelected() {
  return g_cmd && *g_cmd;
}

int runEnvmapIblCompare() {
  const Ktx2Cube spec = readKtx2Cube(g_args.ktx2);
  const int size = spec.levels[0].faces[0].width;
  IblSettings s;
  s.specularSize = size;
  s.sourceSize = g_args.sourceSize > 0 ? g_args.sourceSize : size;
  s.specularSamples = g_args.samples;
  s.irradianceSize = g_args.irradianceSize;
  const int levels = iblSpecularLevels(size);
  if (int(spec.levels.size()) != levels)
    throw InputError(g_args.ktx2, "levelCount",
                     std::to_string(spec.levels.size()) + " levels; moire's chain of a " +
                         std::to_string(size) + "^2 face has " + std::to_string(levels) +
                         " (down to 4 x 4: run the sampler with -mipLevelCount " +
                         std::to_string(levels) + ")");
  std::optional<Ktx2Cube> diffuse;
  if (!g_args.lambertian.empty()) diffuse = readKtx2Cube(g_args.lambertian);
  const EnvMap env = readEnvMap(g_args.map);
  if (g_args.orientations) g_args.path = "cpu";
  const Bakes b = bake(env, s);

  const std::string mapName = std::filesystem::path(g_args.map).filename().string();
  nlohmann::json out = {{"map", mapName},
                        {"ktx2", std::filesystem::path(g_args.ktx2).filename().string()},
                        {"vk_format", formatName(spec.vkFormat)},
                        {"face_size", size},
                        {"levels", levels},
                        {"samples", s.specularSamples},
                        {"source_size", s.sourceSize},
                        {"rotate_deg", g_args.rotateDeg},
                        {"flip_y", g_args.flipY}};
  if (g_args.orientations) {
    if (!g_args.json)
      std::printf("| turn (deg) | flip y | level 0 | level %d |\n|---|---|---|---|\n", levels - 1);
    printOrientations(*b.cpu, spec, out);
    if (g_args.json) std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  // Level 0's mean over the map's: how much energy each tool's source keeps.
  if (const std::optional<double> mean = mapMean(env)) {
    const double mine = b.cpu ? *mapMean(b.cpu->specular[0]) : *mapMean(b.gpu->specular[0]);
    const double other = *mapMean(spec.levels[0]);
    out["level0_mean_over_map_mean"] = {{"moire", mine / *mean}, {"file", other / *mean}};
    if (!g_args.json)
      std::printf("level 0 mean over the map's mean: moire %.4f, the file %.4f\n", mine / *mean,
                  other / *mean);
  }
  if (!g_args.json)
    std::printf(
        "%s against %s (%s, %d levels of %d^2 down to 4^2; moire: %d samples, source %d^2; the "
        "file read at R_y(%g deg) d%s)\n\n| level | face | roughness | CPU rel. RMSE | CPU mean "
        "ratio | CPU max | GPU rel. RMSE | GPU mean ratio | GPU max |\n|---|---|---|---|---|---|"
        "---|---|---|\n",
        mapName.c_str(), g_args.ktx2.c_str(), formatName(spec.vkFormat), levels, size,
        s.specularSamples, s.sourceSize, double(g_args.rotateDeg),
        g_args.flipY ? ", y flipped" : "");
  for (int l = 0; l < levels; ++l) {
    const auto li = static_cast<size_t>(l);
    std::optional<Diff> cpu, gpu;
    if (b.cpu) cpu = compareCube(b.cpu->specular[li], spec.levels[li], 1.0, true);
    if (b.gpu) gpu = compareCube(b.gpu->specular[li], spec.levels[li], 1.0, true);
    nlohmann::json row = {{"level", l},
                          {"face_size", spec.levels[li].faces[0].width},
                          {"roughness", iblLevelRoughness(l, levels)}};
    if (cpu) row["cpu"] = toJson(*cpu);
    if (gpu) row["gpu"] = toJson(*gpu);
    out["specular"].push_back(row);
    if (!g_args.json)
      std::printf("| %d | %d | %.2f %s%s|\n", l, spec.levels[li].faces[0].width,
                  iblLevelRoughness(l, levels), cell(cpu).c_str(), cell(gpu).c_str());
  }
  if (diffuse) {
    // Irradiance E against the file's diffuse cube, moire's E scaled by 1 / pi: the sampler's
    // Lambertian filter averages cosine-distributed samples of L, which is E / pi (its mean ratio
    // in this table is the check of that convention).
    const EnvMap& other = diffuse->levels[0];
    if (!g_args.json)
      std::printf(
          "\nIrradiance / pi against %s (%d^2; moire's cube %d^2, bilinear reads of the "
          "file)\n\n| moire | CPU rel. RMSE | CPU mean ratio | CPU max | GPU rel. RMSE | "
          "GPU mean ratio | GPU max |\n|---|---|---|---|---|---|---|\n",
          g_args.lambertian.c_str(), other.faces[0].width, s.irradianceSize);
    for (const char* kind : {"cube", "sh9"}) {
      std::optional<Diff> cpu, gpu;
      const bool cube = std::string(kind) == "cube";
      const auto of = [&](const IblMaps& m) {
        return compareCube(cube ? m.irradiance : shCube(m.sh, s.irradianceSize), other, 1.0 / kPi,
                           false);
      };
      if (b.cpu) cpu = of(*b.cpu);
      if (b.gpu) gpu = of(*b.gpu);
      nlohmann::json row = {{"irradiance", kind}};
      if (cpu) row["cpu"] = toJson(*cpu);
      if (gpu) row["gpu"] = toJson(*gpu);
      out["lambertian"].push_back(row);
      if (!g_args.json) std::printf("| %s %s%s|\n", kind, cell(cpu).c_str(), cell(gpu).c_str());
    }
  }
  if (g_args.json) std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace moire

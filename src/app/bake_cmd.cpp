#include "app/bake_cmd.hpp"

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/envmap_io.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "ref/lightmap_bake.hpp"

namespace moire {

namespace fs = std::filesystem;

namespace {

struct Options {
  std::string scene, output, mode = "ao", material, env;
  int size = 128, samples = 64, dilate = 2, threads = 0;
  std::optional<int> texcoord;
  uint64_t seed = 1;
  double distance = 0.0;
  std::vector<double> sky{1.0, 1.0, 1.0};
  std::vector<std::string> overrides;
};
Options g_opt;
CLI::App* g_bake = nullptr;
CLI::App* g_lightmap = nullptr;

// The material to bake: --material by name, else the only material with a lightmap block, else
// the only material.
int chooseMaterial(const Scene& scene, const std::string& file) {
  std::string names;
  for (const Material& m : scene.materials)
    names += (names.empty() ? "" : ", ") + ("\"" + m.name + "\"");
  if (!g_opt.material.empty()) {
    for (size_t i = 0; i < scene.materials.size(); ++i)
      if (scene.materials[i].name == g_opt.material) return static_cast<int>(i);
    throw InputError(file, "--material",
                     "no material named \"" + g_opt.material + "\" (the scene has " +
                         (names.empty() ? std::string("none") : names) + ")");
  }
  int found = -1, count = 0;
  for (size_t i = 0; i < scene.materials.size(); ++i)
    if (scene.materials[i].lightmap.enabled) {
      found = static_cast<int>(i);
      ++count;
    }
  if (count == 1) return found;
  if (count == 0 && scene.materials.size() == 1) return 0;
  throw InputError(file, "--material",
                   std::string(count == 0 ? "no material has a lightmap block"
                                          : "several materials have a lightmap block") +
                       "; choose one with --material (the scene has " +
                       (names.empty() ? std::string("none") : names) + ")");
}

int runBake() {
  const fs::path out(g_opt.output);
  const std::string ext = out.extension().string();
  if (ext != ".exr" && ext != ".png")
    throw InputError(g_opt.output, "-o",
                     "unsupported light-map format '" + ext + "' (use .exr: linear float)");
  const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  if (!fs::is_directory(dir))
    throw InputError(g_opt.output, "-o", "output folder '" + dir.string() + "' does not exist");
  if (g_opt.sky.size() != 3 || g_opt.sky[0] < 0 || g_opt.sky[1] < 0 || g_opt.sky[2] < 0)
    throw InputError("", "--sky", "expected three numbers >= 0 (r,g,b linear)");

  const SceneFile sf = loadSceneOrGltf(g_opt.scene, g_opt.overrides);
  const std::string from = sf.path.empty() ? sf.gltfPath : sf.path;
  if (std::error_code ec; !sf.path.empty() && !fs::exists(sf.gltfPath, ec))
    throw InputError(sf.path, "gltf", "\"" + sf.gltfPath + "\": file not found");
  const Scene scene = loadSceneGltf(sf);

  ref::BakeOptions o;
  o.file = from;
  o.material = chooseMaterial(scene, from);
  const Material& mat = scene.materials[static_cast<size_t>(o.material)];
  o.texcoord = g_opt.texcoord ? *g_opt.texcoord : mat.lightmap.enabled ? mat.lightmap.texcoord : 1;
  o.size = g_opt.size;
  o.samples = g_opt.samples;
  o.mode = g_opt.mode == "irradiance" ? ref::BakeMode::Irradiance : ref::BakeMode::Ao;
  o.seed = g_opt.seed;
  o.maxDistance = static_cast<float>(g_opt.distance);
  o.dilate = g_opt.dilate;
  o.threads = g_opt.threads;
  o.sky = glm::vec3(g_opt.sky[0], g_opt.sky[1], g_opt.sky[2]);
  // irradiance: --env, else the scene file's render.environment map, else the constant --sky.
  EnvMap env;
  if (!g_opt.env.empty()) {
    if (o.mode != ref::BakeMode::Irradiance)
      throw InputError(g_opt.env, "--env", "an environment map needs --mode irradiance");
    env = readEnvMap(g_opt.env);
    o.env = &env;
  } else if (o.mode == ref::BakeMode::Irradiance && sf.settings.environment.map) {
    o.env = sf.settings.environment.map.get();
    o.envIntensity = sf.settings.environment.intensity;
  }
  const ref::BakeResult r = ref::bakeLightmap(scene, o);
  writeImage(r.image, g_opt.output);  // temporary file + rename
  std::cout << "moire: baked " << g_opt.output << ": " << o.size << "x" << o.size << ", material \""
            << mat.name << "\", TEXCOORD_" << o.texcoord << ", " << g_opt.mode << ", "
            << r.raysPerTexel << " rays per texel";
  if (o.mode == ref::BakeMode::Ao) std::cout << ", distance " << r.maxDistance;
  std::cout << "; " << r.triangles << " triangles, " << r.covered << " texels covered, "
            << r.dilated << " dilated\n";
  return 0;
}

}  // namespace

void addBakeCommand(CLI::App& app) {
  g_bake = app.add_subcommand("bake", "Precompute lighting into textures (light maps)");
  g_bake->require_subcommand(1);
  g_lightmap = g_bake->add_subcommand(
      "lightmap",
      "Bake ambient occlusion or environment irradiance over a material's UV set with the CPU "
      "ray caster");
  auto* l = g_lightmap;
  l->add_option("scene", g_opt.scene, "Scene file (.json) or glTF (.gltf, .glb)")->required();
  l->add_option("-o,--output", g_opt.output, "Light map to write (.exr: linear float)")->required();
  l->add_option("--size", g_opt.size, "Texels per side (default 128)")->check(CLI::Range(1, 8192));
  l->add_option("--samples", g_opt.samples,
                "Rays per texel (an nx x ny stratified grid, nx = round(sqrt(N)); default 64)")
      ->check(CLI::Range(1, 65536));
  l->add_option("--mode", g_opt.mode, "ao (ambient occlusion) or irradiance (from the sky/env)")
      ->check(CLI::IsMember({"ao", "irradiance"}));
  l->add_option("--material", g_opt.material,
                "Material to bake (default: the only one with a lightmap block)");
  l->add_option("--texcoord", g_opt.texcoord,
                "UV set (default: the material's lightmap.texcoord, else 1)")
      ->check(CLI::IsMember({0, 1}));
  l->add_option("--seed", g_opt.seed, "Seed of the random ray directions (default 1)");
  l->add_option("--distance", g_opt.distance,
                "ao: occluders farther than this do not count (default or 0: a quarter of the "
                "scene's bounding-box diagonal)")
      ->check(CLI::NonNegativeNumber);
  l->add_option("--dilate", g_opt.dilate, "Texels of dilation around each triangle (default 2)")
      ->check(CLI::Range(0, 64));
  l->add_option("--env", g_opt.env,
                "irradiance: environment map seen by rays that miss (default: the scene file's "
                "render.environment.map, else --sky)");
  l->add_option("--sky", g_opt.sky, "irradiance without --env: constant sky radiance r,g,b")
      ->delimiter(',')
      ->expected(3);
  l->add_option("--threads", g_opt.threads, "Threads (0: all cores; the result is the same)")
      ->check(CLI::NonNegativeNumber);
  l->add_option("--set", g_opt.overrides, "Override a scene-file field: key=value (repeatable)");
}

int runBakeCommand() {
  if (!g_bake || !*g_bake) return -1;
  if (g_lightmap && *g_lightmap) return runBake();
  return -1;
}

}  // namespace moire

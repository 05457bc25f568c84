// `moire envmap convert IN --to TYPE [--from TYPE] [--size N] [--lod L] [--backend gpu|cpu]
//  -o OUT`.
#include "app/envmap_cmd.hpp"
#include "app/envmap_study_cmd.hpp"
#include "app/ibl_compare_cmd.hpp"
#include "app/ibl_study_cmd.hpp"

#include <iostream>
#include <optional>
#include <string>

#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "gpu/envmap_gpu.hpp"
#include "io/envmap_io.hpp"
#include "ref/envmap.hpp"

namespace moire {

namespace {

struct ConvertArgs {
  std::string input, output, to, from, backend = "cpu";
  int size = 0;
  float lod = 0.0f;
};
ConvertArgs g_convert;
CLI::App* g_convertCmd = nullptr;

EnvMapType parseType(const std::string& s, const std::string& flag) {
  EnvMapType t;
  if (!parseEnvMapType(s, t))
    throw InputError("", flag, "'" + s + "' is not a map type (latlong, sphere, cube, paraboloid)");
  return t;
}

// A face size that keeps the input's angular resolution: about the input's texels per 90 degrees.
int defaultSize(const EnvMap& in, EnvMapType to) {
  const int w = in.faces[0].width;
  int perQuarter = 0;  // texels across 90 degrees of the input
  switch (in.type) {
    case EnvMapType::LatLong:
      perQuarter = w / 4;
      break;
    case EnvMapType::Cube:
      perQuarter = w;
      break;
    case EnvMapType::Sphere:
      perQuarter = w / 4;
      break;
    case EnvMapType::Paraboloid:
      perQuarter = w / 2;
      break;
  }
  perQuarter = std::max(perQuarter, 1);
  switch (to) {
    case EnvMapType::LatLong:
      return 2 * perQuarter;  // height spans 180 degrees
    case EnvMapType::Cube:
      return perQuarter;
    case EnvMapType::Sphere:
      return 4 * perQuarter;
    case EnvMapType::Paraboloid:
      return 2 * perQuarter;
  }
  return perQuarter;
}

int runConvert(const ConvertArgs& a) {
  const EnvMapType to = parseType(a.to, "--to");
  std::optional<EnvMapType> from;
  if (!a.from.empty()) from = parseType(a.from, "--from");
  const EnvMap in = readEnvMap(a.input, from);
  const int size = a.size > 0 ? a.size : defaultSize(in, to);
  EnvMap out;
  if (a.backend == "gpu") {
    // shaders/envmap_convert.comp; validation follows MOIRE_VALIDATION as for render.
    GpuEnvmapConverter gpu;
    out = gpu.convert(in, to, size, {}, a.lod);
  } else {
    out = ref::convertEnvLod(in, to, size, a.lod);
  }
  writeEnvMap(out, a.output);
  std::cout << a.output << "\n";
  return 0;
}

}  // namespace

CLI::App* addEnvmapCommand(CLI::App& app) {
  auto* env = app.add_subcommand("envmap", "Environment maps: convert between parameterizations");
  env->require_subcommand(1);
  auto* c = env->add_subcommand("convert", "Convert an environment map to another map type");
  c->add_option("input", g_convert.input,
                "Input map (.exr, .hdr, .png; a path with {face} for six cube faces)")
      ->required();
  c->add_option("--to", g_convert.to, "latlong, sphere, cube or paraboloid")
      ->required()
      ->check(CLI::IsMember(enumNames(EnvMapType{})));
  c->add_option("--from", g_convert.from,
                "Input map type (default: from the OpenEXR envmap attribute, else the shape)")
      ->check(CLI::IsMember(enumNames(EnvMapType{})));
  c->add_option("--size", g_convert.size,
                "Face size in texels (lat-long: height; default: the input's resolution)")
      ->check(CLI::PositiveNumber);
  c->add_option("--lod", g_convert.lod,
                "Read the input at this mip LOD (trilinear; 0, the default: no blur)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--backend", g_convert.backend,
                "cpu (the reference, default) or gpu (a compute shader)")
      ->check(CLI::IsMember({"gpu", "cpu"}));
  c->add_option("-o,--output", g_convert.output,
                "Output (.exr, .hdr, .png; cube: {face} -> six files, .exr -> OpenEXR's cube "
                "layout, else a horizontal cross)")
      ->required();
  g_convertCmd = c;
  addEnvmapErrorStudy(env);  // moire envmap error-study (app/envmap_study_cmd.cpp)
  addEnvmapIblStudy(env);    // moire envmap ibl-study (app/ibl_study_cmd.cpp)
  addEnvmapIblCompare(env);  // moire envmap ibl-compare (app/ibl_compare_cmd.cpp)
  return env;
}

int runEnvmapCommand() {
  if (g_convertCmd && *g_convertCmd) return runConvert(g_convert);
  if (envmapErrorStudySelected()) return runEnvmapErrorStudy();
  if (envmapIblStudySelected()) return runEnvmapIblStudy();
  if (envmapIblCompareSelected()) return runEnvmapIblCompare();
  throw InputError("", "envmap", "no envmap subcommand given");
}

}  // namespace moire

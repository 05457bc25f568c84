#include "io/procedural_block.hpp"

#include <algorithm>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/field_schema.hpp"

namespace moire {

namespace {

using json = nlohmann::json;
using namespace schema;
using Entry = schema::Field<ProceduralTexture>;

glm::vec3 vec3Of(const json& v) {
  return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
}

// The block's table (io/field_schema.hpp), with the patterns that read each field.
const std::vector<Entry>& fields() {
  static const std::vector<Entry> f = {
      {"pattern", Type::String, kRequired, names<ProceduralPattern>(),
       "Which pattern (required): see docs/techniques/procedural-textures.md.",
       [](ProceduralTexture& p, const json& v) { p.pattern = enumOf<ProceduralPattern>(v); }, ""},
      {"filter", Type::String, dflt("none"), names<ProceduralFilter>(),
       "none: the pattern at the shading point; analytic: checker / stripes box-filtered over "
       "the pixel footprint's bounding box, noise octaves faded out below the footprint's Nyquist "
       "limit.",
       [](ProceduralTexture& p, const json& v) { p.filter = enumOf<ProceduralFilter>(v); }, ""},
      {"space", Type::String, dflt("uv"), names<ProceduralSpace>(),
       "The coordinate: the base colour's texture coordinate (after its texture transform), or "
       "the object-space position.",
       [](ProceduralTexture& p, const json& v) { p.space = enumOf<ProceduralSpace>(v); }, ""},
      {"scale", Type::Number, dflt(8.0), openClosed(0, 65536),
       "Checker cells, stripe periods or noise lattice cells per unit of the coordinate.",
       [](ProceduralTexture& p, const json& v) { p.scale = v.get<float>(); }, ""},
      {"offset", Type::Vec3, dflt({0.0, 0.0, 0.0}), closed(-65536, 65536),
       "Added to the scaled coordinate, in cells (e.g. 0.5 keeps a cell edge off a plane).",
       [](ProceduralTexture& p, const json& v) { p.offset = vec3Of(v); }, ""},
      {"duty", Type::Number, dflt(0.5), open(0, 1),
       "Fraction of each stripe period drawn in color_a (along the coordinate's first axis).",
       [](ProceduralTexture& p, const json& v) { p.duty = v.get<float>(); }, "stripes"},
      {"octaves", Type::Int, dflt(6), closed(1, 12), "Octaves of value noise summed.",
       [](ProceduralTexture& p, const json& v) { p.octaves = v.get<int>(); }, "noise"},
      {"lacunarity", Type::Number, dflt(2.0), closed(1.25, 4), "Frequency ratio of octaves.",
       [](ProceduralTexture& p, const json& v) { p.lacunarity = v.get<float>(); }, "noise"},
      {"gain", Type::Number, dflt(0.5), openClosed(0, 1), "Amplitude ratio of octaves.",
       [](ProceduralTexture& p, const json& v) { p.gain = v.get<float>(); }, "noise"},
      {"seed", Type::Int, dflt(1), closed(0, 1000000), "Seed of the noise lattice.",
       [](ProceduralTexture& p, const json& v) { p.seed = static_cast<uint32_t>(v.get<int>()); },
       "noise"},
      {"color_a", Type::Vec3, dflt({0.9, 0.9, 0.9}), closed(0, 1),
       "Linear RGB: even checker cells, the duty part of a stripe, noise value 0.",
       [](ProceduralTexture& p, const json& v) { p.colorA = vec3Of(v); }, ""},
      {"color_b", Type::Vec3, dflt({0.05, 0.05, 0.05}), closed(0, 1),
       "Linear RGB: odd checker cells, the rest of a stripe, noise value 1.",
       [](ProceduralTexture& p, const json& v) { p.colorB = vec3Of(v); }, ""},
  };
  return f;
}

bool patternUses(const Entry& f, ProceduralPattern p) {
  return std::string(f.usedBy).empty() || f.usedBy == std::string(toString(p));
}

}  // namespace

ProceduralTexture parseProceduralBlock(const json& block, const std::string& file,
                                       const std::string& field) {
  const Fail fail = blockFail(file, field);
  ProceduralTexture p;
  read(fields(), block, p, fail);
  // A field the pattern does not read is refused, so a misplaced setting is never ignored.
  for (const Entry& f : fields())
    if (block.contains(f.path) && !patternUses(f, p.pattern))
      raise(fail, f.path,
            std::string("is not used by pattern ") + toString(p.pattern) +
                " (used by: " + f.usedBy + ")");
  return p;
}

std::string proceduralBlockMarkdownTable() {
  return markdownTable(fields(), true);
}

}  // namespace moire

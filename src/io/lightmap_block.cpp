#include "io/lightmap_block.hpp"

#include <vector>

#include "io/field_schema.hpp"

namespace moire {
namespace {

using namespace schema;
using Entry = schema::Field<LightmapBlock>;

// The block's table (the scene file's mechanism, io/field_schema.hpp).
const std::vector<Entry>& fields() {
  static const std::vector<Entry> f = {
      {"image", Type::String, kOptional, any(), "The light-map image (EXR/HDR linear, PNG sRGB).",
       [](LightmapBlock& b, const json& v) { b.image = v.get<std::string>(); }},
      {"texcoord", Type::Int, kOptional, oneOf({0, 1}), "0: TEXCOORD_0, 1: TEXCOORD_1.",
       [](LightmapBlock& b, const json& v) { b.texcoord = v.get<int>(); }},
      {"mode", Type::String, dflt("multiply"), names<LightmapMode>(), "How L enters the shading.",
       [](LightmapBlock& b, const json& v) { b.mode = enumOf<LightmapMode>(v); }},
      {"intensity", Type::Number, dflt(1.0), atLeast(0), "Multiplies L.",
       [](LightmapBlock& b, const json& v) { b.intensity = v.get<float>(); }},
      {"enabled", Type::Bool, dflt(true), any(), "false: the block is ignored.",
       [](LightmapBlock& b, const json& v) { b.enabled = v.get<bool>(); }},
  };
  return f;
}

}  // namespace

LightmapBlock parseLightmapBlock(const nlohmann::json& block, const std::string& file,
                                 const std::string& field) {
  const Fail fail = blockFail(file, field);
  LightmapBlock b;
  read(fields(), block, b, fail);
  // Required only when the block is on, so a disabled block may name no image.
  if (b.enabled && b.image.empty()) raise(fail, "image", "required field is missing");
  return b;
}

}  // namespace moire

#include "io/special_block.hpp"

#include <algorithm>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/field_schema.hpp"

namespace moire {

namespace {

using json = nlohmann::json;
using namespace schema;
using Entry = schema::Field<SpecialMaps>;

constexpr const char* k1D = "isophote, toon, contour, pre_classification, post_classification";
constexpr const char* kClass = "pre_classification, post_classification";
constexpr const char* kLines = "isophote, contour, pre_classification, post_classification";

glm::vec3 vec3Of(const json& v) {
  return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
}

// The block's table: the scene file's mechanism (io/field_schema.hpp), plus the modes that read
// each field. Constraints between fields (size by mode, box_min < box_max, the range's order) are
// checked after reading, in parseSpecialBlock; Check::note documents them.
const std::vector<Entry>& fields() {
  static const std::vector<Entry> f = {
      {"mode", Type::String, kRequired, names<SpecialMode>(),
       "Which special map (required): see docs/techniques/special-maps.md.",
       [](SpecialMaps& s, const json& v) { s.mode = enumOf<SpecialMode>(v); }, ""},
      {"size", Type::Int, kOptional, noted("1D: one of 16, 32, ..., 4096; wood: [4, 128]"),
       "1D texels (absent: 256), or the wood volume's edge in voxels (absent: 64).",
       [](SpecialMaps& s, const json& v) { s.size = v.get<int>(); }, ""},
      {"mipmaps", Type::Bool, dflt(true), any(),
       "A box-filtered mip chain for the 1D texture, sampled trilinearly with the LOD of the 1D "
       "coordinate.",
       [](SpecialMaps& s, const json& v) { s.mipmaps = v.get<bool>(); }, k1D},
      {"stripes", Type::Int, dflt(8), closed(1, 64),
       "isophote: stripes over the angles 0 .. 180 degrees; classification: isolines of the "
       "transfer function over range.",
       [](SpecialMaps& s, const json& v) { s.stripes = v.get<int>(); },
       "isophote, pre_classification, post_classification"},
      {"line_width", Type::Number, dflt(0.15), open(0, 1),
       "Fraction of one stripe, contour period or isoline period drawn in line_color.",
       [](SpecialMaps& s, const json& v) { s.lineWidth = v.get<float>(); }, kLines},
      {"steps", Type::Int, dflt(4), closed(1, 32), "Levels of the toon ramp.",
       [](SpecialMaps& s, const json& v) { s.steps = v.get<int>(); }, "toon"},
      {"color_a", Type::Vec3, dflt({0.0, 0.0, 0.0}), closed(0, 1),
       "Linear RGB: toon shadow level, transfer function low end, wood's dark late wood.",
       [](SpecialMaps& s, const json& v) { s.colorA = vec3Of(v); },
       "toon, wood, pre_classification, post_classification"},
      {"color_b", Type::Vec3, dflt({1.0, 1.0, 1.0}), closed(0, 1),
       "Linear RGB: isophote and contour background, toon lit level, transfer function high "
       "end, wood's light early wood.",
       [](SpecialMaps& s, const json& v) { s.colorB = vec3Of(v); }, ""},
      {"line_color", Type::Vec3, dflt({0.02, 0.02, 0.02}), closed(0, 1),
       "Linear RGB of isophote stripes, contour lines and transfer-function isolines.",
       [](SpecialMaps& s, const json& v) { s.lineColor = vec3Of(v); }, kLines},
      {"axis", Type::Vec3, dflt({0.0, 1.0, 0.0}), nonZero(),
       "Direction of the height (contour, scalar height); normalised.",
       [](SpecialMaps& s, const json& v) { s.axis = vec3Of(v); },
       "contour, pre_classification, post_classification"},
      {"space", Type::String, dflt("object"), names<HeightSpace>(),
       "The height's space: the mesh's own coordinates or world space.",
       [](SpecialMaps& s, const json& v) { s.space = enumOf<HeightSpace>(v); }, "contour"},
      {"spacing", Type::Number, dflt(0.25), above(0), "Height between two contour lines.",
       [](SpecialMaps& s, const json& v) { s.spacing = v.get<float>(); }, "contour"},
      {"offset", Type::Number, dflt(0.0), any(), "Height of one of the contour lines.",
       [](SpecialMaps& s, const json& v) { s.offset = v.get<float>(); }, "contour"},
      {"scalar", Type::String, dflt("height"), names<ScalarSource>(),
       "The per-vertex scalar: dot(object position, axis), |object position| or TEXCOORD_1.x.",
       [](SpecialMaps& s, const json& v) { s.scalar = enumOf<ScalarSource>(v); }, kClass},
      {"range", Type::Vec2, dflt({0.0, 1.0}), noted("range[1] > range[0]"),
       "The scalar values mapped onto the transfer function's ends.",
       [](SpecialMaps& s, const json& v) {
         s.range = {v[0].get<float>(), v[1].get<float>()};
       },
       kClass},
      {"rings", Type::Number, dflt(6.0), above(0), "Growth rings per unit of normalised radius.",
       [](SpecialMaps& s, const json& v) { s.rings = v.get<float>(); }, "wood"},
      {"noise", Type::Number, dflt(0.35), closed(0, 10),
       "Ring distortion by value noise, in rings.",
       [](SpecialMaps& s, const json& v) { s.noise = v.get<float>(); }, "wood"},
      {"noise_scale", Type::Number, dflt(3.0), openClosed(0, 64),
       "Noise lattice cells per normalised unit of the volume.",
       [](SpecialMaps& s, const json& v) { s.noiseScale = v.get<float>(); }, "wood"},
      {"seed", Type::Int, dflt(1), atLeast(0), "Seed of the noise lattice.",
       [](SpecialMaps& s, const json& v) { s.seed = static_cast<uint32_t>(v.get<int>()); }, "wood"},
      {"wood_axis", Type::String, dflt("y"), names<WoodAxis>(),
       "The axis the rings grow around, through the volume's centre.",
       [](SpecialMaps& s, const json& v) { s.woodAxis = enumOf<WoodAxis>(v); }, "wood"},
      {"box_min", Type::Vec3, dflt({-1.0, -1.0, -1.0}), noted("each < box_max"),
       "Object-space corner of the box the volume covers (texture coordinate 0).",
       [](SpecialMaps& s, const json& v) { s.boxMin = vec3Of(v); }, "wood"},
      {"box_max", Type::Vec3, dflt({1.0, 1.0, 1.0}), noted("each > box_min"),
       "Object-space corner of the box the volume covers (texture coordinate 1).",
       [](SpecialMaps& s, const json& v) { s.boxMax = vec3Of(v); }, "wood"},
  };
  return f;
}

bool modeUses(const Entry& f, SpecialMode m) {
  const std::vector<std::string> modes = splitPath(f.usedBy, ',');
  if (modes.empty()) return true;
  const std::string name = toString(m);
  // Whole names in a comma list ("pre_classification" must not match "classification").
  return std::any_of(modes.begin(), modes.end(), [&](std::string item) {
    item.erase(0, item.find_first_not_of(' '));
    return item == name;
  });
}

// The size by mode: a power of two for the 1D textures (the mip chain halves it exactly), a
// small volume for wood, nothing for mode none.
void checkSize(SpecialMaps& s, bool hasSize, const Fail& fail) {
  if (usesTexture1D(s.mode)) {
    if (!hasSize) s.size = 256;
    const bool pow2 = s.size >= 16 && s.size <= 4096 && (s.size & (s.size - 1)) == 0;
    if (!pow2)
      raise(fail, "size",
            "value " + std::to_string(s.size) +
                " is not allowed for a 1D texture; allowed: a power of two in [16, 4096] (the "
                "mip chain halves it exactly)");
  } else if (usesTexture3D(s.mode)) {
    if (!hasSize) s.size = 64;
    if (s.size < 4 || s.size > 128)
      raise(fail, "size",
            "value " + std::to_string(s.size) + " is out of range; allowed: [4, 128]");
  } else if (hasSize) {
    raise(fail, "size", "is not used by mode none");
  }
}

}  // namespace

SpecialMaps parseSpecialBlock(const json& block, const std::string& file,
                              const std::string& field) {
  const Fail fail = blockFail(file, field);
  SpecialMaps s;
  read(fields(), block, s, fail);
  // Fields the mode does not read are refused, so a misplaced setting is never silently ignored.
  for (const Entry& f : fields())
    if (block.contains(f.path) && !modeUses(f, s.mode))
      raise(
          fail, f.path,
          std::string("is not used by mode ") + toString(s.mode) + " (used by: " + f.usedBy + ")");
  checkSize(s, block.contains("size"), fail);
  if (!(s.range.y > s.range.x)) raise(fail, "range", "range[1] must be > range[0]");
  if (usesTexture3D(s.mode))
    for (int i = 0; i < 3; ++i)
      if (!(s.boxMax[i] > s.boxMin[i]))
        raise(fail, "box_max", "component " + std::to_string(i) + " must be > box_min's");
  return s;
}

std::string specialBlockMarkdownTable() {
  return markdownTable(fields(), true);
}

}  // namespace moire

#include "io/special_block.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace moire {

namespace {

using json = nlohmann::json;

const std::vector<std::string> kModes = {
    "none", "isophote", "toon", "contour", "wood", "pre_classification", "post_classification"};
constexpr const char* k1D = "isophote, toon, contour, pre_classification, post_classification";
constexpr const char* kClass = "pre_classification, post_classification";

enum class Kind { Int, Number, Bool, String, Vec2, Vec3 };

struct Field {
  const char* name;
  Kind kind;
  const char* def;      // JSON text of the default ("" = required / depends on the mode)
  const char* allowed;  // for the docs
  const char* modes;    // the modes that read it ("" = every mode)
  const char* doc;
  // Checks one value (already of the right kind) and stores it; returns an error text or "".
  std::function<std::string(SpecialMaps&, const json&)> apply;
};

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

glm::vec3 vec3Of(const json& v) {
  return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
}

std::string colour(glm::vec3& out, const json& v) {
  const glm::vec3 c = vec3Of(v);
  for (int i = 0; i < 3; ++i)
    if (!(c[i] >= 0.0f && c[i] <= 1.0f))
      return "component " + std::to_string(i) + " is " + fmt(c[i]) + "; allowed: [0, 1] (linear)";
  out = c;
  return "";
}

template <typename E>
std::string choice(E& out, const json& v, const std::vector<std::string>& names) {
  const auto it = std::find(names.begin(), names.end(), v.get<std::string>());
  if (it == names.end()) {
    std::string all;
    for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
    return "value \"" + v.get<std::string>() + "\" is not allowed; allowed: one of " + all;
  }
  out = static_cast<E>(it - names.begin());
  return "";
}

std::string range(double v, double lo, double hi, bool loOpen, bool hiOpen) {
  if ((loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi)) return "";
  return "value " + fmt(v) + " is out of range; allowed: " + (loOpen ? "(" : "[") + fmt(lo) + ", " +
         fmt(hi) + (hiOpen ? ")" : "]");
}

const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
      {"mode", Kind::String, "",
       "one of none, isophote, toon, contour, wood, "
       "pre_classification, post_classification",
       "", "Which special map (required): see docs/techniques/special-maps.md.",
       [](SpecialMaps& s, const json& v) { return choice(s.mode, v, kModes); }},
      {"size", Kind::Int, "", "1D: one of 16, 32, ..., 4096; wood: [4, 128]", "",
       "1D texels (absent: 256), or the wood volume's edge in voxels (absent: 64).",
       [](SpecialMaps& s, const json& v) {
         s.size = v.get<int>();
         return std::string();  // checked against the mode after every field is read
       }},
      {"mipmaps", Kind::Bool, "true", "any", k1D,
       "A box-filtered mip chain for the 1D texture, sampled trilinearly with the LOD of the 1D "
       "coordinate.",
       [](SpecialMaps& s, const json& v) {
         s.mipmaps = v.get<bool>();
         return std::string();
       }},
      {"stripes", Kind::Int, "8", "[1, 64]", "isophote, pre_classification, post_classification",
       "isophote: stripes over the angles 0 .. 180 degrees; classification: isolines of the "
       "transfer function over range.",
       [](SpecialMaps& s, const json& v) {
         s.stripes = v.get<int>();
         return range(s.stripes, 1, 64, false, false);
       }},
      {"line_width", Kind::Number, "0.15", "(0, 1)",
       "isophote, contour, pre_classification, post_classification",
       "Fraction of one stripe, contour period or isoline period drawn in line_color.",
       [](SpecialMaps& s, const json& v) {
         s.lineWidth = v.get<float>();
         return range(s.lineWidth, 0, 1, true, true);
       }},
      {"steps", Kind::Int, "4", "[1, 32]", "toon", "Levels of the toon ramp.",
       [](SpecialMaps& s, const json& v) {
         s.steps = v.get<int>();
         return range(s.steps, 1, 32, false, false);
       }},
      {"color_a", Kind::Vec3, "[0.0, 0.0, 0.0]", "each in [0, 1]",
       "toon, wood, pre_classification, post_classification",
       "Linear RGB: toon shadow level, transfer function low end, wood's dark late wood.",
       [](SpecialMaps& s, const json& v) { return colour(s.colorA, v); }},
      {"color_b", Kind::Vec3, "[1.0, 1.0, 1.0]", "each in [0, 1]", "",
       "Linear RGB: isophote and contour background, toon lit level, transfer function high "
       "end, wood's light early wood.",
       [](SpecialMaps& s, const json& v) { return colour(s.colorB, v); }},
      {"line_color", Kind::Vec3, "[0.02, 0.02, 0.02]", "each in [0, 1]",
       "isophote, contour, pre_classification, post_classification",
       "Linear RGB of isophote stripes, contour lines and transfer-function isolines.",
       [](SpecialMaps& s, const json& v) { return colour(s.lineColor, v); }},
      {"axis", Kind::Vec3, "[0.0, 1.0, 0.0]", "non-zero",
       "contour, pre_classification, "
       "post_classification",
       "Direction of the height (contour, scalar height); normalised.",
       [](SpecialMaps& s, const json& v) {
         s.axis = vec3Of(v);
         return s.axis == glm::vec3(0.0f) ? std::string("must not be [0, 0, 0]") : std::string();
       }},
      {"space", Kind::String, "\"object\"", "one of object, world", "contour",
       "The height's space: the mesh's own coordinates or world space.",
       [](SpecialMaps& s, const json& v) {
         return choice(s.space, v, {"object", "world"});
       }},
      {"spacing", Kind::Number, "0.25", "> 0", "contour", "Height between two contour lines.",
       [](SpecialMaps& s, const json& v) {
         s.spacing = v.get<float>();
         return s.spacing > 0.0f ? std::string() : "value " + fmt(s.spacing) + " must be > 0";
       }},
      {"offset", Kind::Number, "0.0", "any", "contour", "Height of one of the contour lines.",
       [](SpecialMaps& s, const json& v) {
         s.offset = v.get<float>();
         return std::string();
       }},
      {"scalar", Kind::String, "\"height\"", "one of height, radius, uv1_u", kClass,
       "The per-vertex scalar: dot(object position, axis), |object position| or TEXCOORD_1.x.",
       [](SpecialMaps& s, const json& v) {
         return choice(s.scalar, v, {"height", "radius", "uv1_u"});
       }},
      {"range", Kind::Vec2, "[0.0, 1.0]", "range[1] > range[0]", kClass,
       "The scalar values mapped onto the transfer function's ends.",
       [](SpecialMaps& s, const json& v) {
         s.range = {v[0].get<float>(), v[1].get<float>()};
         return s.range.y > s.range.x ? std::string() : std::string("range[1] must be > range[0]");
       }},
      {"rings", Kind::Number, "6.0", "> 0", "wood", "Growth rings per unit of normalised radius.",
       [](SpecialMaps& s, const json& v) {
         s.rings = v.get<float>();
         return s.rings > 0.0f ? std::string() : "value " + fmt(s.rings) + " must be > 0";
       }},
      {"noise", Kind::Number, "0.35", "[0, 10]", "wood",
       "Ring distortion by value noise, in rings.",
       [](SpecialMaps& s, const json& v) {
         s.noise = v.get<float>();
         return range(s.noise, 0, 10, false, false);
       }},
      {"noise_scale", Kind::Number, "3.0", "(0, 64]", "wood",
       "Noise lattice cells per normalised unit of the volume.",
       [](SpecialMaps& s, const json& v) {
         s.noiseScale = v.get<float>();
         return range(s.noiseScale, 0, 64, true, false);
       }},
      {"seed", Kind::Int, "1", "[0, 2^31)", "wood", "Seed of the noise lattice.",
       [](SpecialMaps& s, const json& v) {
         const int x = v.get<int>();
         s.seed = static_cast<uint32_t>(x);
         return x >= 0 ? std::string() : "value " + std::to_string(x) + " must be >= 0";
       }},
      {"wood_axis", Kind::String, "\"y\"", "one of x, y, z", "wood",
       "The axis the rings grow around, through the volume's centre.",
       [](SpecialMaps& s, const json& v) {
         return choice(s.woodAxis, v, {"x", "y", "z"});
       }},
      {"box_min", Kind::Vec3, "[-1.0, -1.0, -1.0]", "each < box_max", "wood",
       "Object-space corner of the box the volume covers (texture coordinate 0).",
       [](SpecialMaps& s, const json& v) {
         s.boxMin = vec3Of(v);
         return std::string();
       }},
      {"box_max", Kind::Vec3, "[1.0, 1.0, 1.0]", "each > box_min", "wood",
       "Object-space corner of the box the volume covers (texture coordinate 1).",
       [](SpecialMaps& s, const json& v) {
         s.boxMax = vec3Of(v);
         return std::string();
       }},
  };
  return f;
}

const char* kindName(Kind k) {
  switch (k) {
    case Kind::Int:
      return "integer";
    case Kind::Number:
      return "number";
    case Kind::Bool:
      return "boolean";
    case Kind::String:
      return "string";
    case Kind::Vec2:
      return "array of 2 numbers";
    case Kind::Vec3:
      return "array of 3 numbers";
  }
  return "?";
}

bool isNumberArray(const json& v, size_t n) {
  if (!v.is_array() || v.size() != n) return false;
  for (const json& x : v)
    if (!x.is_number() || !std::isfinite(x.get<double>())) return false;
  return true;
}

bool kindMatches(Kind k, const json& v) {
  switch (k) {
    case Kind::Int:
      return v.is_number_integer();
    case Kind::Number:
      return v.is_number() && std::isfinite(v.get<double>());
    case Kind::Bool:
      return v.is_boolean();
    case Kind::String:
      return v.is_string();
    case Kind::Vec2:
      return isNumberArray(v, 2);
    case Kind::Vec3:
      return isNumberArray(v, 3);
  }
  return false;
}

bool modeUses(const Field& f, SpecialMode m) {
  const std::string modes = f.modes;
  if (modes.empty()) return true;
  const std::string name = toString(m);
  // Whole names in a comma list ("pre_classification" must not match "classification").
  size_t at = 0;
  while (at < modes.size()) {
    size_t end = modes.find(',', at);
    if (end == std::string::npos) end = modes.size();
    std::string item = modes.substr(at, end - at);
    item.erase(0, item.find_first_not_of(' '));
    if (item == name) return true;
    at = end + 1;
  }
  return false;
}

}  // namespace

SpecialMaps parseSpecialBlock(const json& block, const std::string& file,
                              const std::string& field) {
  if (!block.is_object()) throw InputError(file, field, "expected an object");
  SpecialMaps s;
  if (!block.contains("mode")) throw InputError(file, field + ".mode", "required field missing");
  for (auto it = block.begin(); it != block.end(); ++it) {
    const auto f = std::find_if(fields().begin(), fields().end(),
                                [&](const Field& x) { return it.key() == x.name; });
    if (f == fields().end()) {
      std::string all;
      for (const Field& x : fields()) all += (all.empty() ? "" : ", ") + std::string(x.name);
      throw InputError(file, field + "." + it.key(), "unknown field; allowed: " + all);
    }
    if (!kindMatches(f->kind, it.value()))
      throw InputError(
          file, field + "." + it.key(),
          std::string("expected ") + (f->kind == Kind::Int ? "an " : "a ") + kindName(f->kind));
    const std::string err = f->apply(s, it.value());
    if (!err.empty()) throw InputError(file, field + "." + it.key(), err);
  }
  // Fields the mode does not read are refused, so a misplaced setting is never silently ignored.
  for (const Field& f : fields())
    if (block.contains(f.name) && !modeUses(f, s.mode))
      throw InputError(
          file, field + "." + f.name,
          std::string("is not used by mode ") + toString(s.mode) + " (used by: " + f.modes + ")");
  const bool hasSize = block.contains("size");
  if (usesTexture1D(s.mode)) {
    if (!hasSize) s.size = 256;
    const bool pow2 = s.size >= 16 && s.size <= 4096 && (s.size & (s.size - 1)) == 0;
    if (!pow2)
      throw InputError(file, field + ".size",
                       "value " + std::to_string(s.size) +
                           " is not allowed for a 1D texture; allowed: a power of two in [16, "
                           "4096] (the mip chain halves it exactly)");
  } else if (usesTexture3D(s.mode)) {
    if (!hasSize) s.size = 64;
    if (s.size < 4 || s.size > 128)
      throw InputError(file, field + ".size",
                       "value " + std::to_string(s.size) + " is out of range; allowed: [4, 128]");
    for (int i = 0; i < 3; ++i)
      if (!(s.boxMax[i] > s.boxMin[i]))
        throw InputError(file, field + ".box_max",
                         "component " + std::to_string(i) + " must be > box_min's");
  } else if (hasSize) {
    throw InputError(file, field + ".size", "is not used by mode none");
  }
  return s;
}

std::string specialBlockMarkdownTable() {
  std::string out =
      "| Field | Type | Default | Allowed | Used by | Description |\n"
      "|-------|------|---------|---------|---------|-------------|\n";
  for (const Field& f : fields()) {
    // Appended piecewise: GCC 12 reports a false -Wrestrict on "`" + std::string(...).
    std::string def;
    if (std::string(f.def).empty()) {
      def = std::string(f.name) == "mode" ? "required" : "by mode";
    } else {
      def.append("`").append(f.def).append("`");
    }
    const std::string modes = std::string(f.modes).empty() ? "all" : f.modes;
    out += "| `" + std::string(f.name) + "` | " + kindName(f.kind) + " | " + def + " | " +
           f.allowed + " | " + modes + " | " + f.doc + " |\n";
  }
  return out;
}

}  // namespace moire

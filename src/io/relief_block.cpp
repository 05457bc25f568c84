#include "io/relief_block.hpp"

#include <vector>

#include <nlohmann/json.hpp>

#include "io/field_schema.hpp"

namespace moire {

namespace {

using json = nlohmann::json;
using namespace schema;
using Entry = schema::Field<ReliefMapping>;

// The block's table (io/field_schema.hpp); the last column names the method that reads a field.
const std::vector<Entry>& fields() {
  static const std::vector<Entry> f = {
      {"method", Type::String, dflt("relief"), names<ReliefMethod>(),
       "relief: linear search then binary refinement; pom: parallax occlusion mapping (the "
       "linear search's last interval intersected by a line); none: off. See "
       "docs/techniques/relief-mapping.md.",
       [](ReliefMapping& r, const json& v) { r.method = enumOf<ReliefMethod>(v); }, ""},
      {"height_texture", Type::Int, kRequired, closed(0, 1 << 20),
       "The glTF texture (index) holding the height map in red (linear; 1 = the surface, 0 = "
       "scale below it), sampled at the base colour's texture coordinate.",
       [](ReliefMapping& r, const json& v) { r.heightTexture = v.get<int>(); }, ""},
      {"scale", Type::Number, dflt(0.05), openClosed(0, 1),
       "The relief's depth in units of the base colour's texture coordinate.",
       [](ReliefMapping& r, const json& v) { r.scale = v.get<float>(); }, ""},
      {"linear_steps", Type::Int, dflt(32), closed(1, 256),
       "Linear search steps over the depth (also the shadow march's steps).",
       [](ReliefMapping& r, const json& v) { r.linearSteps = v.get<int>(); }, ""},
      {"binary_steps", Type::Int, dflt(6), closed(0, 16), "Bisections of the last linear interval.",
       [](ReliefMapping& r, const json& v) { r.binarySteps = v.get<int>(); }, "relief"},
      {"shadow", Type::Bool, dflt(false), any(),
       "Self-shadowing: a second march from the hit toward the light; the direct light is 0 "
       "where the height field blocks it.",
       [](ReliefMapping& r, const json& v) { r.shadow = v.get<bool>(); }, ""},
      {"silhouette", Type::Bool, dflt(false), any(),
       "Discard the fragment where the ray leaves the [0, 1]^2 texture domain (silhouettes at "
       "the edges of a quad mapped once).",
       [](ReliefMapping& r, const json& v) { r.silhouette = v.get<bool>(); }, ""},
  };
  return f;
}

}  // namespace

ReliefMapping parseReliefBlock(const json& block, const std::string& file,
                               const std::string& field) {
  const Fail fail = blockFail(file, field);
  ReliefMapping r;
  read(fields(), block, r, fail);
  // A field the method does not read is refused, so a misplaced setting is never ignored.
  for (const Entry& f : fields())
    if (block.contains(f.path) && !std::string(f.usedBy).empty() &&
        f.usedBy != std::string(toString(r.method)))
      raise(fail, f.path,
            std::string("is not used by method ") + toString(r.method) + " (used by: " + f.usedBy +
                ")");
  return r;
}

std::string reliefBlockMarkdownTable() {
  return markdownTable(fields(), true);
}

}  // namespace moire

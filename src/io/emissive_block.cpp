#include "io/emissive_block.hpp"

#include <vector>

#include "io/field_schema.hpp"

namespace moire {

EmissiveBlock parseEmissiveBlock(const nlohmann::json& b, const std::string& file,
                                 const std::string& field) {
  using schema::Type;
  // The ranges are the glTF's own (glTF 2.0 5.19 material.emissiveFactor: each in [0, 1];
  // KHR_materials_emissive_strength: emissiveStrength >= 0).
  static const std::vector<schema::Field<EmissiveBlock>> kFields = {
      {"factor", Type::Vec3, schema::kOptional, schema::closed(0, 1),
       "Replaces emissiveFactor (linear RGB).",
       [](EmissiveBlock& e, const schema::json& v) {
         e.factor = glm::vec3(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
       }},
      {"strength", Type::Number, schema::kOptional, schema::atLeast(0),
       "Replaces KHR_materials_emissive_strength's emissiveStrength.",
       [](EmissiveBlock& e, const schema::json& v) { e.strength = v.get<float>(); }},
  };
  EmissiveBlock e;
  schema::read(kFields, b, e, schema::blockFail(file, field));
  return e;
}

}  // namespace moire

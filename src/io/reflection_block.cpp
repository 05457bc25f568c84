#include "io/reflection_block.hpp"

#include <vector>

#include "io/field_schema.hpp"

namespace moire {

ReflectionMaterial parseReflectionBlock(const nlohmann::json& b, const std::string& file,
                                        const std::string& field) {
  using schema::Type;
  // The block's table (the scene file's mechanism, io/field_schema.hpp). A block means a
  // reflective material, so factor defaults to 1 here (ReflectionMaterial's own 0 is "no block").
  static const std::vector<schema::Field<ReflectionMaterial>> kFields = {
      {"factor", Type::Number, schema::dflt(1.0), schema::closed(0, 1),
       "Mix of the mirror reflection.",
       [](ReflectionMaterial& r, const schema::json& v) { r.factor = v.get<float>(); }},
      {"roughness", Type::Number, schema::dflt(0.0), schema::closed(0, 1),
       "Blur (core/environment.hpp reflectionLod).",
       [](ReflectionMaterial& r, const schema::json& v) { r.roughness = v.get<float>(); }},
  };
  ReflectionMaterial r;
  schema::read(kFields, b, r, schema::blockFail(file, field));
  return r;
}

}  // namespace moire

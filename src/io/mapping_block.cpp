#include "io/mapping_block.hpp"

#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "io/field_schema.hpp"

namespace moire {
namespace {

using json = nlohmann::json;
using namespace schema;
using Entry = schema::Field<MappingSettings>;

glm::vec3 vec3Of(const json& v) {
  return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
}

// The block's table (the scene file's mechanism, io/field_schema.hpp); docs/SCENE_FORMAT.md
// "Material block `mapping`" describes each field. Every field is optional: MappingSettings'
// defaults, or the primitive's bounds where the doc says "absent".
const std::vector<Entry>& fields() {
  static const std::vector<Entry> f = {
      {"type", Type::String, kOptional, names<MappingType>(), "The proxy shape.",
       [](MappingSettings& m, const json& v) { m.type = enumOf<MappingType>(v); }},
      {"axis", Type::Vec3, kOptional, nonZero(), "The proxy's axis.",
       [](MappingSettings& m, const json& v) { m.axis = vec3Of(v); }},
      {"origin", Type::Vec3, kOptional, any(), "The proxy's centre, object space.",
       [](MappingSettings& m, const json& v) { m.origin = vec3Of(v); }},
      {"size", Type::Vec3, kOptional, above(0), "The proxy's extents.",
       [](MappingSettings& m, const json& v) { m.size = vec3Of(v); }},
      {"repeat", Type::Vec2, kOptional, above(0), "Texture repeats across the proxy.",
       [](MappingSettings& m, const json& v) {
         m.repeat = {v[0].get<float>(), v[1].get<float>()};
       }},
      {"projector.position", Type::Vec3, kOptional, any(), "The projector's eye, world space.",
       [](MappingSettings& m, const json& v) { m.projector.position = vec3Of(v); }},
      {"projector.target", Type::Vec3, kOptional, any(), "The point it looks at.",
       [](MappingSettings& m, const json& v) { m.projector.target = vec3Of(v); }},
      {"projector.up", Type::Vec3, kOptional, nonZero(), "Its up direction.",
       [](MappingSettings& m, const json& v) { m.projector.up = vec3Of(v); }},
      {"projector.fov", Type::Number, kOptional, open(0, 180), "Vertical field of view, degrees.",
       [](MappingSettings& m, const json& v) { m.projector.fovDegrees = v.get<float>(); }},
      {"projector.aspect", Type::Number, kOptional, open(0, 1e6), "Width / height.",
       [](MappingSettings& m, const json& v) { m.projector.aspect = v.get<float>(); }},
  };
  return f;
}

}  // namespace

MappingSettings parseMappingBlock(const json& block, const std::string& file,
                                  const std::string& field) {
  const Fail fail = blockFail(file, field);
  MappingSettings m;
  read(fields(), block, m, fail);
  if (!block.contains("projector")) {
    if (m.type == MappingType::Projective)
      raise(fail, "projector", "required for type projective (at least its position)");
    return m;
  }
  // glm::lookAt needs a view direction and an up that is not parallel to it.
  const ProjectorSettings& ps = m.projector;
  const glm::vec3 dir = ps.target - ps.position;
  if (glm::length(dir) == 0.0f)
    raise(fail, "projector.target",
          "must differ from projector.position (the projector looks along it)");
  if (glm::length(glm::cross(glm::normalize(dir), glm::normalize(ps.up))) < 1e-4f)
    raise(fail, "projector.up", "must not be parallel to the direction from position to target");
  return m;
}

}  // namespace moire

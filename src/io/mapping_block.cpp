#include "io/mapping_block.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace moire {
namespace {

using json = nlohmann::json;

const std::vector<std::string>& typeNames() {  // MappingType order
  static const std::vector<std::string> n = {"uv",     "planar", "cylinder",
                                             "sphere", "cube",   "projective"};
  return n;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

struct Reader {
  const std::string& file;
  std::string field;

  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw InputError(file, field + "." + key, msg);
  }
  void onlyKeys(const json& obj, const std::vector<std::string>& keys) const {
    for (auto it = obj.begin(); it != obj.end(); ++it)
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end())
        fail(it.key(), "unknown field; known fields here: " + join(keys));
  }
  template <int N>
  glm::vec<N, float> vec(const json& obj, const std::string& key, bool positive,
                         bool nonZero) const {
    const json& v = obj.at(key);
    if (!v.is_array() || v.size() != N)
      fail(key, "expected an array of " + std::to_string(N) + " numbers, got " + v.dump());
    glm::vec<N, float> out;
    bool any = false;
    for (int i = 0; i < N; ++i) {
      if (!v[i].is_number()) fail(key, "expected numbers, got " + v.dump());
      const double d = v[i].get<double>();
      if (!std::isfinite(d) || std::abs(d) > 3.0e38 || (positive && !(d > 0.0)))
        fail(key, "value " + v.dump() +
                      " is not allowed; allowed: " + (positive ? "each > 0" : "finite numbers"));
      out[i] = static_cast<float>(d);
      any = any || out[i] != 0.0f;
    }
    if (nonZero && !any) fail(key, "value " + v.dump() + " is not allowed; allowed: non-zero");
    return out;
  }
  // A number in the open interval (lo, hi).
  float number(const json& obj, const std::string& key, double lo, double hi,
               const char* allowed) const {
    const json& v = obj.at(key);
    if (!v.is_number()) fail(key, "expected a number, got " + v.dump());
    const double d = v.get<double>();
    if (!std::isfinite(d) || !(d > lo) || !(d < hi))
      fail(key, "value " + v.dump() + " is not allowed; allowed: " + allowed);
    return static_cast<float>(d);
  }
};

}  // namespace

MappingSettings parseMappingBlock(const json& block, const std::string& file,
                                  const std::string& field) {
  const Reader r{file, field};
  if (!block.is_object())
    throw InputError(file, field,
                     "expected an object with fields type, axis, origin, size, repeat, projector");
  r.onlyKeys(block, {"type", "axis", "origin", "size", "repeat", "projector"});
  MappingSettings m;
  if (block.contains("type")) {
    const json& t = block.at("type");
    const auto& names = typeNames();
    const auto it =
        t.is_string() ? std::find(names.begin(), names.end(), t.get<std::string>()) : names.end();
    if (it == names.end())
      r.fail("type", "value " + t.dump() + " is not allowed; allowed: one of " + join(names));
    m.type = static_cast<MappingType>(it - names.begin());
  }
  if (block.contains("axis")) m.axis = r.vec<3>(block, "axis", false, true);
  if (block.contains("origin")) m.origin = r.vec<3>(block, "origin", false, false);
  if (block.contains("size")) m.size = r.vec<3>(block, "size", true, false);
  if (block.contains("repeat")) m.repeat = r.vec<2>(block, "repeat", true, false);
  if (block.contains("projector")) {
    const json& p = block.at("projector");
    const Reader pr{file, field + ".projector"};
    if (!p.is_object())
      r.fail("projector", "expected an object with fields position, target, up, fov, aspect");
    pr.onlyKeys(p, {"position", "target", "up", "fov", "aspect"});
    ProjectorSettings& ps = m.projector;
    if (p.contains("position")) ps.position = pr.vec<3>(p, "position", false, false);
    if (p.contains("target")) ps.target = pr.vec<3>(p, "target", false, false);
    if (p.contains("up")) ps.up = pr.vec<3>(p, "up", false, true);
    if (p.contains("fov")) ps.fovDegrees = pr.number(p, "fov", 0.0, 180.0, "(0, 180)");
    if (p.contains("aspect")) ps.aspect = pr.number(p, "aspect", 0.0, 1e6, "(0, 1e6)");
    // glm::lookAt needs a view direction and an up that is not parallel to it.
    const glm::vec3 dir = ps.target - ps.position;
    if (glm::length(dir) == 0.0f)
      pr.fail("target", "must differ from projector.position (the projector looks along it)");
    if (glm::length(glm::cross(glm::normalize(dir), glm::normalize(ps.up))) < 1e-4f)
      pr.fail("up", "must not be parallel to the direction from position to target");
  } else if (m.type == MappingType::Projective) {
    r.fail("projector", "required for type projective (at least its position)");
  }
  return m;
}

}  // namespace moire

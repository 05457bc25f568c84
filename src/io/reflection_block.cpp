#include "io/reflection_block.hpp"

#include <cmath>

#include "core/error.hpp"

namespace moire {

ReflectionMaterial parseReflectionBlock(const nlohmann::json& b, const std::string& file,
                                        const std::string& field) {
  ReflectionMaterial r;
  if (!b.is_object())
    throw InputError(file, field, "expected an object with fields factor, roughness");
  r.factor = 1.0f;  // a reflection block means a reflective material
  for (const auto& [key, value] : b.items()) {
    float* dst = key == "factor" ? &r.factor : key == "roughness" ? &r.roughness : nullptr;
    if (!dst)
      throw InputError(file, field + "." + key, "unknown field; known fields: factor, roughness");
    if (!value.is_number() || !std::isfinite(value.get<double>()))
      throw InputError(file, field + "." + key, "expected a number in [0, 1], got " + value.dump());
    const double v = value.get<double>();
    if (v < 0.0 || v > 1.0)
      throw InputError(file, field + "." + key,
                       "value " + value.dump() + " is out of range; allowed: [0, 1]");
    *dst = static_cast<float>(v);
  }
  return r;
}

}  // namespace moire

#include "core/procedural_texture.hpp"

#include "core/enum_names.hpp"

namespace moire {

const NameList& enumNames(ProceduralPattern) {
  static const NameList k{"none", "checker", "stripes", "noise"};
  return k;
}
const NameList& enumNames(ProceduralFilter) {
  static const NameList k{"none", "analytic"};
  return k;
}
const NameList& enumNames(ProceduralSpace) {
  static const NameList k{"uv", "object"};
  return k;
}
const char* toString(ProceduralPattern p) {
  return enumName(p);
}

}  // namespace moire

#pragma once
// The one schema mechanism of src/io. A table of fields -- dotted path, type, default, allowed
// values, documentation and the line that stores the value -- drives validation, defaults, the
// error messages and the generated docs tables of the scene file (io/scene_file.cpp, whose table
// the viewer's panel reads through sceneFieldSchema()) and of every material block (texture,
// lightmap, mapping, reflection, special). Each kind of error has one wording here:
//   unknown field; known fields here: a, b, c
//   expected an object with fields a, b, got 3
//   expected an integer, got 2.5            (and the other types)
//   value 0 is out of range; allowed: [1, 16384]
//   value "x" is not allowed; allowed: one of a, b
//   required field is missing
// Allowed names of an enum come from its one list (core/enum_names.hpp): names<E>(), enumOf<E>().
// Constraints between fields are checked by hand after reading; Check::note documents them.
#include <algorithm>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/enum_names.hpp"

namespace moire::schema {

using json = nlohmann::json;

enum class Type { Int, Number, Bool, String, Vec3, Vec4, Vec2List, Vec2 };

// Allowed values of a number, of each component of a vector, or of a string.
struct Check {
  std::optional<double> lo, hi;
  bool loOpen = false, hiOpen = false;  // exclusive bounds
  std::vector<int> oneOf;               // integers: non-empty: the value must be one of these
  bool nonZero = false;                 // vectors: not all components zero
  std::vector<std::string> names;       // strings: non-empty: the value must be one of these
  std::string note;  // the docs' "allowed" text for a constraint checked after reading
};
Check any();
Check atLeast(double lo);
Check above(double lo);
Check closed(double lo, double hi);
Check open(double lo, double hi);
Check halfOpen(double lo, double hi);    // [lo, hi)
Check openClosed(double lo, double hi);  // (lo, hi]
Check oneOf(std::vector<int> v);
Check nonZero();
Check nonNegative();
Check oneOfNames(std::vector<std::string> v);
// No check while reading; `note` says what the hand-written check after reading allows.
Check noted(std::string note);

// The names of enum E (its one list) as allowed values, and a validated name as its value.
template <class E>
Check names() {
  return oneOfNames(enumNames(E{}));
}
template <class E>
E enumOf(const json& v) {
  const NameList& n = enumNames(E{});
  return static_cast<E>(std::find(n.begin(), n.end(), v.get<std::string>()) - n.begin());
}

// What happens when a field is absent: its default is stored, nothing is stored, or an error.
struct Default {
  enum Kind { Value, Optional, Required } kind;
  json value;
};
Default dflt(json v);
extern const Default kOptional;
extern const Default kRequired;

// One field of a table whose values are stored into a T.
template <class T>
struct Field {
  const char* path;  // dotted, relative to the table's object ("camera.fov", "projector.fov")
  Type type;
  Default def;
  Check check;
  const char* doc;
  void (*apply)(T&, const json&);  // stores a validated value
  const char* usedBy = "";  // a block whose fields depend on its mode: the modes that read it
};

// Reports an error at a field path (relative to the table); must throw.
using Fail = std::function<void(const std::string& path, const std::string& message)>;
[[noreturn]] void raise(const Fail& fail, const std::string& path, const std::string& message);
// A material block's reporter: InputError(file, field + "." + path, message), e.g. field
// "materials.ball.mapping" or "materials[2].extras.moire.mapping".
Fail blockFail(const std::string& file, const std::string& field);

const char* typeName(Type t);
std::string fmtNumber(double v);
std::string fmtJson(const json& v);
std::string joinNames(const std::vector<std::string>& names);
std::vector<std::string> splitPath(const std::string& s, char sep = '.');
// The docs' "allowed" column and the messages' "allowed:" text.
std::string describe(Type type, const Check& check);

// Type and range of one value; the messages above.
void validate(const std::string& path, Type type, const Check& check, const json& v,
              const Fail& fail);

// Over a table's paths: whether `path` is a group (an object holding fields), the names directly
// below `prefix` ("" = the top), the message for an unknown field below `prefix`, the value at a
// dotted path (null when absent), and the check of an object's keys (unknown fields, groups that
// are not objects).
bool isGroup(const std::vector<std::string>& paths, const std::string& path);
std::string childrenOf(const std::vector<std::string>& paths, const std::string& prefix);
std::string unknownFieldMessage(const std::vector<std::string>& paths, const std::string& prefix);
// A material's key that names no block (the blocks are materialBlockNames()).
std::string unknownBlockMessage(const std::vector<std::string>& blocks);
const json* lookup(const json& doc, const std::string& path);
void checkStructure(const json& obj, const std::string& prefix,
                    const std::vector<std::string>& paths, const Fail& fail);
void expectObject(const json& obj, const std::vector<std::string>& paths, const Fail& fail);

template <class T>
std::vector<std::string> pathsOf(const std::vector<Field<T>>& fields) {
  std::vector<std::string> out;
  for (const Field<T>& f : fields) out.emplace_back(f.path);
  return out;
}

// Reads `doc` (an object) into `out`: every key must be a field or group of the table, every
// value valid; absent fields get their defaults. Errors name the field's path (relative to doc).
template <class T>
void read(const std::vector<Field<T>>& fields, const json& doc, T& out, const Fail& fail) {
  const std::vector<std::string> paths = pathsOf(fields);
  expectObject(doc, paths, fail);
  checkStructure(doc, "", paths, fail);
  for (const Field<T>& f : fields) {
    const json* v = lookup(doc, f.path);
    if (!v) {
      if (f.def.kind == Default::Required) raise(fail, f.path, "required field is missing");
      if (f.def.kind == Default::Value) f.apply(out, f.def.value);
      continue;
    }
    validate(f.path, f.type, f.check, *v, fail);
    f.apply(out, *v);
  }
}

// The docs table: | Field | Type | Default | Allowed | [Used by |] Description |.
std::string markdownHeader(bool usedBy);
std::string markdownRow(const std::string& path, Type type, const Default& def, const Check& check,
                        const char* usedBy, const char* doc);
template <class T>
std::string markdownTable(const std::vector<Field<T>>& fields, bool usedBy) {
  std::string out = markdownHeader(usedBy);
  for (const Field<T>& f : fields)
    out += markdownRow(f.path, f.type, f.def, f.check, usedBy ? f.usedBy : nullptr, f.doc);
  return out;
}

}  // namespace moire::schema

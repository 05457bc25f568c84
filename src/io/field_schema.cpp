#include "io/field_schema.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"

namespace moire::schema {

Check any() {
  return {};
}
Check atLeast(double lo) {
  Check c;
  c.lo = lo;
  return c;
}
Check above(double lo) {
  Check c = atLeast(lo);
  c.loOpen = true;
  return c;
}
Check closed(double lo, double hi) {
  Check c;
  c.lo = lo;
  c.hi = hi;
  return c;
}
Check open(double lo, double hi) {
  Check c = closed(lo, hi);
  c.loOpen = c.hiOpen = true;
  return c;
}
Check halfOpen(double lo, double hi) {
  Check c = closed(lo, hi);
  c.hiOpen = true;
  return c;
}
Check openClosed(double lo, double hi) {
  Check c = closed(lo, hi);
  c.loOpen = true;
  return c;
}
Check oneOf(std::vector<int> v) {
  Check c;
  c.oneOf = std::move(v);
  return c;
}
Check nonZero() {
  Check c;
  c.nonZero = true;
  return c;
}
Check nonNegative() {
  return atLeast(0.0);
}
Check oneOfNames(std::vector<std::string> v) {
  Check c;
  c.names = std::move(v);
  return c;
}
Check noted(std::string note) {
  Check c;
  c.note = std::move(note);
  return c;
}

Default dflt(json v) {
  return {Default::Value, std::move(v)};
}
const Default kOptional{Default::Optional, json()};
const Default kRequired{Default::Required, json()};

void raise(const Fail& fail, const std::string& path, const std::string& message) {
  fail(path, message);
  throw InputError("", path, message);  // a Fail that returned: still never go on
}

Fail blockFail(const std::string& file, const std::string& field) {
  return [file, field](const std::string& path, const std::string& message) {
    throw InputError(file, path.empty() ? field : field + "." + path, message);
  };
}

const char* typeName(Type t) {
  switch (t) {
    case Type::Int:
      return "integer";
    case Type::Number:
      return "number";
    case Type::Bool:
      return "boolean";
    case Type::String:
      return "string";
    case Type::Vec2:
      return "array of 2 numbers";
    case Type::Vec3:
      return "array of 3 numbers";
    case Type::Vec4:
      return "array of 4 numbers";
    case Type::Vec2List:
      return "array of [x, y] pairs";
  }
  return "?";
}

std::string fmtNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string fmtJson(const json& v) {
  if (v.is_array()) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + fmtJson(v[i]);
    return out + "]";
  }
  // A string from `--set` is raw bytes; invalid UTF-8 is shown as U+FFFD instead of throwing
  // json::type_error from inside an error message (found by the scene-file fuzzer).
  return v.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::vector<std::string> splitPath(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) parts.push_back(cur);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

std::string describe(Type type, const Check& c) {
  if (!c.note.empty()) return c.note;
  const bool vec =
      type == Type::Vec2 || type == Type::Vec3 || type == Type::Vec4 || type == Type::Vec2List;
  std::string out;
  if (!c.names.empty()) {
    out = "one of " + joinNames(c.names);
  } else if (!c.oneOf.empty()) {
    out = "one of ";
    for (size_t i = 0; i < c.oneOf.size(); ++i) out += (i ? ", " : "") + std::to_string(c.oneOf[i]);
  } else if (c.lo && c.hi) {
    out = std::string(c.loOpen ? "(" : "[") + fmtNumber(*c.lo) + ", " + fmtNumber(*c.hi) +
          (c.hiOpen ? ")" : "]");
    if (vec) out = "each in " + out;
  } else if (c.lo) {
    out = std::string(c.loOpen ? "> " : ">= ") + fmtNumber(*c.lo);
    if (vec) out = "each " + out;
  } else if (c.hi) {
    out = std::string(c.hiOpen ? "< " : "<= ") + fmtNumber(*c.hi);
    if (vec) out = "each " + out;
  }
  if (c.nonZero) out += std::string(out.empty() ? "" : ", ") + "non-zero";
  if (type == Type::String && out.empty()) out = "non-empty";
  return out.empty() ? "any" : out;
}

namespace {

bool inRange(double v, const Check& c) {
  if (c.lo && (c.loOpen ? !(v > *c.lo) : !(v >= *c.lo))) return false;
  if (c.hi && (c.hiOpen ? !(v < *c.hi) : !(v <= *c.hi))) return false;
  return true;
}

// Finite, and within float range: every number field is stored as a float.
bool isFiniteNumber(const json& v) {
  return v.is_number() && std::isfinite(v.get<double>()) &&
         std::abs(v.get<double>()) <= std::numeric_limits<float>::max();
}

void validateNumber(const std::string& path, Type type, const Check& c, const json& v,
                    const Fail& fail) {
  if (type == Type::Int ? !v.is_number_integer() : !isFiniteNumber(v))
    raise(fail, path,
          std::string("expected ") + (type == Type::Int ? "an integer" : "a finite number") +
              ", got " + fmtJson(v));
  const double d = v.get<double>();
  const std::string allowed = "; allowed: " + describe(type, c);
  if (!c.oneOf.empty() && std::find(c.oneOf.begin(), c.oneOf.end(), d) == c.oneOf.end())
    raise(fail, path, "value " + fmtJson(v) + " is not allowed" + allowed);
  if (!inRange(d, c) || (type == Type::Int && std::abs(d) > 2147483647.0))
    raise(fail, path, "value " + fmtJson(v) + " is out of range" + allowed);
}

void validateVector(const std::string& path, Type type, const Check& c, const json& v,
                    const Fail& fail) {
  const size_t n = type == Type::Vec2 ? 2 : type == Type::Vec3 ? 3 : 4;
  if (!v.is_array() || v.size() != n || !std::all_of(v.begin(), v.end(), isFiniteNumber))
    raise(fail, path, std::string("expected an ") + typeName(type) + ", got " + fmtJson(v));
  bool allZero = true;
  for (const json& e : v) {
    if (!inRange(e.get<double>(), c))
      raise(fail, path, "value " + fmtJson(v) + " is out of range; allowed: " + describe(type, c));
    allZero = allZero && e.get<double>() == 0.0;
  }
  if (c.nonZero && allZero) raise(fail, path, "value " + fmtJson(v) + " must be non-zero");
}

}  // namespace

void validate(const std::string& path, Type type, const Check& c, const json& v, const Fail& fail) {
  switch (type) {
    case Type::Bool:
      if (!v.is_boolean()) raise(fail, path, "expected true or false, got " + fmtJson(v));
      return;
    case Type::String:
      if (!v.is_string()) raise(fail, path, "expected a string, got " + fmtJson(v));
      if (v.get<std::string>().empty()) raise(fail, path, "must not be empty");
      if (!c.names.empty() &&
          std::find(c.names.begin(), c.names.end(), v.get<std::string>()) == c.names.end())
        raise(fail, path, "value " + fmtJson(v) + " is not allowed; allowed: " + describe(type, c));
      return;
    case Type::Int:
    case Type::Number:
      validateNumber(path, type, c, v, fail);
      return;
    case Type::Vec2:
    case Type::Vec3:
    case Type::Vec4:
      validateVector(path, type, c, v, fail);
      return;
    case Type::Vec2List: {
      auto pairOk = [](const json& e) {
        return e.is_array() && e.size() == 2 && isFiniteNumber(e[0]) && isFiniteNumber(e[1]);
      };
      if (!v.is_array() || v.empty() || !std::all_of(v.begin(), v.end(), pairOk))
        raise(fail, path, "expected a non-empty array of [x, y] pairs, got " + fmtJson(v));
      for (const json& e : v)
        if (!inRange(e[0].get<double>(), c) || !inRange(e[1].get<double>(), c))
          raise(fail, path,
                "value " + fmtJson(e) + " is out of range; allowed: " + describe(type, c));
      return;
    }
  }
}

namespace {

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

bool isField(const std::vector<std::string>& paths, const std::string& path) {
  return std::find(paths.begin(), paths.end(), path) != paths.end();
}

}  // namespace

bool isGroup(const std::vector<std::string>& paths, const std::string& path) {
  return std::any_of(paths.begin(), paths.end(),
                     [&](const std::string& p) { return startsWith(p, path + "."); });
}

std::string childrenOf(const std::vector<std::string>& paths, const std::string& prefix) {
  std::vector<std::string> names;
  for (std::string p : paths) {
    if (!prefix.empty()) {
      if (!startsWith(p, prefix + ".")) continue;
      p = p.substr(prefix.size() + 1);
    }
    p = p.substr(0, p.find('.'));
    if (std::find(names.begin(), names.end(), p) == names.end()) names.push_back(p);
  }
  return joinNames(names);
}

std::string unknownFieldMessage(const std::vector<std::string>& paths, const std::string& prefix) {
  return "unknown field; known fields here: " + childrenOf(paths, prefix);
}

std::string unknownBlockMessage(const std::vector<std::string>& blocks) {
  return "unknown block; known blocks: " + joinNames(blocks);
}

const json* lookup(const json& doc, const std::string& path) {
  const json* cur = &doc;
  for (const std::string& part : splitPath(path)) {
    if (!cur->is_object()) return nullptr;
    auto it = cur->find(part);
    if (it == cur->end()) return nullptr;
    cur = &*it;
  }
  return cur;
}

void checkStructure(const json& obj, const std::string& prefix,
                    const std::vector<std::string>& paths, const Fail& fail) {
  for (const auto& [key, value] : obj.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    // A key with a dot would alias a nested field ("camera.fov" at the top level); refuse it.
    if (key.find('.') == std::string::npos && !key.empty()) {
      if (isField(paths, path)) continue;
      if (isGroup(paths, path)) {
        if (!value.is_object())
          raise(fail, path,
                "expected an object with fields " + childrenOf(paths, path) + ", got " +
                    fmtJson(value));
        checkStructure(value, path, paths, fail);
        continue;
      }
    }
    raise(fail, path, unknownFieldMessage(paths, prefix));
  }
}

void expectObject(const json& obj, const std::vector<std::string>& paths, const Fail& fail) {
  if (!obj.is_object())
    raise(fail, "",
          "expected an object with fields " + childrenOf(paths, "") + ", got " + fmtJson(obj));
}

std::string markdownHeader(bool usedBy) {
  return usedBy ? "| Field | Type | Default | Allowed | Used by | Description |\n"
                  "|-------|------|---------|---------|---------|-------------|\n"
                : "| Field | Type | Default | Allowed | Description |\n"
                  "|-------|------|---------|---------|-------------|\n";
}

std::string markdownRow(const std::string& path, Type type, const Default& def, const Check& check,
                        const char* usedBy, const char* doc) {
  // Appended piecewise: GCC 12 reports a false -Wrestrict on "`" + std::string(...).
  std::string d;
  if (def.kind == Default::Required) d = "required";
  if (def.kind == Default::Optional) d = "absent";
  if (def.kind == Default::Value) d.append("`").append(fmtJson(def.value)).append("`");
  std::string row = "| `";
  row.append(path).append("` | ").append(typeName(type)).append(" | ").append(d);
  row.append(" | ").append(describe(type, check)).append(" | ");
  if (usedBy) row.append(*usedBy ? usedBy : "all").append(" | ");
  return row.append(doc).append(" |\n");
}

}  // namespace moire::schema

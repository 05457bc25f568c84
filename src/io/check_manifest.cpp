// The `moire check` manifest parser. Every object's keys are checked against the ones it may
// have, so a misspelt field is an error naming it rather than a silently ignored limit.
#include "io/check_manifest.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace moire {

namespace {

constexpr double kBig = 1e300;  // "no upper bound"

// One JSON object of the manifest: its file and dotted field name, for messages.
struct Node {
  const json& j;
  const std::string& file;
  std::string field;

  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw InputError(file, key.empty() ? field : sub(key), msg);
  }
  std::string sub(const std::string& key) const { return field.empty() ? key : field + "." + key; }
  void onlyKeys(std::initializer_list<const char*> keys) const {
    if (!j.is_object()) fail("", "must be an object");
    // A named key, not a structured binding: clang 14 (the fuzz build's compiler) cannot
    // capture a structured binding in a lambda (P1091, C++20, clang 16).
    for (const auto& item : j.items()) {
      const std::string& k = item.key();
      if (std::none_of(keys.begin(), keys.end(), [&](const char* a) { return k == a; }))
        fail(k, "unknown field");
    }
  }
  const json* find(const char* key) const {
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }
  std::string text(const char* key) const {
    const json* v = find(key);
    if (!v->is_string() || v->get<std::string>().empty()) fail(key, "must be a non-empty string");
    return v->get<std::string>();
  }
  double number(const char* key, double lo, double hi) const {
    const json* v = find(key);
    if (!v->is_number()) fail(key, "must be a number");
    const double d = v->get<double>();
    if (d < lo || d > hi)
      fail(key, (hi >= kBig ? "must be at least " + fmt(lo)
                            : "must be in [" + fmt(lo) + ", " + fmt(hi) + "]") +
                    ", not " + fmt(d));
    return d;
  }
  std::vector<std::string> texts(const char* key) const {
    const json* v = find(key);
    if (!v->is_array()) fail(key, "must be an array of strings");
    std::vector<std::string> out;
    for (size_t i = 0; i < v->size(); ++i) {
      if (!(*v)[i].is_string())
        fail(std::string(key) + "[" + std::to_string(i) + "]", "must be a string");
      out.push_back((*v)[i].get<std::string>());
    }
    return out;
  }
  static std::string fmt(double d) {
    std::ostringstream s;
    s << d;
    return s.str();
  }
};

Tolerance parseTolerance(const Node& n) {
  n.onlyKeys({"max_abs", "max_fail_percent", "hard_max_abs", "min_psnr", "max_flip", "reason"});
  Tolerance t;
  if (n.find("max_abs")) t.maxAbs = n.number("max_abs", 0.0, kBig);
  if (n.find("max_fail_percent")) t.maxFailPercent = n.number("max_fail_percent", 0.0, 100.0);
  if (n.find("hard_max_abs")) t.hardMaxAbs = n.number("hard_max_abs", 0.0, kBig);
  if (n.find("min_psnr")) t.minPsnr = n.number("min_psnr", 0.0, kBig);
  if (n.find("max_flip")) t.maxFlip = n.number("max_flip", 0.0, 1.0);
  if (n.find("reason")) t.reason = n.text("reason");
  // A parity-test rule: a tolerance is written next to the reason for its size.
  if (!t.exact() && t.reason.empty())
    n.fail("reason", "required: say why the tolerance is what it is");
  return t;
}

// The fields an entry and the defaults block share; the entry's replace the defaults', except
// "set", which appends (later overrides win, as repeated --set flags do).
void applyShared(const Node& n, CheckEntry& e) {
  if (const json* b = n.find("backends")) {
    e.backends = n.texts("backends");
    std::set<std::string> seen;
    for (size_t i = 0; i < e.backends.size(); ++i) {
      const std::string f = "backends[" + std::to_string(i) + "]";
      if (e.backends[i] != "gpu" && e.backends[i] != "cpu") n.fail(f, "must be \"gpu\" or \"cpu\"");
      if (!seen.insert(e.backends[i]).second)
        n.fail(f, "\"" + e.backends[i] + "\" is listed twice");
    }
    if (b->empty()) n.fail("backends", "must name at least one backend");
  }
  if (n.find("golden_from")) {
    e.goldenFrom = n.text("golden_from");
    if (e.goldenFrom != "gpu" && e.goldenFrom != "cpu")
      n.fail("golden_from", "must be \"gpu\" or \"cpu\"");
  }
  if (n.find("size")) e.size = n.text("size");  // checked as --size is, by the caller
  if (n.find("set"))
    for (const std::string& s : n.texts("set")) e.overrides.push_back(s);
  if (const json* t = n.find("tolerance"))
    e.tolerance = parseTolerance({*t, n.file, n.sub("tolerance")});
}

// A name becomes file names of the report's images: letters, digits, '.', '_' and '-'.
bool plainName(const std::string& s) {
  return !s.empty() && s[0] != '.' && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
  });
}

CheckEntry parseEntry(const Node& n, const CheckEntry& defaults, const fs::path& base) {
  n.onlyKeys({"name", "scene", "golden", "backends", "golden_from", "size", "set", "tolerance"});
  CheckEntry e = defaults;
  e.field = n.field;
  for (const char* key : {"scene", "golden"})
    if (!n.find(key)) n.fail(key, "required");
  const std::string scene = n.text("scene"), golden = n.text("golden");
  e.scene = (base / scene).lexically_normal().string();
  e.golden = (base / golden).lexically_normal().string();
  if (std::error_code ec; !fs::is_regular_file(e.scene, ec))
    n.fail("scene", "\"" + e.scene + "\": file not found");
  const std::string ext = fs::path(golden).extension().string();
  if (ext != ".png" && ext != ".exr")
    n.fail("golden", "unsupported format '" + ext + "' (use .png or .exr)");
  e.name = n.find("name") ? n.text("name") : fs::path(scene).stem().string();
  if (!plainName(e.name))
    n.fail("name", "\"" + e.name + "\" is not a plain name (letters, digits, '.', '_', '-')");
  applyShared(n, e);
  if (e.goldenFrom.empty()) e.goldenFrom = e.backends.front();
  return e;
}

// The JSON syntax error without nlohmann's "[json.exception...]" tag.
std::string jsonMessage(const json::exception& e) {
  const std::string m = e.what();
  const size_t tag = m.find("] ");
  return tag == std::string::npos ? m : m.substr(tag + 2);
}

}  // namespace

CheckManifest parseCheckManifest(const std::string& jsonText, const std::string& path) {
  json doc;
  try {
    doc = json::parse(jsonText);
  } catch (const json::exception& e) {
    throw InputError(path, "", "invalid JSON: " + jsonMessage(e));
  }
  const Node root{doc, path, ""};
  root.onlyKeys({"moire_check", "defaults", "entries"});
  if (const json* v = root.find("moire_check"); !v || *v != 1)
    root.fail("moire_check", std::string(v ? "must be" : "required:") + " 1 (the format version)");
  CheckEntry defaults;
  defaults.backends = {"gpu"};
  if (const json* d = root.find("defaults")) {
    const Node n{*d, path, "defaults"};
    n.onlyKeys({"backends", "golden_from", "size", "set", "tolerance"});
    applyShared(n, defaults);
  }
  const json* entries = root.find("entries");
  if (!entries || !entries->is_array() || entries->empty())
    root.fail("entries", "required: a non-empty array of entries");
  CheckManifest m{path, {}};
  const fs::path base = fs::path(path).parent_path();
  std::set<std::string> names;
  for (size_t i = 0; i < entries->size(); ++i) {
    const Node n{(*entries)[i], path, "entries[" + std::to_string(i) + "]"};
    m.entries.push_back(parseEntry(n, defaults, base));
    if (!names.insert(m.entries.back().name).second)
      n.fail("name",
             "\"" + m.entries.back().name + "\" is used by an earlier entry (give each a name)");
  }
  return m;
}

CheckManifest loadCheckManifest(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot open the manifest");
  std::ostringstream s;
  s << f.rdbuf();
  return parseCheckManifest(s.str(), path);
}

}  // namespace moire

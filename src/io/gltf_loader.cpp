// glTF 2.0 -> moire::Scene. tinygltf parses the JSON / GLB container; everything else is ours:
// file access goes through FsCallbacks that refuse any path outside the glTF's folder, images are
// kept encoded by tinygltf and decoded with OpenImageIO (image_io), and accessors are read and
// bounds-checked here before a single byte is interpreted. Section numbers cite the glTF 2.0 spec.
#include "io/gltf_loader.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <new>
#include <numbers>
#include <optional>
#include <set>

#include <tiny_gltf.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "core/tangents.hpp"
#include "io/base64.hpp"
#include "io/emissive_block.hpp"
#include "io/field_schema.hpp"
#include "io/image_io.hpp"
#include "io/lightmap_block.hpp"
#include "io/mapping_block.hpp"
#include "io/procedural_block.hpp"
#include "io/reflection_block.hpp"
#include "io/relief_block.hpp"
#include "io/scene_file.hpp"
#include "io/special_block.hpp"

namespace moire {
namespace {

namespace fs = std::filesystem;
namespace tg = tinygltf;
using json = nlohmann::json;

// Extensions whose absence of support would change the rendering; anything else listed in
// extensionsRequired is refused (3.12: a client MUST NOT load an asset it cannot support).
// KHR_mesh_quantization only widens the accessor types allowed (the node transform dequantizes)
// and EXT_texture_webp only adds an image format OpenImageIO reads, so both are implemented.
const std::set<std::string> kSupportedExtensions = {"KHR_texture_transform", "KHR_materials_unlit",
                                                    "KHR_mesh_quantization", "EXT_texture_webp",
                                                    "KHR_materials_emissive_strength"};

struct Context {
  std::string file;     // the glTF as given, for messages
  fs::path base;        // canonical folder of the glTF: the only place files come from
  std::string refused;  // a path the file-system guard refused, if any
  std::vector<std::vector<uint8_t>> encoded;  // per image: bytes tinygltf handed over
  std::vector<bool> captured;
  AssetBudget* budget = nullptr;  // what this asset has allocated (LoadLimits::maxAssetMemory)
  // The scene file's materials block (MaterialOverrides), parsed; null when there is none.
  nlohmann::json materialOverrides;
  std::string overridesFile;
  // Buffers tinygltf gets a 3-byte placeholder for: without a uri and without GLB data (glTF 2.0
  // §5.10 buffer.uri: only a GLB's first buffer may omit it; read as zeros, with a warning), or
  // with a URI moire never fetches (`refusal` set: reading one is that error).
  struct NoData {
    std::string refusal;
    uint64_t byteLength = 0;
  };
  std::map<size_t, NoData> noData;
  std::map<size_t, std::string> imageRefusal;  // images whose URI is refused only when sampled
  // Primitives whose indices accessor has no bufferView: tinygltf refuses those, so the
  // document it parses lacks them; (mesh, primitive) -> accessor, put back after parsing.
  std::map<std::pair<size_t, size_t>, int> indicesWithoutView;

  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw InputError(file, field, oneLine(message));
  }
  void warn(const std::string& field, const std::string& message) const {
    say("warning", field, message);
  }
  void note(const std::string& field, const std::string& message) const {
    say("note", field, message);
  }
  // One line per message (moire's contract: each diagnostic is one line on stderr), kept until
  // the asset has loaded: a refused asset prints its error line and nothing else.
  void say(const char* kind, const std::string& field, const std::string& message) const {
    const std::string line = std::string("moire: ") + kind + ": " + file + ": " +
                             (field.empty() ? "" : field + ": ") + oneLine(message);
    if (!seen.insert(line).second) return;
    if (pending.size() < kMaxLines) pending.push_back(line);
  }
  void flush() const {
    for (const std::string& line : pending) std::cerr << line << "\n";
    // A fuzzed file may have 100000 skipped primitives: the rest are counted, not listed.
    if (seen.size() > pending.size())
      std::cerr << "moire: warning: " << file << ": " << seen.size() - pending.size()
                << " more warnings not shown\n";
    pending.clear();
    seen.clear();
  }
  static constexpr size_t kMaxLines = 20;
  mutable std::vector<std::string> pending;
  mutable std::set<std::string> seen;
  static std::string oneLine(const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '\n' || c == '\r') {
        while (!out.empty() && out.back() == ' ') out.pop_back();
        if (!out.empty() && out.back() != ';') out += "; ";
        continue;
      }
      out += c;
    }
    while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
    return out;
  }
};

// ---------------------------------------------------------------------------------------------
// Files: URIs stay inside the glTF's folder.

// True when `p` (after resolving "..", symlinks and relative parts) lies inside `base`. Works on
// canonical paths so that "a/../../x" and a symlink pointing out are both caught.
bool isInside(const fs::path& base, const fs::path& p) {
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  if (ec) return false;
  const fs::path c = fs::weakly_canonical(abs, ec);
  if (ec) return false;
  auto [bi, ci] = std::mismatch(base.begin(), base.end(), c.begin(), c.end());
  return bi == base.end();
}

// RFC 3986 percent-decoding (3.1.3: URIs are relative references, percent-encoded as needed).
std::string percentDecode(const std::string& s) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

bool isDataUri(const std::string& uri) {
  return uri.rfind("data:", 0) == 0;
}

// Checks one external URI before tinygltf sees the document, so the error can name its field.
// `maxBytes`: the largest file the URI may name (tinygltf reads a referenced file whole).
// Returns the refusal of a URI with a scheme (http:, file:), which is never fetched: the caller
// reports it when the data is needed (an unused buffer or image with one is valid glTF).
std::optional<std::string> checkUri(const std::string& uri, const std::string& field,
                                    const Context& ctx, uint64_t maxBytes, const char* limitFlag) {
  if (isDataUri(uri)) return std::nullopt;
  const size_t colon = uri.find(':');
  const size_t slash = uri.find('/');
  if (colon != std::string::npos && (slash == std::string::npos || colon < slash))
    return "URI \"" + uri + "\" has a scheme; only relative paths and data: URIs are allowed";
  const std::string decoded = percentDecode(uri);
  if (decoded.empty()) ctx.fail(field, "empty URI");
  const fs::path rel(decoded);
  // Absolute paths stay refused even with --allow-external-uris: glTF URIs are relative
  // references (3.3 "URIs"), and tinygltf would join one to the folder anyway.
  if (rel.is_absolute() || decoded[0] == '/' || decoded[0] == '\\')
    ctx.fail(field, "absolute path \"" + uri +
                        "\" refused: URIs must be relative to the glTF's folder (3.3)");
  const fs::path full = ctx.base / rel;
  if (!loadLimits().allowExternalUris && !isInside(ctx.base, full))
    ctx.fail(field, "URI \"" + uri + "\" resolves outside the glTF's folder (" + ctx.base.string() +
                        "); refused");
  std::error_code ec;
  if (!fs::is_regular_file(full, ec)) ctx.fail(field, "file not found: \"" + uri + "\"");
  if (const uintmax_t size = fs::file_size(full, ec); !ec && size > maxBytes)
    ctx.fail(field, "\"" + uri + "\" is " + std::to_string(size) + " bytes, over " + limitFlag +
                        " " + std::to_string(maxBytes));
  return std::nullopt;
}

// The file-system guard: tinygltf reaches the disk only through these. Everything outside the
// glTF's folder is refused before it is stat'ed or opened (tinygltf would also try "./<uri>").
bool guardFileExists(const std::string& path, void* user) {
  auto* ctx = static_cast<Context*>(user);
  if (!loadLimits().allowExternalUris && !isInside(ctx->base, path)) {
    if (ctx->refused.empty()) ctx->refused = path;
    return false;
  }
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::string guardExpandFilePath(const std::string& path, void*) {
  return path;  // no "~" or environment expansion: a URI means exactly what it says
}

bool guardReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                        void* user) {
  auto* ctx = static_cast<Context*>(user);
  if (!loadLimits().allowExternalUris && !isInside(ctx->base, path)) {
    if (ctx->refused.empty()) ctx->refused = path;
    if (err) *err += "refused: outside the glTF's folder";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (err) *err += "cannot open";
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

bool guardWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                         void*) {
  if (err) *err += "the loader never writes files";
  return false;
}

// tinygltf's image callback: keep the encoded bytes; decoding happens after parsing, with OIIO.
bool keepEncodedImage(tg::Image*, const int index, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void* user) {
  auto* ctx = static_cast<Context*>(user);
  const auto i = static_cast<size_t>(index);
  if (i >= ctx->encoded.size()) {
    ctx->encoded.resize(i + 1);
    ctx->captured.resize(i + 1, false);
  }
  ctx->encoded[i].assign(bytes, bytes + std::max(size, 0));
  ctx->captured[i] = true;
  return true;
}

std::vector<uint8_t> readFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "file not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "not a regular file");
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw InputError(path, "", "cannot read the file");
  return bytes;
}

uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// The JSON chunk of a GLB, after checking the container byte by byte (glTF 2.0 spec 4.4: a 12-byte
// header magic/version/length, then chunks of length, type and data, lengths multiples of 4,
// chunk 0 JSON, an optional chunk 1 BIN). Messages give the byte offset of the field at fault.
// `bin`: set to the BIN chunk's data (offset, length) when there is one.
std::string glbJson(const std::vector<uint8_t>& b, const Context& ctx,
                    std::optional<std::pair<size_t, size_t>>& bin) {
  auto size = static_cast<uint64_t>(b.size());
  if (size < 12) ctx.fail("", "GLB header needs 12 bytes, the file has " + std::to_string(size));
  if (const uint32_t version = le32(&b[4]); version != 2)
    ctx.fail("", "GLB version " + std::to_string(version) + " at byte 4; moire reads version 2");
  // 4.4.2: length is the GLB's total length. Bytes after it are not part of the GLB (the
  // validator warns, GLB_EXTRA_DATA): ignored, with a warning; a length past the end is an error.
  if (const uint32_t length = le32(&b[8]); length > size || length < 12) {
    ctx.fail("", "GLB header length " + std::to_string(length) +
                     " at byte 8 differs from the file size " + std::to_string(size));
  } else if (length < size) {
    // Only when the chunks end exactly at `length`: else the length itself is what is wrong.
    uint64_t end = 12;
    while (end + 8 <= length && le32(&b[end]) <= length - end - 8)
      end += 8 + uint64_t{le32(&b[end])};
    if (end != length || length < 20)
      ctx.fail("", "GLB header length " + std::to_string(length) +
                       " at byte 8 differs from the file size " + std::to_string(size));
    ctx.warn("", std::to_string(size - length) + " bytes after the GLB header's length " +
                     std::to_string(length) + " (byte 8) are ignored");
    size = length;
  }
  uint64_t at = 12;
  std::string json;
  for (int chunk = 0; at < size; ++chunk) {
    const std::string where =
        "GLB chunk " + std::to_string(chunk) + " at byte " + std::to_string(at);
    if (size - at < 8) ctx.fail("", where + ": 8-byte chunk header cut off by the end of the file");
    const uint32_t len = le32(&b[at]), type = le32(&b[at + 4]);
    if (len > size - at - 8)
      ctx.fail("", where + ": chunk length " + std::to_string(len) + " runs past the end (" +
                       std::to_string(size - at - 8) + " bytes left)");
    if (len % 4 != 0)
      ctx.fail("",
               where + ": chunk length " + std::to_string(len) + " is not a multiple of 4 (4.4.3)");
    if (chunk == 0) {
      if (type != 0x4E4F534Au) ctx.fail("", where + ": the first chunk must be JSON");
      if (len == 0) ctx.fail("", where + ": JSON chunk length 0");
      json.assign(reinterpret_cast<const char*>(&b[at + 8]), len);
    } else if (type == 0x004E4942u) {
      // 4.4.3.1: the BIN chunk, when present, is the second one; chunks of other types are
      // ignored wherever they are.
      if (chunk != 1) ctx.fail("", where + ": a BIN chunk must be the second chunk (4.4.3.1)");
      bin = std::make_pair(static_cast<size_t>(at + 8), static_cast<size_t>(len));
    }
    at += 8 + uint64_t{len};
  }
  if (json.empty()) ctx.fail("", "GLB has no JSON chunk (the file ends at byte 12)");
  return json;
}

// An integer >= 0 at `key` (absent: `dflt`); nullopt for anything else.
std::optional<uint64_t> unsignedField(const json& obj, const char* key, uint64_t dflt) {
  if (!obj.is_object() || !obj.contains(key)) return dflt;
  const json& v = obj[key];
  if (v.is_number_unsigned()) return v.get<uint64_t>();
  if (v.is_number_integer() && v.get<int64_t>() >= 0)
    return static_cast<uint64_t>(v.get<int64_t>());
  return std::nullopt;
}

bool isBase64DataUri(const std::string& uri) {
  const size_t comma = uri.find(',');
  return comma != std::string::npos && uri.compare(comma - std::min<size_t>(comma, 7),
                                                   std::min<size_t>(comma, 7), ";base64") == 0;
}

// The decoded size of a data URI (RFC 2397; base64 per RFC 4648, or percent-encoded text
// without ";base64"), or nullopt when it is not valid. tinygltf decodes it later; this check
// lets the error name the field.
std::optional<uint64_t> dataUriSize(const std::string& uri) {
  const size_t comma = uri.find(',');
  if (comma == std::string::npos) return std::nullopt;
  if (!isBase64DataUri(uri)) return percentDecode(uri.substr(comma + 1)).size();
  const size_t n = uri.size() - comma - 1;
  size_t pad = 0;
  for (size_t i = comma + 1; i < uri.size(); ++i) {
    const char c = uri[i];
    const bool alpha = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       c == '+' || c == '/';
    if (c == '=' && i + 2 >= uri.size()) {
      ++pad;
      continue;
    }
    if (!alpha || pad) return std::nullopt;
  }
  if (n % 4 != 0) return std::nullopt;
  return n / 4 * 3 - pad;
}

// Checks every external URI and every bufferView range in the raw JSON, before tinygltf reads a
// file or copies an image out of a buffer.
void precheckDocument(const json& doc, Context& ctx) {
  auto arr = [&](const char* key) -> const json* {
    auto it = doc.find(key);
    return it != doc.end() && it->is_array() ? &*it : nullptr;
  };
  for (const char* key : {"buffers", "images"}) {
    const json* a = arr(key);
    if (!a) continue;
    for (size_t i = 0; i < a->size(); ++i) {
      const json& e = (*a)[i];
      const std::string field = std::string(key) + "[" + std::to_string(i) + "]";
      const bool isBuffer = key[0] == 'b';
      std::optional<uint64_t> byteLength;
      if (isBuffer) {
        // Before anything is read or decoded: a 60-byte file may claim a 1 TiB buffer.
        byteLength = unsignedField(e, "byteLength", 0);
        if (!byteLength) ctx.fail(field + ".byteLength", "must be an integer >= 0");
        if (*byteLength > loadLimits().maxBufferBytes)
          ctx.fail(field + ".byteLength", std::to_string(*byteLength) +
                                              " bytes is over --max-buffer-bytes " +
                                              std::to_string(loadLimits().maxBufferBytes));
        ctx.budget->charge(*byteLength, field + ".byteLength", "buffer");
        // 5.10: byteLength >= 1. An empty buffer is read as empty, whatever its uri or the GLB
        // BIN chunk hold (tinygltf indexes the first byte of a zero-length GLB buffer).
        if (*byteLength == 0 && e.is_object() && e.contains("byteLength")) {
          ctx.warn(field + ".byteLength", "0 is below the minimum 1 (5.10); read as empty");
          ctx.noData[i] = {};
          continue;
        }
      }
      if (isBuffer && ctx.noData.count(i)) ctx.noData[i].byteLength = *byteLength;
      if (!e.is_object() || !e.contains("uri") || !e["uri"].is_string()) continue;
      const std::string uri = e["uri"].get<std::string>();
      if (isDataUri(uri)) {
        const std::optional<uint64_t> n = dataUriSize(uri);
        if (!n) ctx.fail(field + ".uri", "data URI is not valid base64 (RFC 4648)");
        if (byteLength && *n < *byteLength)
          ctx.fail(field + ".uri", "data URI holds " + std::to_string(*n) +
                                       " bytes, fewer than byteLength " +
                                       std::to_string(*byteLength));
      }
      const std::optional<std::string> refusal =
          isBuffer ? checkUri(uri, field + ".uri", ctx, loadLimits().maxBufferBytes,
                              "--max-buffer-bytes")
                   : checkUri(uri, field + ".uri", ctx, loadLimits().maxAssetMemory,
                              "--max-asset-memory");
      if (refusal && isBuffer) ctx.noData[i] = {*refusal, *byteLength};
      if (refusal && !isBuffer) ctx.imageRefusal[i] = *refusal;
    }
  }
  // tinygltf hands image bytes straight out of a bufferView without checking its range.
  const json* buffers = arr("buffers");
  const json* views = arr("bufferViews");
  if (!views) return;
  for (size_t i = 0; i < views->size(); ++i) {
    const json& v = (*views)[i];
    const std::string field = "bufferViews[" + std::to_string(i) + "]";
    if (!v.is_object() || !v.contains("buffer")) continue;  // tinygltf reports it
    const std::optional<uint64_t> bi = unsignedField(v, "buffer", 0);
    if (!bi) ctx.fail(field + ".buffer", "must be an integer >= 0");
    const uint64_t b = *bi;
    if (!buffers || b >= buffers->size())
      ctx.fail(field + ".buffer", "buffer " + std::to_string(b) + " does not exist");
    const json& buf = (*buffers)[b];
    const auto off = unsignedField(v, "byteOffset", 0), len = unsignedField(v, "byteLength", 0);
    const auto blen = unsignedField(buf, "byteLength", 0);
    if (!off || !len || !blen)
      ctx.fail(field, "byteOffset, byteLength and the buffer's byteLength must be integers >= 0");
    if (*off > *blen || *len > *blen - *off)
      ctx.fail(field, "range [" + std::to_string(*off) + ", +" + std::to_string(*len) +
                          ") exceeds buffers[" + std::to_string(b) + "].byteLength " +
                          std::to_string(*blen));
  }
  // tinygltf copies an image's bytes out of its bufferView while parsing: one in a buffer
  // without data must be refused before that (markUrilessBuffers).
  const json* images = arr("images");
  for (size_t i = 0; images && i < images->size(); ++i) {
    const auto v = unsignedField((*images)[i], "bufferView", views->size());
    if (!v || *v >= views->size()) continue;  // absent, or tinygltf reports it
    const auto b = unsignedField((*views)[*v], "buffer", 0);
    if (b && ctx.noData.count(*b))
      ctx.fail("images[" + std::to_string(i) + "].bufferView",
               "bufferViews[" + std::to_string(*v) + "] lies in buffers[" + std::to_string(*b) +
                   "], which has no data: " +
                   (ctx.noData[*b].refusal.empty() ? "no uri (glTF 2.0 §5.10 buffer.uri)"
                                                   : ctx.noData[*b].refusal));
  }
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// glTF 2.0 §5 gives integer properties the JSON Schema type "integer", and JSON Schema counts
// 1.0 as an integer (the validator accepts it); tinygltf reads integers only from JSON integers.
// Every integral number becomes an integer (unsigned when >= 0, as nlohmann parses "1") before
// tinygltf sees the document. Iterative with a depth limit: the serializer that hands the
// document on recurses, and a file of 500000 "[" must not overflow the stack there.
void normalizeIntegers(json& doc, const Context& ctx) {
  constexpr size_t kMaxDepth = 512;
  std::vector<std::pair<json*, size_t>> stack{{&doc, 0}};
  while (!stack.empty()) {
    auto [v, depth] = stack.back();
    stack.pop_back();
    if (depth > kMaxDepth) ctx.fail("", "JSON nested deeper than 512 levels");
    if (v->is_number_float()) {
      const double d = v->get<double>();
      if (std::floor(d) == d && std::abs(d) <= 9007199254740992.0)  // 2^53: exact in a double
        *v = d >= 0.0 ? json(static_cast<uint64_t>(d)) : json(static_cast<int64_t>(d));
    } else if (v->is_structured()) {
      for (json& c : *v) stack.emplace_back(&c, depth + 1);
    }
  }
}

// glTF 2.0 §5.10 buffer.uri: undefined only for a GLB's first buffer, which is the BIN chunk.
// Any other buffer without a uri holds no data: valid as long as nothing reads it (the validator
// accepts an asset whose accessors read one: its data may come from elsewhere), read as zeros
// with a warning. tinygltf would try to open the folder itself ("./") for it.
void markUrilessBuffers(const json& doc, bool glbBin, Context& ctx) {
  auto it = doc.find("buffers");
  if (it == doc.end() || !it->is_array()) return;
  for (size_t i = 0; i < it->size(); ++i) {
    const json& b = (*it)[i];
    if (b.is_object() && !b.contains("uri") && !(glbBin && i == 0)) ctx.noData[i] = {};
  }
}

// The document tinygltf parses, after the prechecks: a 3-byte placeholder for each buffer
// without data and each image whose URI is refused; data URIs as base64 with a media type
// tinygltf knows (it reads "data:image/webp;base64," or an RFC 2397 URI without ";base64" as a
// file name); no indices accessor without a bufferView (tinygltf refuses those, 5.1 allows them).
void rewriteForTinygltf(json& doc, Context& ctx) {
  const std::string placeholder = "data:application/octet-stream;base64,AAAA";
  for (const auto& [i, nd] : ctx.noData) {
    json& b = doc["buffers"][i];
    b["uri"] = placeholder;
    b["byteLength"] = 3;
  }
  for (const auto& [i, why] : ctx.imageRefusal) doc["images"][i]["uri"] = placeholder;
  for (const char* key : {"buffers", "images"}) {
    auto a = doc.find(key);
    if (a == doc.end() || !a->is_array()) continue;
    for (json& e : *a) {
      if (!e.is_object() || !e.contains("uri") || !e["uri"].is_string()) continue;
      const std::string uri = e["uri"].get<std::string>();
      if (!isDataUri(uri)) continue;
      const size_t comma = uri.find(',');
      e["uri"] = "data:application/octet-stream;base64," +
                 (isBase64DataUri(uri) ? uri.substr(comma + 1)
                                       : base64Encode(percentDecode(uri.substr(comma + 1))));
    }
  }
  auto meshes = doc.find("meshes");
  auto accessors = doc.find("accessors");
  if (meshes == doc.end() || !meshes->is_array() || accessors == doc.end() ||
      !accessors->is_array())
    return;
  for (size_t mi = 0; mi < meshes->size(); ++mi) {
    json& mesh = (*meshes)[mi];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
      continue;
    for (size_t pi = 0; pi < mesh["primitives"].size(); ++pi) {
      json& prim = mesh["primitives"][pi];
      const auto a = unsignedField(prim, "indices", accessors->size());
      if (!a || *a >= accessors->size() || !(*accessors)[*a].is_object() ||
          (*accessors)[*a].contains("bufferView"))
        continue;
      ctx.indicesWithoutView[{mi, pi}] = static_cast<int>(*a);
      prim.erase("indices");
    }
  }
}

// After tinygltf: buffers without a uri as zeros, the indices taken out put back.
void restoreAfterTinygltf(tg::Model& model, const Context& ctx) {
  for (const auto& [i, nd] : ctx.noData)
    if (nd.refusal.empty() && i < model.buffers.size())
      model.buffers[i].data.assign(static_cast<size_t>(nd.byteLength), 0);
  for (const auto& [mp, a] : ctx.indicesWithoutView)
    if (mp.first < model.meshes.size() && mp.second < model.meshes[mp.first].primitives.size())
      model.meshes[mp.first].primitives[mp.second].indices = a;
}

// A GLB of the rewritten JSON and the original BIN chunk (4.4: header, JSON chunk padded with
// spaces to 4 bytes, BIN chunk); chunks of unknown types are dropped (4.4.3.1: ignored).
std::vector<uint8_t> rebuildGlb(const std::string& text, const std::vector<uint8_t>& original,
                                const std::optional<std::pair<size_t, size_t>>& bin) {
  std::string j = text;
  while (j.size() % 4) j += ' ';
  const size_t binLen = bin ? bin->second : 0;
  const size_t total = 12 + 8 + j.size() + (bin ? 8 + binLen : 0);
  std::vector<uint8_t> out;
  out.reserve(total);
  auto put32 = [&](uint64_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<uint8_t>(v >> (8 * k)));
  };
  out.insert(out.end(), {'g', 'l', 'T', 'F'});
  put32(2);
  put32(total);
  put32(j.size());
  put32(0x4E4F534Au);
  out.insert(out.end(), j.begin(), j.end());
  if (bin) {
    put32(binLen);
    put32(0x004E4942u);
    out.insert(out.end(), original.begin() + static_cast<long>(bin->first),
               original.begin() + static_cast<long>(bin->first + binLen));
  }
  return out;
}

json parseJson(const std::string& text, bool glb, size_t fileSize, const Context& ctx) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is 1-based in nlohmann; report the offset in the file (the GLB JSON chunk starts at
    // byte 20).
    std::string msg = e.what();
    const size_t tag = msg.find("] ");
    if (tag != std::string::npos) msg = msg.substr(tag + 2);
    ctx.fail("", "invalid JSON at byte " + std::to_string(e.byte - 1 + (glb ? 20 : 0)) + " of " +
                     std::to_string(fileSize) + ": " + msg);
  } catch (const json::exception& e) {
    // A number out of double's range (out_of_range.406) is the parser's too, not a syntax error.
    std::string msg = e.what();
    const size_t tag = msg.find("] ");
    if (tag != std::string::npos) msg = msg.substr(tag + 2);
    ctx.fail("", "invalid JSON: " + msg);
  }
}

// Accessors that no primitive reads (animation and skin data, unused ones) cannot change the
// image, but tinygltf refuses a whole document for one with an unknown type or componentType
// (3.6.2.2): for those the error is a warning, and tinygltf gets a valid stand-in.
void ignoreBrokenUnusedAccessors(json& doc, const Context& ctx) {
  auto accessors = doc.find("accessors");
  if (accessors == doc.end() || !accessors->is_array()) return;
  std::set<uint64_t> read;
  if (auto meshes = doc.find("meshes"); meshes != doc.end() && meshes->is_array())
    for (const json& mesh : *meshes) {
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
        continue;
      for (const json& prim : mesh["primitives"]) {
        if (!prim.is_object()) continue;
        if (auto i = unsignedField(prim, "indices", UINT64_MAX)) read.insert(*i);
        if (prim.contains("attributes") && prim["attributes"].is_object())
          for (const json& a : prim["attributes"])
            if (a.is_number_unsigned()) read.insert(a.get<uint64_t>());
      }
    }
  static const std::set<std::string> types = {"SCALAR", "VEC2", "VEC3", "VEC4",
                                              "MAT2",   "MAT3", "MAT4"};
  static const std::set<uint64_t> componentTypes = {5120, 5121, 5122, 5123, 5125, 5126};
  for (size_t i = 0; i < accessors->size(); ++i) {
    json& a = (*accessors)[i];
    if (read.count(i) || !a.is_object()) continue;
    const std::string f = "accessors[" + std::to_string(i) + "]";
    const std::string why = "; no primitive reads this accessor: ignored";
    if (!a.contains("type") || !a["type"].is_string() ||
        !types.count(a["type"].get<std::string>())) {
      ctx.warn(f + ".type", "not an accessor type (3.6.2.2)" + why);
      a["type"] = "SCALAR";
    }
    const auto ct = unsignedField(a, "componentType", 0);
    if (!ct || !componentTypes.count(*ct)) {
      ctx.warn(f + ".componentType", "not a component type (3.6.2.2)" + why);
      a["componentType"] = 5126;
    }
  }
}

// Parses the container with tinygltf, every file access guarded.
tg::Model parseModel(const std::vector<uint8_t>& bytes, Context& ctx) {
  const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  if (lowerExtension(ctx.file) == ".glb" && !glb)
    ctx.fail("", "not a GLB file: the header does not start with \"glTF\"");
  if (bytes.size() > 0xFFFFFFFFu) ctx.fail("", "file too large");

  std::optional<std::pair<size_t, size_t>> bin;
  const std::string text = glb ? glbJson(bytes, ctx, bin) : std::string(bytes.begin(), bytes.end());
  json doc = parseJson(text, glb, bytes.size(), ctx);
  if (!doc.is_object()) ctx.fail("", "the top level of a glTF must be a JSON object");
  normalizeIntegers(doc, ctx);
  ignoreBrokenUnusedAccessors(doc, ctx);
  markUrilessBuffers(doc, glb && bin, ctx);
  precheckDocument(doc, ctx);
  rewriteForTinygltf(doc, ctx);
  // What tinygltf parses: the document as checked and normalized here.
  const std::string checked = doc.dump(-1, ' ', false, json::error_handler_t::replace);
  const std::vector<uint8_t> container =
      glb ? rebuildGlb(checked, bytes, bin) : std::vector<uint8_t>(checked.begin(), checked.end());

  tg::TinyGLTF loader;
  loader.SetImageLoader(keepEncodedImage, &ctx);
  loader.SetFsCallbacks(tg::FsCallbacks{guardFileExists, guardExpandFilePath, guardReadWholeFile,
                                        guardWriteWholeFile, &ctx});
  tg::Model model;
  std::string err, warn;
  const std::string baseDir = fs::path(ctx.file).parent_path().string();
  if (container.size() > 0xFFFFFFFFu) ctx.fail("", "file too large");
  const auto size = static_cast<unsigned int>(container.size());
  bool ok = false;
  try {
    ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, container.data(), size, baseDir)
             : loader.LoadASCIIFromString(&model, &err, &warn,
                                          reinterpret_cast<const char*>(container.data()), size,
                                          baseDir);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // The prechecks above are meant to leave tinygltf nothing to throw on; should one slip
    // through, it is still this file's fault, not an internal error.
    ctx.fail("", std::string(glb ? "invalid GLB: " : "invalid glTF: ") + e.what());
  }
  if (!ctx.refused.empty())
    ctx.fail("", "refused to read \"" + ctx.refused + "\": outside the glTF's folder");
  if (!ok) ctx.fail("", std::string(glb ? "invalid GLB: " : "invalid glTF: ") + trimmed(err));
  if (!warn.empty()) ctx.warn("", trimmed(warn));
  restoreAfterTinygltf(model, ctx);
  return model;
}

// ---------------------------------------------------------------------------------------------
// Accessors (3.6.2): bounds-checked reads of every component as double, normalized integers
// decoded with the spec's equations (3.11: f = c / (2^n - 1), signed: max(c / (2^(n-1) - 1), -1)).

int componentSize(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

double readComponent(const uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const auto v = static_cast<int8_t>(*p);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? *p / 255.0 : *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

std::string accName(int index) {
  return "accessors[" + std::to_string(index) + "]";
}

// A checked view of `count` elements of `elemSize` bytes, `stride` apart, in a buffer view.
const uint8_t* viewRange(const tg::Model& m, int viewIndex, size_t offset, size_t count,
                         size_t elemSize, size_t stride, const std::string& field,
                         const std::string& what, const Context& ctx) {
  if (viewIndex < 0 || static_cast<size_t>(viewIndex) >= m.bufferViews.size())
    ctx.fail(field, what + ": bufferView " + std::to_string(viewIndex) + " does not exist");
  const tg::BufferView& v = m.bufferViews[static_cast<size_t>(viewIndex)];
  const std::string vname = "bufferViews[" + std::to_string(viewIndex) + "]";
  if (v.buffer < 0 || static_cast<size_t>(v.buffer) >= m.buffers.size())
    ctx.fail(field, vname + ": buffer " + std::to_string(v.buffer) + " does not exist");
  if (auto nd = ctx.noData.find(static_cast<size_t>(v.buffer)); nd != ctx.noData.end()) {
    const std::string bname = "buffers[" + std::to_string(v.buffer) + "]";
    if (!nd->second.refusal.empty()) ctx.fail(bname + ".uri", nd->second.refusal);
    ctx.warn(bname, "no uri and no GLB BIN chunk (glTF 2.0 §5.10 buffer.uri): its " +
                        std::to_string(nd->second.byteLength) + " bytes are read as zeros");
  }
  const std::vector<unsigned char>& data = m.buffers[static_cast<size_t>(v.buffer)].data;
  if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset)
    ctx.fail(field, vname + " exceeds buffers[" + std::to_string(v.buffer) + "] (" +
                        std::to_string(data.size()) + " bytes)");
  if (count == 0) return data.data();
  // Last element ends at offset + (count - 1) * stride + elemSize; computed without overflow.
  const size_t len = v.byteLength;
  if (offset > len || elemSize > len - offset || (count - 1) > (len - offset - elemSize) / stride)
    ctx.fail(field, what + ": " + std::to_string(count) + " elements of " +
                        std::to_string(elemSize) + " bytes (stride " + std::to_string(stride) +
                        ", offset " + std::to_string(offset) + ") exceed " + vname + " (" +
                        std::to_string(len) + " bytes)");
  return data.data() + v.byteOffset + offset;
}

struct AccessorData {
  size_t count = 0;
  int comps = 0;
  std::vector<double> v;  // count * comps
};

AccessorData readAccessor(const tg::Model& m, int index, const std::string& field,
                          const std::vector<int>& allowedTypes, const Context& ctx) {
  if (index < 0 || static_cast<size_t>(index) >= m.accessors.size())
    ctx.fail(field, "accessor " + std::to_string(index) + " does not exist");
  const tg::Accessor& a = m.accessors[static_cast<size_t>(index)];
  const std::string name = accName(index);
  if (std::find(allowedTypes.begin(), allowedTypes.end(), a.type) == allowedTypes.end())
    ctx.fail(field, name + " has an unsupported type for this attribute (3.7.2.1)");
  const int csize = componentSize(a.componentType);
  if (csize == 0)
    ctx.fail(field, name + ": invalid componentType " + std::to_string(a.componentType));
  AccessorData out;
  out.count = a.count;
  out.comps = tg::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  const size_t elem = static_cast<size_t>(csize) * static_cast<size_t>(out.comps);
  const auto comps = static_cast<size_t>(out.comps);
  // The range is checked before anything is allocated: a count of 2^60 must not reach a vector.
  const uint8_t* src = nullptr;
  size_t stride = elem;
  if (a.bufferView >= 0) {
    if (static_cast<size_t>(a.bufferView) >= m.bufferViews.size())
      ctx.fail(field, name + ": bufferView " + std::to_string(a.bufferView) + " does not exist");
    const tg::BufferView& view = m.bufferViews[static_cast<size_t>(a.bufferView)];
    stride = view.byteStride ? view.byteStride : elem;
    if (stride < elem)
      ctx.fail(field, name + ": byteStride " + std::to_string(stride) +
                          " is smaller than an element (" + std::to_string(elem) + " bytes)");
    src = viewRange(m, a.bufferView, a.byteOffset, out.count, elem, stride, field, name, ctx);
  }
  // Without a bufferView the accessor is all zeros (glTF 2.0 §5.1 accessor.bufferView: "When
  // undefined, the accessor MUST be initialized with zeros"), then sparse values apply.
  // Decoded as doubles: count * comps * 8 bytes, against the asset's memory limit.
  if (out.count > loadLimits().maxAssetMemory / (comps * sizeof(double)))
    ctx.fail(field, name + ": count " + std::to_string(out.count) + " x " + std::to_string(comps) +
                        " components is over --max-asset-memory " +
                        std::to_string(loadLimits().maxAssetMemory) + " bytes");
  ctx.budget->charge(out.count * comps * sizeof(double), field, name);
  // No bufferView: zeros, sparse substitution (3.6.2.3 Sparse Accessors) may replace some.
  out.v.assign(out.count * comps, 0.0);
  auto decode = [&](const uint8_t* p, size_t i) {
    for (size_t c = 0; c < comps; ++c)
      out.v[i * comps + c] =
          readComponent(p + c * static_cast<size_t>(csize), a.componentType, a.normalized);
  };
  if (src)
    for (size_t i = 0; i < out.count; ++i) decode(src + i * stride, i);
  if (a.sparse.isSparse) {
    const auto n = static_cast<size_t>(std::max(a.sparse.count, 0));
    const int icsize = componentSize(a.sparse.indices.componentType);
    if (icsize == 0 || a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
      ctx.fail(field, name + ".sparse.indices: invalid componentType");
    const uint8_t* ip =
        viewRange(m, a.sparse.indices.bufferView, static_cast<size_t>(a.sparse.indices.byteOffset),
                  n, static_cast<size_t>(icsize), static_cast<size_t>(icsize), field,
                  name + ".sparse.indices", ctx);
    const uint8_t* vp =
        viewRange(m, a.sparse.values.bufferView, static_cast<size_t>(a.sparse.values.byteOffset), n,
                  elem, elem, field, name + ".sparse.values", ctx);
    for (size_t k = 0; k < n; ++k) {
      const auto i = static_cast<size_t>(readComponent(ip + k * static_cast<size_t>(icsize),
                                                       a.sparse.indices.componentType, false));
      if (i >= out.count)
        ctx.fail(field, name + ".sparse.indices[" + std::to_string(k) + "] = " + std::to_string(i) +
                            " is out of range (count " + std::to_string(out.count) + ")");
      decode(vp + k * elem, i);
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Meshes (3.7.2)

// Triangle list indices for a primitive's vertex sequence, per 3.7.2.1's topology table.
std::vector<uint32_t> triangulate(const std::vector<uint32_t>& seq, int mode) {
  std::vector<uint32_t> out;
  const size_t n = seq.size();
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    out.assign(seq.begin(), seq.begin() + static_cast<long>(n - n % 3));
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    // p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}: every other triangle flips to keep the winding.
    for (size_t i = 0; i + 2 < n; ++i)
      out.insert(out.end(), {seq[i], seq[i + 1 + i % 2], seq[i + 2 - i % 2]});
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    // p_i = {v_{i+1}, v_{i+2}, v_0}
    for (size_t i = 0; i + 2 < n; ++i) out.insert(out.end(), {seq[i + 1], seq[i + 2], seq[0]});
  }
  return out;
}

const char* modeName(int mode) {
  switch (mode) {
    case 0:
      return "POINTS";
    case 1:
      return "LINES";
    case 2:
      return "LINE_LOOP";
    case 3:
      return "LINE_STRIP";
    default:
      return "unknown";
  }
}

// The component types each attribute may have: glTF 2.0 §3.7.2.1's attribute table (POSITION,
// NORMAL float; TEXCOORD_n, COLOR_n float or normalized unsigned byte / short), widened by
// KHR_mesh_quantization when the asset uses it (POSITION and TEXCOORD_n: byte, unsigned byte,
// short, unsigned short, normalized or not; NORMAL: normalized byte or short). Integer values
// that are not normalized are read as they are: the node transform dequantizes them.
void checkAttributeComponents(const tg::Model& m, const tg::Primitive& src, const std::string& af,
                              const Context& ctx) {
  const bool quantized = std::find(m.extensionsUsed.begin(), m.extensionsUsed.end(),
                                   "KHR_mesh_quantization") != m.extensionsUsed.end();
  enum Allowed { FloatOnly, FloatOrNormUnsigned, AnyInt, NormSigned };
  auto ok = [](const tg::Accessor& a, Allowed allowed) {
    const int t = a.componentType;
    const bool small =
        t == TINYGLTF_COMPONENT_TYPE_BYTE || t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
        t == TINYGLTF_COMPONENT_TYPE_SHORT || t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    const bool unsignedSmall =
        t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    const bool signedSmall =
        t == TINYGLTF_COMPONENT_TYPE_BYTE || t == TINYGLTF_COMPONENT_TYPE_SHORT;
    if (t == TINYGLTF_COMPONENT_TYPE_FLOAT) return true;
    switch (allowed) {
      case FloatOnly:
        return false;
      case FloatOrNormUnsigned:
        return a.normalized && unsignedSmall;
      case AnyInt:
        return small;
      case NormSigned:
        return a.normalized && signedSmall;
    }
    return false;
  };
  auto require = [&](const std::string& name, Allowed base, Allowed withQuantization,
                     const char* what) {
    auto it = src.attributes.find(name);
    if (it == src.attributes.end() || it->second < 0 ||
        static_cast<size_t>(it->second) >= m.accessors.size())
      return;
    const tg::Accessor& a = m.accessors[static_cast<size_t>(it->second)];
    if (ok(a, base) || (quantized && ok(a, withQuantization))) return;
    ctx.fail(af + name, accName(it->second) + ": componentType " + std::to_string(a.componentType) +
                            (a.normalized ? " (normalized)" : "") + " is not allowed for " + name +
                            " (3.7.2.1: " + what +
                            (quantized ? "" : "; more with KHR_mesh_quantization") + ")");
  };
  require("POSITION", FloatOnly, AnyInt,
          quantized ? "float, or byte/short signed or not" : "float");
  require("NORMAL", FloatOnly, NormSigned,
          quantized ? "float or normalized signed byte/short" : "float");
  for (const char* uv : {"TEXCOORD_0", "TEXCOORD_1"})
    require(uv, FloatOrNormUnsigned, AnyInt,
            quantized ? "float, or byte/short signed or not"
                      : "float or normalized unsigned byte/short");
  require("COLOR_0", FloatOrNormUnsigned, FloatOrNormUnsigned,
          "float or normalized unsigned byte/short");
  require("TANGENT", FloatOnly, NormSigned,
          quantized ? "float or normalized signed byte/short" : "float");
}

// Converts one primitive; false when it is skipped (not triangles, or no positions).
bool convertPrimitive(const tg::Model& m, const tg::Primitive& src, const std::string& field,
                      const Context& ctx, Primitive& dst) {
  const int mode = src.mode < 0 ? TINYGLTF_MODE_TRIANGLES : src.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    ctx.warn(field, "mode " + std::to_string(mode) + " (" + modeName(mode) +
                        ") is not rendered; primitive skipped");
    return false;
  }
  auto attr = [&](const char* name) {
    auto it = src.attributes.find(name);
    return it == src.attributes.end() ? -1 : it->second;
  };
  const int posIndex = attr("POSITION");
  if (posIndex < 0) {
    // 3.7.2.1: "When positions are not specified, client implementations SHOULD skip [it]".
    ctx.warn(field, "no POSITION attribute; primitive skipped");
    return false;
  }
  if (src.material >= static_cast<int>(m.materials.size()))
    ctx.fail(field + ".material", "material " + std::to_string(src.material) + " does not exist");
  dst.material = src.material;

  const std::string af = field + ".attributes.";
  checkAttributeComponents(m, src, af, ctx);
  const AccessorData pos = readAccessor(m, posIndex, af + "POSITION", {TINYGLTF_TYPE_VEC3}, ctx);
  const size_t n = pos.count;
  for (size_t i = 0; i < pos.v.size(); ++i)
    if (!std::isfinite(pos.v[i]) || std::abs(pos.v[i]) > 3.4e38)
      ctx.fail(af + "POSITION",
               "vertex " + std::to_string(i / 3) + " has a non-finite (NaN or Inf) position");
  auto optional = [&](const char* name, const std::vector<int>& types) {
    AccessorData d;
    const int idx = attr(name);
    if (idx < 0) return d;
    d = readAccessor(m, idx, af + name, types, ctx);
    // 3.7.2.1: all attribute accessors of a primitive MUST have the same count.
    if (d.count != n)
      ctx.fail(af + name, accName(idx) + " has " + std::to_string(d.count) +
                              " elements but POSITION has " + std::to_string(n));
    return d;
  };
  const AccessorData nrm = optional("NORMAL", {TINYGLTF_TYPE_VEC3});
  const AccessorData uv0 = optional("TEXCOORD_0", {TINYGLTF_TYPE_VEC2});
  const AccessorData uv1 = optional("TEXCOORD_1", {TINYGLTF_TYPE_VEC2});
  const AccessorData col = optional("COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4});
  // 3.7.2.1 TANGENT: VEC4, xyz a unit vector, w = +1 or -1 the bitangent's sign.
  const AccessorData tan = optional("TANGENT", {TINYGLTF_TYPE_VEC4});
  for (size_t i = 0; i < tan.v.size(); ++i)
    if (!std::isfinite(tan.v[i]))
      ctx.fail(af + "TANGENT", "vertex " + std::to_string(i / 4) + " has a non-finite tangent");

  std::vector<Vertex> verts(n);
  for (size_t i = 0; i < n; ++i) {
    Vertex& v = verts[i];
    v.position = glm::vec3(pos.v[i * 3], pos.v[i * 3 + 1], pos.v[i * 3 + 2]);
    if (nrm.count) v.normal = glm::vec3(nrm.v[i * 3], nrm.v[i * 3 + 1], nrm.v[i * 3 + 2]);
    if (uv0.count) v.uv0 = glm::vec2(uv0.v[i * 2], uv0.v[i * 2 + 1]);
    if (uv1.count) v.uv1 = glm::vec2(uv1.v[i * 2], uv1.v[i * 2 + 1]);
    if (tan.count)  // w's sign only: a w that is not exactly +-1 is read as its sign
      v.tangent = glm::vec4(tan.v[i * 4], tan.v[i * 4 + 1], tan.v[i * 4 + 2],
                            tan.v[i * 4 + 3] < 0.0 ? -1.0 : 1.0);
    if (col.count) {
      const auto c = static_cast<size_t>(col.comps);
      v.color = glm::vec4(col.v[i * c], col.v[i * c + 1], col.v[i * c + 2],
                          c == 4 ? col.v[i * c + 3] : 1.0);
    }
  }

  std::vector<uint32_t> seq;
  if (src.indices >= 0) {
    const std::string f = field + ".indices";
    const tg::Accessor* ia = static_cast<size_t>(src.indices) < m.accessors.size()
                                 ? &m.accessors[static_cast<size_t>(src.indices)]
                                 : nullptr;
    if (ia && ia->componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        ia->componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ia->componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      ctx.fail(f, accName(src.indices) + ": indices must be unsigned byte, short or int (3.7.2.1)");
    if (ia && ia->normalized)
      ctx.fail(f, accName(src.indices) + ": indices must not be normalized");
    const AccessorData idx = readAccessor(m, src.indices, f, {TINYGLTF_TYPE_SCALAR}, ctx);
    seq.resize(idx.count);
    for (size_t i = 0; i < idx.count; ++i) {
      if (idx.v[i] >= static_cast<double>(n))
        ctx.fail(f, "index " + std::to_string(static_cast<uint64_t>(idx.v[i])) + " at position " +
                        std::to_string(i) + " is out of range: the primitive has " +
                        std::to_string(n) + " vertices");
      seq[i] = static_cast<uint32_t>(idx.v[i]);
    }
  } else {
    // Non-indexed: the vertices in order (3.7.2.1).
    seq.resize(n);
    for (size_t i = 0; i < n; ++i) seq[i] = static_cast<uint32_t>(i);
  }
  const std::vector<uint32_t> tris = triangulate(seq, mode);

  if (nrm.count) {
    dst.vertices = std::move(verts);
    dst.indices = tris;
  } else {
    // 3.7.2.1: "When normals are not specified, client implementations MUST calculate flat
    // normals": de-index so each triangle's corners carry its face normal.
    dst.vertices.reserve(tris.size());
    for (size_t t = 0; t + 2 < tris.size(); t += 3) {
      Vertex a = verts[tris[t]], b = verts[tris[t + 1]], c = verts[tris[t + 2]];
      const glm::vec3 cr = glm::cross(b.position - a.position, c.position - a.position);
      const float len = glm::length(cr);
      const glm::vec3 fn = len > 0.0f ? cr / len : glm::vec3(0.0f, 0.0f, 1.0f);
      a.normal = b.normal = c.normal = fn;
      for (const Vertex& v : {a, b, c}) {
        dst.indices.push_back(static_cast<uint32_t>(dst.vertices.size()));
        dst.vertices.push_back(v);
      }
    }
  }
  for (const Vertex& v : dst.vertices) dst.bounds.extend(v.position);
  dst.hasTangents = tan.count > 0;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Materials, textures, samplers (3.8, 3.9)

std::optional<glm::vec2> vec2Of(const tg::Value& obj, const char* key) {
  if (!obj.Has(key)) return std::nullopt;
  const tg::Value& v = obj.Get(key);
  if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
    return std::nullopt;
  return glm::vec2(v.Get(0).GetNumberAsDouble(), v.Get(1).GetNumberAsDouble());
}

TextureRef convertTextureRef(const tg::Model& m, const tg::TextureInfo& info,
                             const std::string& field, const Context& ctx) {
  TextureRef ref;
  if (info.index < 0) return ref;
  if (static_cast<size_t>(info.index) >= m.textures.size())
    ctx.fail(field + ".index", "texture " + std::to_string(info.index) + " does not exist");
  ref.texture = info.index;
  ref.texCoord = info.texCoord;
  auto ext = info.extensions.find("KHR_texture_transform");
  if (ext != info.extensions.end() && ext->second.IsObject()) {
    const tg::Value& t = ext->second;
    const std::string tf = field + ".extensions.KHR_texture_transform";
    if (auto o = vec2Of(t, "offset")) ref.transform.offset = *o;
    if (auto s = vec2Of(t, "scale")) ref.transform.scale = *s;
    if (t.Has("rotation") && t.Get("rotation").IsNumber())
      ref.transform.rotation = static_cast<float>(t.Get("rotation").GetNumberAsDouble());
    // The extension's texCoord overrides the textureInfo's (KHR_texture_transform README).
    if (t.Has("texCoord") && t.Get("texCoord").IsNumber())
      ref.texCoord = t.Get("texCoord").GetNumberAsInt();
    for (float v : {ref.transform.offset.x, ref.transform.offset.y, ref.transform.rotation,
                    ref.transform.scale.x, ref.transform.scale.y})
      if (!std::isfinite(v)) ctx.fail(tf, "non-finite value");
  }
  if (ref.texCoord != 0 && ref.texCoord != 1)
    ctx.fail(field + ".texCoord", "TEXCOORD_" + std::to_string(ref.texCoord) +
                                      " is not supported; moire reads TEXCOORD_0 and TEXCOORD_1");
  return ref;
}

// tinygltf's parsed JSON value back to JSON, for the scene-file schema's checks.
nlohmann::json toJson(const tg::Value& v) {
  if (v.IsObject()) {
    nlohmann::json o = nlohmann::json::object();
    for (const std::string& k : v.Keys()) o[k] = toJson(v.Get(k));
    return o;
  }
  if (v.IsArray()) {
    nlohmann::json a = nlohmann::json::array();
    for (size_t i = 0; i < v.ArrayLen(); ++i) a.push_back(toJson(v.Get(static_cast<int>(i))));
    return a;
  }
  if (v.IsBool()) return v.Get<bool>();
  if (v.IsInt()) return v.Get<int>();
  if (v.IsNumber()) return v.GetNumberAsDouble();
  if (v.IsString()) return v.Get<std::string>();
  return nullptr;
}

// One of a material's moire extension blocks with where it came from, for messages: the glTF's
// extras.moire.<block>, or the scene file's materials.<name>.<block> (docs/SCENE_FORMAT.md
// "Per-material settings").
struct MoireBlock {
  nlohmann::json value;  // an object
  std::string file;      // the glTF or the scene file
  std::string field;     // e.g. "materials[2].extras.moire.texture" or "materials.floor.texture"
};
using MoireBlocks = std::map<std::string, MoireBlock>;

// moire's material extension: "extras": {"moire": {"<block>": {...}}}, then the scene file's
// materials["*"] and materials["<name>"] (or the index as text), each block replacing the one
// before. Other keys of extras are the author's and are left alone; unknown keys inside
// extras.moire are errors, so a typo does not silently do nothing.
MoireBlocks moireBlocksOf(const tg::Material& src, size_t index, const std::string& field,
                          const Context& ctx) {
  MoireBlocks blocks;
  const std::vector<std::string>& known = materialBlockNames();
  if (src.extras.IsObject() && src.extras.Has("moire")) {
    const tg::Value& moire = src.extras.Get("moire");
    if (!moire.IsObject()) ctx.fail(field + ".extras.moire", "expected an object");
    for (const std::string& key : moire.Keys()) {
      const std::string f = field + ".extras.moire." + key;
      if (std::find(known.begin(), known.end(), key) == known.end())
        ctx.fail(f, schema::unknownBlockMessage(known));
      nlohmann::json v = toJson(moire.Get(key));
      if (!v.is_object()) ctx.fail(f, "expected an object");
      blocks[key] = {std::move(v), ctx.file, f};
    }
  }
  if (ctx.materialOverrides.is_object())
    for (const std::string& key : {std::string("*"), src.name, std::to_string(index)}) {
      if (key.empty() || (key == std::to_string(index) && key == src.name)) continue;
      auto it = ctx.materialOverrides.find(key);
      if (it == ctx.materialOverrides.end()) continue;
      // The scene file checked the shape (checkMaterials): an object of known blocks.
      for (const auto& [block, value] : it->items())
        blocks[block] = {value, ctx.overridesFile, "materials." + key + "." + block};
    }
  return blocks;
}

TextureSettings textureOverridesOf(const MoireBlocks& blocks) {
  auto it = blocks.find("texture");
  if (it == blocks.end()) return {};
  return parseTextureOverrides(it->second.value.dump(), it->second.file, it->second.field);
}

// The `lightmap` block (fields read by io/lightmap_block.hpp; core/lightmap.hpp,
// docs/SCENE_FORMAT.md "Light maps"). `image` is relative to the file the block is in: a glTF's
// extras resolve against the glTF's folder and must stay inside it (as images[i].uri do), a scene
// file's against the scene file's folder. `texcoord` defaults to 1 when a primitive using the
// material has TEXCOORD_1, else 0. The image is read here (linear RGB: EXR/HDR as is, PNG
// sRGB-decoded); when it cannot be read the error is kept and thrown by a renderer that draws the
// material (LightmapSettings::require), so `moire bake lightmap` can write a light map that does
// not exist yet.
LightmapSettings lightmapOf(const MoireBlocks& blocks, const tg::Model& m, size_t index,
                            const Context& ctx) {
  LightmapSettings lm;
  auto it = blocks.find("lightmap");
  if (it == blocks.end()) return lm;
  const MoireBlock& b = it->second;
  auto fail = [&](const std::string& f, const std::string& msg) {
    throw InputError(b.file, b.field + (f.empty() ? "" : "." + f), msg);
  };
  const LightmapBlock block = parseLightmapBlock(b.value, b.file, b.field);
  lm.enabled = block.enabled;
  if (!lm.enabled) return lm;
  lm.texcoord = 0;
  for (const tg::Mesh& mesh : m.meshes)
    for (const tg::Primitive& p : mesh.primitives)
      if (p.material == static_cast<int>(index) && p.attributes.count("TEXCOORD_1"))
        lm.texcoord = 1;
  lm.texcoord = block.texcoord.value_or(lm.texcoord);
  lm.mode = block.mode;
  lm.intensity = block.intensity;
  lm.image = block.image;
  const fs::path rel(lm.image);
  const bool fromGltf = b.file == ctx.file;
  fs::path full;
  if (fromGltf) {
    if (rel.is_absolute())
      fail("image", "absolute path \"" + lm.image + "\" refused: relative to the glTF's folder");
    full = ctx.base / rel;
    if (!loadLimits().allowExternalUris && !isInside(ctx.base, full))
      fail("image", "\"" + lm.image + "\" resolves outside the glTF's folder (" +
                        ctx.base.string() + "); refused");
  } else {
    full = rel.is_absolute() ? rel : fs::path(b.file).parent_path() / rel;
  }
  lm.path = full.lexically_normal().string();
  lm.errorFile = b.file;
  lm.errorField = b.field + ".image";
  std::error_code ec;
  if (!fs::is_regular_file(full, ec)) {
    lm.errorMessage = "file not found: \"" + lm.path + "\" (bake it with moire bake lightmap)";
    return lm;
  }
  try {
    auto img = std::make_shared<ImageF>(readImageLinear(lm.path));
    if (img->empty()) throw InputError(lm.path, "", "empty image");
    lm.texels = std::move(img);
  } catch (const InputError& e) {
    lm.errorMessage = e.what();
  }
  return lm;
}

// A texture slot moire may render without (emissive, metallic-roughness): a texture coordinate
// set it cannot read (TEXCOORD_2 and up, valid glTF) drops the texture with a warning, so a valid
// asset still renders; every other error stays an error.
TextureRef optionalTextureRef(const tg::Model& m, const tg::TextureInfo& info,
                              const std::string& field, const Context& ctx) {
  try {
    return convertTextureRef(m, info, field, ctx);
  } catch (const InputError& e) {
    if (e.field() != field + ".texCoord") throw;
    ctx.warn(field + ".texCoord",
             "moire reads TEXCOORD_0 and TEXCOORD_1 only; the texture is left out");
    return {};
  }
}

// glTF 2.0 3.9.5 (emission) and 5.19: emissiveFactor, three numbers in [0, 1] (linear);
// emissiveTexture, sRGB RGB (3.9.2: as base colour, the texture's alpha is ignored);
// KHR_materials_emissive_strength's emissiveStrength (>= 0) scales both; then the `emissive`
// block of extras.moire / the scene file (io/emissive_block.hpp).
void convertEmissive(const tg::Model& m, const tg::Material& src, const MoireBlocks& blocks,
                     const std::string& field, const Context& ctx, Material& mat) {
  const std::vector<double>& e = src.emissiveFactor;
  if (e.size() != 3) ctx.fail(field + ".emissiveFactor", "expected 3 numbers");
  for (double v : e)
    if (!(v >= 0.0 && v <= 1.0))
      ctx.fail(field + ".emissiveFactor", "each component must be in [0, 1]");
  mat.emissiveFactor = glm::vec3(e[0], e[1], e[2]);
  mat.emissiveTexture = optionalTextureRef(m, src.emissiveTexture, field + ".emissiveTexture", ctx);
  if (auto it = src.extensions.find("KHR_materials_emissive_strength");
      it != src.extensions.end()) {
    const std::string f = field + ".extensions.KHR_materials_emissive_strength";
    if (!it->second.IsObject()) ctx.fail(f, "expected an object");
    if (it->second.Has("emissiveStrength")) {
      const tg::Value& v = it->second.Get("emissiveStrength");
      const double d = v.IsNumber() ? v.GetNumberAsDouble() : -1.0;
      if (!(d >= 0.0) || !std::isfinite(d) || d > 3.4e38)
        ctx.fail(f + ".emissiveStrength", "expected a finite number >= 0");
      mat.emissiveStrength = static_cast<float>(d);
    }
  }
  if (auto it = blocks.find("emissive"); it != blocks.end()) {
    const EmissiveBlock b = parseEmissiveBlock(it->second.value, it->second.file, it->second.field);
    if (b.factor) mat.emissiveFactor = *b.factor;
    if (b.strength) mat.emissiveStrength = *b.strength;
  }
}

// glTF 2.0 5.22 material.pbrMetallicRoughness: metallicFactor and roughnessFactor in [0, 1]
// (default 1); metallicRoughnessTexture (linear data: roughness in G, metallic in B); and the
// occlusionTexture (R, linear) with its strength. convertModel replaces the data textures' scene
// textures by UNORM twins.
void convertMetallicRoughness(const tg::Model& m, const tg::Material& src, const std::string& field,
                              const Context& ctx, Material& mat) {
  const tg::PbrMetallicRoughness& pbr = src.pbrMetallicRoughness;
  const std::string f = field + ".pbrMetallicRoughness";
  if (!(pbr.metallicFactor >= 0.0 && pbr.metallicFactor <= 1.0))
    ctx.fail(f + ".metallicFactor", "must be in [0, 1]");
  if (!(pbr.roughnessFactor >= 0.0 && pbr.roughnessFactor <= 1.0))
    ctx.fail(f + ".roughnessFactor", "must be in [0, 1]");
  mat.metallicFactor = static_cast<float>(pbr.metallicFactor);
  mat.roughnessFactor = static_cast<float>(pbr.roughnessFactor);
  mat.metallicRoughnessTexture =
      optionalTextureRef(m, pbr.metallicRoughnessTexture, f + ".metallicRoughnessTexture", ctx);
  // 5.23 occlusionTextureInfo: the R channel (linear, a UNORM twin too), strength in [0, 1].
  const tg::OcclusionTextureInfo& occ = src.occlusionTexture;
  if (!(occ.strength >= 0.0 && occ.strength <= 1.0))
    ctx.fail(field + ".occlusionTexture.strength", "must be in [0, 1]");
  tg::TextureInfo info;
  info.index = occ.index;
  info.texCoord = occ.texCoord;
  info.extensions = occ.extensions;
  mat.occlusionTexture = optionalTextureRef(m, info, field + ".occlusionTexture", ctx);
  mat.occlusionStrength = static_cast<float>(occ.strength);
  // 5.24 normalTextureInfo: linear RGB (a UNORM twin), scale any finite number (3.9.3: it
  // scales X and Y of the tangent-space normal).
  const tg::NormalTextureInfo& nrm = src.normalTexture;
  if (!std::isfinite(nrm.scale))
    ctx.fail(field + ".normalTexture.scale", "must be a finite number");
  info.index = nrm.index;
  info.texCoord = nrm.texCoord;
  info.extensions = nrm.extensions;
  mat.normalTexture = optionalTextureRef(m, info, field + ".normalTexture", ctx);
  mat.normalScale = static_cast<float>(nrm.scale);
}

Material convertMaterial(const tg::Model& m, const tg::Material& src, size_t index,
                         const std::string& field, const Context& ctx) {
  Material mat;
  // Each feature's block: parse it from blocks.at("<name>") (value, file, field for messages).
  const MoireBlocks blocks = moireBlocksOf(src, index, field, ctx);
  mat.name = src.name;
  const std::vector<double>& f = src.pbrMetallicRoughness.baseColorFactor;
  if (f.size() != 4)
    ctx.fail(field + ".pbrMetallicRoughness.baseColorFactor", "expected 4 numbers");
  mat.baseColorFactor = glm::vec4(f[0], f[1], f[2], f[3]);
  mat.baseColorTexture = convertTextureRef(m, src.pbrMetallicRoughness.baseColorTexture,
                                           field + ".pbrMetallicRoughness.baseColorTexture", ctx);
  // 3.9.4 (alpha coverage): OPAQUE ignores alpha, MASK compares with alphaCutoff (default 0.5),
  // BLEND composites.
  if (src.alphaMode == "OPAQUE")
    mat.alphaMode = AlphaMode::Opaque;
  else if (src.alphaMode == "MASK")
    mat.alphaMode = AlphaMode::Mask;
  else if (src.alphaMode == "BLEND")
    mat.alphaMode = AlphaMode::Blend;
  else
    ctx.fail(field + ".alphaMode", "unknown alpha mode \"" + src.alphaMode + "\"");
  if (!(src.alphaCutoff >= 0.0)) ctx.fail(field + ".alphaCutoff", "must be >= 0");
  mat.alphaCutoff = static_cast<float>(src.alphaCutoff);
  mat.doubleSided = src.doubleSided;
  mat.unlit = src.extensions.count("KHR_materials_unlit") > 0;
  convertEmissive(m, src, blocks, field, ctx, mat);
  convertMetallicRoughness(m, src, field, ctx, mat);
  mat.textureOverrides = textureOverridesOf(blocks);
  mat.lightmap = lightmapOf(blocks, m, index, ctx);
  if (auto it = blocks.find("mapping"); it != blocks.end())
    mat.mapping = parseMappingBlock(it->second.value, it->second.file, it->second.field);
  if (auto it = blocks.find("reflection"); it != blocks.end())
    mat.reflection = parseReflectionBlock(it->second.value, it->second.file, it->second.field);
  if (auto it = blocks.find("special"); it != blocks.end())
    mat.special = parseSpecialBlock(it->second.value, it->second.file, it->second.field);
  if (auto it = blocks.find("procedural"); it != blocks.end())
    mat.procedural = parseProceduralBlock(it->second.value, it->second.file, it->second.field);
  if (auto it = blocks.find("relief"); it != blocks.end()) {
    mat.relief = parseReliefBlock(it->second.value, it->second.file, it->second.field);
    // The height map must be one of the glTF's textures, with an image (3.8, 5.29).
    const int t = mat.relief.heightTexture;
    if (mat.relief.enabled() && (static_cast<size_t>(t) >= m.textures.size() ||
                                 m.textures[static_cast<size_t>(t)].source < 0))
      throw InputError(
          it->second.file, it->second.field + ".height_texture",
          "texture " + std::to_string(t) +
              (static_cast<size_t>(t) >= m.textures.size()
                   ? " does not exist (the glTF has " + std::to_string(m.textures.size()) + ")"
                   : " has no image"));
  }
  return mat;
}

AddressMode toAddressMode(int wrap, const std::string& field, const Context& ctx) {
  switch (wrap) {
    case TINYGLTF_TEXTURE_WRAP_REPEAT:
      return AddressMode::Repeat;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
      return AddressMode::MirroredRepeat;
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
      return AddressMode::ClampToEdge;
    default:
      ctx.fail(field, "unknown wrap mode " + std::to_string(wrap));
  }
}

// glTF sampler (3.8.4) -> Vulkan sampler state. Absent filters are left to the implementation by
// glTF; moire's choice is magFilter LINEAR and minFilter LINEAR_MIPMAP_LINEAR (trilinear).
// GL's non-mipmapped minification filters become mipmapMode NEAREST with maxLod 0.25, the
// mapping the Vulkan spec recommends (VkSamplerCreateInfo notes) so that only level 0 is used.
SamplerDesc convertSampler(const tg::Sampler& s, const std::string& field, const Context& ctx) {
  SamplerDesc d;
  d.addressModeU = toAddressMode(s.wrapS, field + ".wrapS", ctx);
  d.addressModeV = toAddressMode(s.wrapT, field + ".wrapT", ctx);
  switch (s.magFilter) {
    case -1:
    case TINYGLTF_TEXTURE_FILTER_LINEAR:
      d.magFilter = Filter::Linear;
      break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST:
      d.magFilter = Filter::Nearest;
      break;
    default:
      ctx.fail(field + ".magFilter", "unknown filter " + std::to_string(s.magFilter));
  }
  auto set = [&](Filter f, MipmapMode mm, float maxLod) {
    d.minFilter = f;
    d.mipmapMode = mm;
    d.maxLod = maxLod;
  };
  switch (s.minFilter) {
    case TINYGLTF_TEXTURE_FILTER_NEAREST:
      set(Filter::Nearest, MipmapMode::Nearest, 0.25f);
      break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR:
      set(Filter::Linear, MipmapMode::Nearest, 0.25f);
      break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
      set(Filter::Nearest, MipmapMode::Nearest, kLodClampNone);
      break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
      set(Filter::Linear, MipmapMode::Nearest, kLodClampNone);
      break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
      set(Filter::Nearest, MipmapMode::Linear, kLodClampNone);
      break;
    case -1:
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR:
      set(Filter::Linear, MipmapMode::Linear, kLodClampNone);
      break;
    default:
      ctx.fail(field + ".minFilter", "unknown filter " + std::to_string(s.minFilter));
  }
  return d;
}

Texture convertTexture(const tg::Model& m, const tg::Texture& t, const std::string& field,
                       const Context& ctx) {
  Texture tex;
  // EXT_texture_webp: the extension's source is a WebP image, texture.source (if any) its
  // fallback; OpenImageIO reads WebP, so the extension's image is the one used.
  int source = t.source;
  std::string sourceField = field + ".source";
  if (auto ext = t.extensions.find("EXT_texture_webp");
      ext != t.extensions.end() && ext->second.IsObject() && ext->second.Has("source")) {
    const tg::Value& v = ext->second.Get("source");
    sourceField = field + ".extensions.EXT_texture_webp.source";
    if (!v.IsInt() || v.Get<int>() < 0) ctx.fail(sourceField, "expected an integer >= 0");
    source = v.Get<int>();
  }
  // glTF 2.0 §5.29 texture.source is optional ("an extension or other mechanism SHOULD supply
  // an alternate texture source"): without one, image stays -1 and the materials that use the
  // texture render without it (convertModel).
  if (source >= 0 && static_cast<size_t>(source) >= m.images.size())
    ctx.fail(sourceField, "image " + std::to_string(source) + " does not exist");
  tex.image = source;
  if (t.sampler >= 0) {
    if (static_cast<size_t>(t.sampler) >= m.samplers.size())
      ctx.fail(field + ".sampler", "sampler " + std::to_string(t.sampler) + " does not exist");
    tex.sampler = convertSampler(m.samplers[static_cast<size_t>(t.sampler)],
                                 "samplers[" + std::to_string(t.sampler) + "]", ctx);
  } else {
    tex.sampler = convertSampler(tg::Sampler{}, field + ".sampler", ctx);  // glTF's defaults
  }
  // Only baseColorTexture and emissiveTexture are sampled so far, both sRGB-encoded (3.9.2). A
  // texture used for linear data later would become a second moire::Texture with srgb = false.
  tex.srgb = true;
  return tex;
}

// The UNORM twin of scene texture t (same image and sampler, srgb false), added once: data
// textures (metallic-roughness) are linear, glTF 2.0 3.9.3.
int unormTwin(Scene& scene, int t, std::map<int, int>& twins) {
  auto it = twins.find(t);
  if (it != twins.end()) return it->second;
  Texture twin = scene.textures[static_cast<size_t>(t)];
  twin.srgb = false;
  scene.textures.push_back(twin);
  return twins[t] = static_cast<int>(scene.textures.size()) - 1;
}

// `sampled`: a material samples the image. One that is not cannot change the rendering, so
// when it cannot be read or decoded the asset still renders, with a warning (an empty Image).
Image decodeGltfImage(const tg::Image& img, size_t i, bool sampled, const Context& ctx) {
  const std::string field = "images[" + std::to_string(i) + "]";
  const bool external = !img.uri.empty() && !isDataUri(img.uri);
  const std::string label = external              ? "\"" + img.uri + "\""
                            : img.bufferView >= 0 ? "bufferView " + std::to_string(img.bufferView)
                                                  : "data URI";
  if (auto r = ctx.imageRefusal.find(i); r != ctx.imageRefusal.end()) {
    if (sampled) ctx.fail(field + ".uri", r->second);
    ctx.warn(field + ".uri", r->second + "; no material samples it: ignored");
    return {};
  }
  if (i >= ctx.captured.size() || !ctx.captured[i]) {
    const std::string message = "image data (" + label + ") could not be read";
    if (sampled) ctx.fail(external ? field + ".uri" : field, message);
    ctx.warn(external ? field + ".uri" : field, message + "; no material samples it: ignored");
    return {};
  }
  const std::string name = external ? img.uri : !img.name.empty() ? img.name : field;
  try {
    std::string decoderSaid;
    Image out = decodeImage8(ctx.encoded[i], name, &decoderSaid);
    if (!decoderSaid.empty()) ctx.warn(field, "the image decoder said: " + decoderSaid);
    out.name = name;
    ctx.budget->charge(out.data.size(), field, "decoded image " + std::to_string(i));
    return out;
  } catch (const InputError& e) {
    if (e.field() == field) throw;  // the asset budget's own error
    const std::string message =
        "cannot decode image " + std::to_string(i) + " (" + label + "): " + e.what();
    if (sampled) ctx.fail(field, message);
    ctx.warn(field, message + "; no material samples it: ignored");
    return {};
  }
}

// ---------------------------------------------------------------------------------------------
// Cameras (3.10) and nodes (3.5)

Camera convertCameraChecked(const tg::Camera& c, const std::string& field, bool used,
                            const Context& ctx) {
  Camera cam;
  cam.name = c.name;
  if (c.type == "perspective") {
    const tg::PerspectiveCamera& p = c.perspective;
    cam.type = Camera::Type::Perspective;
    // 3.10.2 / schema: yfov > 0, znear > 0, zfar > znear, aspectRatio > 0 when given.
    if (!(p.yfov > 0.0) || !std::isfinite(p.yfov))
      ctx.fail(field + ".perspective.yfov", "must be > 0");
    // §5.13.1 perspective.yfov: the field of view "SHOULD be less than π"; a valid asset may
    // have more, which no projection can show: clamped, and said.
    constexpr double kMaxYfov = 170.0 * std::numbers::pi / 180.0;
    double yfov = p.yfov;
    if (yfov > kMaxYfov) {
      if (used)
        ctx.warn(field + ".perspective.yfov",
                 std::to_string(p.yfov) + " rad is not below pi; rendered with 170 degrees");
      yfov = kMaxYfov;
    }
    if (!(p.znear > 0.0)) ctx.fail(field + ".perspective.znear", "must be > 0");
    if (p.zfar != 0.0 && !(p.zfar > p.znear))
      ctx.fail(field + ".perspective.zfar", "must be greater than znear");
    if (p.aspectRatio < 0.0) ctx.fail(field + ".perspective.aspectRatio", "must be > 0");
    cam.yfov = static_cast<float>(yfov);
    cam.znear = static_cast<float>(p.znear);
    if (p.aspectRatio > 0.0) cam.aspectRatio = static_cast<float>(p.aspectRatio);
    if (p.zfar > 0.0) cam.zfar = static_cast<float>(p.zfar);
  } else if (c.type == "orthographic") {
    const tg::OrthographicCamera& o = c.orthographic;
    cam.type = Camera::Type::Orthographic;
    if (o.xmag == 0.0 || o.ymag == 0.0 || !std::isfinite(o.xmag) || !std::isfinite(o.ymag))
      ctx.fail(field + ".orthographic", "xmag and ymag must be finite and non-zero");
    if (!(o.znear >= 0.0)) ctx.fail(field + ".orthographic.znear", "must be >= 0");
    if (!(o.zfar > o.znear)) ctx.fail(field + ".orthographic.zfar", "must be greater than znear");
    cam.xmag = static_cast<float>(o.xmag);
    cam.ymag = static_cast<float>(o.ymag);
    cam.znear = static_cast<float>(o.znear);
    cam.zfar = static_cast<float>(o.zfar);
  } else {
    ctx.fail(field + ".type", "unknown camera type \"" + c.type + "\"");
  }
  return cam;
}

// The message of an InputError without its "file: field: " prefix.
std::string bareMessage(const InputError& e) {
  std::string w = e.what();
  const std::string prefix =
      (e.file().empty() ? "" : e.file() + ": ") + (e.field().empty() ? "" : e.field() + ": ");
  return w.rfind(prefix, 0) == 0 ? w.substr(prefix.size()) : w;
}

// A camera no node uses cannot change the rendering: its errors become warnings.
Camera convertCamera(const tg::Camera& c, const std::string& field, bool used, const Context& ctx) {
  try {
    return convertCameraChecked(c, field, used, ctx);
  } catch (const InputError& e) {
    if (used) throw;
    ctx.warn(e.field(), bareMessage(e) + "; no node uses this camera: ignored");
    return Camera{};
  }
}

Node convertNode(const tg::Model& m, const tg::Node& src, const std::string& field,
                 const Context& ctx) {
  Node n;
  n.name = src.name;
  // 3.5.2: either a column-major matrix or TRS, local = T * R * S.
  if (!src.matrix.empty()) {
    if (src.matrix.size() != 16) ctx.fail(field + ".matrix", "expected 16 numbers");
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) n.local[c][r] = static_cast<float>(src.matrix[size_t(c * 4 + r)]);
  } else {
    glm::mat4 t(1.0f), r(1.0f), s(1.0f);
    if (!src.translation.empty()) {
      if (src.translation.size() != 3) ctx.fail(field + ".translation", "expected 3 numbers");
      t[3] = glm::vec4(src.translation[0], src.translation[1], src.translation[2], 1.0);
    }
    if (!src.rotation.empty()) {
      if (src.rotation.size() != 4) ctx.fail(field + ".rotation", "expected 4 numbers");
      // glTF stores (x, y, z, w); glm::quat's constructor takes w first.
      const glm::quat q(static_cast<float>(src.rotation[3]), static_cast<float>(src.rotation[0]),
                        static_cast<float>(src.rotation[1]), static_cast<float>(src.rotation[2]));
      r = glm::mat4_cast(glm::normalize(q));
    }
    if (!src.scale.empty()) {
      if (src.scale.size() != 3) ctx.fail(field + ".scale", "expected 3 numbers");
      s = glm::scale(glm::mat4(1.0f), glm::vec3(src.scale[0], src.scale[1], src.scale[2]));
    }
    n.local = t * r * s;
  }
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(n.local[c][r])) ctx.fail(field, "non-finite transform");
  if (src.mesh >= static_cast<int>(m.meshes.size()))
    ctx.fail(field + ".mesh", "mesh " + std::to_string(src.mesh) + " does not exist");
  if (src.camera >= static_cast<int>(m.cameras.size()))
    ctx.fail(field + ".camera", "camera " + std::to_string(src.camera) + " does not exist");
  n.mesh = src.mesh;
  n.camera = src.camera;
  for (int c : src.children) {
    if (c < 0 || c >= static_cast<int>(m.nodes.size()))
      ctx.fail(field + ".children", "node " + std::to_string(c) + " does not exist");
    n.children.push_back(c);
  }
  return n;
}

// 3.5.3: the node hierarchy MUST be a set of disjoint strict trees (no cycles, one parent each).
// Returns each node's parent (-1 for roots).
std::vector<int> checkForest(const std::vector<Node>& nodes, const Context& ctx) {
  std::vector<int> parent(nodes.size(), -1);
  for (size_t i = 0; i < nodes.size(); ++i)
    for (int c : nodes[i].children) {
      if (parent[static_cast<size_t>(c)] != -1 || c == static_cast<int>(i))
        ctx.fail("nodes[" + std::to_string(i) + "].children",
                 "node " + std::to_string(c) + " has more than one parent or is its own child");
      parent[static_cast<size_t>(c)] = static_cast<int>(i);
    }
  for (size_t i = 0; i < nodes.size(); ++i) {
    int p = static_cast<int>(i);
    for (size_t steps = 0; p != -1; ++steps, p = parent[static_cast<size_t>(p)])
      if (steps > nodes.size())
        ctx.fail("nodes[" + std::to_string(i) + "]", "the node hierarchy has a cycle");
  }
  return parent;
}

std::string idx(const char* array, size_t i) {
  return std::string(array) + "[" + std::to_string(i) + "]";
}

Scene convertModel(const tg::Model& m, const Context& ctx) {
  std::string supported, ignored;
  for (const std::string& e : kSupportedExtensions)
    supported += (supported.empty() ? "" : ", ") + e;
  for (size_t i = 0; i < m.extensionsRequired.size(); ++i)
    if (!kSupportedExtensions.count(m.extensionsRequired[i]))
      ctx.fail(idx("extensionsRequired", i), "required extension " + m.extensionsRequired[i] +
                                                 " is not supported (supported: " + supported +
                                                 ")");
  // 3.12: an extension that is used but not required may be ignored; say so, once.
  for (const std::string& e : m.extensionsUsed)
    if (!kSupportedExtensions.count(e)) ignored += (ignored.empty() ? "" : ", ") + e;
  if (!ignored.empty()) ctx.note("extensionsUsed", "not implemented, ignored: " + ignored);
  Scene scene;
  scene.sourcePath = ctx.file;
  for (size_t i = 0; i < m.samplers.size(); ++i)
    convertSampler(m.samplers[i], idx("samplers", i), ctx);  // validate even unused samplers
  for (size_t i = 0; i < m.textures.size(); ++i)
    scene.textures.push_back(convertTexture(m, m.textures[i], idx("textures", i), ctx));
  // The images moire samples: base colour, emissive, metallic-roughness, occlusion and normal
  // textures (3.9.2-3.9.6); other images are decoded for their errors, which then cannot change
  // the rendering.
  std::vector<bool> sampled(m.images.size(), false);
  for (const tg::Material& mat : m.materials)
    for (const int t : {mat.pbrMetallicRoughness.baseColorTexture.index, mat.emissiveTexture.index,
                        mat.pbrMetallicRoughness.metallicRoughnessTexture.index,
                        mat.occlusionTexture.index, mat.normalTexture.index})
      if (t >= 0 && static_cast<size_t>(t) < scene.textures.size() &&
          scene.textures[static_cast<size_t>(t)].image >= 0)
        sampled[static_cast<size_t>(scene.textures[static_cast<size_t>(t)].image)] = true;
  for (size_t i = 0; i < m.images.size(); ++i)
    scene.images.push_back(decodeGltfImage(m.images[i], i, sampled[i], ctx));
  std::map<int, int> twins;  // scene texture -> its UNORM twin (data textures)
  for (size_t i = 0; i < m.materials.size(); ++i) {
    scene.materials.push_back(convertMaterial(m, m.materials[i], i, idx("materials", i), ctx));
    // A texture without an image (glTF 2.0 §5.29 texture.source) is left out of the material.
    Material& mat = scene.materials.back();
    for (TextureRef* ref :
         {&mat.baseColorTexture, &mat.emissiveTexture, &mat.metallicRoughnessTexture,
          &mat.occlusionTexture, &mat.normalTexture})
      if (ref->valid() && scene.textures[static_cast<size_t>(ref->texture)].image < 0) *ref = {};
    for (TextureRef* ref :
         {&mat.metallicRoughnessTexture, &mat.occlusionTexture, &mat.normalTexture})
      if (ref->valid()) ref->texture = unormTwin(scene, ref->texture, twins);
    // The height map is data too (linear).
    if (mat.relief.enabled())
      mat.relief.heightTexture = unormTwin(scene, mat.relief.heightTexture, twins);
  }
  for (size_t i = 0; i < m.meshes.size(); ++i) {
    Mesh mesh;
    mesh.name = m.meshes[i].name;
    for (size_t p = 0; p < m.meshes[i].primitives.size(); ++p) {
      Primitive prim;
      const std::string field = idx("meshes", i) + "." + idx("primitives", p);
      if (!convertPrimitive(m, m.meshes[i].primitives[p], field, ctx, prim)) continue;
      // Tangent frames where a material needs one and the asset gives none (core/tangents.hpp),
      // over the texture coordinate the relief is marched in (the base colour's), else the
      // normal map's (glTF 2.0 3.7.2.1: "When tangents are not specified, client
      // implementations SHOULD calculate tangents using default MikkTSpace algorithms").
      const Material& pm = materialOf(scene, prim);
      const bool normalMapped = pm.normalTexture.valid() && !pm.unlit;
      if (!prim.hasTangents && (pm.relief.enabled() || normalMapped)) {
        generateTangents(
            prim, pm.relief.enabled() ? pm.baseColorTexture.texCoord : pm.normalTexture.texCoord);
        prim.hasTangents = true;
      }
      mesh.primitives.push_back(std::move(prim));
    }
    scene.meshes.push_back(std::move(mesh));
  }
  std::vector<bool> cameraUsed(m.cameras.size(), false);
  for (const tg::Node& n : m.nodes)
    if (n.camera >= 0 && static_cast<size_t>(n.camera) < m.cameras.size())
      cameraUsed[static_cast<size_t>(n.camera)] = true;
  for (size_t i = 0; i < m.cameras.size(); ++i)
    scene.cameras.push_back(convertCamera(m.cameras[i], idx("cameras", i), cameraUsed[i], ctx));
  for (size_t i = 0; i < m.nodes.size(); ++i)
    scene.nodes.push_back(convertNode(m, m.nodes[i], idx("nodes", i), ctx));
  const std::vector<int> parent = checkForest(scene.nodes, ctx);

  // 3.5.1: render the default scene, else scene 0. Without any scene, moire renders every root.
  const int sceneIndex = m.defaultScene >= 0 ? m.defaultScene : m.scenes.empty() ? -1 : 0;
  if (sceneIndex >= static_cast<int>(m.scenes.size()))
    ctx.fail("scene", "scene " + std::to_string(sceneIndex) + " does not exist");
  if (sceneIndex >= 0) {
    const tg::Scene& s = m.scenes[static_cast<size_t>(sceneIndex)];
    for (int n : s.nodes) {
      if (n < 0 || n >= static_cast<int>(scene.nodes.size()))
        ctx.fail(idx("scenes", static_cast<size_t>(sceneIndex)) + ".nodes",
                 "node " + std::to_string(n) + " does not exist");
      scene.roots.push_back(n);
    }
  } else {
    for (size_t i = 0; i < parent.size(); ++i)
      if (parent[i] == -1) scene.roots.push_back(static_cast<int>(i));
  }
  return scene;
}

}  // namespace

Scene loadGltf(const std::string& path, const MaterialOverrides& overrides) {
  return parseGltf(readFile(path), path, overrides);
}

Scene loadSceneGltf(const SceneFile& sf) {
  return loadGltf(sf.gltfPath, sf.materials);
}

Scene parseGltf(const std::vector<uint8_t>& bytes, const std::string& path,
                const MaterialOverrides& overrides) {
  Context ctx;
  ctx.file = path;
  if (!overrides.json.empty()) {
    ctx.materialOverrides = nlohmann::json::parse(overrides.json);
    ctx.overridesFile = overrides.file;
  }
  AssetBudget budget(path);
  ctx.budget = &budget;
  std::error_code ec;
  const fs::path folder = fs::absolute(path, ec).parent_path();
  ctx.base = fs::canonical(folder, ec);
  if (ec) throw InputError(path, "", "cannot resolve the glTF's folder: " + ec.message());
  const tg::Model model = parseModel(bytes, ctx);
  Scene scene = convertModel(model, ctx);
  // A materials key that names no material is a typo, not a no-op.
  if (ctx.materialOverrides.is_object())
    for (const auto& [key, value] : ctx.materialOverrides.items()) {
      if (key == "*") continue;
      bool found = false;
      std::string names;
      for (size_t i = 0; i < model.materials.size(); ++i) {
        found = found || model.materials[i].name == key || std::to_string(i) == key;
        names += (names.empty() ? "" : ", ") +
                 (model.materials[i].name.empty() ? std::to_string(i) : model.materials[i].name);
      }
      if (!found)
        throw InputError(ctx.overridesFile, "materials." + key,
                         "no material of that name or index in " + path +
                             " (its materials: " + (names.empty() ? "none" : names) + ")");
    }
  ctx.flush();
  return scene;
}

}  // namespace moire

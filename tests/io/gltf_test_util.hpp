#pragma once
// Building small glTF inputs in tests: a binary buffer assembled value by value, base64 for data
// URIs, GLB containers, and a one-triangle document to mutate. Layouts are spelled out by hand so
// expected values never come from the loader.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace moire::test {

using json = nlohmann::json;

// A little-endian byte buffer; every add() starts 4-byte aligned (glTF 2.0 spec, 3.6.2.4).
struct Bin {
  std::vector<uint8_t> bytes;
  template <class T>
  size_t add(std::initializer_list<T> values) {
    while (bytes.size() % 4) bytes.push_back(0);
    const size_t offset = bytes.size();
    for (T v : values) {
      uint8_t raw[sizeof(T)];
      std::memcpy(raw, &v, sizeof(T));
      bytes.insert(bytes.end(), raw, raw + sizeof(T));
    }
    return offset;
  }
  size_t addBytes(const std::vector<uint8_t>& b) {
    while (bytes.size() % 4) bytes.push_back(0);
    const size_t offset = bytes.size();
    bytes.insert(bytes.end(), b.begin(), b.end());
    return offset;
  }
};

inline std::string base64(const std::vector<uint8_t>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    const uint32_t n = uint32_t(in[i]) << 16 | (i + 1 < in.size() ? uint32_t(in[i + 1]) << 8 : 0) |
                       (i + 2 < in.size() ? in[i + 2] : 0);
    out += k[n >> 18 & 63];
    out += k[n >> 12 & 63];
    out += i + 1 < in.size() ? k[n >> 6 & 63] : '=';
    out += i + 2 < in.size() ? k[n & 63] : '=';
  }
  return out;
}

inline std::string dataUri(const std::vector<uint8_t>& bytes) {
  return "data:application/octet-stream;base64," + base64(bytes);
}

// GLB container (glTF 2.0 spec, 4.4): header, JSON chunk padded with spaces, BIN chunk with zeros.
inline std::vector<uint8_t> makeGlb(const json& doc, std::vector<uint8_t> bin) {
  std::string text = doc.dump();
  while (text.size() % 4) text += ' ';
  while (bin.size() % 4) bin.push_back(0);
  std::vector<uint8_t> out;
  auto u32 = [&](uint32_t v) {
    for (int s = 0; s < 32; s += 8) out.push_back(static_cast<uint8_t>(v >> s));
  };
  const uint32_t total = 12 + 8 + static_cast<uint32_t>(text.size()) +
                         (bin.empty() ? 0 : 8 + static_cast<uint32_t>(bin.size()));
  u32(0x46546C67);  // "glTF"
  u32(2);
  u32(total);
  u32(static_cast<uint32_t>(text.size()));
  u32(0x4E4F534A);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  if (!bin.empty()) {
    u32(static_cast<uint32_t>(bin.size()));
    u32(0x004E4942);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

// One triangle: positions (0,0,0), (1,0,0), (0,1,0) at byte 0, uint16 indices 0,1,2 at byte 36.
// Buffer 0 is `bufferUri` (external file, data URI, or absent for GLB).
inline std::vector<uint8_t> triangleBin() {
  Bin b;
  b.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.add<uint16_t>({0, 1, 2});
  return b.bytes;
}

inline json triangleDoc(const std::string& bufferUri) {
  json buffer = {{"byteLength", 42}};
  if (!bufferUri.empty()) buffer["uri"] = bufferUri;
  return json{
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
        {{"bufferView", 1}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
        {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 6}}}},
      {"buffers", {buffer}},
  };
}

}  // namespace moire::test

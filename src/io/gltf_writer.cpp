#include "io/gltf_writer.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <glm/common.hpp>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace moire {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

template <class T>
void append(std::vector<unsigned char>& bin, const std::vector<T>& data) {
  const std::size_t at = bin.size();
  bin.resize(at + data.size() * sizeof(T));
  if (!data.empty()) std::memcpy(bin.data() + at, data.data(), data.size() * sizeof(T));
}

}  // namespace

void writeGltf(const std::string& path, const std::vector<GltfWritePrimitive>& primitives,
               const std::string& meshName, const std::string& baseColorImage) {
  const fs::path out(path);
  const fs::path binPath = out.parent_path() / (out.stem().string() + ".bin");
  std::vector<unsigned char> bin;
  json bufferViews = json::array(), accessors = json::array(), prims = json::array();
  // Every element is 4-byte aligned (float, uint32), so consecutive views need no padding
  // (glTF 2.0 spec, 3.6.2.4: accessor offsets aligned to the component size).
  auto addView = [&](std::size_t offset, std::size_t length, int target) {
    bufferViews.push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}, {"target", target}});
    return static_cast<int>(bufferViews.size()) - 1;
  };
  for (std::size_t p = 0; p < primitives.size(); ++p) {
    const GltfWritePrimitive& prim = primitives[p];
    const std::size_t n = prim.positions.size();
    if (prim.normals.size() != n || prim.uvs.size() != n || prim.indices.size() % 3 != 0 ||
        std::any_of(prim.indices.begin(), prim.indices.end(), [&](uint32_t i) { return i >= n; }))
      throw InputError(path, "meshes[0].primitives[" + std::to_string(p) + "]",
                       "inconsistent vertex data");
    json attributes;
    // POSITION needs min and max (glTF 2.0 spec, 5.1.1 accessor.min: required for POSITION).
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    for (const auto& v : prim.positions) lo = glm::min(lo, v), hi = glm::max(hi, v);
    constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
    constexpr int kFloat = 5126, kUnsignedInt = 5125;
    std::size_t at = bin.size();
    append(bin, prim.positions);
    accessors.push_back({{"bufferView", addView(at, bin.size() - at, kArrayBuffer)},
                         {"componentType", kFloat},
                         {"count", n},
                         {"type", "VEC3"},
                         {"min", {lo.x, lo.y, lo.z}},
                         {"max", {hi.x, hi.y, hi.z}}});
    attributes["POSITION"] = accessors.size() - 1;
    at = bin.size();
    append(bin, prim.normals);
    accessors.push_back({{"bufferView", addView(at, bin.size() - at, kArrayBuffer)},
                         {"componentType", kFloat},
                         {"count", n},
                         {"type", "VEC3"}});
    attributes["NORMAL"] = accessors.size() - 1;
    at = bin.size();
    append(bin, prim.uvs);
    accessors.push_back({{"bufferView", addView(at, bin.size() - at, kArrayBuffer)},
                         {"componentType", kFloat},
                         {"count", n},
                         {"type", "VEC2"}});
    attributes["TEXCOORD_0"] = accessors.size() - 1;
    at = bin.size();
    append(bin, prim.indices);
    accessors.push_back({{"bufferView", addView(at, bin.size() - at, kElementArrayBuffer)},
                         {"componentType", kUnsignedInt},
                         {"count", prim.indices.size()},
                         {"type", "SCALAR"}});
    prims.push_back({{"attributes", attributes}, {"indices", accessors.size() - 1}, {"mode", 4}});
    if (!baseColorImage.empty()) prims.back()["material"] = 0;
  }
  json doc = json::object();
  doc["asset"] = {{"version", "2.0"}, {"generator", "moire param solve"}};
  doc["scene"] = 0;
  doc["scenes"] = json::array({json::object({{"nodes", json::array({0})}})});
  doc["nodes"] = json::array({json::object({{"mesh", 0}, {"name", meshName}})});
  doc["meshes"] = json::array({json::object({{"name", meshName}, {"primitives", prims}})});
  doc["accessors"] = accessors;
  doc["bufferViews"] = bufferViews;
  doc["buffers"] = json::array(
      {json::object({{"byteLength", bin.size()}, {"uri", binPath.filename().string()}})});
  if (!baseColorImage.empty()) {
    // LINEAR_MIPMAP_LINEAR / LINEAR, REPEAT (glTF 2.0 spec, 5.26 sampler).
    doc["samplers"] = json::array(
        {{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 10497}, {"wrapT", 10497}}});
    doc["images"] = json::array({json::object({{"uri", baseColorImage}})});
    doc["textures"] = json::array({json::object({{"sampler", 0}, {"source", 0}})});
    doc["materials"] = json::array({json::object(
        {{"name", "checker"},
         {"doubleSided", true},
         {"pbrMetallicRoughness", json::object({{"baseColorTexture", json::object({{"index", 0}})},
                                                {"metallicFactor", 0.0}})}})});
  }
  writeFileAtomically(binPath, std::string(bin.begin(), bin.end()));
  try {
    writeFileAtomically(out, doc.dump(1) + "\n");
  } catch (...) {
    // No half-written output: a .bin without its .gltf is removed again.
    std::error_code ec;
    fs::remove(binPath, ec);
    throw;
  }
}

}  // namespace moire

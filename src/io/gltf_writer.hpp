#pragma once
// A minimal glTF 2.0 writer (`moire param solve`): one mesh of triangle-list primitives
// with POSITION, NORMAL, TEXCOORD_0 and uint32 indices, in one node of one scene, the binary data
// in NAME.bin beside NAME.gltf. Both files are written to temporary names and renamed, so a failed
// write leaves no half-written output.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace moire {

struct GltfWritePrimitive {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // unit length
  std::vector<glm::vec2> uvs;      // glTF convention: (0,0) is the image's top-left corner
  std::vector<uint32_t> indices;   // 3 per triangle
};

// `baseColorImage`: when not empty, a relative URI of an image every primitive shows as its base
// colour (one double-sided, non-metallic material, repeat wrap, trilinear).
// Throws InputError naming `path` when it cannot be written or a primitive is inconsistent.
void writeGltf(const std::string& path, const std::vector<GltfWritePrimitive>& primitives,
               const std::string& meshName, const std::string& baseColorImage = "");

}  // namespace moire

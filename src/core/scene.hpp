#pragma once
// moire's own scene types. The glTF loader (src/io) converts into these; tinygltf types never leave
// the loader. Both renderers read only these types.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/environment.hpp"
#include "core/image.hpp"
#include "core/lightmap.hpp"
#include "core/mapping.hpp"
#include "core/procedural_texture.hpp"
#include "core/relief_mapping.hpp"
#include "core/sampler.hpp"
#include "core/special_maps.hpp"
#include "core/texture_settings.hpp"

namespace moire {

struct Aabb {
  glm::vec3 min{std::numeric_limits<float>::max()};
  glm::vec3 max{std::numeric_limits<float>::lowest()};
  bool valid() const { return min.x <= max.x && min.y <= max.y && min.z <= max.z; }
  void extend(glm::vec3 p);
  void extend(const Aabb& b);
  Aabb transformed(const glm::mat4& m) const;
  glm::vec3 center() const { return (min + max) * 0.5f; }
};

// One vertex with every attribute moire uses. The loader fills absent attributes with glTF's
// defaults: colour (1,1,1,1), texture coordinates (0,0), flat normals (glTF 2.0 spec, 3.7.2.1:
// "When normals are not specified, client implementations MUST calculate flat normals").
struct Vertex {
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  glm::vec2 uv0{0.0f};
  glm::vec2 uv1{0.0f};
  glm::vec4 color{1.0f};
  // Tangent-space techniques (relief mapping): xyz the unit tangent, w the bitangent's sign,
  // bitangent = w * cross(normal, tangent) (glTF 2.0 3.7.2.1 TANGENT). glTF's TANGENT when given,
  // else core generateTangents for the primitives whose material needs a frame; (1, 0, 0, 1)
  // elsewhere (never read there).
  glm::vec4 tangent{1.0f, 0.0f, 0.0f, 1.0f};
};
static_assert(sizeof(Vertex) == 72, "Vertex layout is shared with the GPU vertex input");

// A triangle list. Non-indexed glTF primitives, strips and fans are converted to indexed lists by
// the loader, so every consumer sees one topology.
struct Primitive {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;  // 3 per triangle
  int material = -1;              // -1: glTF's default material
  Aabb bounds;                    // object space
  // Vertex::tangent holds a tangent frame: glTF's TANGENT, or core generateTangents.
  bool hasTangents = false;
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
};

// KHR_texture_transform: uv' = T * R * S * uv (the extension's matrix order).
struct TextureTransform {
  glm::vec2 offset{0.0f};
  float rotation = 0.0f;  // radians
  glm::vec2 scale{1.0f};
  bool operator==(const TextureTransform&) const = default;
  // Column-major 3x3 so that uv' = (M * vec3(uv, 1)).xy.
  glm::mat3 matrix() const;
};

struct TextureRef {
  int texture = -1;  // index into Scene::textures, -1 = none
  int texCoord = 0;  // 0 = TEXCOORD_0, 1 = TEXCOORD_1 (KHR_texture_transform's texCoord wins)
  TextureTransform transform;
  bool valid() const { return texture >= 0; }
};

enum class AlphaMode { Opaque, Mask, Blend };
const char* toString(AlphaMode m);

struct Material {
  std::string name;
  glm::vec4 baseColorFactor{1.0f};  // linear
  TextureRef baseColorTexture;      // sRGB-encoded texels
  AlphaMode alphaMode = AlphaMode::Opaque;
  float alphaCutoff = 0.5f;
  bool doubleSided = false;
  bool unlit = false;  // KHR_materials_unlit: no Lambert term
  // glTF 2.0 3.9.5 / 5.19: emitted radiance, added to the shaded colour and never lit
  // (docs/techniques/pbr-materials.md). emissiveFactor is linear RGB; emissiveTexture sRGB RGB;
  // KHR_materials_emissive_strength multiplies both. The scene file's materials.<name>.emissive
  // block replaces factor / strength (io/emissive_block.hpp).
  glm::vec3 emissiveFactor{0.0f};
  TextureRef emissiveTexture;
  float emissiveStrength = 1.0f;
  glm::vec3 emission() const { return emissiveFactor * emissiveStrength; }
  bool emissive() const { return emission() != glm::vec3(0.0f); }
  // glTF 2.0 3.9.2 / 5.22: metallic-roughness, shaded by render.shading = pbr (Appendix B). The
  // texture is linear (a UNORM moire::Texture): roughness in G, metallic in B.
  float metallicFactor = 1.0f;
  float roughnessFactor = 1.0f;
  TextureRef metallicRoughnessTexture;
  // glTF 2.0 3.9.6 / 5.23: ambient occlusion (R channel, linear: a UNORM moire::Texture), applied
  // to the ambient term by render.shading = pbr as 1 + strength (R - 1).
  TextureRef occlusionTexture;
  float occlusionStrength = 1.0f;
  // glTF 2.0 3.9.3 / 5.24: the tangent-space normal map (linear RGB: a UNORM moire::Texture),
  // n = normalize((2 rgb - 1) * (scale, scale, 1)) in the frame (T, B, N) of Vertex::tangent,
  // under both shading models (docs/techniques/pbr-materials.md "Normal mapping"); ignored where
  // the material is unlit or relief-mapped (the relief's height field gives the normal there).
  TextureRef normalTexture;
  float normalScale = 1.0f;
  // The glTF material's "extras": {"moire": {"texture": {...}}}: wins over render.texture.
  TextureSettings textureOverrides;
  // The `lightmap` block: precomputed lighting over a UV set (core/lightmap.hpp).
  LightmapSettings lightmap;
  // The material block `mapping`: texture coordinates from a projection instead of
  // TEXCOORD_n.
  MappingSettings mapping;
  // extras.moire.reflection / materials.<name>.reflection: mirror reflection of
  // render.environment, mixed in by factor, blurred by roughness.
  ReflectionMaterial reflection;
  // extras.moire.special: 1D / 3D special texture maps and classification.
  SpecialMaps special;
  // extras.moire.procedural: a procedural pattern multiplying the base colour.
  ProceduralTexture procedural;
  // extras.moire.relief: relief mapping / parallax occlusion mapping of a height map.
  ReliefMapping relief;
};

// An image as sampled: which image, with which sampler, decoded as sRGB or as UNORM. The same glTF
// image used for colour and for data becomes two textures.
struct Texture {
  int image = -1;
  SamplerDesc sampler;
  bool srgb = true;
};

struct Camera {
  enum class Type { Perspective, Orthographic };
  std::string name;
  Type type = Type::Perspective;
  float yfov = 0.8f;                 // radians (perspective)
  std::optional<float> aspectRatio;  // absent: the viewport's
  float znear = 0.1f;
  std::optional<float> zfar;       // absent: infinite projection (perspective only)
  float xmag = 1.0f, ymag = 1.0f;  // orthographic half extents
};

struct Node {
  std::string name;
  glm::mat4 local{1.0f};
  int mesh = -1;
  int camera = -1;
  std::vector<int> children;
};

struct Scene {
  std::string sourcePath;  // the glTF (or the procedural scene's name), for messages
  std::vector<Image> images;
  std::vector<Texture> textures;
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Camera> cameras;
  std::vector<Node> nodes;
  std::vector<int> roots;  // the glTF's default scene's root nodes
};

// One primitive placed in the world: the scene graph flattened, in scene order.
struct DrawItem {
  int mesh = -1;
  int primitive = -1;
  glm::mat4 world{1.0f};
  glm::mat3 normalMatrix{1.0f};  // inverse transpose of world's upper 3x3
  // The world matrix has a negative determinant: the winding of its triangles is reversed
  // (glTF 2.0 spec, 3.7.4: "the front face has a clockwise winding" then).
  bool mirrored = false;
  Aabb worldBounds;
};

struct CameraInstance {
  int camera = -1;
  glm::mat4 world{1.0f};  // camera-to-world
};

std::vector<DrawItem> flatten(const Scene& scene);
std::vector<CameraInstance> cameraInstances(const Scene& scene);
Aabb worldBounds(const Scene& scene);

// The material a primitive uses, glTF's default material when it has none.
const Material& materialOf(const Scene& scene, const Primitive& p);

// The order both renderers draw in: opaque and masked items in scene order, then blended items
// sorted back to front by the view-space depth of their bounds' centre (stable for ties). Sorting
// is a contract between the paths, not a rendering rule, so it lives here once.
std::vector<int> drawOrder(const Scene& scene, const std::vector<DrawItem>& items,
                           const glm::mat4& view);

}  // namespace moire

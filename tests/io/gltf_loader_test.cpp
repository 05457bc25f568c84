// The glTF loader on the shipped Khronos sample models. Expected values were read by hand from
// each model's .gltf JSON (and its .bin where noted), never from the loader.
#include "io/gltf_loader.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "expect_input_error.hpp"
#include "support/test_env.hpp"

namespace moire {
namespace {

std::string modelPath(const std::string& name) {
  return "models/" + name + "/glTF/" + name + ".gltf";
}

const Primitive& prim(const Scene& s, size_t mesh, size_t p = 0) {
  return s.meshes.at(mesh).primitives.at(p);
}

class IoGltfModels : public ::testing::TestWithParam<const char*> {};

// Every model loads, every image decodes to RGBA8, every index is in range.
TEST_P(IoGltfModels, LoadsCompletely) {
  MOIRE_REQUIRE_ASSET(path, modelPath(GetParam()));
  const Scene s = loadGltf(path);
  EXPECT_EQ(s.sourcePath, path);
  EXPECT_FALSE(s.meshes.empty());
  EXPECT_FALSE(s.roots.empty());
  for (const Image& img : s.images) {
    EXPECT_GT(img.width, 0) << img.name;
    EXPECT_EQ(img.data.size(), static_cast<size_t>(img.width) * img.height * 4) << img.name;
  }
  for (const Texture& t : s.textures) {
    EXPECT_GE(t.image, 0);
    EXPECT_LT(t.image, static_cast<int>(s.images.size()));
  }
  // Colour textures are sRGB-decoded, data textures not (glTF 2.0 3.9.2, 3.9.3).
  for (const Material& m : s.materials) {
    for (const TextureRef* r : {&m.baseColorTexture, &m.emissiveTexture}) {
      if (r->valid()) {
        EXPECT_TRUE(s.textures[static_cast<size_t>(r->texture)].srgb) << m.name;
      }
    }
    for (const TextureRef* r : {&m.metallicRoughnessTexture, &m.occlusionTexture}) {
      if (r->valid()) {
        EXPECT_FALSE(s.textures[static_cast<size_t>(r->texture)].srgb) << m.name;
      }
    }
  }
  for (const Mesh& m : s.meshes)
    for (const Primitive& p : m.primitives) {
      EXPECT_EQ(p.indices.size() % 3, 0u);
      for (uint32_t i : p.indices) ASSERT_LT(i, p.vertices.size());
      EXPECT_TRUE(p.bounds.valid());
      EXPECT_LT(p.material, static_cast<int>(s.materials.size()));
    }
}

INSTANTIATE_TEST_SUITE_P(All, IoGltfModels,
                         ::testing::Values("BoxTextured", "BoxTexturedNonPowerOfTwo",
                                           "TextureCoordinateTest", "TextureSettingsTest",
                                           "VertexColorTest", "AlphaBlendModeTest", "MultiUVTest",
                                           "TextureTransformTest", "TextureTransformMultiTest",
                                           "Avocado", "WaterBottle", "ToyCar", "SheenChair",
                                           "TextureEncodingTest",
                                           "TextureLinearInterpolationTest"));

TEST(IoGltf, BoxTextured) {
  MOIRE_REQUIRE_ASSET(path, modelPath("BoxTextured"));
  const Scene s = loadGltf(path);
  ASSERT_EQ(s.meshes.size(), 1u);
  const Primitive& p = prim(s, 0);
  EXPECT_EQ(p.vertices.size(), 24u);                                 // accessor 1 (POSITION) count
  EXPECT_EQ(p.indices.size(), 36u);                                  // accessor 0 (indices) count
  EXPECT_EQ(p.vertices[0].position, glm::vec3(-0.5f, -0.5f, 0.5f));  // first vec3 of the .bin
  EXPECT_EQ(p.vertices[0].color, glm::vec4(1.0f));                   // no COLOR_0
  EXPECT_EQ(p.bounds.min, glm::vec3(-0.5f));                         // accessor min / max
  EXPECT_EQ(p.bounds.max, glm::vec3(0.5f));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "Texture");
  EXPECT_EQ(s.materials[0].baseColorFactor, glm::vec4(1.0f));
  EXPECT_EQ(s.materials[0].baseColorTexture.texture, 0);
  EXPECT_EQ(s.materials[0].alphaMode, AlphaMode::Opaque);
  EXPECT_FALSE(s.materials[0].doubleSided);
  // Sampler: magFilter 9729, minFilter 9986 (NEAREST_MIPMAP_LINEAR), wrap 10497 both.
  ASSERT_EQ(s.textures.size(), 1u);
  const SamplerDesc& sd = s.textures[0].sampler;
  EXPECT_EQ(sd.magFilter, Filter::Linear);
  EXPECT_EQ(sd.minFilter, Filter::Nearest);
  EXPECT_EQ(sd.mipmapMode, MipmapMode::Linear);
  EXPECT_EQ(sd.maxLod, kLodClampNone);
  EXPECT_EQ(sd.addressModeU, AddressMode::Repeat);
  ASSERT_EQ(s.images.size(), 1u);
  EXPECT_EQ(s.images[0].width, 256);  // CesiumLogoFlat.png, a palette PNG
  EXPECT_EQ(s.images[0].height, 256);
  EXPECT_EQ(s.images[0].name, "CesiumLogoFlat.png");
  // Node 0: matrix rotating -90 degrees about x (column-major in the JSON), child node 1.
  ASSERT_EQ(s.nodes.size(), 2u);
  EXPECT_EQ(s.roots, std::vector<int>{0});
  EXPECT_EQ(s.nodes[0].children, std::vector<int>{1});
  EXPECT_EQ(s.nodes[0].local[1], glm::vec4(0, 0, -1, 0));
  EXPECT_EQ(s.nodes[0].local[2], glm::vec4(0, 1, 0, 0));
  EXPECT_EQ(s.nodes[1].mesh, 0);
}

TEST(IoGltf, BoxTexturedNonPowerOfTwoImageSize) {
  MOIRE_REQUIRE_ASSET(path, modelPath("BoxTexturedNonPowerOfTwo"));
  const Scene s = loadGltf(path);
  ASSERT_EQ(s.images.size(), 1u);
  EXPECT_EQ(s.images[0].width, 211);
  EXPECT_EQ(s.images[0].height, 211);
}

TEST(IoGltf, TextureSettingsSamplers) {
  MOIRE_REQUIRE_ASSET(path, modelPath("TextureSettingsTest"));
  const Scene s = loadGltf(path);
  ASSERT_EQ(s.textures.size(), 9u);
  // textures[i].sampler -> samplers: 0 default (repeat/repeat), 1 repeat S clamp T,
  // 2 clamp S repeat T, 3 repeat S mirror T, 4 mirror S repeat T.
  struct Expect {
    int texture;
    AddressMode u, v;
  };
  const Expect expected[] = {
      {0, AddressMode::Repeat, AddressMode::MirroredRepeat},  // sampler 3
      {1, AddressMode::MirroredRepeat, AddressMode::Repeat},  // sampler 4
      {2, AddressMode::ClampToEdge, AddressMode::Repeat},     // sampler 2
      {3, AddressMode::Repeat, AddressMode::ClampToEdge},     // sampler 1
      {6, AddressMode::Repeat, AddressMode::Repeat},          // sampler 0
  };
  for (const Expect& e : expected) {
    const SamplerDesc& sd = s.textures[static_cast<size_t>(e.texture)].sampler;
    EXPECT_EQ(sd.addressModeU, e.u) << "texture " << e.texture;
    EXPECT_EQ(sd.addressModeV, e.v) << "texture " << e.texture;
    EXPECT_EQ(sd.magFilter, Filter::Linear);
    EXPECT_EQ(sd.minFilter, Filter::Nearest);  // 9986 NEAREST_MIPMAP_LINEAR
    EXPECT_EQ(sd.mipmapMode, MipmapMode::Linear);
  }
  EXPECT_EQ(s.textures[0].image, 0);
  EXPECT_EQ(s.textures[1].image, 1);
  EXPECT_EQ(s.textures[8].image, 2);
  EXPECT_EQ(s.materials[3].name, "TextureClampMaterialT");
  EXPECT_EQ(s.materials[3].baseColorTexture.texture, 3);
  EXPECT_FALSE(s.materials[4].baseColorTexture.valid());  // BackgroundMaterial
  EXPECT_NEAR(s.materials[4].baseColorFactor.r, 0.0891927, 1e-6);
  EXPECT_NEAR(s.materials[4].baseColorFactor.b, 0.64, 1e-6);
  EXPECT_EQ(s.images[0].width, 512);
}

TEST(IoGltf, TextureTransformValues) {
  MOIRE_REQUIRE_ASSET(path, modelPath("TextureTransformTest"));
  const Scene s = loadGltf(path);
  ASSERT_EQ(s.materials.size(), 9u);
  const auto& t = [&](size_t m) { return s.materials[m].baseColorTexture.transform; };
  EXPECT_EQ(s.materials[0].name, "Offset U");
  EXPECT_EQ(t(0).offset, glm::vec2(0.5f, 0.0f));
  EXPECT_EQ(t(1).offset, glm::vec2(0.0f, 0.5f));
  EXPECT_EQ(t(2).offset, glm::vec2(0.5f, 0.5f));
  EXPECT_FLOAT_EQ(t(3).rotation, 0.39269908169872414f);
  EXPECT_EQ(t(3).offset, glm::vec2(0.0f));
  EXPECT_EQ(t(4).scale, glm::vec2(1.5f));
  EXPECT_EQ(t(5).offset, glm::vec2(-0.2f, -0.1f));
  EXPECT_FLOAT_EQ(t(5).rotation, 0.3f);
  EXPECT_EQ(t(5).scale, glm::vec2(1.5f));
  EXPECT_EQ(t(6), TextureTransform{});  // "Correct": no extension
  // Sampler 0: clamp both, magFilter LINEAR, minFilter 9729 LINEAR (non-mipmapped).
  const SamplerDesc& sd = s.textures[0].sampler;
  EXPECT_EQ(sd.addressModeU, AddressMode::ClampToEdge);
  EXPECT_EQ(sd.addressModeV, AddressMode::ClampToEdge);
  EXPECT_EQ(sd.minFilter, Filter::Linear);
  EXPECT_EQ(sd.mipmapMode, MipmapMode::Nearest);
  EXPECT_EQ(sd.maxLod, 0.25f);
  // textures[2] has no sampler: moire's defaults, trilinear and repeat.
  const SamplerDesc& def = s.textures[2].sampler;
  EXPECT_EQ(def.magFilter, Filter::Linear);
  EXPECT_EQ(def.minFilter, Filter::Linear);
  EXPECT_EQ(def.mipmapMode, MipmapMode::Linear);
  EXPECT_EQ(def.maxLod, kLodClampNone);
  EXPECT_EQ(def.addressModeU, AddressMode::Repeat);
  // Node 0 "Offset U": translation [-1.1, 0.55, 0].
  EXPECT_EQ(s.nodes[0].local[3], glm::vec4(-1.1f, 0.55f, 0.0f, 1.0f));
  // Meshes have no NORMAL: flat normals on de-indexed triangles (6 indices -> 6 vertices).
  EXPECT_EQ(prim(s, 0).vertices.size(), 6u);
  EXPECT_EQ(prim(s, 0).indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  for (const Vertex& v : prim(s, 0).vertices) EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
}

TEST(IoGltf, TextureTransformMultiUnlitAndTexCoord) {
  MOIRE_REQUIRE_ASSET(path, modelPath("TextureTransformMultiTest"));
  const Scene s = loadGltf(path);
  EXPECT_EQ(s.materials[17].name, "UnlitTest0Mat");
  EXPECT_TRUE(s.materials[17].unlit);
  EXPECT_FALSE(s.materials[0].unlit);
  EXPECT_TRUE(s.materials[19].unlit);  // UnlitSampleMat
  EXPECT_EQ(s.materials[0].baseColorTexture.transform.scale, glm::vec2(0.35f));
  EXPECT_FLOAT_EQ(s.materials[0].baseColorTexture.transform.rotation, 1.5707963705062866f);
}

TEST(IoGltf, SheenChairTexCoordOverrideAndRequiredExtension) {
  MOIRE_REQUIRE_ASSET(path, modelPath("SheenChair"));
  // extensionsRequired: ["KHR_texture_transform"] is supported, so it loads.
  const Scene s = loadGltf(path);
  const TextureRef& r = s.materials[0].baseColorTexture;
  EXPECT_EQ(r.texture, 2);
  EXPECT_EQ(r.texCoord, 0);
  EXPECT_EQ(r.transform.offset, glm::vec2(-3.0f, 3.0f));
  EXPECT_EQ(r.transform.scale, glm::vec2(7.0f));
  EXPECT_NEAR(s.materials[0].baseColorFactor.r, 0.883f, 1e-6f);
  // 14350 vertices in the file; its material is normal-mapped and the primitive has no TANGENT,
  // so generateTangents splits the 279 vertices whose corners disagree on handedness (UV mirror
  // seams, IoGltfTangent.MirrorSeamSplitsTheVertex). The index count is the file's.
  EXPECT_EQ(prim(s, 0).vertices.size(), 14629u);
  EXPECT_EQ(prim(s, 0).indices.size(), 78528u);
  // Sampler 0: minFilter 9987 LINEAR_MIPMAP_LINEAR.
  EXPECT_EQ(s.textures[2].sampler.mipmapMode, MipmapMode::Linear);
  EXPECT_EQ(s.images[0].name, "./chair_fabric_normal.png");
}

TEST(IoGltf, AlphaModes) {
  MOIRE_REQUIRE_ASSET(path, modelPath("AlphaBlendModeTest"));
  const Scene s = loadGltf(path);
  ASSERT_EQ(s.materials.size(), 6u);
  EXPECT_EQ(s.materials[0].alphaMode, AlphaMode::Opaque);  // MatBed: no alphaMode
  EXPECT_FALSE(s.materials[0].doubleSided);
  EXPECT_EQ(s.materials[1].alphaMode, AlphaMode::Blend);  // MatBlend
  EXPECT_TRUE(s.materials[1].doubleSided);
  EXPECT_EQ(s.materials[2].alphaMode, AlphaMode::Mask);  // MatCutoff25
  EXPECT_FLOAT_EQ(s.materials[2].alphaCutoff, 0.25f);
  EXPECT_EQ(s.materials[3].alphaMode, AlphaMode::Mask);  // MatCutoff75
  EXPECT_FLOAT_EQ(s.materials[3].alphaCutoff, 0.75f);
  EXPECT_EQ(s.materials[4].alphaMode, AlphaMode::Mask);  // MatCutoffDefault
  EXPECT_FLOAT_EQ(s.materials[4].alphaCutoff, 0.5f);
  EXPECT_EQ(s.materials[5].alphaMode, AlphaMode::Opaque);  // MatOpaque
  EXPECT_EQ(prim(s, 2).vertices.size(), 72u);
  EXPECT_EQ(prim(s, 2).indices.size(), 90u);
  EXPECT_EQ(prim(s, 0).material, 2);
  EXPECT_EQ(s.images[3].width, 1024);  // AlphaBlendLabels.png, RGBA
}

TEST(IoGltf, MultiUvTexcoord1AndCamera) {
  MOIRE_REQUIRE_ASSET(path, modelPath("MultiUVTest"));
  const Scene s = loadGltf(path);
  const Primitive& p = prim(s, 0);
  ASSERT_EQ(p.vertices.size(), 24u);
  // TEXCOORD_1 (accessor on bufferView 5): (0.25, 0.25), (0, 0), (0, 0.25) from the .bin.
  EXPECT_EQ(p.vertices[0].uv1, glm::vec2(0.25f, 0.25f));
  EXPECT_EQ(p.vertices[1].uv1, glm::vec2(0.0f, 0.0f));
  EXPECT_EQ(p.vertices[2].uv1, glm::vec2(0.0f, 0.25f));
  EXPECT_EQ(p.vertices[0].uv0, glm::vec2(0.5f, 0.5000001192092896f));
  EXPECT_EQ(std::vector<uint32_t>(p.indices.begin(), p.indices.begin() + 6),
            (std::vector<uint32_t>{0, 1, 2, 3, 1, 0}));
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].type, Camera::Type::Perspective);
  EXPECT_FLOAT_EQ(s.cameras[0].yfov, 0.5033799372418416f);
  EXPECT_FLOAT_EQ(*s.cameras[0].aspectRatio, 1.7777777777777777f);
  EXPECT_FLOAT_EQ(*s.cameras[0].zfar, 100.0f);
  EXPECT_FLOAT_EQ(s.cameras[0].znear, 0.1f);
  EXPECT_EQ(s.roots, (std::vector<int>{2, 1}));  // scenes[0].nodes
  EXPECT_EQ(s.nodes[0].camera, 0);
  EXPECT_EQ(s.nodes[1].children, std::vector<int>{0});
}

TEST(IoGltf, VertexColors) {
  MOIRE_REQUIRE_ASSET(path, modelPath("VertexColorTest"));
  const Scene s = loadGltf(path);
  EXPECT_EQ(prim(s, 0).vertices[0].color, glm::vec4(1.0f));  // mesh 0 has no COLOR_0
  const Primitive& p = prim(s, 1);
  ASSERT_EQ(p.vertices.size(), 48u);
  // COLOR_0: VEC4 float, first element (0.501960813999176 x3, 1.0) from the .bin.
  EXPECT_EQ(p.vertices[0].color,
            glm::vec4(0.501960813999176f, 0.501960813999176f, 0.501960813999176f, 1.0f));
  EXPECT_EQ(p.vertices[0].position, glm::vec3(0.9999999403953552f, -1.0f, -0.17186647653579712f));
}

TEST(IoGltf, ToyCarCameraAndTrs) {
  MOIRE_REQUIRE_ASSET(path, modelPath("ToyCar"));
  const Scene s = loadGltf(path);
  ASSERT_GE(s.cameras.size(), 1u);
  EXPECT_FLOAT_EQ(s.cameras[0].yfov, 0.9f);
  EXPECT_FALSE(s.cameras[0].aspectRatio);
  EXPECT_FLOAT_EQ(*s.cameras[0].zfar, 2.0f);
  EXPECT_FLOAT_EQ(s.cameras[0].znear, 0.001f);
  // Node 0: rotation ~90 degrees about x, scale 1e-4: local * (0, 1, 0) ~ (0, 0, 1e-4).
  const glm::vec4 y = s.nodes[0].local * glm::vec4(0, 1, 0, 0);
  EXPECT_NEAR(y.x, 0.0f, 1e-9f);
  EXPECT_NEAR(y.y, 0.0f, 1e-9f);
  EXPECT_NEAR(y.z, 1e-4f, 1e-9f);
  EXPECT_EQ(prim(s, 0).vertices.size(), 66951u);
  EXPECT_EQ(prim(s, 0).indices.size(), 266511u);
  EXPECT_EQ(s.materials[2].name, "Glass");
  EXPECT_NEAR(s.materials[2].baseColorFactor.g, 0.8f, 1e-6f);
}

TEST(IoGltf, TextureEncodingMaskAndCounts) {
  MOIRE_REQUIRE_ASSET(path, modelPath("TextureEncodingTest"));
  const Scene s = loadGltf(path);
  EXPECT_EQ(s.images.size(), 8u);
  EXPECT_EQ(s.materials[12].alphaMode, AlphaMode::Mask);
  EXPECT_TRUE(s.materials[12].doubleSided);
  EXPECT_NEAR(s.materials[0].baseColorFactor.g, 0.24620132670783548f, 1e-7f);
  // textures[6] uses sampler 0: clamp both.
  EXPECT_EQ(s.textures[6].sampler.addressModeU, AddressMode::ClampToEdge);
  EXPECT_EQ(s.textures[0].sampler.addressModeU, AddressMode::Repeat);
  // Mesh 12 has no NORMAL: 6 indices become 6 de-indexed vertices.
  EXPECT_EQ(prim(s, 12).vertices.size(), 6u);
  EXPECT_EQ(prim(s, 0).vertices.size(), 205u);
}

TEST(IoGltf, LinearInterpolationSampler) {
  MOIRE_REQUIRE_ASSET(path, modelPath("TextureLinearInterpolationTest"));
  const Scene s = loadGltf(path);
  // Sampler 0: minFilter 9729 LINEAR, magFilter 9729.
  const SamplerDesc& sd = s.textures[0].sampler;
  EXPECT_EQ(sd.minFilter, Filter::Linear);
  EXPECT_EQ(sd.mipmapMode, MipmapMode::Nearest);
  EXPECT_EQ(sd.maxLod, 0.25f);
  EXPECT_EQ(sd.magFilter, Filter::Linear);
}

TEST(IoGltf, AvocadoAndWaterBottleCounts) {
  MOIRE_REQUIRE_ASSET(avocado, modelPath("Avocado"));
  MOIRE_REQUIRE_ASSET(bottle, modelPath("WaterBottle"));
  const Scene a = loadGltf(avocado);
  EXPECT_EQ(prim(a, 0).vertices.size(), 406u);
  EXPECT_EQ(prim(a, 0).indices.size(), 2046u);
  EXPECT_EQ(a.materials[0].name, "2256_Avocado_d");
  // Its 3 textures, and the UNORM twins of the metallic-roughness and normal ones (data, not sRGB).
  EXPECT_EQ(a.textures.size(), 5u);
  const Scene b = loadGltf(bottle);
  EXPECT_EQ(prim(b, 0).vertices.size(), 2549u);
  EXPECT_EQ(prim(b, 0).indices.size(), 13530u);
  EXPECT_EQ(b.images.size(), 4u);
}

}  // namespace
}  // namespace moire

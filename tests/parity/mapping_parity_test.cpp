// Parity of the projection mappings and the distortion heat map
// (docs/techniques/projection-mappings.md): each mapping type and each render.debug metric on the
// GPU path and the CPU reference, on small procedural meshes. Gates: docs/CONVENTIONS.md ("lat-long
// / sphere / paraboloid (shader math)": 4 steps, seam, pole and rim pixels apart), each calibrated
// on lavapipe 22.3.6 (measured values in the [parity] lines of
// build/test-output/parity-summary.tsv).
#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/distortion_field.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;
constexpr float kPi = 3.14159265358979f;

// A latitude-longitude sphere of radius 1 about the origin, poles on y, TEXCOORD_0 = (phi / 2pi,
// theta / pi): the sphere mapping sampled at the vertices (the heat map's subject).
Primitive sphereMesh(int rings, int segments, int material) {
  Primitive p;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s) {
      const float theta = kPi * static_cast<float>(r) / static_cast<float>(rings);
      const float phi = 2.0f * kPi * static_cast<float>(s) / static_cast<float>(segments);
      Vertex v;
      v.normal = glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                           -std::sin(theta) * std::sin(phi));
      v.position = v.normal;
      v.uv0 = v.uv1 = glm::vec2(static_cast<float>(s) / static_cast<float>(segments),
                                static_cast<float>(r) / static_cast<float>(rings));
      p.vertices.push_back(v);
    }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = static_cast<uint32_t>(r * (segments + 1) + s);
      const uint32_t b = a + static_cast<uint32_t>(segments + 1);
      for (uint32_t i : {a, b, a + 1, a + 1, b, b + 1}) p.indices.push_back(i);
    }
  p.material = material;
  return p;
}

// An open cylinder, radius 1, y in [-1, 1], outward normals, counter-clockwise from outside.
Primitive cylinderMesh(int segments, int material) {
  Primitive p;
  for (int r = 0; r <= 1; ++r)
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * kPi * static_cast<float>(s) / static_cast<float>(segments);
      Vertex v;
      v.normal = glm::vec3(std::cos(phi), 0.0f, -std::sin(phi));
      v.position = v.normal + glm::vec3(0.0f, r == 0 ? 1.0f : -1.0f, 0.0f);
      v.uv0 = v.uv1 =
          glm::vec2(static_cast<float>(s) / static_cast<float>(segments), static_cast<float>(r));
      p.vertices.push_back(v);
    }
  for (int s = 0; s < segments; ++s) {
    const uint32_t a = static_cast<uint32_t>(s), b = a + static_cast<uint32_t>(segments + 1);
    for (uint32_t i : {a, b, a + 1, a + 1, b, b + 1}) p.indices.push_back(i);
  }
  p.material = material;
  return p;
}

// A box [-1, 1]^3 with 24 vertices (flat face normals), counter-clockwise from outside.
Primitive boxMesh(int material) {
  Primitive p;
  const glm::vec3 n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const glm::vec3& f : n) {
    // Two in-face axes with u x v = f.
    const glm::vec3 u = std::abs(f.y) > 0.5f ? glm::vec3(1, 0, 0) : glm::vec3(-f.z, 0, f.x);
    const glm::vec3 v = glm::cross(f, u);
    const uint32_t base = static_cast<uint32_t>(p.vertices.size());
    for (const glm::vec2 c :
         {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
      Vertex vx;
      vx.position = f + c.x * u + c.y * v;
      vx.normal = f;
      vx.uv0 = vx.uv1 = 0.5f * (c + 1.0f);
      p.vertices.push_back(vx);
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) p.indices.push_back(base + i);
  }
  p.material = material;
  return p;
}

// The mappings' seam (-x, the proxy's -U) turned to +z, towards the cameras below:
// R_y(+90 degrees) takes (-1, 0, 0) to (0, 0, 1). Moved by about a pixel to the right so that
// the seam does not fall on the border between two quads (the image centre is one), where no
// quad would straddle it.
glm::mat4 seamToFront() {
  return glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.023f, 0.0f, 0.0f)), 0.5f * kPi,
                     glm::vec3(0, 1, 0));
}

struct MappedScene {
  Scene scene;
  RenderSettings settings;
};

// One object with a grid texture (distinct cells, dark lines: orientation, seams and LOD show),
// trilinear, REPEAT, sRGB; unlit so the pixels are the filtered texture; 96x96.
MappedScene mappedScene(Primitive (*mesh)(int), MappingSettings m, glm::mat4 world, glm::vec3 eye) {
  MappedScene out;
  Scene& s = out.scene;
  s.sourcePath = std::string("procedural:mapping-") + toString(m.type);
  const int tex = addTexture(s, gridImage(64, 8), SamplerDesc{});
  const int mat = addMaterial(s, tex);
  s.materials[static_cast<size_t>(mat)].mapping = m;
  addPrimitive(s, mesh(mat), world);
  out.settings = settingsFor(96, 96, false);
  out.settings.camera.position = eye;
  out.settings.camera.fovDegrees = 40.0f;
  return out;
}

Primitive sphere32(int mat) {
  return sphereMesh(16, 32, mat);
}
Primitive cylinder32(int mat) {
  return cylinderMesh(32, mat);
}

// Bilinear/trilinear on sRGB texels: 4 + 1 steps (docs/CONVENTIONS.md), plus shader math (atan,
// acos on llvmpipe vs libm). The reference models lavapipe's derivatives for this path (fine, LOD
// per pixel: docs/techniques/projection-mappings.md); the few pixels beyond are texel edges where
// the two paths' rounding of the coordinate differs. Allowed counts about 3 times the measured ones
// ([parity] lines), the hard maximum about twice.
constexpr double kMapTol = 5 * kStep;

TEST(MappingParity, Planar) {
  MappingSettings m;
  m.type = MappingType::Planar;
  m.repeat = glm::vec2(2.0f);
  const MappedScene ms = mappedScene(sphere32, m, glm::mat4(1.0f), {1.2f, 1.0f, 3.0f});
  // Measured: 4 px (0.04 %) over, max 6.6 steps.
  expectParity(ms.scene, ms.settings, {kMapTol, 0.15, 14 * kStep, "5 steps; 0.15 %, 14"});
}

TEST(MappingParity, CylinderSeamFacingTheCamera) {
  MappingSettings m;
  m.type = MappingType::Cylinder;
  m.repeat = glm::vec2(3.0f, 1.0f);
  // The seam (-x) turned towards the camera at +z, so quads straddle it.
  const MappedScene ms = mappedScene(cylinder32, m, seamToFront(), {0.0f, 1.5f, 3.5f});
  // Measured: 4 px (0.04 %) over, max 5.6 steps.
  expectParity(ms.scene, ms.settings, {kMapTol, 0.15, 12 * kStep, "5 steps; 0.15 %, 12"});
}

TEST(MappingParity, SphereSeamAndPole) {
  MappingSettings m;
  m.type = MappingType::Sphere;
  m.repeat = glm::vec2(2.0f, 1.0f);
  const MappedScene ms = mappedScene(sphere32, m, seamToFront(), {0.0f, 2.0f, 2.5f});
  // Measured: 1 px over, max 5.4 steps (with the quad-uniform derivatives of the plain path it
  // was 49 px at the pole, max 54).
  expectParity(ms.scene, ms.settings, {kMapTol, 0.1, 12 * kStep, "5 steps; 0.1 %, 12"});
}

// 4x MSAA: the mapping's input is interpolated at the pixel centre like every other (GLSL
// interpolation, no centroid), the coverage per sample; only edge pixels may differ more.
TEST(MappingParity, SphereWithMsaa4) {
  MappingSettings m;
  m.type = MappingType::Sphere;
  m.repeat = glm::vec2(2.0f, 1.0f);
  MappedScene ms = mappedScene(sphere32, m, seamToFront(), {0.0f, 2.0f, 2.5f});
  ms.settings.aa.samples = 4;
  // Measured: 1 px over, max 7.2 steps.
  expectParity(ms.scene, ms.settings, {kMapTol, 0.1, 14 * kStep, "5 steps; 0.1 %, 14"});
}

TEST(MappingParity, CubeOnABox) {
  MappingSettings m;
  m.type = MappingType::Cube;
  const MappedScene ms = mappedScene(boxMesh, m, glm::mat4(1.0f), {3.5f, 3.0f, 4.5f});
  // Flat faces: the mapping is affine per triangle. Measured: 1 px over, max 5.2 steps.
  expectParity(ms.scene, ms.settings, {kMapTol, 0.1, 10 * kStep, "5 steps; 0.1 %, 10"});
}

TEST(MappingParity, CubeOnASphere) {
  // Smooth normals: the face changes inside triangles; the derivatives there are the face's
  // projection of the position differences, through each pixel's own face on both paths.
  MappingSettings m;
  m.type = MappingType::Cube;
  const MappedScene ms = mappedScene(sphere32, m, glm::mat4(1.0f), {2.0f, 1.6f, 2.4f});
  // Measured: 4 px (0.04 %) over, max 5.7 steps.
  expectParity(ms.scene, ms.settings, {kMapTol, 0.15, 12 * kStep, "5 steps; 0.15 %, 12"});
}

TEST(MappingParity, ProjectiveOntoABox) {
  MappingSettings m;
  m.type = MappingType::Projective;
  m.projector.position = glm::vec3(1.5f, 2.5f, 2.0f);
  m.projector.target = glm::vec3(0.0f);
  m.projector.fovDegrees = 35.0f;
  const MappedScene ms = mappedScene(boxMesh, m, glm::mat4(1.0f), {3.5f, 3.0f, 4.5f});
  // The frustum's rim: black outside, texture inside, decided per pixel by a comparison.
  // Measured: 1 px over, max 5.4 steps.
  expectParity(ms.scene, ms.settings, {kMapTol, 0.1, 12 * kStep, "5 steps; 0.1 %, 12"});
}

// The seam handled as docs/techniques/projection-mappings.md says: with the wrapped u difference
// the quads across the sphere's seam get the footprint of their neighbours. render.texture.debug =
// texel_density paints log2 of the footprint (the heat ramp of filters.glsl / ref filters); an
// unwrapped difference of about one period (2 x 64 texels per pixel) would paint the seam column
// red among green-blue neighbours (a difference near 1 in some channel).
TEST(MappingParity, SphereSeamKeepsTheFootprint) {
  MappingSettings m;
  m.type = MappingType::Sphere;
  m.repeat = glm::vec2(2.0f, 1.0f);
  MappedScene ms = mappedScene(sphere32, m, seamToFront(), {0.0f, 0.0f, 3.0f});
  ms.settings.texture.debug = TextureDebug::TexelDensity;
  // Measured: max 2.0 steps, 0 px over 4 (the footprint through the same derivatives).
  const ParityResult r =
      expectParity(ms.scene, ms.settings, {4 * kStep, 0.0, 4 * kStep, "debug colour: 4 steps"});
  // The seam projects onto the centre column (camera on +z looking at the centre).
  const int cx = r.cpu.width / 2;
  for (const ImageF* img : {&r.cpu, &r.gpu})
    for (int y = 30; y < 66; ++y)
      for (int x = cx - 2; x < cx + 2; ++x) {
        const glm::vec4 a = img->at(x, y), b = img->at(x < cx ? x - 4 : x + 4, y);
        for (int c = 0; c < 3; ++c)
          EXPECT_LT(std::abs(a[c] - b[c]), 0.25f)
              << (img == &r.cpu ? "cpu" : "gpu") << " " << x << "," << y;
      }
}

// The heat map: both paths paint the same per-triangle value through the ramp, so only
// rasterization (which triangle covers a pixel) and the ramp's float arithmetic differ.
TEST(MappingParity, DistortionHeatMapEveryMetric) {
  for (DebugView v : {DebugView::DistortionAngle, DebugView::DistortionArea, DebugView::StretchL2,
                      DebugView::StretchLinf}) {
    SCOPED_TRACE(toString(v));
    MappedScene ms = mappedScene(sphere32, MappingSettings{}, glm::mat4(1.0f), {0.0f, 1.2f, 3.0f});
    ms.settings.debug = v;
    const ParityResult r =
        expectParity(ms.scene, ms.settings, {1e-5, 0.0, 1e-5, "same value, same ramp: float"});
    // Not one flat colour: the sphere mapping's distortion varies with the latitude (the
    // smallest spread, L2 stretch, is 0.04 in red from the equator to 60 degrees).
    float lo = 1.0f, hi = 0.0f;
    for (int y = 0; y < r.cpu.height; ++y)
      for (int x = 0; x < r.cpu.width; ++x) {
        const glm::vec4 c = r.cpu.at(x, y);
        if (c == ms.settings.background || c == glm::vec4(1, 0, 1, 1)) continue;
        lo = std::min(lo, c.r);
        hi = std::max(hi, c.r);
      }
    EXPECT_GT(hi - lo, 0.03f);
  }
}

}  // namespace
}  // namespace moire::test

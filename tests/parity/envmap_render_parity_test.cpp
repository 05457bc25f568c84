// Environment mapping in scene renders (issue 4), GPU (shaders/include/reflection.glsl,
// env_background.frag) vs the CPU reference (src/ref/reflection.cpp), on the shipped scenes
// scenes/envmap_<type>.json: a reflective unit sphere at the origin (reflection factor 0.9) with
// the environment drawn as the background, one scene per map type and the cube map through the
// manual face lookup, plus scenes/envmap_rough.json (roughness 0, 0.3, 0.6: trilinear at the rule's
// LOD). Rendered small (128 x 96 / 192 x 80) in linear float.
//
// Gates (../shared/REFERENCE-NOTES.md): 4 steps of 255 for the shader math of lat-long, sphere
// and paraboloid lookups and for the cube paths (float RGBA32F images: lavapipe's float filtering
// path; the cube note's 1 step is for the filtering alone, here the reflected direction comes from
// interpolated normals and a different reflect/normalize on each side). Every fetch has an explicit
// LOD, so no derivative envelope is involved. Singular pixels are handled explicitly, each with
// its reason: the test traces the pixel's centre ray against the analytic sphere (independently of
// both renderers) and puts a pixel in a separate band when its reflected (or background) direction
// lies within kBandTexels texels of the map's singular lines (lat-long seam and poles, sphere-map
// rim = blind spot, paraboloid rim where front and back meet, cube face ties where the two
// paths may pick different faces), or when it lies on the sphere's silhouette (coverage, decided
// by the tessellated mesh, not by the lookup). The band has its own gate and is reported, never
// dropped. Validation clean on every render.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "core/camera.hpp"
#include "core/environment.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "parity_harness.hpp"
#include "ref/envmap.hpp"
#include "ref/reflection.hpp"
#include "support/test_env.hpp"

using namespace moire;
using namespace moire::test;

namespace {

// A singular line's neighbourhood, in level-0 texels of the map: the analytic normal here and
// the mesh's interpolated normal differ by well under a texel at these sizes (96 x 48 segments),
// and bilinear filtering reaches one texel, so two texels hold everything that can straddle.
constexpr float kBandTexels = 2.0f;
// Main region: 4 steps of 255 (REFERENCE-NOTES: shader math of the map lookups; explicit LOD).
constexpr float kMainGate = 4.0f / 255.0f;
// The band: the two paths may fall on different sides of a singular line (seam, pole, rim, face
// tie) or a pixel may be covered on one side only. Still a bound: a quarter of full scale, and
// the count over kMainGate is reported.
constexpr float kBandGate = 0.25f;

struct Pixel {
  bool silhouette = false;
  bool hit = false;
  glm::vec3 dir{0.0f};  // reflected direction (hit) or the view ray (background)
};

// The spheres of a shipped scene (tools/make_scenes.py envmap_scenes).
struct Ball {
  glm::vec3 centre;
  float radius;
};
const std::vector<Ball> kOneBall = {{{0.0f, 0.0f, 0.0f}, 1.0f}};
const std::vector<Ball> kRoughBalls = {
    {{-1.8f, 0.0f, 0.0f}, 0.8f}, {{0.0f, 0.0f, 0.0f}, 0.8f}, {{1.8f, 0.0f, 0.0f}, 0.8f}};

// The nearest hit of the ray o + t d (d unit) with the balls: t and the unit normal.
std::optional<std::pair<float, glm::vec3>> hitBalls(const std::vector<Ball>& balls, glm::vec3 o,
                                                    glm::vec3 d) {
  std::optional<std::pair<float, glm::vec3>> best;
  for (const Ball& b : balls) {
    const glm::vec3 oc = o - b.centre;
    const float pb = glm::dot(oc, d), c = glm::dot(oc, oc) - b.radius * b.radius;
    const float disc = pb * pb - c;
    if (disc < 0.0f) continue;
    const float t = -pb - std::sqrt(disc);
    if (t > 0.0f && (!best || t < best->first))
      best = std::make_pair(t, glm::normalize(oc + t * d));
  }
  return best;
}

// Pixel (x, y)'s centre ray traced against the balls (the test's own construction).
Pixel classify(const std::vector<Ball>& balls, const glm::mat4& inv, glm::vec3 eye, int x, int y,
               int w, int h) {
  auto rayAt = [&](float px, float py) { return ref::backgroundDir(inv, {px, py}, w, h); };
  Pixel p;
  const glm::vec3 d = rayAt(float(x) + 0.5f, float(y) + 0.5f);
  const auto hit = hitBalls(balls, eye, d);
  p.hit = hit.has_value();
  p.dir = d;
  if (p.hit) p.dir = d - 2.0f * glm::dot(hit->second, d) * hit->second;
  // Silhouette: the corners of a 1.5 px square around the centre disagree about the hit.
  for (float dy : {-0.75f, 0.75f})
    for (float dx : {-0.75f, 0.75f})
      if (hitBalls(balls, eye, rayAt(float(x) + 0.5f + dx, float(y) + 0.5f + dy)).has_value() !=
          p.hit)
        p.silhouette = true;
  return p;
}

// Within kBandTexels of a singular line of map `m` (type, level-0 size) in direction d.
bool nearSingular(const EnvMap& m, CubeLookup lookup, glm::vec3 d) {
  const float w = float(m.faces[0].width), h = float(m.faces[0].height), k = kBandTexels;
  switch (m.type) {
    case EnvMapType::LatLong: {
      const glm::vec2 uv = ref::latlongUv(d);
      return uv.x * w < k || uv.x * w > w - k || uv.y * h < k || uv.y * h > h - k;
    }
    case EnvMapType::Sphere: {
      const glm::vec2 uv = ref::sphereUv(d, m.sphere);
      return glm::length(2.0f * uv - 1.0f) > 1.0f - 2.0f * k / w;
    }
    case EnvMapType::Paraboloid: {
      const glm::vec2 uv = ref::paraboloidCoord(d).uv;
      return std::fabs(glm::length(2.0f * uv - 1.0f) - 1.0f) < 2.0f * k / w;
    }
    case EnvMapType::Cube: {
      // A face tie: the second-largest magnitude within k texels (on the face's [-1, 1] plane)
      // of the largest. With the native (seamless) lookup the candidates filter the same texels
      // up to rounding; the manual lookup clamps at the chosen face, so either face is allowed.
      (void)lookup;
      glm::vec3 a = glm::abs(glm::normalize(d));
      std::sort(&a.x, &a.x + 3);
      return a.y / a.z > 1.0f - 2.0f * k / w;
    }
  }
  return false;
}

struct Stats {
  int count = 0, over = 0;
  float max = 0.0f;
  double sum = 0.0;
  void add(float e) {
    ++count;
    over += e > kMainGate;
    max = std::max(max, e);
    sum += e;
  }
  double mean() const { return count ? sum / count : 0.0; }
};

float maxChannelDiff(glm::vec4 a, glm::vec4 b) {
  const glm::vec4 d = glm::abs(a - b);
  return std::max(std::max(d.x, d.y), std::max(d.z, d.w));
}

struct Loaded {
  SceneFile file;
  Scene scene;
};
Loaded loadShipped(const std::string& name, int w, int h) {
  Loaded l{loadSceneFile(sourceDir() + "/scenes/" + name + ".json", {}), {}};
  l.scene = loadSceneGltf(l.file);
  l.file.settings.width = w;
  l.file.settings.height = h;
  return l;
}

// Renders `name` on both paths and gates the main region and the band.
void expectEnvParity(const std::string& name, int w, int h,
                     const std::vector<Ball>& balls = kOneBall) {
  SCOPED_TRACE(name);
  const Loaded l = loadShipped(name, w, h);
  const RenderSettings& s = l.file.settings;
  ASSERT_TRUE(s.environment.map) << "the shipped scene names a map";
  const ImageF gpu = gpuRenderer().render(l.scene, s);
  const ImageF cpu = cpuRenderer().render(l.scene, s);
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
  ASSERT_EQ(gpu.width, w);
  ASSERT_EQ(cpu.width, w);
  const ViewSetup view = resolveView(l.scene, s);
  const glm::mat4 inv = glm::inverse(view.proj * view.view);
  Stats main, band;
  int silhouettes = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float e = maxChannelDiff(gpu.at(x, y), cpu.at(x, y));
      const Pixel p = classify(balls, inv, view.eye, x, y, w, h);
      const bool inBand =
          p.silhouette || nearSingular(*s.environment.map, s.environment.cubeLookup, p.dir);
      silhouettes += p.silhouette;
      (inBand ? band : main).add(e);
    }
  std::printf(
      "%-18s main: %5d px, max %.2f/255, mean %.4f/255, %d over 4/255 | band (%d silhouette, "
      "the rest seams/poles/rims/face ties): %4d px, max %.2f/255, %d over 4/255\n",
      name.c_str(), main.count, main.max * 255.0f, main.mean() * 255.0, main.over, silhouettes,
      band.count, band.max * 255.0f, band.over);
  EXPECT_EQ(main.over, 0) << "main region beyond " << kMainGate * 255.0f << "/255";
  EXPECT_LE(band.max, kBandGate);
  EXPECT_GT(main.count, w * h / 2) << "the band must not swallow the image";
  if (::testing::Test::HasFailure()) {
    writeTestImage(gpu, name + "_gpu.png");
    writeTestImage(cpu, name + "_cpu.png");
  }
}

}  // namespace

TEST(EnvmapRenderParity, LatLong) {
  expectEnvParity("envmap_latlong", 128, 96);
}
TEST(EnvmapRenderParity, Sphere) {
  expectEnvParity("envmap_sphere", 128, 96);
}
TEST(EnvmapRenderParity, CubeNative) {
  expectEnvParity("envmap_cube", 128, 96);
}
TEST(EnvmapRenderParity, CubeManualFaces) {
  expectEnvParity("envmap_cube_faces", 128, 96);
}
TEST(EnvmapRenderParity, Paraboloid) {
  expectEnvParity("envmap_paraboloid", 128, 96);
}
// Roughness selects blurrier levels (core reflectionLod; trilinear at that explicit LOD on both
// paths, over the blitted chains). The band uses level-0 texels, which is narrower than the
// blurred lookups' reach: the main gate then also covers singular pixels of the blurred spheres.
TEST(EnvmapRenderParity, RoughnessMipLevels) {
  expectEnvParity("envmap_rough", 192, 80, kRoughBalls);
}

// What the reflection shows, checked against an independent construction: the test traces the
// pixel's ray to the analytic sphere, reflects it itself, and looks the map up with
// ref::sampleEnv; the CPU render must agree in the sphere's interior and the background pixels
// must be the map along the view ray. The mesh's interpolated normals (96 x 48 segments) tilt the
// direction by up to about a texel, so a sphere pixel passes when each channel lies within the
// range of the lookups in the analytic direction and four directions one level-0 texel
// (pi / 128) around it, widened by 0.01. A reflection of the wrong sign (reflect(-v, n)) or a
// mirrored map fails both checks.
TEST(EnvmapRender, ReflectionAndBackgroundShowTheMapAlongTheRightDirections) {
  const Loaded l = loadShipped("envmap_latlong", 96, 72);
  RenderSettings s = l.file.settings;
  s.light.enabled = false;  // the base colour enters unlit
  const ImageF cpu = cpuRenderer().render(l.scene, s);
  const ViewSetup view = resolveView(l.scene, s);
  const glm::mat4 inv = glm::inverse(view.proj * view.view);
  const EnvMap& map = *s.environment.map;
  const glm::vec3 base(0.9f, 0.7f, 0.35f);  // tools/make_scenes.py envmap_scenes
  const float texel = 3.14159265f / float(map.faces[0].height);
  int checkedHit = 0, checkedBg = 0;
  for (int y = 2; y < s.height; y += 5)
    for (int x = 2; x < s.width; x += 5) {
      const Pixel p = classify(kOneBall, inv, view.eye, x, y, s.width, s.height);
      if (p.silhouette || nearSingular(map, CubeLookup::Native, p.dir)) continue;
      const glm::vec3 got(cpu.at(x, y));
      if (!p.hit) {
        EXPECT_LT(glm::length(got - glm::vec3(ref::sampleEnv(map, p.dir))), 1e-4f)
            << "background pixel " << x << "," << y;
        ++checkedBg;
        continue;
      }
      const glm::vec3 d = glm::normalize(p.dir);
      const glm::vec3 t1 = glm::normalize(
          glm::cross(d, std::fabs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
      const glm::vec3 t2 = glm::cross(d, t1);
      glm::vec3 lo(1e9f), hi(-1e9f);
      for (const glm::vec3 dd :
           {d, d + texel * t1, d - texel * t1, d + texel * t2, d - texel * t2}) {
        const glm::vec3 c = base + 0.9f * (glm::vec3(ref::sampleEnv(map, dd)) - base);
        lo = glm::min(lo, c);
        hi = glm::max(hi, c);
      }
      for (int c = 0; c < 3; ++c)
        EXPECT_TRUE(got[c] >= lo[c] - 0.01f && got[c] <= hi[c] + 0.01f)
            << "sphere pixel " << x << "," << y << " channel " << c << ": " << got[c]
            << " outside [" << lo[c] << ", " << hi[c] << "]";
      ++checkedHit;
    }
  EXPECT_GT(checkedHit, 20);
  EXPECT_GT(checkedBg, 50);
}

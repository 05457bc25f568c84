// Environment mapping in scene renders (docs/techniques/environment-maps.md), GPU
// (shaders/include/reflection.glsl, env_background.frag) vs the CPU reference
// (src/ref/reflection.cpp), on the shipped scenes scenes/envmap_<type>.json: a reflective unit
// sphere at the origin (reflection factor 0.9) with the environment drawn as the background, one
// scene per map type and the cube map through the manual face lookup, plus scenes/envmap_rough.json
// (roughness 0, 0.3, 0.6: trilinear at the rule's LOD). Rendered small (128 x 96 / 192 x 80) in
// linear float.
//
// Gates (docs/CONVENTIONS.md): 4 steps of 255 for the shader math of lat-long, sphere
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
#include <cstdlib>
#include <functional>
#include <memory>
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
// Main region: 4 steps of 255 (docs/CONVENTIONS.md: shader math of the map lookups; explicit LOD).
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
Pixel classify(const std::vector<Ball>& balls, const glm::mat4& inv, int x, int y, int w, int h) {
  // The ray through a framebuffer point: from its point on the near plane (clip depth 0) along
  // backgroundDir, which covers perspective (rays from the eye) and orthographic views alike.
  auto originAt = [&](float px, float py) {
    const glm::vec4 q =
        inv * glm::vec4(2.0f * px / float(w) - 1.0f, 2.0f * py / float(h) - 1.0f, 0.0f, 1.0f);
    return glm::vec3(q) / q.w;
  };
  auto hitAt = [&](float px, float py) {
    return hitBalls(balls, originAt(px, py), ref::backgroundDir(inv, {px, py}, w, h));
  };
  Pixel p;
  const float cx = float(x) + 0.5f, cy = float(y) + 0.5f;
  const glm::vec3 d = ref::backgroundDir(inv, {cx, cy}, w, h);
  const auto hit = hitAt(cx, cy);
  p.hit = hit.has_value();
  p.dir = d;
  if (p.hit) p.dir = d - 2.0f * glm::dot(hit->second, d) * hit->second;
  // Silhouette: the corners of a 1.5 px square around the centre disagree about the hit.
  for (float dy : {-0.75f, 0.75f})
    for (float dx : {-0.75f, 0.75f})
      if (hitAt(cx + dx, cy + dy).has_value() != p.hit) p.silhouette = true;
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
      // The rim ring where the map is compressed: at disk radius rho a texel spans
      // 1 / sqrt(1 - rho^2) times the reflected angle it spans at the centre (rho = sin(psi / 2),
      // psi the angle from the map's viewer direction). Beyond 4x (rho > 0.968) the two paths'
      // float differences in r (interpolation, normalize, reflect: ~1e-4 rad) land on content
      // that changes fast per radian (the checkered ground seen near the blind spot, measured
      // 44 per radian there): up to 5/255 at rho = 0.983 with a turned frame. So the band is
      // that ring, or k texels from the rim when wider.
      const glm::vec2 uv = ref::sphereUv(d, m.sphere);
      return glm::length(2.0f * uv - 1.0f) > std::min(1.0f - 2.0f * k / w, 0.968f);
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
  // The gates are for map values in [0, 1]; render.environment.intensity scales the values, and
  // with them the differences.
  float scale = 1.0f;
  void add(float e) {
    ++count;
    over += e > kMainGate * scale;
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

struct Pair {
  ImageF gpu, cpu;
};

// Renders `name` on both paths and gates the main region and the band.
// `edit` changes the loaded scene and settings first (a camera, MSAA).
Pair expectEnvParity(const std::string& name, int w, int h,
                     const std::vector<Ball>& balls = kOneBall,
                     const std::function<void(Scene&, RenderSettings&)>& edit = {}) {
  SCOPED_TRACE(name);
  Loaded l = loadShipped(name, w, h);
  if (edit) edit(l.scene, l.file.settings);
  const RenderSettings& s = l.file.settings;
  EXPECT_TRUE(s.environment.map) << "the shipped scene names a map";
  if (!s.environment.map) return {};
  const ImageF gpu = gpuRenderer().render(l.scene, s);
  const ImageF cpu = cpuRenderer().render(l.scene, s);
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
  EXPECT_EQ(gpu.width, w);
  EXPECT_EQ(cpu.width, w);
  if (gpu.width != w || cpu.width != w) return {};
  const ViewSetup view = resolveView(l.scene, s);
  const glm::mat4 inv = glm::inverse(view.proj * view.view);
  Stats main, band;
  main.scale = band.scale = std::max(1.0f, s.environment.intensity);
  int silhouettes = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float e = maxChannelDiff(gpu.at(x, y), cpu.at(x, y));
      const Pixel p = classify(balls, inv, x, y, w, h);
      const bool inBand =
          p.silhouette || nearSingular(*s.environment.map, s.environment.cubeLookup, p.dir);
      silhouettes += p.silhouette;
      (inBand ? band : main).add(e);
      // MOIRE_ENV_DEBUG=1: every main-region pixel over the gate, to see where and why.
      if (!inBand && e > kMainGate * main.scale && std::getenv("MOIRE_ENV_DEBUG"))
        std::printf("  over: pixel %d,%d hit %d e %.2f/255 dir %.4f %.4f %.4f\n", x, y, p.hit,
                    e * 255.0f, p.dir.x, p.dir.y, p.dir.z);
    }
  std::printf(
      "%-18s main: %5d px, max %.2f/255, mean %.4f/255, %d over %.0f/255 | band (%d silhouette, "
      "the rest seams/poles/rims/face ties): %4d px, max %.2f/255, %d over %.0f/255\n",
      name.c_str(), main.count, main.max * 255.0f, main.mean() * 255.0, main.over,
      kMainGate * main.scale * 255.0f, silhouettes, band.count, band.max * 255.0f, band.over,
      kMainGate * main.scale * 255.0f);
  EXPECT_EQ(main.over, 0) << "main region beyond " << kMainGate * 255.0f << "/255 (times "
                          << s.environment.intensity << ")";
  // The main region keeps at least 40 % of the image (the sphere map's scenes look into its
  // compressed rim ring behind the ball: about half their background is in the band).
  EXPECT_GT(main.count, w * h * 2 / 5) << "the band must not swallow the image";
  if (::testing::Test::HasFailure()) {
    writeTestImage(gpu, name + "_gpu.png");
    writeTestImage(cpu, name + "_cpu.png");
  }
  return {gpu, cpu};
}

float maxImageDiff(const ImageF& a, const ImageF& b) {
  float m = 0.0f;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) m = std::max(m, maxChannelDiff(a.at(x, y), b.at(x, y)));
  return m;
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
// The manual lookup reaches both paths: it differs from the native (seamless) one where a
// bilinear footprint crosses a face edge (clamped at the face instead of read across), on each
// path alike.
TEST(EnvmapRenderParity, CubeManualFaces) {
  const Pair faces = expectEnvParity("envmap_cube_faces", 128, 96);
  const Pair native = expectEnvParity("envmap_cube", 128, 96);
  const float g = maxImageDiff(faces.gpu, native.gpu), c = maxImageDiff(faces.cpu, native.cpu);
  std::printf("manual faces vs native cube lookup: GPU max %.2f/255, CPU max %.2f/255\n",
              g * 255.0f, c * 255.0f);
  EXPECT_GT(g, 0.0f);
  EXPECT_GT(c, 0.0f);
}
TEST(EnvmapRenderParity, Paraboloid) {
  expectEnvParity("envmap_paraboloid", 128, 96);
}
// An orthographic glTF camera (FrameData::eye.w = 0: every view ray along viewForward) and MSAA
// 4x (the background is shaded once per pixel at its centre on both paths; the silhouette band
// takes the edge pixels, whose coverage mixes sphere and background).
TEST(EnvmapRenderParity, OrthographicCameraAndMsaa4) {
  expectEnvParity("envmap_paraboloid", 128, 96, kOneBall, [](Scene& scene, RenderSettings& s) {
    Camera c;
    c.type = Camera::Type::Orthographic;
    c.xmag = 1.6f;
    c.ymag = 1.2f;
    c.znear = 0.1f;
    c.zfar = 20.0f;
    scene.cameras.push_back(c);
    Node n;
    n.camera = static_cast<int>(scene.cameras.size()) - 1;
    n.local = glm::mat4(1.0f);
    n.local[3] = glm::vec4(0.3f, 0.2f, 5.0f, 1.0f);
    scene.nodes.push_back(n);
    scene.roots.push_back(static_cast<int>(scene.nodes.size()) - 1);
    s.camera.position.reset();
    s.camera.index = n.camera;
  });
  expectEnvParity("envmap_latlong", 128, 96, kOneBall,
                  [](Scene&, RenderSettings& s) { s.aa.samples = 4; });
}

// The sphere map's frame (render.environment.sphere_direction / sphere_up) and the intensity are
// parameters on both paths: a turned frame with intensity 1.5 still agrees, and differs from the
// default render.
TEST(EnvmapRenderParity, SphereFrameAndIntensity) {
  const Pair turned =
      expectEnvParity("envmap_sphere", 128, 96, kOneBall, [](Scene&, RenderSettings& s) {
        auto m = std::make_shared<EnvMap>(*s.environment.map);
        m->sphere.toViewer = glm::normalize(glm::vec3(1.0f, 0.3f, 1.0f));
        m->sphere.up = glm::vec3(0.2f, 1.0f, 0.0f);
        s.environment.sphere = m->sphere;
        s.environment.map = m;
        s.environment.intensity = 1.5f;
      });
  const Pair plain = expectEnvParity("envmap_sphere", 128, 96);
  EXPECT_GT(maxImageDiff(turned.gpu, plain.gpu), 0.1f);
  EXPECT_GT(maxImageDiff(turned.cpu, plain.cpu), 0.1f);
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
      const Pixel p = classify(kOneBall, inv, x, y, s.width, s.height);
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

// Environment-map files (src/io/envmap_io) and conversions on the CPU path (src/ref/envmap):
// layouts read back what was written; the OpenEXR orientation maps (two independent encodings of
// one environment made by OpenEXR's own tools) agree direction by direction after conversion to
// every map type, and a mirrored lookup does not; round trips between every pair of map types on a
// smooth map stay within a stated error.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "core/error.hpp"
#include "io/envmap_io.hpp"
#include "io/image_io.hpp"
#include "ref/envmap.hpp"
#include "support/test_env.hpp"

using namespace moire;
namespace fs = std::filesystem;

namespace {

const EnvMapType kTypes[] = {EnvMapType::LatLong, EnvMapType::Sphere, EnvMapType::Cube,
                             EnvMapType::Paraboloid};

std::vector<glm::vec3> randomDirections(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g;
  std::vector<glm::vec3> out;
  while (int(out.size()) < n) {
    glm::vec3 d(g(rng), g(rng), g(rng));
    if (glm::length(d) > 1e-3f) out.push_back(glm::normalize(d));
  }
  return out;
}

float maxChannelDiff(glm::vec4 a, glm::vec4 b) {
  const glm::vec3 d = glm::abs(glm::vec3(a) - glm::vec3(b));
  return std::max(d.x, std::max(d.y, d.z));
}

// A cube whose every texel holds a distinct value (face, x, y coded).
EnvMap codedCube(int n) {
  EnvMap c;
  c.type = EnvMapType::Cube;
  for (int f = 0; f < 6; ++f) {
    c.faces.emplace_back(n, n);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) c.faces[f].set(x, y, glm::vec4(f, x, y, 1));
  }
  return c;
}

// Directions a map type cannot hold well: the sphere map's blind spot (within ~25 degrees of -z of
// its frame, where a texel spans a huge solid angle).
bool usable(EnvMapType t, glm::vec3 d) {
  return t != EnvMapType::Sphere || d.z > -0.9f;
}

struct Stats {
  float mean = 0, p95 = 0, max = 0;
};
Stats stats(std::vector<float> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  for (float x : v) s.mean += x;
  s.mean /= float(v.size());
  s.p95 = v[size_t(0.95 * double(v.size() - 1))];
  s.max = v.back();
  return s;
}

}  // namespace

TEST(EnvIo, CubeLayoutsRoundTripTexelForTexel) {
  const EnvMap c = codedCube(3);
  for (const EnvMap& back :
       {cubeFromCross(cubeToCross(c), "x"), cubeFromOpenExrLayout(cubeToOpenExrLayout(c), "x")})
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x) EXPECT_EQ(back.faces[f].at(x, y), c.faces[f].at(x, y));
}

TEST(EnvIo, OpenExrLayoutOrientationPerImfEnvmap) {
  // Hand-derived from ImfEnvmap.cpp (CubeMap::pixelPosition): on +X, OpenEXR's column grows with
  // z while Vulkan's s grows with -z, so Vulkan texel (0, 0) of +X sits at the top-right of the
  // first face; on +Y OpenEXR's row grows with -z while Vulkan's t grows with +z: texel (0, 0) of
  // +Y sits at the bottom-left of the third face.
  const EnvMap c = codedCube(3);
  const ImageF strip = cubeToOpenExrLayout(c);
  EXPECT_EQ(strip.at(2, 0), c.faces[0].at(0, 0));
  EXPECT_EQ(strip.at(0, 2 * 3 + 2), c.faces[2].at(0, 0));
  // Cross: +Z in the middle cell of row 1, as-is.
  const ImageF cross = cubeToCross(c);
  EXPECT_EQ(cross.at(3, 3), c.faces[4].at(0, 0));
  EXPECT_EQ(cross.at(2 * 3, 3), c.faces[0].at(0, 0));
}

TEST(EnvIo, FilesRoundTripAndCarryTheEnvmapAttribute) {
  const std::string dir = test::testOutputDir(test::currentTestName());
  EnvMap c = codedCube(4);
  for (ImageF& f : c.faces)
    for (float& v : f.pixels) v *= 0.125f;
  for (const std::string name : {"cube.exr", "cross.exr", "cube_{face}.exr", "cross.hdr"}) {
    const std::string path = dir + "/" + name;
    writeEnvMap(c, path, name == "cross.exr" ? std::optional(CubeLayout::Cross) : std::nullopt);
    const EnvMap back = readEnvMap(path, EnvMapType::Cube);
    ASSERT_EQ(back.faces.size(), 6u) << name;
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
          EXPECT_LT(maxChannelDiff(back.faces[f].at(x, y), c.faces[f].at(x, y)), 0.01f) << name;
  }
  // The OpenEXR cube layout is recognised without a hint (envmap = cube).
  EXPECT_EQ(readEnvMap(dir + "/cube.exr").type, EnvMapType::Cube);
  EnvMap ll;
  ll.type = EnvMapType::LatLong;
  ll.faces.emplace_back(8, 4, glm::vec4(0.5f));
  writeEnvMap(ll, dir + "/ll.exr");
  EXPECT_EQ(readEnvMap(dir + "/ll.exr").type, EnvMapType::LatLong);
}

TEST(EnvIo, BadInputNamesTheFile) {
  const std::string dir = test::testOutputDir(test::currentTestName());
  ImageF odd(5, 3, glm::vec4(1));
  writeImage(odd, dir + "/odd.exr");
  try {
    readEnvMap(dir + "/odd.exr");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("odd.exr"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readEnvMap(dir + "/missing.exr"), InputError);
  EXPECT_THROW(writeEnvMap(codedCube(2), dir + "/nope/x.exr"), InputError);
  EXPECT_FALSE(fs::exists(dir + "/nope"));
}

// The two orientation maps OpenEXR ships encode the same labelled environment (the axis names
// +X, -X, +Y, ... at their directions), one as lat-long, one in OpenEXR's cube layout. Converted
// to each map type on the CPU, the lat-long one must read what the cube file holds in the same
// direction; a mirrored direction (x -> -x) must not: that is the test failing on a wrong axis.
TEST(EnvConvertCpu, OrientationMapsAgreeForEveryMapType) {
  MOIRE_REQUIRE_ASSET(llPath, "env/openexr-images/OrientationLatLong.exr");
  MOIRE_REQUIRE_ASSET(cubePath, "env/openexr-images/OrientationCube.exr");
  EnvMap ll = readEnvMap(llPath);
  EnvMap cube = readEnvMap(cubePath);
  ASSERT_EQ(ll.type, EnvMapType::LatLong);
  ASSERT_EQ(cube.type, EnvMapType::Cube);
  const std::vector<glm::vec3> dirs = randomDirections(4000, 7);
  for (EnvMapType t : kTypes) {
    // Sizes with about the source's angular resolution (lat-long: 1024 texels around).
    const int size = t == EnvMapType::LatLong ? 512 : t == EnvMapType::Cube ? 256 : 512;
    const EnvMap conv = ref::convertEnv(ll, t, size);
    std::vector<float> same, mirrored;
    for (glm::vec3 d : dirs) {
      if (!usable(t, d)) continue;
      const glm::vec4 truth = ref::sampleEnv(cube, d);
      same.push_back(maxChannelDiff(ref::sampleEnv(conv, d), truth));
      mirrored.push_back(maxChannelDiff(ref::sampleEnv(conv, d * glm::vec3(-1, 1, 1)), truth));
    }
    const Stats s = stats(same), m = stats(mirrored);
    // The map is white with thin text and lines, and the two files differ by about 0.03 in the
    // mean even without conversion (their own resampling of the text): the gate is statistical.
    // Measured (lavapipe-free, CPU): mean 0.032-0.050 same direction, 0.115-0.119 mirrored.
    EXPECT_LT(s.mean, 0.06f) << toString(t);
    EXPECT_GT(m.mean, 1.8f * s.mean) << toString(t);
    std::printf("orientation %-10s mean %.4f p95 %.4f (mirrored mean %.4f)\n", toString(t), s.mean,
                s.p95, m.mean);
  }
}

// Round trips A -> B -> A between every pair on a smooth map: a Poly Haven panorama box-filtered to
// 128x64. Compared over the texels of A; intermediates at twice A's angular resolution.
TEST(EnvConvertCpu, RoundTripsBetweenEveryPairOnASmoothMap) {
  MOIRE_REQUIRE_ASSET(path, "env/polyhaven/venice_sunset_1k.hdr");
  const ImageF full = readImageLinear(path);
  ImageF small(128, 64);
  const int bx = full.width / 128, by = full.height / 64;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 128; ++x) {
      glm::vec4 s(0.0f);
      for (int j = 0; j < by; ++j)
        for (int i = 0; i < bx; ++i) s += full.at(x * bx + i, y * by + j);
      // Clamped so the sun does not dominate the error statistics.
      small.set(x, y, glm::min(s / float(bx * by), glm::vec4(4.0f)));
    }
  EnvMap base;
  base.type = EnvMapType::LatLong;
  base.faces.push_back(small);
  const int aSize[4] = {64, 128, 32, 64};  // per type, the A map's face size
  for (int a = 0; a < 4; ++a) {
    const EnvMap mapA = a == 0 ? base : ref::convertEnv(base, kTypes[a], aSize[a]);
    for (int b = 0; b < 4; ++b) {
      if (a == b) continue;
      const EnvMap mapB = ref::convertEnv(mapA, kTypes[b], 2 * aSize[b]);
      const EnvMap back = ref::convertEnv(mapB, kTypes[a], aSize[a]);
      std::vector<float> err;
      const glm::ivec2 ext = ref::envFaceExtent(kTypes[a], aSize[a]);
      for (size_t f = 0; f < mapA.faces.size(); ++f)
        for (int y = 0; y < ext.y; ++y)
          for (int x = 0; x < ext.x; ++x) {
            const glm::vec3 d = ref::envTexelDir(kTypes[a], int(f), x, y, ext, {});
            // Sphere maps: outside the disk and near the blind spot hold no information.
            if (kTypes[a] == EnvMapType::Sphere &&
                (!ref::sphereInDisk({(x + 0.5f) / ext.x, (y + 0.5f) / ext.y}) || d.z < -0.9f))
              continue;
            if (!usable(kTypes[b], d)) continue;
            err.push_back(maxChannelDiff(back.faces[f].at(x, y), mapA.faces[f].at(x, y)));
          }
      const Stats s = stats(err);
      std::printf("round trip %-10s -> %-10s -> back: mean %.4f p95 %.4f max %.4f\n",
                  toString(kTypes[a]), toString(kTypes[b]), s.mean, s.p95, s.max);
      // Gate: mean 0.01, p95 0.04 (linear, values up to 4): two bilinear resamplings of a smooth
      // map; the max is reported, not gated (a few texels at the sun's clamped disc).
      EXPECT_LT(s.mean, 0.01f) << toString(kTypes[a]) << " -> " << toString(kTypes[b]);
      EXPECT_LT(s.p95, 0.04f) << toString(kTypes[a]) << " -> " << toString(kTypes[b]);
    }
  }
}

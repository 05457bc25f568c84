// Environment-map conversion, GPU (shaders/envmap_convert.comp through GpuEnvmapConverter) vs the
// CPU reference (ref::convertEnv), for every (from, to) pair of map types, texel by texel in linear
// float. Gates from docs/CONVENTIONS.md: 4 steps of 255 where the source is sampled
// through the lat-long / sphere / paraboloid shader math, 1 step where it is a seamless cube map
// (bilinear). Seams, poles and rims are handled explicitly: each destination texel whose direction
// lies within one texel of a singular line of the source or destination parameterization (the
// lat-long seam columns and pole rows, the sphere map's rim and everything outside its disk, the
// paraboloid rim) is counted in a separate band with its own gate, so the main gate is never
// loosened by them and they are not hidden either. Every device runs with validation; any message
// fails the test.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "core/error.hpp"
#include "gpu/envmap_gpu.hpp"
#include "io/envmap_io.hpp"
#include "io/image_io.hpp"
#include "ref/envmap.hpp"
#include "support/test_env.hpp"

using namespace moire;

namespace {

const EnvMapType kTypes[] = {EnvMapType::LatLong, EnvMapType::Sphere, EnvMapType::Cube,
                             EnvMapType::Paraboloid};

GpuEnvmapConverter& gpu() {
  static std::unique_ptr<GpuEnvmapConverter> g = [] {
    GpuOptions o;
    o.validation = true;
    return std::make_unique<GpuEnvmapConverter>(o);
  }();
  return *g;
}

// Fails the current test on every validation message that arrived since the last call.
void expectNoValidationMessages() {
  static size_t seen = 0;
  const std::vector<std::string> all = gpu().validationMessages();
  for (size_t i = seen; i < all.size(); ++i) ADD_FAILURE() << "validation: " << all[i];
  seen = all.size();
}

float maxChannelDiff(glm::vec4 a, glm::vec4 b) {
  const glm::vec4 d = glm::abs(a - b);
  return std::max(std::max(d.x, d.y), std::max(d.z, d.w));
}

// True when `uv` (of an image w x h) lies within one texel of the singular lines of map type `t`:
// lat-long seam columns and pole rows; sphere and paraboloid within one texel of the rim (radius 1
// in the [-1, 1] disk coordinates) or, for the sphere map, outside the disk (there every texel
// holds the blind spot). Cube maps have none (their edges are the seamless-filtering band,
// reported separately).
bool nearSingular(EnvMapType t, glm::vec2 uv, int w, int h) {
  switch (t) {
    case EnvMapType::LatLong:
      return uv.x * w < 1.0f || uv.x * w > w - 1.0f || uv.y * h < 1.0f || uv.y * h > h - 1.0f;
    case EnvMapType::Sphere: {
      const float r = glm::length(2.0f * uv - 1.0f);
      return r > 1.0f - 2.0f / float(w);
    }
    case EnvMapType::Paraboloid: {
      const float r = glm::length(2.0f * uv - 1.0f);
      return std::fabs(r - 1.0f) < 2.0f / float(w);
    }
    case EnvMapType::Cube:
      return false;
  }
  return false;
}

// Within one texel of a cube face's edge: where seamless filtering reads the neighbouring face.
bool nearCubeEdge(glm::vec2 st, int n) {
  return st.x * n < 1.0f || st.x * n > n - 1.0f || st.y * n < 1.0f || st.y * n > n - 1.0f;
}

// The source-side coordinate of direction d in a map of type t (for the singular-band test).
glm::vec2 sourceUv(EnvMapType t, glm::vec3 d) {
  switch (t) {
    case EnvMapType::LatLong:
      return ref::latlongUv(d);
    case EnvMapType::Sphere:
      return ref::sphereUv(d, {});
    case EnvMapType::Cube:
      return ref::cubeCoord(d).st;
    case EnvMapType::Paraboloid:
      return ref::paraboloidCoord(d).uv;
  }
  return {};
}

struct Band {
  int count = 0, over = 0;
  float max = 0.0f;
  void add(float e, float gate) {
    ++count;
    over += e > gate;
    max = std::max(max, e);
  }
  double overPercent() const { return count ? 100.0 * over / count : 0.0; }
};

// The base map: a Poly Haven lat-long panorama box-filtered to 256 x 128 and clamped to [0, 1], so
// that the gates in 8-bit steps read as the notes define them (differences scale with the value).
EnvMap baseLatLong(const std::string& path) {
  const ImageF full = readImageLinear(path);
  const int w = 256, h = 128, bx = full.width / w, by = full.height / h;
  ImageF small(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      glm::vec4 s(0.0f);
      for (int j = 0; j < by; ++j)
        for (int i = 0; i < bx; ++i) s += full.at(x * bx + i, y * by + j);
      small.set(x, y, glm::clamp(s / float(bx * by), glm::vec4(0.0f), glm::vec4(1.0f)));
    }
  EnvMap m;
  m.type = EnvMapType::LatLong;
  m.faces.push_back(small);
  return m;
}

// Face sizes per type with about the base map's angular resolution (lat-long: height).
int sizeFor(EnvMapType t) {
  return t == EnvMapType::LatLong  ? 128
         : t == EnvMapType::Cube   ? 64
         : t == EnvMapType::Sphere ? 256
                                   : 128;
}

}  // namespace

// Every (from, to) pair, identity conversions included. The source map of each type is made on
// the CPU from the base map, so both paths read the same texels.
TEST(EnvmapParity, EveryPairGpuVsCpu) {
  MOIRE_REQUIRE_ASSET(path, "env/polyhaven/venice_sunset_1k.hdr");
  const EnvMap base = baseLatLong(path);
  for (EnvMapType from : kTypes) {
    const EnvMap src =
        from == EnvMapType::LatLong ? base : ref::convertEnv(base, from, sizeFor(from));
    for (EnvMapType to : kTypes) {
      const int size = sizeFor(to);
      const EnvMap g = gpu().convert(src, to, size);
      expectNoValidationMessages();
      const EnvMap c = ref::convertEnv(src, to, size);
      ASSERT_EQ(g.faces.size(), c.faces.size());
      // Gate: seamless cube sampling 1 step (bilinear, float path on both sides); the shader math
      // of the other three 4 steps (atan / normalize / sqrt on the GPU vs libm on the CPU shift
      // the coordinate by a few ulps, which a high-contrast texel pair turns into a few steps).
      const float gate = (from == EnvMapType::Cube ? 1.0f : 4.0f) / 255.0f;
      Band interior, singular, cubeEdge;
      const int srcW = src.faces[0].width, srcH = src.faces[0].height;
      for (size_t f = 0; f < c.faces.size(); ++f) {
        const int w = c.faces[f].width, h = c.faces[f].height;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const glm::vec2 uv((x + 0.5f) / w, (y + 0.5f) / h);
            const glm::vec3 d = ref::envTexelDir(to, int(f), x, y, {w, h}, {});
            const float e = maxChannelDiff(g.faces[f].at(x, y), c.faces[f].at(x, y));
            if (nearSingular(to, uv, w, h) || nearSingular(from, sourceUv(from, d), srcW, srcH))
              singular.add(e, gate);
            else if (from == EnvMapType::Cube && nearCubeEdge(sourceUv(from, d), srcW))
              cubeEdge.add(e, gate);
            else
              interior.add(e, gate);
          }
      }
      std::printf(
          "envmap parity %-10s -> %-10s interior max %.2f/255 (%d px, %d over); singular band "
          "max %.2f/255 (%d px, %.3f %% over); cube-edge band max %.2f/255 (%d px, %d over)\n",
          toString(from), toString(to), interior.max * 255, interior.count, interior.over,
          singular.max * 255, singular.count, singular.overPercent(), cubeEdge.max * 255,
          cubeEdge.count, cubeEdge.over);
      const std::string pair = std::string(toString(from)) + " -> " + toString(to);
      // Interior: zero texels beyond the gate (the notes' rule).
      EXPECT_EQ(interior.over, 0) << pair << " interior max " << interior.max * 255 << "/255";
      EXPECT_GT(interior.count, 0) << pair;
      // Cube-edge band: seamless filtering reads across faces; lavapipe and the reference both
      // average the three texels at a corner. Same 1-step gate; where the major axes tie either
      // face is allowed (notes), which a float direction makes a handful of texels at most.
      EXPECT_LE(cubeEdge.over, 8) << pair << " cube-edge max " << cubeEdge.max * 255 << "/255";
      // Singular band (within one texel of a seam, pole or rim): the coordinate there moves by up
      // to a texel per ulp of direction, so GPU and CPU may read different texel pairs. Gated on
      // the fraction beyond the main gate (0.5 %) and a hard max of a quarter of the map's range.
      // Measured on lavapipe 22.3.6: no texel beyond the main gate in any band of any pair
      // (worst 0.02/255, lat-long sources: GPU atan vs libm atan2).
      EXPECT_LE(singular.overPercent(), 0.5) << pair << " singular max " << singular.max * 255;
      EXPECT_LE(singular.max, 0.25f) << pair;
    }
  }
}

// Seamless cube filtering across edges and corners (Vulkan spec, "Cube Map Edge Handling"): a cube
// of six flat, distinct colours, 4 texels a face, magnified into a 32-texel cube and a lat-long.
// Every destination texel within half a source texel of an edge blends two faces, at a corner
// three; clamping per face (a non-seamless cube) would miss the reference by up to 3/8 of the
// colour difference, far beyond the 1-step gate.
TEST(EnvmapParity, SeamlessCubeAcrossEdgesAndCorners) {
  EnvMap cube;
  cube.type = EnvMapType::Cube;
  for (int f = 0; f < 6; ++f)
    cube.faces.emplace_back(4, 4, glm::vec4(f / 5.0f, 1.0f - f / 5.0f, float(f % 2), 1.0f));
  for (EnvMapType to : {EnvMapType::Cube, EnvMapType::LatLong}) {
    const EnvMap g = gpu().convert(cube, to, 32);
    expectNoValidationMessages();
    const EnvMap c = ref::convertEnv(cube, to, 32);
    int over = 0, blended = 0;
    float worst = 0.0f;
    for (size_t f = 0; f < c.faces.size(); ++f)
      for (int y = 0; y < c.faces[f].height; ++y)
        for (int x = 0; x < c.faces[f].width; ++x) {
          const float e = maxChannelDiff(g.faces[f].at(x, y), c.faces[f].at(x, y));
          worst = std::max(worst, e);
          over += e > 1.0f / 255.0f;
          // A texel that is none of the six flat colours comes from filtering across faces.
          bool flat = false;
          for (int k = 0; k < 6; ++k)
            flat = flat || maxChannelDiff(c.faces[f].at(x, y), cube.faces[k].at(0, 0)) < 1e-4f;
          blended += !flat;
        }
    std::printf("seamless cube -> %s: max %.3f/255, %d texels over 1/255, %d blended texels\n",
                toString(to), worst * 255, over, blended);
    EXPECT_GT(blended, 0) << "the test must exercise cross-face filtering";
    // Ties of the major axes (either face allowed): directions exactly on an edge; the 32-texel
    // destination's texel centres never sit exactly there, so none are expected.
    EXPECT_EQ(over, 0) << toString(to) << " max " << worst * 255 << "/255";
  }
}

// The OpenEXR orientation maps on the GPU path: the lat-long one converted on the GPU to each map
// type must read, direction by direction, what the cube file holds (CPU lookups of both), and a
// mirrored direction must not; and the cube file converted on the GPU (native cube view) to
// lat-long must match the lat-long file. Same statistical gates as the CPU test in
// tests/io/envmap_io_test.cpp (the two files differ by about 0.03 in the mean by themselves).
TEST(EnvmapParity, OrientationMapsOnTheGpu) {
  MOIRE_REQUIRE_ASSET(llPath, "env/openexr-images/OrientationLatLong.exr");
  MOIRE_REQUIRE_ASSET(cubePath, "env/openexr-images/OrientationCube.exr");
  const EnvMap ll = readEnvMap(llPath);
  const EnvMap cube = readEnvMap(cubePath);
  ASSERT_EQ(ll.type, EnvMapType::LatLong);
  ASSERT_EQ(cube.type, EnvMapType::Cube);
  std::mt19937 rng(7);
  std::normal_distribution<float> gauss;
  std::vector<glm::vec3> dirs;
  while (dirs.size() < 4000) {
    const glm::vec3 d(gauss(rng), gauss(rng), gauss(rng));
    if (glm::length(d) > 1e-3f) dirs.push_back(glm::normalize(d));
  }
  auto check = [&](const EnvMap& conv, const EnvMap& truthMap, const std::string& what) {
    double same = 0, mirrored = 0;
    int n = 0;
    for (glm::vec3 d : dirs) {
      // The sphere map's blind spot (within ~25 degrees of -z) holds no usable texels.
      if (conv.type == EnvMapType::Sphere && d.z < -0.9f) continue;
      const glm::vec4 truth = ref::sampleEnv(truthMap, d);
      same += maxChannelDiff(ref::sampleEnv(conv, d), truth);
      mirrored += maxChannelDiff(ref::sampleEnv(conv, d * glm::vec3(-1, 1, 1)), truth);
      ++n;
    }
    same /= n;
    mirrored /= n;
    std::printf("gpu orientation %-24s mean %.4f (mirrored %.4f)\n", what.c_str(), same, mirrored);
    EXPECT_LT(same, 0.06) << what;
    EXPECT_GT(mirrored, 1.8 * same) << what;
  };
  for (EnvMapType t : kTypes) {
    const int size = t == EnvMapType::Cube ? 256 : 512;
    check(gpu().convert(ll, t, size), cube, std::string("latlong -> ") + toString(t));
    expectNoValidationMessages();
  }
  check(gpu().convert(cube, EnvMapType::LatLong, 512), ll, "cube file -> latlong");
  expectNoValidationMessages();
}

// Mip-mapped lookups: every (from, to) pair read at explicit LOD 1.5 (trilinear between the
// source's blitted levels 1 and 2), GPU (vkCmdBlitImage chain, textureLod) vs CPU (ref::blitLinear
// chain, sampleEnvLod). Same gates and bands as at LOD 0 (the band widths in level-0 texels, a
// conservative choice: a level-1 texel is twice as wide, so texels just outside the band still
// read near a seam; the main gate is kept anyway). With an explicit LOD there is no derivative
// envelope; a float blit of an exact 2:1 level is a 2x2 box on both sides.
TEST(EnvmapParity, MipMappedLookupsEveryPair) {
  MOIRE_REQUIRE_ASSET(path, "env/polyhaven/venice_sunset_1k.hdr");
  const EnvMap base = baseLatLong(path);
  const float lod = 1.5f;
  for (EnvMapType from : kTypes) {
    const EnvMap src =
        from == EnvMapType::LatLong ? base : ref::convertEnv(base, from, sizeFor(from));
    for (EnvMapType to : kTypes) {
      const int size = sizeFor(to) / 2;
      const EnvMap g = gpu().convert(src, to, size, {}, lod);
      expectNoValidationMessages();
      const EnvMap c = ref::convertEnvLod(src, to, size, lod);
      ASSERT_EQ(g.faces.size(), c.faces.size());
      const float gate = (from == EnvMapType::Cube ? 1.0f : 4.0f) / 255.0f;
      Band interior, singular;
      const int srcW = src.faces[0].width, srcH = src.faces[0].height;
      for (size_t f = 0; f < c.faces.size(); ++f) {
        const int w = c.faces[f].width, h = c.faces[f].height;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const glm::vec2 uv((x + 0.5f) / w, (y + 0.5f) / h);
            const glm::vec3 d = ref::envTexelDir(to, int(f), x, y, {w, h}, {});
            const float e = maxChannelDiff(g.faces[f].at(x, y), c.faces[f].at(x, y));
            if (nearSingular(to, uv, w, h) || nearSingular(from, sourceUv(from, d), srcW, srcH))
              singular.add(e, gate);
            else
              interior.add(e, gate);
          }
      }
      std::printf(
          "envmap parity lod %.1f %-10s -> %-10s interior max %.2f/255 (%d px, %d over); singular "
          "band max %.2f/255 (%d px, %.3f %% over)\n",
          lod, toString(from), toString(to), interior.max * 255, interior.count, interior.over,
          singular.max * 255, singular.count, singular.overPercent());
      const std::string pair = std::string(toString(from)) + " -> " + toString(to);
      EXPECT_EQ(interior.over, 0) << pair << " interior max " << interior.max * 255 << "/255";
      EXPECT_GT(interior.count, 0) << pair;
      EXPECT_LE(singular.overPercent(), 0.5) << pair << " singular max " << singular.max * 255;
      EXPECT_LE(singular.max, 0.25f) << pair;
      // The lookup really is blurred: the LOD-1.5 map differs from the LOD-0 one by several gates
      // somewhere, so a GPU path that ignored the LOD would fail the parity gate.
      const EnvMap sharp = ref::convertEnv(src, to, size);
      float blur = 0.0f;
      for (size_t f = 0; f < c.faces.size(); ++f)
        for (int y = 0; y < c.faces[f].height; ++y)
          for (int x = 0; x < c.faces[f].width; ++x)
            blur = std::max(blur, maxChannelDiff(sharp.faces[f].at(x, y), c.faces[f].at(x, y)));
      EXPECT_GT(blur, 4.0f * gate) << pair;
    }
  }
}

// The manual cube lookup (envCubeCoord in envmap.glsl: the spec's face-selection table written
// out, then a 2D fetch from that face's layer) against the CPU's seamless lookup, for a cube
// source converted to every map type. In the face interior (the source lookup more than one texel
// from every face edge) seamless and per-face clamped filtering read the same four texels: gate 4
// steps (shader math, bilinear CLAMP_TO_EDGE), and the native cube lookup on the GPU within 1
// step of it. In the edge band the manual lookup clamps at the face (not seamless, so it differs
// from the reference there: reported, and required to differ somewhere on this detailed map,
// which shows that the band is where seamless filtering matters).
TEST(EnvmapParity, ManualCubeLookupMatchesInTheFaceInterior) {
  MOIRE_REQUIRE_ASSET(path, "env/polyhaven/venice_sunset_1k.hdr");
  const EnvMap base = baseLatLong(path);
  const EnvMap src = ref::convertEnv(base, EnvMapType::Cube, sizeFor(EnvMapType::Cube));
  const int n = src.faces[0].width;
  for (EnvMapType to : kTypes) {
    const int size = sizeFor(to);
    const EnvMap manual = gpu().convert(src, to, size, {}, 0.0f, true);
    const EnvMap native = gpu().convert(src, to, size);
    expectNoValidationMessages();
    const EnvMap c = ref::convertEnv(src, to, size);
    Band interior, nativeVsManual, edge;
    for (size_t f = 0; f < c.faces.size(); ++f) {
      const int w = c.faces[f].width, h = c.faces[f].height;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const glm::vec3 d = ref::envTexelDir(to, int(f), x, y, {w, h}, {});
          const float e = maxChannelDiff(manual.faces[f].at(x, y), c.faces[f].at(x, y));
          if (nearCubeEdge(ref::cubeCoord(d).st, n)) {
            edge.add(e, 4.0f / 255.0f);
          } else {
            interior.add(e, 4.0f / 255.0f);
            nativeVsManual.add(maxChannelDiff(manual.faces[f].at(x, y), native.faces[f].at(x, y)),
                               1.0f / 255.0f);
          }
        }
    }
    std::printf(
        "manual cube -> %-10s interior max %.2f/255 (%d px, %d over); native vs manual max "
        "%.2f/255; edge band max %.2f/255 (%d px, %d over 4/255)\n",
        toString(to), interior.max * 255, interior.count, interior.over, nativeVsManual.max * 255,
        edge.max * 255, edge.count, edge.over);
    EXPECT_EQ(interior.over, 0) << toString(to);
    EXPECT_EQ(nativeVsManual.over, 0) << toString(to);
    // A cube of the source's own size puts every texel centre on a source texel centre (no
    // neighbour is weighted, so no edge is crossed); every other type crosses the edges.
    if (to != EnvMapType::Cube) {
      EXPECT_GT(edge.max, 1.0f / 255.0f) << toString(to) << ": the manual lookup is not seamless";
    }
    EXPECT_LE(edge.max, 1.0f) << toString(to);
  }
}

// A sphere map with a frame other than the default (viewer off-axis, up tilted): the frame reaches
// the shader for a sphere source (EnvMap::sphere) and a sphere destination (the frame argument).
// Same gates as the pair test; texels near the rim are the separate band.
TEST(EnvmapParity, SphereFrameOtherThanTheDefault) {
  MOIRE_REQUIRE_ASSET(path, "env/polyhaven/venice_sunset_1k.hdr");
  const EnvMap base = baseLatLong(path);
  SphereFrame frame;
  frame.toViewer = glm::normalize(glm::vec3(0.6f, 0.3f, -0.7f));
  frame.up = glm::normalize(glm::vec3(0.2f, 1.0f, 0.1f));
  const EnvMap gSphere = gpu().convert(base, EnvMapType::Sphere, 256, frame);
  const EnvMap cSphere = ref::convertEnv(base, EnvMapType::Sphere, 256, frame);
  const EnvMap gBack = gpu().convert(cSphere, EnvMapType::LatLong, 128);
  const EnvMap cBack = ref::convertEnv(cSphere, EnvMapType::LatLong, 128);
  expectNoValidationMessages();
  // The frame matters: the default-frame map differs from this one.
  const EnvMap plain = ref::convertEnv(base, EnvMapType::Sphere, 256);
  float frameEffect = 0.0f;
  Band toSphere, fromSphere;
  const float gate = 4.0f / 255.0f;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const glm::vec2 uv((x + 0.5f) / 256, (y + 0.5f) / 256);
      frameEffect =
          std::max(frameEffect, maxChannelDiff(plain.faces[0].at(x, y), cSphere.faces[0].at(x, y)));
      if (nearSingular(EnvMapType::Sphere, uv, 256, 256)) continue;
      toSphere.add(maxChannelDiff(gSphere.faces[0].at(x, y), cSphere.faces[0].at(x, y)), gate);
    }
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 256; ++x) {
      const glm::vec2 uv((x + 0.5f) / 256, (y + 0.5f) / 128);
      const glm::vec3 d = ref::latlongDir(uv);
      if (nearSingular(EnvMapType::LatLong, uv, 256, 128) ||
          nearSingular(EnvMapType::Sphere, ref::sphereUv(d, frame), 256, 256))
        continue;
      fromSphere.add(maxChannelDiff(gBack.faces[0].at(x, y), cBack.faces[0].at(x, y)), gate);
    }
  std::printf(
      "sphere frame: latlong -> sphere max %.2f/255 (%d px), sphere -> latlong max "
      "%.2f/255 (%d px), frame effect %.3f\n",
      toSphere.max * 255, toSphere.count, fromSphere.max * 255, fromSphere.count, frameEffect);
  EXPECT_GT(frameEffect, 0.1f);
  EXPECT_EQ(toSphere.over, 0);
  EXPECT_EQ(fromSphere.over, 0);
  EXPECT_GT(fromSphere.count, 20000);
}

// Malformed maps and sizes: one clear InputError, no device error, no validation message.
TEST(EnvmapParity, BadInputIsRefused) {
  EnvMap cube;
  cube.type = EnvMapType::Cube;
  for (int f = 0; f < 5; ++f) cube.faces.emplace_back(4, 4);
  EXPECT_THROW(gpu().convert(cube, EnvMapType::LatLong, 8), InputError);
  cube.faces.emplace_back(4, 2);
  EXPECT_THROW(gpu().convert(cube, EnvMapType::LatLong, 8), InputError);
  EnvMap ll;
  ll.faces.emplace_back(8, 4);
  EXPECT_THROW(gpu().convert(ll, EnvMapType::Cube, 0), InputError);
  EXPECT_THROW(gpu().convert(ll, EnvMapType::Cube, 4, {}, -1.0f), InputError);
  expectNoValidationMessages();
}

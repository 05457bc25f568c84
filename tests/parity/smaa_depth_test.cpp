// SMAA depth edges in scene renders (render.post.smaa.edge_detection = depth): both renderers
// hand the depth of sample 0 of each pixel to the post pass (GPU: the D32 attachment copied, or
// its SAMPLE_ZERO resolve under MSAA; emulated locations: the first pass; FSAA: the block's
// top-left large pixel, core smaaFsaaDepth). Compared through render.post.smaa.debug_edges, which
// paints every edge pixel pure red / green / yellow, so the edge masks of the two paths can be
// read off the rendered images without a second API.
//
// Gate: edges exact. Float rounding can move a depth by a few ulps between the paths (the GPU
// interpolates z in its own order), which flips an edge only where |D - D_neighbour| lies within
// those ulps of SMAA_DEPTH_THRESHOLD (0.1 * 0.1 = 0.01 for the high preset). The procedural scene
// keeps every neighbour difference far from it by construction (0 or below 0.002 on one surface,
// at least 0.03 across a silhouette), and on the shipped scenes no edge flipped by rounding, so any
// flip is a bug, not rounding. The one exception is a pixel that shows a different surface on the
// two paths (see expectSameEdges), which then has another depth, not a rounded one.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/smaa.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "support/test_env.hpp"

namespace moire::test {
namespace {

// A frame-filling quad at z = 0 (depth 9/99 under addPixelCamera's near 1, far 100) and, in front
// of it, a rotated quad tilted in depth (z 4..6.5: depth 0.035..0.060, at most 0.0015 per pixel),
// both the same flat colour: the silhouette shows in depth only.
Scene sameColourScene(int w, int h, glm::vec4 frontColour) {
  Scene s;
  s.sourcePath = "procedural:same-colour-overlap";
  addPixelCamera(s, w, h);
  const int back = addMaterial(s, -1, glm::vec4(0.6f, 0.6f, 0.6f, 1.0f));
  const int front = addMaterial(s, -1, frontColour);
  addPrimitive(s, quad({-40, -30, 0}, {80, 0, 0}, {0, 60, 0}, {1, 1}, back));
  const float a = glm::radians(17.0f);
  addPrimitive(s, quad({-12, -11, 4}, {30 * std::cos(a), 30 * std::sin(a), 2.5f},
                       {-20 * std::sin(a), 20 * std::cos(a), 0}, {1, 1}, front));
  return s;
}

RenderSettings depthSmaa(RenderSettings r, SmaaEdgeMode m = SmaaEdgeMode::Depth) {
  r.post.method = PostMethod::Smaa;
  r.post.smaa.edgeMode = m;
  r.post.smaa.debugEdges = true;
  return r;
}

// Per pixel: bit 0 left edge, bit 1 top edge (debug view: edges are exactly 1 in r / g with b 0;
// the dimmed image is at most 0.25).
std::vector<int> edgeMask(const ImageF& debug) {
  std::vector<int> m(static_cast<size_t>(debug.width) * static_cast<size_t>(debug.height));
  for (int y = 0; y < debug.height; ++y)
    for (int x = 0; x < debug.width; ++x) {
      const glm::vec4 c = debug.at(x, y);
      m[static_cast<size_t>(y * debug.width + x)] =
          c.b == 0.0f ? (c.r == 1.0f ? 1 : 0) | (c.g == 1.0f ? 2 : 0) : 0;
    }
  return m;
}

int countEdges(const std::vector<int>& m) {
  int n = 0;
  for (int v : m) n += v != 0 ? 1 : 0;
  return n;
}

void expectSameEdges(const Scene& scene, const RenderSettings& r, const std::string& what,
                     int minEdges) {
  const ImageF g = gpuRenderer().render(scene, r);
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
  const ImageF c = cpuRenderer().render(scene, r);
  const std::vector<int> gm = edgeMask(g), cm = edgeMask(c);
  int differ = 0;
  for (size_t i = 0; i < gm.size(); ++i) differ += gm[i] != cm[i] ? 1 : 0;
  // Pixels whose rendered colour differs between the paths by more than any shading rounding
  // (0.1: a different surface, e.g. an alpha-tested leaf texel on one path only, which the
  // texture gates of docs/CONVENTIONS.md allow near the alpha cutoff) have a different depth too;
  // the edges of such a pixel and of its right and lower neighbours (which compare against it) are
  // excused, and counted. Every other edge must match.
  RenderSettings plain = r;
  plain.post = PostSettings{};
  const ImageF gp = gpuRenderer().render(scene, plain), cp = cpuRenderer().render(scene, plain);
  std::vector<bool> excused(gm.size(), false);
  int surfaceDiffers = 0;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const glm::vec4 d = glm::abs(gp.at(x, y) - cp.at(x, y));
      if (std::max({d.r, d.g, d.b, d.a}) <= 0.1f) continue;
      ++surfaceDiffers;
      for (const auto& [dx, dy] : {std::pair{0, 0}, {1, 0}, {0, 1}})
        if (x + dx < g.width && y + dy < g.height)
          excused[static_cast<size_t>((y + dy) * g.width + x + dx)] = true;
    }
  int unexcused = 0;
  for (size_t i = 0; i < gm.size(); ++i) unexcused += gm[i] != cm[i] && !excused[i] ? 1 : 0;
  std::cout << "[smaa depth parity] " << what << ": " << countEdges(cm) << " CPU edge pixels, "
            << countEdges(gm) << " GPU, differing " << differ << " (" << unexcused
            << " not next to one of the " << surfaceDiffers << " pixels showing another surface)\n";
  EXPECT_GE(countEdges(cm), minEdges) << what;  // there are depth edges to agree on
  EXPECT_EQ(unexcused, 0) << what;
  EXPECT_LE(surfaceDiffers, 4)
      << what;  // measured 0 on the procedural scene, 2 on post_aa and aa_foliage
  if (unexcused) {
    writeTestImage(g, "smaa_depth_gpu.png");
    writeTestImage(c, "smaa_depth_cpu.png");
  }
}

TEST(SmaaDepth, SceneRenderEdgesMatchOnBothPaths) {
  const Scene scene = sameColourScene(80, 60, glm::vec4(0.6f, 0.6f, 0.6f, 1.0f));
  const RenderSettings base = depthSmaa(settingsFor(80, 60, false));
  // The front quad's perimeter is about 100 px; each of its pixels on the silhouette is an edge.
  expectSameEdges(scene, base, "1x", 80);
  RenderSettings msaa = base;
  msaa.aa.samples = 4;
  expectSameEdges(scene, msaa, "MSAA 4x (SAMPLE_ZERO depth resolve)", 80);
  RenderSettings emu = msaa;
  emu.aa.pattern = SamplePattern::Rgss;
  emu.aa.sampleLocations = SampleLocationsMode::Emulated;
  expectSameEdges(scene, emu, "4x RGSS emulated (first pass's depth)", 80);
  RenderSettings fsaa = base;
  fsaa.aa.method = AaMethod::Fsaa;
  fsaa.aa.fsaaFactor = 2;
  expectSameEdges(scene, fsaa, "FSAA 2x (top-left large pixel's depth)", 80);
}

TEST(SmaaDepth, ShippedScenesEdgesMatchOnBothPaths) {
  for (const char* name : {"post_aa", "aa_foliage"}) {
    const SceneFile sf = loadSceneFile(sourceDir() + "/scenes/" + name + ".json", {});
    const Scene scene = loadSceneGltf(sf);
    expectSameEdges(scene, depthSmaa(sf.settings), name, 50);
    RenderSettings msaa = depthSmaa(sf.settings);
    msaa.aa.samples = 4;
    expectSameEdges(scene, msaa, std::string(name) + " MSAA 4x", 50);
  }
}

// The point of depth edges: two overlapping surfaces of one colour have a silhouette that luma
// cannot see. Luma finds no edge at all; depth finds the front quad's outline, and every depth
// edge is a real one: the same geometry with the front quad in another colour differs across it.
TEST(SmaaDepth, FindsSameColourSilhouetteThatLumaMisses) {
  const int w = 80, h = 60;
  const Scene same = sameColourScene(w, h, glm::vec4(0.6f, 0.6f, 0.6f, 1.0f));
  const Scene marked = sameColourScene(w, h, glm::vec4(0.9f, 0.1f, 0.1f, 1.0f));
  const RenderSettings base = settingsFor(w, h, false);
  const ImageF truth = cpuRenderer().render(marked, base);
  for (Renderer* r : {&cpuRenderer(), &gpuRenderer()}) {
    SCOPED_TRACE(r->name());
    const std::vector<int> luma = edgeMask(r->render(same, depthSmaa(base, SmaaEdgeMode::Luma)));
    const std::vector<int> depth = edgeMask(r->render(same, depthSmaa(base)));
    for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
    EXPECT_EQ(countEdges(luma), 0);
    EXPECT_GE(countEdges(depth), 80);
    int unreal = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int e = depth[static_cast<size_t>(y * w + x)];
        const glm::vec4 c = truth.at(x, y);
        if ((e & 1) && (x == 0 || c == truth.at(x - 1, y))) ++unreal;
        if ((e & 2) && (y == 0 || c == truth.at(x, y - 1))) ++unreal;
      }
    EXPECT_EQ(unreal, 0);
  }
}

}  // namespace
}  // namespace moire::test

// Cube maps rendered from the scene (core/probe.hpp), GPU vs CPU: the shipped room's
// mirror ball with render.environment.source = probe. Each path captures its own six faces with
// its own rasterizer, then reflects them; the gate allows for both steps (below).
#include <gtest/gtest.h>

#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "parity/parity_harness.hpp"
#include "support/test_env.hpp"

namespace moire {
namespace {

constexpr double kStep = 1.0 / 255.0;

SceneFile roomFile(const std::vector<std::string>& extra) {
  std::vector<std::string> o = {"image.width=96", "image.height=72",
                                "render.environment.probe_size=32"};
  o.insert(o.end(), extra.begin(), extra.end());
  return loadSceneFile(test::sourceDir() + "/scenes/env_room.json", o);
}

// The walls are trilinear-filtered RGBA8 sRGB textures (4 steps + 1 for sRGB, docs/CONVENTIONS.md),
// and the ball shows them twice filtered: once into the probe face (32 px, minified, so the LOD
// envelope's freedom shows), then bilinearly from the float cube. Measured on lavapipe 22.3.6:
// max 6.2 steps, 1 pixel of 6912 beyond 5 steps, mean 0.00056; the gate leaves room for one
// checker-edge texel of a capture moving (a few pixels up to 10 steps), no more.
TEST(ProbeParity, MirrorBallInTheRoom) {
  const SceneFile sf = roomFile({});
  const Scene scene = loadGltf(sf.gltfPath);
  const test::ParityGate gate{5 * kStep, 0.1, 10 * kStep,
                              "probe: walls 4+1 steps (trilinear sRGB); the ball reflects each "
                              "path's own 32 px capture: <= 0.1 % of the pixels beyond 5 steps, "
                              "none beyond 10"};
  test::expectParity(scene, sf.settings, gate);
  EXPECT_TRUE(test::takeValidationMessages().empty());
}

// The manual face lookup (cube_lookup = faces) with the probe: the same gate.
TEST(ProbeParity, MirrorBallManualFaces) {
  const SceneFile sf = roomFile({"render.environment.cube_lookup=faces"});
  const Scene scene = loadGltf(sf.gltfPath);
  const test::ParityGate gate{5 * kStep, 0.1, 10 * kStep,
                              "as MirrorBallInTheRoom, manual face lookup"};
  test::expectParity(scene, sf.settings, gate);
  EXPECT_TRUE(test::takeValidationMessages().empty());
}

// Three reflective balls of roughness 0, 0.5 and 1 under a lat-long sky drawn as the background
// (scenes/envmap_rough.json): three captures, each ball seeing the other two in its probe, and
// the roughness LOD taken from the probe cube. Measured on lavapipe 22.3.6 at 96 x 64: max 3.8
// steps (a sky texel at a blurred level), mean 2e-5.
TEST(ProbeParity, ThreeRoughBallsEachWithItsOwnProbe) {
  const SceneFile sf =
      loadSceneFile(test::sourceDir() + "/scenes/envmap_rough.json",
                    {"image.width=96", "image.height=64", "render.environment.source=probe",
                     "render.environment.probe_size=32"});
  const Scene scene = loadGltf(sf.gltfPath);
  const test::ParityGate gate{5 * kStep, 0.1, 10 * kStep,
                              "as MirrorBallInTheRoom: each path's own captures, trilinear from "
                              "the float cube at the roughness LOD"};
  test::expectParity(scene, sf.settings, gate);
  EXPECT_TRUE(test::takeValidationMessages().empty());
}

}  // namespace
}  // namespace moire

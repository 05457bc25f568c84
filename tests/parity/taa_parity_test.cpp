// Temporal AA parity (docs/techniques/taa.md): the GPU path (shaders/taa_motion.comp,
// taa_resolve.comp, history on the device) against the CPU reference (ref/taa.cpp), on lavapipe,
// compared in linear float. Three layers, each with its own gate:
//  - the jitter: one jittered frame (alpha 1: the resolve returns the frame itself);
//  - the reprojection: the motion vectors and the reprojected history (the debug views) after a
//    camera move;
//  - the resolve over a short sequence, static and moving camera; and the resolve alone, both
//    fed the same images, where only float rounding separates the paths.
#include <cmath>
#include <random>

#include <vector>

#include <gtest/gtest.h>

#include "core/camera_path.hpp"
#include "core/taa.hpp"
#include "gpu/gpu_renderer_internals.hpp"
#include "gpu/taa_pass.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "ref/taa.hpp"
#include "support/test_env.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;  // one 8-bit step, in linear units

// The cube (a grid texture per face, linear filtering) seen from a look-at camera: silhouettes
// against the background, so a moving camera disoccludes background and faces.
RenderSettings cubeSettings() {
  RenderSettings s = settingsFor(40, 32);
  s.camera.position = glm::vec3(1.6f, 1.2f, 2.2f);
  s.post.method = PostMethod::Taa;
  return s;
}

RenderSettings orbiting(RenderSettings s) {
  s.cameraPath.type = CameraPathType::Orbit;
  s.cameraPath.radius = 2.7f;
  s.cameraPath.height = 1.2f;
  s.cameraPath.startDegrees = 36.0f;
  s.cameraPath.degreesPerFrame = 3.0f;
  return s;
}

// Frames 0..last on `r`, returning the last one (the history lives in the renderer).
ImageF renderSequence(Renderer& r, const Scene& scene, const RenderSettings& s, int last) {
  ImageF out;
  for (int k = 0; k <= last; ++k) out = r.render(scene, settingsAtFrame(s, k));
  return out;
}

struct Pair {
  ImageF gpu, cpu;
};
Pair bothSequences(const Scene& scene, const RenderSettings& s, int last) {
  Pair p{renderSequence(gpuRenderer(), scene, s, last),
         renderSequence(cpuRenderer(), scene, s, last)};
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
  return p;
}

// Largest per-channel difference and the share of pixels above `tol` (RGB only).
struct Diff {
  double worst = 0.0, overPercent = 0.0;
};
Diff diffOf(const ImageF& a, const ImageF& b, double tol) {
  Diff d;
  size_t over = 0;
  for (size_t i = 0; i < a.pixels.size() / 4; ++i) {
    double m = 0.0;
    for (size_t c = 0; c < 3; ++c)
      m = std::max(m, static_cast<double>(std::abs(a.pixels[i * 4 + c] - b.pixels[i * 4 + c])));
    d.worst = std::max(d.worst, m);
    over += m > tol ? 1 : 0;
  }
  d.overPercent = 100.0 * static_cast<double>(over) / static_cast<double>(a.pixels.size() / 4);
  return d;
}

// The jittered frame alone: with alpha 1 the resolve gives the current frame, so both paths'
// TAA output of frame 3 is their render of the Halton(2, 3) point 4 jitter. Gate: the cube's
// plain render parity gate (Parity.CubeWithATexturePerFace: 4 steps, no pixel beyond): both
// paths rasterize the same jittered projection (core/camera.cpp), snapped to 1/256 px.
TEST(TaaParity, OneJitteredFrameMatches) {
  const Scene scene = multiTextureCubeScene();
  RenderSettings s = cubeSettings();
  s.post.taa.alpha = 1.0f;
  s.frameIndex = 3;
  const ParityResult r =
      expectParity(scene, s, {4 * kStep, 0.0, 4 * kStep, "the cube's render gate: 4 steps"});
  // The jitter moved the image: the unjittered frame differs from it somewhere by a lot.
  RenderSettings plain = s;
  plain.post = PostSettings{};
  const Diff moved = diffOf(cpuRenderer().render(scene, plain), r.cpu, 0.05);
  EXPECT_GT(moved.worst, 0.1);
  // And it is exactly the frame rendered with that jitter directly.
  plain.jitter = taaJitter(s.post.taa, 3);
  EXPECT_EQ(diffOf(cpuRenderer().render(scene, plain), r.cpu, 0.0).worst, 0.0);
}

// The motion vectors after one orbit step (debug view motion: px in red / green). Both paths
// reconstruct them from their own depth buffers, which agree to float rounding (the cube's
// coverage is identical, Parity.CubeWithATexturePerFace); 1e-3 px, no pixel beyond, covers the
// matrix products in another order on the GPU (measured: 1.2e-4 px). Rejected pixels (debug view
// rejected) must be the same set but for a pixel whose depth comparison falls within rounding of
// a bound: at most 2 of the 1280 pixels (measured: none).
TEST(TaaParity, MotionVectorsAndRejectionMatch) {
  const Scene scene = multiTextureCubeScene();
  RenderSettings s = orbiting(cubeSettings());
  s.post.taa.debug = TaaDebug::Motion;
  const Pair m = bothSequences(scene, s, 1);
  const Diff dm = diffOf(m.gpu, m.cpu, 1e-3);
  std::cout << "motion: worst " << dm.worst << " px, over 1e-3: " << dm.overPercent << " %\n";
  EXPECT_EQ(dm.overPercent, 0.0);
  // The camera moved by 3 degrees: the motion is not zero.
  EXPECT_GT(diffOf(m.cpu, ImageF(m.cpu.width, m.cpu.height, glm::vec4(0, 0, 0, 1)), 0.0).worst,
            0.2);
  s.post.taa.debug = TaaDebug::Rejected;
  const Pair rj = bothSequences(scene, s, 1);
  const Diff dr = diffOf(rj.gpu, rj.cpu, 0.5);
  std::cout << "rejected: differing " << dr.overPercent << " %\n";
  EXPECT_LE(dr.overPercent, 100.0 * 2 / 1280);
}

// The sequences' gate, 5 steps and no pixel beyond: every frame is within the cube's render gate
// (4 steps); the history is a blend of such frames (a convex combination) fetched through the
// Catmull-Rom weights, whose negative lobes can weigh a difference by a little more than 1
// (+1 step). Measured: 2.6 to 3.0 steps.
constexpr double kSequenceGate = 5 * kStep;

// The reprojected history (debug view history: the Catmull-Rom fetch before the clip) after
// two orbit steps.
TEST(TaaParity, ReprojectedHistoryMatches) {
  const Scene scene = multiTextureCubeScene();
  RenderSettings s = orbiting(cubeSettings());
  s.post.taa.debug = TaaDebug::History;
  const Pair h = bothSequences(scene, s, 2);
  const Diff d = diffOf(h.gpu, h.cpu, kSequenceGate);
  std::cout << "history: worst " << d.worst * 255 << " steps\n";
  EXPECT_EQ(d.overPercent, 0.0);
}

// The resolve over a short sequence, kSequenceGate. Static camera: 6 frames of the Halton
// sequence, the default settings (variance clip in YCoCg); moving: 6 orbit frames with clamp in
// RGB.
TEST(TaaParity, ResolveOverAStaticSequence) {
  const Scene scene = multiTextureCubeScene();
  const Pair p = bothSequences(scene, cubeSettings(), 5);
  const Diff d = diffOf(p.gpu, p.cpu, kSequenceGate);
  std::cout << "static: worst " << d.worst * 255 << " steps\n";
  EXPECT_EQ(d.overPercent, 0.0);
}

TEST(TaaParity, ResolveOverAMovingSequence) {
  const Scene scene = multiTextureCubeScene();
  RenderSettings s = orbiting(cubeSettings());
  s.post.taa.clip = TaaClip::Clamp;
  s.post.taa.space = TaaSpace::Rgb;
  const Pair p = bothSequences(scene, s, 5);
  const Diff d = diffOf(p.gpu, p.cpu, kSequenceGate);
  std::cout << "moving: worst " << d.worst * 255 << " steps\n";
  EXPECT_EQ(d.overPercent, 0.0);
}

// The GPU's two routes: a frame of one band resolves on the device, in the frame's own command
// buffer (pass "taa input": the colour target and the depth copied in, no frame readback); the
// same sequence rendered in bands (a tiny band budget) takes the host route (the frame read back,
// "taa upload"). The same dispatches; the inputs differ only by the banded frame's rasterization
// (each band's projection offset by its rows: float rounding in the interpolants), so 1e-4, well
// under an 8-bit step (measured 1.5e-5); a route that lost the history or the depth would be off
// by whole steps.
TEST(TaaParity, DeviceRouteEqualsTheHostRoute) {
  const Scene scene = multiTextureCubeScene();
  const RenderSettings s = orbiting(cubeSettings());
  auto& gpu = dynamic_cast<GpuRenderer&>(gpuRenderer());
  const auto sequence = [&](const char* wantPass, const char* notPass) {
    gpu.releaseCachedTargets();  // a new history: the sequence starts at frame 0 either way
    gpu.setProfiling(true);
    const ImageF out = renderSequence(gpu, scene, s, 3);
    gpu.setProfiling(false);
    bool want = false, other = false;
    for (const GpuPassTime& t : gpu.takePassTimes()) {
      want = want || t.pass == wantPass;
      other = other || t.pass == notPass;
    }
    EXPECT_TRUE(want) << "no pass \"" << wantPass << "\"";
    EXPECT_FALSE(other) << "a pass \"" << notPass << "\"";
    return out;
  };
  const ImageF device = sequence("taa input", "taa upload");
  gpu.setFrameBandBudget(uint64_t{40} * 4 * (16 + 16 + 16));  // about four rows a band
  const ImageF host = sequence("taa upload", "taa input");
  gpu.setFrameBandBudget(0);
  const Diff d = diffOf(device, host, 1e-4);
  std::cout << "device vs host route: worst " << d.worst << "\n";
  EXPECT_EQ(d.overPercent, 0.0);
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
}

// Frames in flight (submitFrame, two at once): the resolve of frame k is recorded while frame
// k-1 may still run, against the history k-1 leaves on the device; the frames must be those of
// the synchronous sequence, bit for bit (the same passes on the same inputs, in queue order).
// Every third frame goes to a presenter's image instead of the host (readback off), so the
// history also carries on through frames nobody reads back; both slots read back frames.
TEST(TaaParity, FramesInFlightEqualTheSynchronousSequence) {
  const Scene scene = multiTextureCubeScene();
  const RenderSettings s = orbiting(cubeSettings());
  auto& gpu = dynamic_cast<GpuRenderer&>(gpuRenderer());
  ASSERT_TRUE(gpu.keepsInFlight(settingsAtFrame(s, 0)));
  constexpr int kFrames = 6;
  gpu.releaseCachedTargets();
  std::vector<ImageF> sync;
  for (int k = 0; k < kFrames; ++k) sync.push_back(gpu.render(scene, settingsAtFrame(s, k)));
  gpu.releaseCachedTargets();  // a new history
  gpu.setProfiling(true);
  std::vector<uint64_t> ids;
  std::vector<ImageF> flight(kFrames);
  for (int k = 0; k < kFrames; ++k) {
    ids.push_back(gpu.submitFrame(scene, settingsAtFrame(s, k), k % 3 != 2));
    if (k > 0) flight[static_cast<size_t>(k - 1)] = gpu.waitFrame(ids[static_cast<size_t>(k - 1)]);
  }
  flight.back() = gpu.waitFrame(ids.back());
  gpu.setProfiling(false);
  bool deviceRoute = false, hostRoute = false;
  for (const GpuPassTime& t : gpu.takePassTimes()) {
    deviceRoute = deviceRoute || t.pass == "taa input";
    hostRoute = hostRoute || t.pass == "taa upload";
  }
  EXPECT_TRUE(deviceRoute);
  EXPECT_FALSE(hostRoute);
  for (int k = 0; k < kFrames; ++k) {
    const auto i = static_cast<size_t>(k);
    if (k % 3 == 2) {
      EXPECT_TRUE(flight[i].pixels.empty()) << "frame " << k << " was not to be read back";
      continue;
    }
    ASSERT_EQ(flight[i].pixels.size(), sync[i].pixels.size()) << "frame " << k;
    EXPECT_TRUE(flight[i].pixels == sync[i].pixels)
        << "frame " << k << ": worst " << diffOf(flight[i], sync[i], 0.0).worst;
  }
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
}

// Frames submitFrame cannot resolve on the device take the host route and still equal the
// synchronous sequence: a 16-bit target (not kept in flight: a frame left in flight without its
// resolve would have nothing to resolve on the host) and a frame in bands (waited for band by
// band inside submitFrame, then resolved on the host). Bit for bit: the same passes either way.
TEST(TaaParity, HostRouteFramesThroughSubmitFrameEqualTheSynchronousSequence) {
  const Scene scene = multiTextureCubeScene();
  auto& gpu = dynamic_cast<GpuRenderer&>(gpuRenderer());
  const auto check = [&](const RenderSettings& s, const char* what) {
    constexpr int kFrames = 4;
    gpu.releaseCachedTargets();
    std::vector<ImageF> sync;
    for (int k = 0; k < kFrames; ++k) sync.push_back(gpu.render(scene, settingsAtFrame(s, k)));
    gpu.releaseCachedTargets();
    gpu.setProfiling(true);
    std::vector<uint64_t> ids;
    std::vector<ImageF> flight(kFrames);
    for (int k = 0; k < kFrames; ++k) {  // at most two kept: frame k-1 taken after k is submitted
      ids.push_back(gpu.submitFrame(scene, settingsAtFrame(s, k)));
      if (k > 0)
        flight[static_cast<size_t>(k - 1)] = gpu.waitFrame(ids[static_cast<size_t>(k - 1)]);
    }
    flight.back() = gpu.waitFrame(ids.back());
    for (int k = 0; k < kFrames; ++k) {
      const auto i = static_cast<size_t>(k);
      ASSERT_EQ(flight[i].pixels.size(), sync[i].pixels.size()) << what << ": frame " << k;
      EXPECT_TRUE(flight[i].pixels == sync[i].pixels) << what << ": frame " << k;
    }
    gpu.setProfiling(false);
    bool hostRoute = false;
    for (const GpuPassTime& t : gpu.takePassTimes())
      hostRoute = hostRoute || t.pass == "taa upload";
    EXPECT_TRUE(hostRoute) << what;
  };
  RenderSettings half = orbiting(cubeSettings());
  half.targetFormat = TargetFormat::Rgba16f;
  EXPECT_FALSE(gpu.keepsInFlight(settingsAtFrame(half, 0)));
  check(half, "rgba16f");
  gpu.setFrameBandBudget(uint64_t{40} * 4 * (16 + 16 + 16));  // about four rows a band
  check(orbiting(cubeSettings()), "bands");
  gpu.setFrameBandBudget(0);
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
}

// The resolve alone: the GPU pass and the CPU reference fed the same colour and depth images
// (random colours; depths at 3 and 4 units, near 0.01, far 100: a step between two planes) over
// three frames of a camera sliding 0.1 units a frame (0.8 px at 3 units). Only float rounding
// separates them (the GPU may fuse the multiply-adds of the Catmull-Rom sums and the matrix
// products): 1e-5 on values up to 1 (measured: 2.7e-7), and the rejected sets differ nowhere (no
// expected depth lies near a bound: the planes are 33 % apart, the tolerance 5 %).
TEST(TaaParity, ResolveAloneMatchesOnTheSameInput) {
  auto& gpu = dynamic_cast<GpuRenderer&>(gpuRenderer());
  gpu::TaaPass pass(GpuRenderer::Internals::context(gpu), gpu.shaderDir(), gpu.cacheDir());
  ref::TaaHistory cpu;
  const int w = 24, h = 20;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  TaaTracker tracker;
  RenderSettings s = settingsFor(w, h);
  s.post.method = PostMethod::Taa;
  Scene empty;
  for (int frame = 0; frame < 3; ++frame) {
    ImageF color(w, h), depth(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        color.set(x, y, glm::vec4(u01(rng), u01(rng), u01(rng), 1.0f));
        depth.set(x, y, glm::vec4(x < w / 2 ? 0.99677f : 0.9976f, 0, 0, 1));
      }
    RenderSettings f = s;
    f.frameIndex = frame;
    f.camera.position = glm::vec3(0.1f * static_cast<float>(frame), 0.0f, 3.0f);
    const ViewSetup view = resolveView(empty, f);
    const TaaParams p = tracker.begin(view, f);
    const ImageF g = pass.resolve(color, depth, p), c = cpu.resolve(color, depth, p);
    const Diff d = diffOf(g, c, 1e-5);
    EXPECT_EQ(d.overPercent, 0.0) << "frame " << frame << ": worst " << d.worst;
    std::cout << "resolve alone, frame " << frame << ": worst " << d.worst << "\n";
    // From frame 1 the history is used: the output is not simply this frame's colour.
    if (frame > 0) {
      EXPECT_GT(diffOf(c, color, 0.0).worst, 0.01);
    }
    tracker.end(view, f);
  }
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
}

}  // namespace
}  // namespace moire::test

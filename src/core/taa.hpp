#pragma once
// Temporal AA's contract between the two paths (data and bookkeeping, not the resolve): the
// jitter sequence, the per-frame settings of the jittered render, and the matrices the resolve
// reprojects with. The resolve itself (motion vectors, disocclusion test, Catmull-Rom history
// fetch, clamp / variance clip, blend) is written twice: shaders/taa_*.comp and src/ref/taa.cpp.
// docs/techniques/taa.md.
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>

#include "core/camera.hpp"
#include "core/settings.hpp"

namespace moire {

// Linear depth stored for "nothing drawn" (depth buffer value 1): a large finite number instead
// of infinity, so the disocclusion test's arithmetic is the same on both paths (GLSL gives no
// guarantee for infinities).
inline constexpr float kTaaFarDepth = 1e30f;

// The i-th point (i >= 1) of the radical-inverse sequence in `base` (Halton 1964).
float radicalInverse(int base, int i);
// The jitter sequence's positions in [0, 1)^2 from the pixel's top-left corner, snapped to
// 1/256 px like the sample patterns (core/sample_patterns.hpp), so both rasterizers sample
// exactly there: Halton(2, 3) points 1..length, or samplePattern(pattern, length, seed).
// Throws std::invalid_argument when the pattern cannot have `length` samples.
std::vector<glm::vec2> taaSequence(const TaaSettings& s);
// Frame `frameIndex`'s sub-pixel offset from the pixel centre, in pixels (y down).
glm::vec2 taaJitter(const TaaSettings& s, int frameIndex);

// The settings the jittered frame is rasterized with: render.post off (TAA is the post step),
// the jitter of s.frameIndex.
RenderSettings taaFrameSettings(const RenderSettings& s);

// What one resolve needs besides the images. Matrices are the unjittered ones: the history
// converges to the pixel-centred image, so motion is that of the pixel centres.
struct TaaParams {
  int width = 0, height = 0;
  bool historyValid = false;  // false: first frame (or a new size): the output is the current
  // Whether the camera moved since the previous frame. Without object motion (moire's scenes
  // animate no node) an unmoved camera disoccludes nothing, so the depth test is skipped: the
  // jittered depth buffers would otherwise "disocclude" sub-pixel features one sample misses.
  bool cameraMoved = true;
  // Current clip space (unjittered) -> previous clip space: prevViewProj * inverse(viewProj).
  glm::mat4 reproject{1.0f};
  // Previous clip -> previous view space (inverse of the previous projection): linear depths of
  // the previous depth buffer and of the reprojected point, for the disocclusion test.
  glm::mat4 prevInvProj{1.0f};
  TaaSettings settings;
};

// The camera of the frame before, kept by each renderer between frames (pure bookkeeping shared
// by both paths). begin() gives this frame's parameters; end() remembers this frame's camera.
class TaaTracker {
 public:
  TaaParams begin(const ViewSetup& view, const RenderSettings& s) const;
  void end(const ViewSetup& view, const RenderSettings& s);
  void reset() { valid_ = false; }

 private:
  bool valid_ = false;
  int width_ = 0, height_ = 0;
  glm::mat4 prevViewProj_{1.0f}, prevInvProj_{1.0f};
};

}  // namespace moire

// Layout of the post-processing pass (src/gpu/post_pass.cpp, shaders/post_*, fxaa*.frag, smaa_*),
// shared by C++ and GLSL like shared.h. Every member is a vec4 / ivec4 so std430 push constants
// and C++ agree without padding (static_asserts in post_pass.cpp).
#ifndef MOIRE_POST_H
#define MOIRE_POST_H

#ifdef __cplusplus
#include <glm/vec4.hpp>
namespace moire::gpu::post {
using vec4 = glm::vec4;
using ivec4 = glm::ivec4;
#endif

// The compute dispatches (SMAA, the HUD): one descriptor set.
#define MOIRE_POST_BINDING_SRC 0     // rgba32f storage image: the renderer's linear output
#define MOIRE_POST_BINDING_DST 3     // rgba32f storage image: the pass output
#define MOIRE_POST_BINDING_GLYPHS 4  // storage buffer: 7 row masks per HUD character
// SMAA 1x (shaders/smaa_*.comp): rgba32f storage images.
#define MOIRE_POST_BINDING_SMAA_EDGES 5    // r: left edge, g: top edge
#define MOIRE_POST_BINDING_SMAA_WEIGHTS 6  // r, g: top line near / far; b, a: left line
#define MOIRE_POST_BINDING_SMAA_AREA 7     // core/smaa.hpp smaaAreaTable (x, y in r, g)
#define MOIRE_POST_BINDING_SMAA_SEARCH 8   // core/smaa.hpp smaaSearchTable
#define MOIRE_POST_BINDING_DEPTH 9         // depth in r, for depth edge detection
#define MOIRE_POST_BINDING_SMAA_LEVELS 10  // core/smaa.hpp smaaLevelThresholds, 255 x 1
#define MOIRE_SMAA_AREA_SIDE 67            // core/smaa.hpp kSmaaAreaSide (static_assert)
#define MOIRE_SMAA_DIAG_SIDE 17            // core/smaa.hpp kSmaaDiagSide (static_assert)

// FXAA's fragment passes (post_prepare.frag, fxaa_detect.frag, fxaa.frag): their own set layout,
// fragment stage, sampled images (linear filtering, clamp to edge). Two sets: prepare's holds
// the renderer's linear output; detect's and FXAA's the sRGB-encoded image and its luma.
#define MOIRE_FXAA_BINDING_TEX 0   // prepare: the input; detect, FXAA: the encoded rgb
#define MOIRE_FXAA_BINDING_LUMA 1  // detect, FXAA: FXAA's luma (R32_SFLOAT)

#define MOIRE_POST_FLAG_LUMA_GREEN 1
#define MOIRE_POST_FLAG_DEBUG_EDGES 2
#define MOIRE_POST_FLAG_SMAA_COLOR 4  // SMAA colour edge detection (else luma)
#define MOIRE_POST_FLAG_SMAA_DEPTH 8  // SMAA depth edge detection

#define MOIRE_POST_GROUP 8  // local size of every post dispatch, in x and y

struct PostPush {
  ivec4 size;     // x: width, y: height, z: MOIRE_POST_FLAG_* bits, w: FXAA step count, or
                  // SMAA max search steps
  vec4 params;    // FXAA x: edge_threshold, y: edge_threshold_min, z: subpix; SMAA x: threshold
                  // in integer units (exact in a float, < 2^24), y: depth threshold, z: max
                  // diagonal search steps (0: off)
  vec4 steps[3];  // FXAA_QUALITY__P0..P11 (core/post.hpp fxaaPresetSteps)
  ivec4 hud;      // x, y, w, h of the HUD rectangle
  ivec4 hudText;  // x: textX, y: textY, z: scale, w: character count
};

#ifdef __cplusplus
}  // namespace moire::gpu::post
#endif

#endif

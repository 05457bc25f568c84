// Layout of the temporal AA pass (src/gpu/taa_pass.cpp, shaders/taa_motion.comp,
// taa_resolve.comp), shared by C++ and GLSL like post.h. One uniform buffer; every member is a
// mat4 / vec4 / ivec4 so std140 and C++ agree without padding (static_asserts in taa_pass.cpp).
#ifndef MOIRE_TAA_H
#define MOIRE_TAA_H

#ifdef __cplusplus
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
namespace moire::gpu::taa {
using mat4 = glm::mat4;
using vec4 = glm::vec4;
using ivec4 = glm::ivec4;
#endif

// One descriptor set; every image is rgba32f, in GENERAL.
#define MOIRE_TAA_BINDING_COLOR 0       // this frame, jittered, linear RGBA
#define MOIRE_TAA_BINDING_DEPTH 1       // its depth buffer, R32_SFLOAT (1: nothing drawn)
#define MOIRE_TAA_BINDING_PREV_DEPTH 2  // the previous frame's
#define MOIRE_TAA_BINDING_HISTORY 3     // the previous output
#define MOIRE_TAA_BINDING_MOTION 4      // rg: the centre's previous position (px), b: rejected
#define MOIRE_TAA_BINDING_OUT 5         // the resolved frame (the next history)
#define MOIRE_TAA_BINDING_VIEW 6        // the debug view (render.post.taa.debug)
#define MOIRE_TAA_BINDING_UBO 7

#define MOIRE_TAA_GROUP 8  // local size in x and y

// The enums' values as core/settings.hpp declares them (static_asserts in taa_pass.cpp).
#define MOIRE_TAA_CLIP_CLAMP 0
#define MOIRE_TAA_SPACE_YCOCG 1
#define MOIRE_TAA_DEBUG_HISTORY 1
#define MOIRE_TAA_DEBUG_MOTION 2
#define MOIRE_TAA_DEBUG_REJECTED 3

struct TaaUniforms {
  mat4 reproject;    // current clip (unjittered) -> previous clip
  mat4 prevInvProj;  // previous clip -> previous view space
  ivec4 size;        // x: width, y: height, z: history valid, w: TaaDebug
  ivec4 mode;        // x: TaaClip, y: TaaSpace, z: the camera moved (else no depth test)
  vec4 params;       // x: alpha, y: gamma, z: depth tolerance, w: kTaaFarDepth
};

#ifdef __cplusplus
}  // namespace moire::gpu::taa
#endif

#endif

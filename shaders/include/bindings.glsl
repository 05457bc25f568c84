// Resource declarations both mesh stages use. The layouts come from shared.h, which C++ includes
// too; std140 / std430 match it because every member there is a vec4, a mat4 or four scalars.
#ifndef MOIRE_BINDINGS_GLSL
#define MOIRE_BINDINGS_GLSL

#include "shared.h"

layout(std140, set = MOIRE_SET_FRAME, binding = MOIRE_BINDING_FRAME_UBO) uniform FrameUbo {
  FrameData frame;
};

layout(std430, set = MOIRE_SET_FRAME, binding = MOIRE_BINDING_DRAW_SSBO) readonly buffer DrawSsbo {
  DrawData draws[];
};

layout(push_constant) uniform Push {
  PushConstants pc;
};

#endif

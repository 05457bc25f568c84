// Declarations shared by the temporal AA passes (taa_motion.comp, taa_resolve.comp).
#ifndef MOIRE_TAA_COMMON_GLSL
#define MOIRE_TAA_COMMON_GLSL

#include "taa.h"

layout(local_size_x = MOIRE_TAA_GROUP, local_size_y = MOIRE_TAA_GROUP) in;

layout(std140, set = 0, binding = MOIRE_TAA_BINDING_UBO) uniform Taa {
  TaaUniforms u;
};

#endif

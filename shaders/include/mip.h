// Layout of the compute mip generation (src/gpu/mip_compute.cpp, shaders/mip_downsample.comp),
// shared by C++ and GLSL like post.h: ivec4 members only, so std430 and C++ agree.
#ifndef MOIRE_MIP_H
#define MOIRE_MIP_H

#ifdef __cplusplus
#include <glm/vec4.hpp>
namespace moire::gpu::mip {
using ivec4 = glm::ivec4;
#endif

#define MOIRE_MIP_BINDING_TEXELS 0  // storage buffer: every level's RGBA8 texels, one uint each
#define MOIRE_MIP_FILTER_BOX 0
#define MOIRE_MIP_FILTER_LANCZOS 1
#define MOIRE_MIP_GROUP 8  // local size in x and y

struct MipPush {
  ivec4 size;    // source width, height, destination width, height
  ivec4 params;  // x: source offset, y: destination offset (in texels), z: filter, w: 1 = sRGB
};

#ifdef __cplusplus
}  // namespace moire::gpu::mip
#endif

#endif

#version 460
// Transform (docs/RENDERING.md, "Transform"): clip = proj * view * world * position; the world
// normal is normalize(normalMatrix * normal). The projection already flips y and maps depth to
// [0, 1], so nothing here adjusts for Vulkan's conventions.
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"

layout(location = MOIRE_LOC_POSITION) in vec3 inPosition;
layout(location = MOIRE_LOC_NORMAL) in vec3 inNormal;
layout(location = MOIRE_LOC_UV0) in vec2 inUv0;
layout(location = MOIRE_LOC_UV1) in vec2 inUv1;
layout(location = MOIRE_LOC_COLOR) in vec4 inColor;

// No `centroid`: with sample shading off the fragment is shaded once at the pixel centre
// (docs/RENDERING.md, MSAA), which is where non-centroid inputs are interpolated.
layout(location = 0) out vec3 vNormal;
layout(location = 1) out vec2 vUv0;
layout(location = 2) out vec2 vUv1;
layout(location = 3) out vec4 vColor;

void main() {
  DrawData d = draws[pc.drawIndex];
  gl_Position = frame.viewProj * (d.world * vec4(inPosition, 1.0));
  vNormal = normalize(mat3(d.normalMatrix) * inNormal);
  vUv0 = inUv0;
  vUv1 = inUv1;
  vColor = inColor;
}

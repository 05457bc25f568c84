#version 460
// The environment as the background: each pixel looks the map up (LOD 0) along the view ray
// through its centre (gl_FragCoord.xy is the pixel centre: no sample shading in this pipeline).
// ref's TileRenderer does the same per pixel (src/ref/reflection.cpp backgroundDir).
#extension GL_GOOGLE_include_directive : require

#include "reflection.glsl"

layout(location = 0) out vec4 outColor;

void main() {
  // envViewport.zw: the band's offset in the frame (gpu_renderer.cpp renders large frames in
  // bands with the viewport moved by it); whole pixels, so the sum is exact.
  const vec3 d = envBackgroundDir(gl_FragCoord.xy + frame.envViewport.zw, frame.envViewport.xy);
  outColor = vec4(envLookup(d, 0.0), 1.0);
}

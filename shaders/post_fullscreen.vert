#version 460
// FXAA's fragment passes (src/gpu/post_pass.cpp): one triangle that covers the image (vertex i
// at (-1,-1), (3,-1), (-1,3) in clip space), no vertex buffer, at depth 0 (fxaa_detect.frag
// marks the edge pixels with that depth; fxaa.frag's EQUAL test then passes only there).
void main() {
  const vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}

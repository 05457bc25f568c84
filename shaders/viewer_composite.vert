#version 450
// The viewer's composite pass (src/viewer): one triangle that covers the window
// (vertex i at (-1,-1), (3,-1), (-1,3) in clip space), no vertex buffer.
void main() {
  const vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}

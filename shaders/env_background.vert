#version 460
// The environment drawn as the background (render.environment.background): one
// triangle covering the viewport (vertices (-1,-1), (3,-1), (-1,3) in clip space), drawn first in
// the geometry pass with depth test and writes off, so every later draw lands on top of it.
void main() {
  const vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
  gl_Position = vec4(2.0 * p - 1.0, 1.0, 1.0);
}

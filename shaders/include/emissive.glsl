// Emissive materials (docs/techniques/pbr-materials.md): glTF 2.0 3.9.5, emission added to the
// shaded colour, never lit. The texture is sRGB-decoded by its image format (3.9.2: "the
// emissive texture ... MUST be encoded with the sRGB transfer function"), filtered in linear
// (TextureLinearInterpolationTest), and its slot takes render.texture like the base colour's: the
// hardware sampler made from it, or filters.glsl's shader filter when filter_impl = shader.
// Included by mesh.frag after filters.glsl; the CPU twin is emissionAt in src/ref/cpu_renderer.cpp.
#ifndef MOIRE_EMISSIVE_GLSL
#define MOIRE_EMISSIVE_GLSL

// mode: DrawData::emissiveMode (x texCoord, y MOIRE_TEX_* bits, z address modes); lod:
// DrawData::emissiveLod; ddx / ddy the coarse derivatives of uv. shaderPaths / shaderFilter:
// mesh.frag's kShaderPaths / kShaderFilter (15: chosen from mode.y at run time).
vec3 emTexel(sampler2D t, vec2 uv, vec2 ddx, vec2 ddy, uvec4 mode, vec4 lod, bool shaderPaths,
             uint shaderFilter) {
  if (shaderPaths && (mode.y & MOIRE_TEX_SHADER) != 0u) {
    const TexState ts = texState(uvec4(0u, mode.z, 0u, 0u), lod);
    const uint which =
        shaderFilter != 15u ? shaderFilter : (mode.y >> MOIRE_TEX_FILTER_SHIFT) & 15u;
    return mfFilter(t, which, ts, uv, ddx, ddy).rgb;
  }
  // Implicit derivatives, as the base colour's texture(): lavapipe takes them per quad (coarse),
  // the CPU reference's model; the caller is in uniform control flow (flat inputs only).
  return texture(t, uv).rgb;
}

#endif  // MOIRE_EMISSIVE_GLSL

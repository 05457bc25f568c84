#version 460
// Shading (docs/RENDERING.md, "Shading"), in linear RGBA into an R32G32B32A32_SFLOAT target.
// Blending itself is fixed-function state (the BLEND pipeline), not done here.
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"
#include "filters.glsl"
#include "emissive.glsl"
#include "pbr.glsl"
#define MOIRE_IBL_SHADING
#include "ibl.glsl"
#include "lightmap.glsl"
#include "mapping.glsl"
#include "reflection.glsl"
#include "procedural_texture.glsl"
#include "relief.glsl"
#include "normal_map.glsl"
#include "special_maps.glsl"

layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_BASE_COLOR) uniform sampler2D baseColorTex;

layout(location = 0) in vec3 vNormal;
layout(location = 1) in vec2 vUv;  // selected and transformed in mesh.vert (see there why)
layout(location = 2) in vec4 vColor;
layout(location = 3) noperspective in vec2 vUvAffine;  // render.texture.interpolation = affine
layout(location = 4) flat in uvec4 vTexMode;           // texMode.xy, flags, alphaMode (mesh.vert)
layout(location = 5) flat in vec4 vTexLod;             // DrawData::texLod, via mesh.vert
layout(location = 6) in vec3 vWorldPos;                // world-space position
layout(location = 7) in vec3 vObjPos;                  // object-space position
layout(location = 8) in vec3 vObjNormal;               // object-space normal (not normalized)
layout(location = 9) in vec2 vUv1;                     // raw TEXCOORD_1
layout(location = 10) in vec2 vUv0;                    // raw TEXCOORD_0 (light maps)
layout(location = 14) in vec4 vMapCoord;               // projection mappings: proxy space
layout(location = 15) flat in uvec4 vMapFlat;          // mapping type, render.debug, repeat
layout(location = 11) in vec4 vSpecial;                // special maps: 1D / 3D coordinates
layout(location = 12) flat in uvec4 vSpecialMode;  // special maps: mode, double-sided; alphaCutoff
layout(location = 13) flat in vec4 vBaseColorFactor;   // DrawData::baseColorFactor
layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_TEX1D) uniform sampler1D specialTex1D;
layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_TEX3D) uniform sampler3D specialTex3D;
layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_EMISSIVE) uniform sampler2D emissiveTex;
layout(location = 16) in vec2 vEmissiveUv;         // emissive.glsl, via mesh.vert
layout(location = 17) flat in vec4 vEmissive;      // DrawData::emissive
layout(location = 18) flat in uvec4 vEmissiveMode;  // DrawData::emissiveMode
layout(location = 19) flat in vec4 vEmissiveLod;    // DrawData::emissiveLod
layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_METAL_ROUGH) uniform sampler2D metalRoughTex;
layout(location = 20) in vec2 vPbrUv;          // pbr.glsl, via mesh.vert
layout(location = 21) flat in vec4 vPbr;       // DrawData::pbr
layout(location = 22) flat in uvec4 vPbrMode;  // DrawData::pbrMode
layout(location = 23) flat in vec4 vPbrLod;    // DrawData::pbrLod
layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_OCCLUSION) uniform sampler2D occlusionTex;
// render.environment.lighting (ibl.glsl): placeholders when off.
layout(set = MOIRE_SET_FRAME, binding = MOIRE_BINDING_IBL_IRRADIANCE) uniform samplerCube iblIrradianceTex;
layout(set = MOIRE_SET_FRAME, binding = MOIRE_BINDING_IBL_SPECULAR) uniform samplerCube iblSpecularTex;
layout(set = MOIRE_SET_FRAME, binding = MOIRE_BINDING_IBL_LUT) uniform sampler2DArray iblLutTex;
layout(location = 24) in vec2 vOcclusionUv;          // pbr.glsl, via mesh.vert
layout(location = 25) flat in uvec4 vOcclusionMode;  // DrawData::occlusionMode
layout(location = 26) flat in vec4 vOcclusionLod;    // DrawData::occlusionLod

layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_HEIGHT) uniform sampler2D heightTex;
layout(location = 27) in vec4 vTangent;     // relief.glsl: world tangent, w bitangent sign
layout(location = 28) flat in uvec4 vRelief;  // DrawData::relief
layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_NORMAL) uniform sampler2D normalTex;
layout(location = 29) in vec2 vNormalUv;          // normal_map.glsl, via mesh.vert
layout(location = 30) flat in uvec4 vNormalMode;  // x the scale (float bits), yzw normalMode's
layout(location = 31) flat in vec4 vNormalLod;    // DrawData::normalLod

layout(location = 0) out vec4 outColor;

// False in the pipeline of draws that use the hardware sampler only (src/gpu/gpu_renderer.cpp
// Pipelines): the shader filters and debug views below are then removed at pipeline creation.
// llvmpipe executes a branch on a flat input for every pixel with the lanes masked off, so
// without this every draw paid for every filter in filters.glsl (docs/PERFORMANCE.md).
layout(constant_id = 0) const bool kShaderPaths = true;
// True only in the pipelines of emulated sample-location passes shaded at the pixel centre
// (renderEmulated); elsewhere the interpolateAtOffset block below is compiled out.
layout(constant_id = 1) const bool kAtCentre = true;
// True only in the pipelines of frames with render.aa.centroid under MSAA: elsewhere the
// interpolateAtCentroid block below is compiled out (llvmpipe ran it for every fragment although
// its condition is a uniform, ~5% of a 1080p frame; docs/PERFORMANCE.md).
layout(constant_id = 2) const bool kCentroid = true;
// Projection mappings and the distortion heat map: false in the pipelines of draws with
// neither (mapping uv, render.debug none), where mapping.glsl is compiled out.
layout(constant_id = 11) const bool kMapping = true;
// True only in the pipelines of draws with a reflective material (environment mapping):
// elsewhere the reflection below is compiled out.
layout(constant_id = 10) const bool kEnvironment = false;
// True only in the pipelines of draws with a `special` block: elsewhere the special
// maps below are compiled out (MOIRE_FLAG_SPECIAL).
layout(constant_id = 12) const bool kSpecial = false;
// The shader filter (MOIRE_FILTER_*) of every draw of this pipeline, so that mfFilter keeps only
// that one (gpu_renderer.cpp kVarFilterShift); 15: the draw's vTexMode chooses at run time.
layout(constant_id = 14) const uint kShaderFilter = 15u;
// alphaMode MASK's discard, and render.texture.interpolation = affine: only in the pipelines of
// draws that use them (a shader with a discard loses llvmpipe's early depth test for every
// fragment; the affine coordinate is one more interpolant), docs/PERFORMANCE.md.
layout(constant_id = 15) const bool kAlphaMask = true;
layout(constant_id = 16) const bool kAffine = true;
// Emissive materials (emissive.glsl): only in the pipelines of draws that emit.
layout(constant_id = 17) const bool kEmissive = true;
// render.shading = pbr (pbr.glsl): only in the pipelines of draws it shades.
layout(constant_id = 18) const bool kPbr = true;
// True only in the pipelines of draws with a `procedural` block: elsewhere the pattern is
// compiled out.
layout(constant_id = 19) const bool kProcedural = false;
// Relief mapping (relief.glsl): only in the pipelines of draws with a `relief` block, which use
// the MOIRE_RELIEF module (it writes gl_FragDepth); pom instead of binary refinement,
// self-shadowing and the silhouette discard as the block asks.
layout(constant_id = 20) const bool kRelief = false;
layout(constant_id = 21) const bool kReliefPom = false;
layout(constant_id = 22) const bool kReliefShadow = false;
layout(constant_id = 23) const bool kReliefSilhouette = false;
// Normal mapping (normal_map.glsl): only in the pipelines of draws with a normal texture.
layout(constant_id = 24) const bool kNormalMap = false;

void main() {
  // The draw's constants from flat inputs (mesh.vert); the storage buffer only in the variants
  // that need more of DrawData (light maps, reflection).
  const uint flags = vTexMode.z, alphaMode = vTexMode.w;
  const float alphaCutoff = uintBitsToFloat(vSpecialMode.z);

  // Sampled before any discard so that implicit derivatives stay defined for the whole quad.
  // Every input of the derivatives is an interpolated or flat input (never a storage-buffer
  // load, see mesh.vert), and they are taken in uniform control flow.
  const uint mode = vTexMode.x;
  // Emulated sample locations, MSAA semantics (docs/RENDERING.md): this pass rasterizes with the
  // scene moved by minus the sample's offset, so the pixel centre lies at frame.aaOffset.xy from
  // here; interpolateAtOffset (GLSL 4.50 8.13.2) shades there. The branch is uniform (a UBO).
  vec2 uvP = vUv, uvA = vUvAffine;
  vec3 normalIn = vNormal;
  vec4 colorIn = vColor;
  vec3 worldPosIn = vWorldPos, objPosIn = vObjPos, objNormalIn = vObjNormal;
  vec2 uv1In = vUv1, uv0In = vUv0;
  vec4 mapCoordIn = vMapCoord;
  vec4 specialIn = vSpecial;
  vec2 emissiveUvIn = vEmissiveUv, pbrUvIn = vPbrUv, occlusionUvIn = vOcclusionUv;
  vec4 tangentIn = vTangent;
  vec2 normalUvIn = vNormalUv;
  if (kAtCentre && frame.aaOffset.z != 0.0) {
    uvP = interpolateAtOffset(vUv, frame.aaOffset.xy);
    uvA = interpolateAtOffset(vUvAffine, frame.aaOffset.xy);
    normalIn = interpolateAtOffset(vNormal, frame.aaOffset.xy);
    colorIn = interpolateAtOffset(vColor, frame.aaOffset.xy);
    worldPosIn = interpolateAtOffset(vWorldPos, frame.aaOffset.xy);
    objPosIn = interpolateAtOffset(vObjPos, frame.aaOffset.xy);
    objNormalIn = interpolateAtOffset(vObjNormal, frame.aaOffset.xy);
    uv1In = interpolateAtOffset(vUv1, frame.aaOffset.xy);
    uv0In = interpolateAtOffset(vUv0, frame.aaOffset.xy);
    mapCoordIn = interpolateAtOffset(vMapCoord, frame.aaOffset.xy);
    specialIn = interpolateAtOffset(vSpecial, frame.aaOffset.xy);
    emissiveUvIn = interpolateAtOffset(vEmissiveUv, frame.aaOffset.xy);
    pbrUvIn = interpolateAtOffset(vPbrUv, frame.aaOffset.xy);
    occlusionUvIn = interpolateAtOffset(vOcclusionUv, frame.aaOffset.xy);
    tangentIn = interpolateAtOffset(vTangent, frame.aaOffset.xy);
    normalUvIn = interpolateAtOffset(vNormalUv, frame.aaOffset.xy);
  } else if (kCentroid && frame.aaOffset.w != 0.0) {
    // render.aa.centroid: the same inputs at the centroid, a point inside both the pixel and the
    // primitive (GLSL 4.50 8.13.2 interpolateAtCentroid, SPIR-V InterpolateAtCentroid, Vulkan
    // "Interpolation Decorations"). A uniform switch instead of `centroid` qualifiers keeps one
    // shader; the derivatives then come from the centroid values of the quad, as with the
    // qualifier. Where the centroid lies is the implementation's choice: docs/RENDERING.md.
    uvP = interpolateAtCentroid(vUv);
    uvA = interpolateAtCentroid(vUvAffine);
    normalIn = interpolateAtCentroid(vNormal);
    colorIn = interpolateAtCentroid(vColor);
    worldPosIn = interpolateAtCentroid(vWorldPos);
    objPosIn = interpolateAtCentroid(vObjPos);
    objNormalIn = interpolateAtCentroid(vObjNormal);
    uv1In = interpolateAtCentroid(vUv1);
    uv0In = interpolateAtCentroid(vUv0);
    mapCoordIn = interpolateAtCentroid(vMapCoord);
    specialIn = interpolateAtCentroid(vSpecial);
    emissiveUvIn = interpolateAtCentroid(vEmissiveUv);
    pbrUvIn = interpolateAtCentroid(vPbrUv);
    occlusionUvIn = interpolateAtCentroid(vOcclusionUv);
    tangentIn = interpolateAtCentroid(vTangent);
    normalUvIn = interpolateAtCentroid(vNormalUv);
  }
#ifdef MOIRE_PER_SAMPLE
  // Sample-rate shading (render.aa.sample_shading, more than one invocation per pixel): every
  // input at this invocation's sample position (GLSL 4.50 8.13.2 interpolateAtSample), what the
  // `sample` qualifier would give; the renderer compiles this variant only for such pipelines.
  uvP = interpolateAtSample(vUv, gl_SampleID);
  uvA = interpolateAtSample(vUvAffine, gl_SampleID);
  normalIn = interpolateAtSample(vNormal, gl_SampleID);
  colorIn = interpolateAtSample(vColor, gl_SampleID);
  worldPosIn = interpolateAtSample(vWorldPos, gl_SampleID);
  objPosIn = interpolateAtSample(vObjPos, gl_SampleID);
  objNormalIn = interpolateAtSample(vObjNormal, gl_SampleID);
  uv1In = interpolateAtSample(vUv1, gl_SampleID);
  uv0In = interpolateAtSample(vUv0, gl_SampleID);
  mapCoordIn = interpolateAtSample(vMapCoord, gl_SampleID);
  specialIn = interpolateAtSample(vSpecial, gl_SampleID);
  emissiveUvIn = interpolateAtSample(vEmissiveUv, gl_SampleID);
  pbrUvIn = interpolateAtSample(vPbrUv, gl_SampleID);
  occlusionUvIn = interpolateAtSample(vOcclusionUv, gl_SampleID);
  tangentIn = interpolateAtSample(vTangent, gl_SampleID);
  normalUvIn = interpolateAtSample(vNormalUv, gl_SampleID);
#endif
  // Relief mapping (relief.glsl): the ray through the height field from the base colour's
  // coordinate. The texture lookups below take the undisplaced coordinate's quad derivatives
  // (the marched one jumps where the hit moves to another step) at the marched coordinate; the
  // shading normal becomes the height field's; the hit's depth replaces the polygon's.
  vec2 reliefUv = kAffine && (vTexMode.x & MOIRE_TEX_AFFINE) != 0u ? uvA : uvP;
  vec2 reliefDx = dFdxCoarse(reliefUv), reliefDy = dFdyCoarse(reliefUv);
  float reliefShadow = 1.0;
  bool reliefOutside = false;
  if (kRelief) {
    const vec3 toEye = frame.eye.w != 0.0 ? normalize(frame.eye.xyz - worldPosIn)
                                          : -normalize(frame.viewForward.xyz);
    const ReliefHit rh = rmApply(heightTex, reliefUv, worldPosIn, normalIn, tangentIn, toEye,
                                 -normalize(frame.lightDirection.xyz), vRelief, kReliefPom,
                                 kReliefShadow);
    reliefUv = rh.uv;
    normalIn = rh.normal;
    reliefShadow = rh.shadow;
    reliefOutside = kReliefSilhouette && rh.outside;
#ifdef MOIRE_RELIEF
    const vec4 clip = frame.viewProj * vec4(rh.position, 1.0);
    gl_FragDepth = clamp(clip.z / clip.w, 0.0, 1.0);
#endif
  }
#ifdef MOIRE_RELIEF
  // Every path writes it (a DepthReplacing module must): the polygon's own depth otherwise.
  if (!kRelief) gl_FragDepth = gl_FragCoord.z;
#endif
  // render.debug: the triangle's distortion through the heat-map ramp, unlit, opaque.
  if (kMapping && (vMapFlat.x >> 8) != 0u) {
    outColor = vec4(mapDistortionColour(uintBitsToFloat(vMapFlat.w)), 1.0);
    return;
  }
  vec2 uv = kRelief ? reliefUv : kAffine && (mode & MOIRE_TEX_AFFINE) != 0u ? uvA : uvP;
  // The kShaderPaths variant draws only shader-filtered textures and debug views
  // (gpu_renderer.cpp picks it from MOIRE_TEX_SHADER | the debug bits), so there the hardware
  // lookup below would be overwritten or unused; it is compiled out rather than branched around
  // because llvmpipe executes masked-off branches too (and with max_anisotropy it is the
  // sampler's whole anisotropic filter: docs/PERFORMANCE.md).
  vec4 tex = vec4(1.0);
  // Coarse derivatives, one pair per 2x2 quad, as the sampler takes them (docs/RENDERING.md LOD).
  vec2 ddx, ddy;
  // Projection mappings: the coordinate from the proxy, the derivatives seam-free
  // (mapping.glsl), the lookup with them explicitly; black where a projector does not reach.
  bool mapInside = true;
  if (kMapping && (vMapFlat.x & 255u) != MOIRE_MAP_UV) {
    mapApply(vMapFlat, mapCoordIn, objNormalIn, uv, ddx, ddy, mapInside);
    if (!kShaderPaths) tex = textureGrad(baseColorTex, uv, ddx, ddy);
  } else if (kRelief) {
    if (!kShaderPaths) tex = textureGrad(baseColorTex, uv, reliefDx, reliefDy);
    ddx = reliefDx;
    ddy = reliefDy;
  } else {
    if (!kShaderPaths) tex = texture(baseColorTex, uv);
    ddx = dFdxCoarse(uv);
    ddy = dFdyCoarse(uv);
  }
  if (kShaderPaths) {
    const TexState ts = texState(vTexMode, vTexLod);
    // A pipeline specialized to one shader filter never draws a debug view (gpu_renderer.cpp),
    // so there the debug views are compiled out too (masked, they cost more than a probe).
    const uint debugMode = kShaderFilter != 15u ? MOIRE_DEBUG_NONE
                                                : (mode >> MOIRE_TEX_DEBUG_SHIFT) & 15u;
    if (debugMode != MOIRE_DEBUG_NONE) {
      // render.texture.debug: the visualisation replaces the shading (opaque, unlit).
      outColor = mfDebug(baseColorTex, debugMode, ts, ddx, ddy);
      return;
    }
    if ((mode & MOIRE_TEX_SHADER) != 0u)
      tex = mfFilter(baseColorTex,
                     kShaderFilter != 15u ? kShaderFilter : (mode >> MOIRE_TEX_FILTER_SHIFT) & 15u,
                     ts, uv, ddx, ddy);
  }
  if (!mapInside) tex = vec4(0.0, 0.0, 0.0, 1.0);
  // Emission (emissive.glsl), sampled here with the quad's coarse derivatives, before any
  // discard; added after the lighting and the reflection below.
  vec3 emission = vec3(0.0);
  if (kEmissive) {
    emission = vEmissive.rgb;
    const vec2 eddx = dFdxCoarse(emissiveUvIn), eddy = dFdyCoarse(emissiveUvIn);
    if (vEmissive.w != 0.0)
      emission *= emTexel(emissiveTex, emissiveUvIn, eddx, eddy, vEmissiveMode, vEmissiveLod,
                          kShaderPaths, kShaderFilter);
  }
  // render.shading = pbr: metallic (B) and roughness (G) times their factors (glTF 2.0 3.9.2),
  // sampled here for the same reason.
  // The occlusion (3.9.6): 1 + strength (R - 1), for the ambient term.
  vec2 metalRough = vec2(0.0);
  float occlusion = 1.0;
  if (kPbr) {
    metalRough = vPbr.xy;
    const vec2 pddx = dFdxCoarse(pbrUvIn), pddy = dFdyCoarse(pbrUvIn);
    if (vPbr.w != 0.0)
      metalRough *= emTexel(metalRoughTex, pbrUvIn, pddx, pddy, vPbrMode, vPbrLod, kShaderPaths,
                            kShaderFilter).bg;
    const vec2 oddx = dFdxCoarse(occlusionUvIn), oddy = dFdyCoarse(occlusionUvIn);
    if (vOcclusionMode.w != 0u)
      occlusion = 1.0 + vPbr.z * (emTexel(occlusionTex, occlusionUvIn, oddx, oddy, vOcclusionMode,
                                          vOcclusionLod, kShaderPaths, kShaderFilter).r -
                                  1.0);
  }
  // Normal mapping (normal_map.glsl, glTF 2.0 3.9.3): the shading normal from the tangent-space
  // normal map, sampled here with the quad's coarse derivatives like the other slots, before any
  // discard. Special maps below still read the geometric normal (their CPU twin does too).
  vec3 shadingNormal = normalIn;
  if (kNormalMap) {
    const vec2 nddx = dFdxCoarse(normalUvIn), nddy = dFdyCoarse(normalUvIn);
    if (vNormalMode.w != 0u)
      shadingNormal = nmPerturb(normalIn, tangentIn,
                                emTexel(normalTex, normalUvIn, nddx, nddy, vNormalMode, vNormalLod,
                                        kShaderPaths, kShaderFilter),
                                uintBitsToFloat(vNormalMode.x));
  }
  vec4 base = vBaseColorFactor * tex * colorIn;
  // Special texture maps (special_maps.glsl), before any discard: the 1D lookups take quad
  // derivatives.
  SpecialResult special = SpecialResult(vec3(1.0), false, vec3(0.0), false);
  if (kSpecial) {
    special = smShade(specialTex1D, specialTex3D, vSpecialMode, specialIn, normalIn, gl_FrontFacing,
                      -normalize(frame.lightDirection.xyz));
    base.rgb *= special.factor;
  }
  // Procedural textures (procedural_texture.glsl): the pattern multiplies the base colour. The fine
  // derivatives of both candidate coordinates are taken here, of inputs only and in uniform control
  // flow: storage-buffer loads read 0 in helper invocations on lavapipe, so the space is chosen
  // after the derivatives, from the draw's data.
  if (kProcedural) {
    const vec3 uvc = vec3(uv, 0.0);
    const vec3 uvDx = dFdxFine(uvc), uvDy = dFdyFine(uvc);
    const vec3 objDx = dFdxFine(objPosIn), objDy = dFdyFine(objPosIn);
    const DrawData pd = draws[pc.drawIndex];
    const bool object = pd.procedural.z != 0u;
    base.rgb *= ptColor(pd.procedural, pd.proceduralParams, pd.proceduralOffset,
                        pd.proceduralColorA.rgb, pd.proceduralColorB.rgb, object ? objPosIn : uvc,
                        object ? objDx : uvDx, object ? objDy : uvDy);
  }

  const bool lit =
      frame.lightDirection.w != 0.0 && (flags & MOIRE_FLAG_UNLIT) == 0u && !special.unlit;
  const bool iblLit = kPbr && (flags & MOIRE_FLAG_PBR) != 0u && frame.iblParams.x != 0.0 &&
                      (flags & MOIRE_FLAG_UNLIT) == 0u && !special.unlit;
  if (kLightmap && (flags & MOIRE_FLAG_LIGHTMAP) != 0u) {
    // Light maps (lightmap.glsl): L replaces or scales the lighting of the else branch.
    vec3 n = normalize(shadingNormal);
    if ((flags & MOIRE_FLAG_DOUBLE_SIDED) != 0u && !gl_FrontFacing) n = -n;
    const vec3 lambert = frame.lightColor.a * frame.lightColor.rgb *
                         max(dot(n, -normalize(frame.lightDirection.xyz)), 0.0);
    const vec2 lmUv = (flags & MOIRE_FLAG_LIGHTMAP_UV1) != 0u ? uv1In : uv0In;
    base.rgb =
        lightmapApply(base.rgb, flags, draws[pc.drawIndex].lightmap, lmUv, lit, frame.lightAmbient.x, lambert);
  } else if (lit || iblLit) {
    // The environment lighting lights pbr materials with the directional light off too.
    vec3 n = normalize(shadingNormal);
    if ((flags & MOIRE_FLAG_DOUBLE_SIDED) != 0u && !gl_FrontFacing) n = -n;
    vec3 l = -normalize(frame.lightDirection.xyz);
    float intensity = lit ? frame.lightColor.a * reliefShadow : 0.0;  // relief self-shadowing
    if (kPbr && (flags & MOIRE_FLAG_PBR) != 0u) {
      // The view direction: towards the eye, or against the orthographic camera's rays.
      const vec3 v = frame.eye.w != 0.0 ? normalize(frame.eye.xyz - worldPosIn)
                                        : -normalize(frame.viewForward.xyz);
      const vec3 ambientRgb =
          iblLit ? occlusion * iblAmbient(iblIrradianceTex, iblSpecularTex, iblLutTex, base.rgb,
                                          metalRough.x, metalRough.y, n, v)
                 : pbrConstantAmbient(base.rgb, metalRough.x, frame.lightAmbient.x * occlusion);
      base.rgb = pbrShade(base.rgb, metalRough.x, metalRough.y, n, l, v,
                          intensity * frame.lightColor.rgb, ambientRgb);
    } else {
      const vec3 lambert = special.replaceLambert ? special.lambert : vec3(max(dot(n, l), 0.0));
      base.rgb *= frame.lightAmbient.x + intensity * frame.lightColor.rgb * lambert;
    }
  }
  if (kEnvironment && (flags & MOIRE_FLAG_REFLECTIVE) != 0u) {
    // Environment mapping (reflection.glsl): mix in the environment along r = reflect(v, n).
    vec3 nr = normalize(shadingNormal);
    if ((flags & MOIRE_FLAG_DOUBLE_SIDED) != 0u && !gl_FrontFacing) nr = -nr;
    base.rgb = envReflect(base.rgb, worldPosIn, nr, draws[pc.drawIndex].envReflect);
  }
  base.rgb += emission;
  // Relief silhouettes: after every derivative, as the alpha-test discard below.
  if (kReliefSilhouette && reliefOutside) discard;

  if (alphaMode == MOIRE_ALPHA_BLEND) {
    outColor = base;
  } else {
    // MASK with render.aa.alpha_to_coverage: no discard; the alpha written here becomes the
    // coverage (spec "Multisample Coverage") and is stored as written (no alphaToOne).
    if ((flags & MOIRE_FLAG_ALPHA_TO_COVERAGE) != 0u) {
      outColor = base;
      return;
    }
    if (kAlphaMask && alphaMode == MOIRE_ALPHA_MASK && base.a < alphaCutoff) discard;
    outColor = vec4(base.rgb, 1.0);
  }
}

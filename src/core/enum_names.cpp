#include "core/enum_names.hpp"

#include "core/sample_patterns.hpp"

namespace moire {

// Each list in the order of its enum's declaration (the index is the enum value).
const NameList& enumNames(AaMethod) {
  static const NameList k{"none", "msaa", "fsaa", "csaa"};
  return k;
}
const NameList& enumNames(SampleLocationsMode) {
  static const NameList k{"auto", "extension", "emulated"};
  return k;
}
const NameList& enumNames(SamplePattern) {
  return samplePatternNames();
}
const NameList& enumNames(PostMethod) {
  static const NameList k{"none", "fxaa", "smaa", "taa"};
  return k;
}
const NameList& enumNames(FxaaLuma) {
  static const NameList k{"alpha", "green"};
  return k;
}
const NameList& enumNames(TaaSequence) {
  static const NameList k{"halton", "pattern"};
  return k;
}
const NameList& enumNames(TaaClip) {
  static const NameList k{"clamp", "variance"};
  return k;
}
const NameList& enumNames(TaaSpace) {
  static const NameList k{"rgb", "ycocg"};
  return k;
}
const NameList& enumNames(TaaDebug) {
  static const NameList k{"none", "history", "motion", "rejected"};
  return k;
}
const NameList& enumNames(CameraPathType) {
  static const NameList k{"none", "orbit", "dolly"};
  return k;
}
const NameList& enumNames(SmaaPreset) {
  static const NameList k{"low", "medium", "high", "ultra"};
  return k;
}
const NameList& enumNames(SmaaEdgeMode) {
  static const NameList k{"luma", "color", "depth"};
  return k;
}
const NameList& enumNames(TargetFormat) {
  static const NameList k{"rgba32f", "rgba16f"};
  return k;
}
const NameList& enumNames(Filter) {
  static const NameList k{"nearest", "linear"};
  return k;
}
const NameList& enumNames(MipmapMode) {
  static const NameList k{"nearest", "linear"};
  return k;
}
const NameList& enumNames(AddressMode) {
  static const NameList k{"repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border",
                          "mirror_clamp_to_edge"};
  return k;
}
const NameList& enumNames(BorderColor) {
  static const NameList k{"transparent_black", "opaque_black", "opaque_white"};
  return k;
}
const NameList& enumNames(TexInterpolation) {
  static const NameList k{"perspective", "affine"};
  return k;
}
const NameList& enumNames(MinFilterMode) {
  static const NameList k{"nearest",
                          "linear",
                          "nearest_mip_nearest",
                          "linear_mip_nearest",
                          "nearest_mip_linear",
                          "linear_mip_linear"};
  return k;
}
const NameList& enumNames(FilterImpl) {
  static const NameList k{"hardware", "shader"};
  return k;
}
const NameList& enumNames(TextureFilter) {
  static const NameList k{"nearest", "bilinear",     "trilinear",      "anisotropic",
                          "ewa",     "ground_truth", "anisotropic_lod"};
  return k;
}
const NameList& enumNames(TextureDebug) {
  static const NameList k{"none", "mip_level", "anisotropy", "texel_density"};
  return k;
}
const NameList& enumNames(MipGeneration) {
  static const NameList k{"blit", "compute"};
  return k;
}
const NameList& enumNames(MipFilter) {
  static const NameList k{"box", "lanczos"};
  return k;
}
const NameList& enumNames(EnvMapType) {
  static const NameList k{"latlong", "sphere", "cube", "paraboloid"};
  return k;
}
const NameList& enumNames(CubeLookup) {
  static const NameList k{"native", "faces"};
  return k;
}
const NameList& enumNames(IrradianceMode) {
  static const NameList k{"cube", "sh9"};
  return k;
}
const NameList& enumNames(EnvSource) {
  static const NameList k{"file", "probe"};
  return k;
}
const NameList& enumNames(ReflectionMethod) {
  static const NameList k{"lookup", "raytrace"};
  return k;
}
const NameList& enumNames(ShadingModel) {
  static const NameList k{"lambert", "pbr"};
  return k;
}
const NameList& enumNames(DebugView) {
  static const NameList k{"none", "distortion_angle", "distortion_area", "stretch_l2",
                          "stretch_linf"};
  return k;
}
const NameList& enumNames(MappingType) {
  static const NameList k{"uv", "planar", "cylinder", "sphere", "cube", "projective"};
  return k;
}
const NameList& enumNames(LightmapMode) {
  static const NameList k{"multiply", "ambient", "only"};
  return k;
}
const NameList& enumNames(SpecialMode) {
  static const NameList k{
      "none", "isophote", "toon", "contour", "wood", "pre_classification", "post_classification"};
  return k;
}
const NameList& enumNames(HeightSpace) {
  static const NameList k{"object", "world"};
  return k;
}
const NameList& enumNames(ScalarSource) {
  static const NameList k{"height", "radius", "uv1_u"};
  return k;
}
const NameList& enumNames(WoodAxis) {
  static const NameList k{"x", "y", "z"};
  return k;
}

const char* toString(Filter f) {
  return enumName(f);
}
const char* toString(MipmapMode m) {
  return enumName(m);
}
const char* toString(AddressMode a) {
  return enumName(a);
}
const char* toString(BorderColor b) {
  return enumName(b);
}
const char* toString(TexInterpolation v) {
  return enumName(v);
}
const char* toString(MinFilterMode v) {
  return enumName(v);
}
const char* toString(FilterImpl v) {
  return enumName(v);
}
const char* toString(TextureFilter v) {
  return enumName(v);
}
const char* toString(TextureDebug v) {
  return enumName(v);
}
const char* toString(EnvMapType t) {
  return enumName(t);
}
const char* toString(EnvSource s) {
  return enumName(s);
}
const char* toString(ReflectionMethod m) {
  return enumName(m);
}
const char* toString(DebugView v) {
  return enumName(v);
}
const char* toString(MappingType t) {
  return enumName(t);
}
const char* toString(LightmapMode m) {
  return enumName(m);
}
const char* toString(SpecialMode m) {
  return enumName(m);
}

}  // namespace moire

#pragma once
// One list of names per enum, in the enum's order: the names the scene file and the material
// blocks accept (docs/SCENE_FORMAT.md), the names toString() prints, and the names the viewer's
// panel offers all come from here, so each is written once. The argument only picks the
// overload: enumNames(AddressMode{}).
#include <cstddef>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/envmap.hpp"
#include "core/ibl.hpp"
#include "core/lightmap.hpp"
#include "core/mapping.hpp"
#include "core/probe.hpp"
#include "core/sampler.hpp"
#include "core/settings.hpp"
#include "core/special_maps.hpp"
#include "core/texture_settings.hpp"

namespace moire {

using NameList = std::vector<std::string>;

const NameList& enumNames(AaMethod);
const NameList& enumNames(SampleLocationsMode);
const NameList& enumNames(SamplePattern);
const NameList& enumNames(PostMethod);
const NameList& enumNames(FxaaLuma);
const NameList& enumNames(SmaaPreset);
const NameList& enumNames(TaaSequence);
const NameList& enumNames(TaaClip);
const NameList& enumNames(TaaSpace);
const NameList& enumNames(TaaDebug);
const NameList& enumNames(CameraPathType);
const NameList& enumNames(SmaaEdgeMode);
const NameList& enumNames(TargetFormat);
const NameList& enumNames(Filter);
const NameList& enumNames(MipmapMode);
const NameList& enumNames(AddressMode);
const NameList& enumNames(BorderColor);
const NameList& enumNames(TexInterpolation);
const NameList& enumNames(MinFilterMode);
const NameList& enumNames(FilterImpl);
const NameList& enumNames(TextureFilter);
const NameList& enumNames(TextureDebug);
const NameList& enumNames(MipGeneration);
const NameList& enumNames(MipFilter);
const NameList& enumNames(EnvMapType);
const NameList& enumNames(CubeLookup);
const NameList& enumNames(IrradianceMode);
const NameList& enumNames(EnvSource);
const NameList& enumNames(ReflectionMethod);
const NameList& enumNames(DebugView);
const NameList& enumNames(MappingType);
const NameList& enumNames(LightmapMode);
const NameList& enumNames(SpecialMode);
const NameList& enumNames(ShadingModel);
const NameList& enumNames(HeightSpace);
const NameList& enumNames(ScalarSource);
const NameList& enumNames(WoodAxis);

// The name of `e` ("?" for a value outside the enum).
template <class E>
const char* enumName(E e) {
  const NameList& names = enumNames(E{});
  const auto i = static_cast<size_t>(e);
  return i < names.size() ? names[i].c_str() : "?";
}

}  // namespace moire

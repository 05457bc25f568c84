#pragma once
// The content key of an image-based-lighting bake (core/ibl.hpp): both paths keep their last bake
// while the map's texels and the bake's settings are the same, so two scene files that load the
// same environment file, or a viewer reload, bake once ("cached by content like the textures").
#include <cstdint>

#include "core/envmap.hpp"
#include "core/ibl.hpp"

namespace moire {

// FNV-1a over the map's type, sphere frame, image sizes and texels, and the settings that change
// the bake (sizes and sample counts; not intensity, rotation or the irradiance mode, which only
// the shading reads).
uint64_t iblBakeKey(const EnvMap& map, const IblSettings& s);

// True when `a` and `b` bake the same maps from one map (the fields iblBakeKey hashes): the cheap
// check before hashing the texels.
inline bool iblSameBake(const IblSettings& a, const IblSettings& b) {
  return a.sourceSize == b.sourceSize && a.irradianceSize == b.irradianceSize &&
         a.specularSize == b.specularSize && a.specularSamples == b.specularSamples &&
         a.lutSize == b.lutSize && a.lutSamples == b.lutSamples;
}

}  // namespace moire

#include "core/sampler.hpp"

#include <sstream>

namespace moire {

std::string SamplerDesc::to_string() const {
  std::ostringstream s;
  s << "SamplerDesc{mag=" << toString(magFilter) << " min=" << toString(minFilter)
    << " mip=" << toString(mipmapMode) << " u=" << toString(addressModeU)
    << " v=" << toString(addressModeV) << " w=" << toString(addressModeW) << " bias=" << mipLodBias
    << " aniso=" << (anisotropyEnable ? "on" : "off") << "/" << maxAnisotropy << " lod=[" << minLod
    << "," << maxLod << "] border=" << toString(borderColor)
    << " unnormalized=" << unnormalizedCoordinates << "}";
  return s.str();
}

}  // namespace moire

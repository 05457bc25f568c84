#include "core/sampler.hpp"

#include <sstream>

namespace moire {

const char* toString(Filter f) {
  return f == Filter::Nearest ? "nearest" : "linear";
}
const char* toString(MipmapMode m) {
  return m == MipmapMode::Nearest ? "nearest" : "linear";
}
const char* toString(AddressMode a) {
  switch (a) {
    case AddressMode::Repeat:
      return "repeat";
    case AddressMode::MirroredRepeat:
      return "mirrored_repeat";
    case AddressMode::ClampToEdge:
      return "clamp_to_edge";
    case AddressMode::ClampToBorder:
      return "clamp_to_border";
    case AddressMode::MirrorClampToEdge:
      return "mirror_clamp_to_edge";
  }
  return "?";
}
const char* toString(BorderColor b) {
  switch (b) {
    case BorderColor::TransparentBlack:
      return "transparent_black";
    case BorderColor::OpaqueBlack:
      return "opaque_black";
    case BorderColor::OpaqueWhite:
      return "opaque_white";
  }
  return "?";
}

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

#include "io/base64.hpp"

#include <cstdint>

namespace moire {

std::string base64Encode(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    auto at = [&](size_t j) { return j < in.size() ? uint32_t(static_cast<uint8_t>(in[j])) : 0u; };
    const uint32_t n = at(i) << 16 | at(i + 1) << 8 | at(i + 2);
    out += k[n >> 18 & 63];
    out += k[n >> 12 & 63];
    out += i + 1 < in.size() ? k[n >> 6 & 63] : '=';
    out += i + 2 < in.size() ? k[n & 63] : '=';
  }
  return out;
}

}  // namespace moire

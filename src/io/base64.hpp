#pragma once
// Base64 (RFC 4648 section 4, with '=' padding): glTF data URIs, images inlined in the HTML
// report of `moire check`.
#include <string>

namespace moire {

std::string base64Encode(const std::string& bytes);

}  // namespace moire

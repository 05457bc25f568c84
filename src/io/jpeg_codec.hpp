#pragma once
// JPEG decoding through libjpeg(-turbo) (ITU-T T.81; libjpeg's libjpeg.txt), without OpenImageIO
// (oiio_module.hpp says why).
#include <cstdint>
#include <string>
#include <vector>

#include "io/decoded_pixels.hpp"

namespace moire {

// Decodes a JPEG held in memory as OpenImageIO 2.4's JPEG reader did: grey as one channel,
// YCbCr as RGB (libjpeg's own conversion and upsampling), CMYK / YCCK converted to RGB as
// R = C x K (Adobe's inverted CMYK, as OIIO's cmyk_to_rgb); libjpeg's warnings (corrupt data it
// recovers from, a cut file's missing rows filled with grey) are not reported, as OIIO's reader
// did not report them. The size is checked against the load limits (checkDecodeSize) before the
// pixels are allocated. Throws InputError naming `name` when libjpeg gives up.
DecodedPixels decodeJpeg(const std::vector<uint8_t>& bytes, const std::string& name);

}  // namespace moire

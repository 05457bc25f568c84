#pragma once
// PNG through libpng (ISO/IEC 15948, libpng 1.6's manual): decoding textures and images read by
// path, and writing render output, without OpenImageIO (oiio_module.hpp says why).
#include <cstdint>
#include <string>
#include <vector>

#include "io/decoded_pixels.hpp"

namespace moire {

// Decodes a PNG held in memory as OpenImageIO 2.4's PNG reader did, so textures keep their
// texels: palette expanded to RGB, grey below 8 bits to 8, a tRNS chunk to an alpha channel,
// 16-bit samples kept, no gamma applied, alpha unassociated. The size is checked against the
// load limits (checkDecodeSize) before the pixels are allocated. libpng's warnings of an image
// that decodes are returned in `*warnings` ("libpng warning: ..." lines joined by "; ").
// Throws InputError naming `name` when libpng refuses the data.
DecodedPixels decodePng(const std::vector<uint8_t>& bytes, const std::string& name,
                        std::string* warnings);

// Encodes RGBA8 (`rgba`, width x height x 4 bytes, rows top to bottom) as an 8-bit RGBA PNG with
// an sRGB chunk (PNG 11.3.3.5) and gAMA / cHRM beside it (11.3.3.5: for decoders without sRGB
// support), zlib's default compression, nothing time-dependent: the same image is the same file.
// Throws InputError naming `name` on failure.
std::vector<uint8_t> encodePng8(const std::vector<uint8_t>& rgba, int width, int height,
                                const std::string& name);

}  // namespace moire

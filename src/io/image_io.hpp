#pragma once
// Image files: texture decoding, render output, images for `moire compare`. PNG and JPEG through
// libpng and libjpeg; OpenEXR, Radiance HDR and WebP through OpenImageIO, in moire's OpenImageIO
// module (oiio_module.hpp), which is loaded the first time one of them is read or written.
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.hpp"

namespace moire {

// Decodes an encoded image (PNG, JPEG, ...) held in memory to RGBA8 (grey -> RRR1, grey+alpha ->
// RRRA, RGB -> alpha 255; 16-bit and float sources rounded to 8 bits; alpha kept unassociated).
// The result's format is RGBA8_UNORM: whether texels are sRGB is the caller's decision. `name`
// is used in messages. Throws InputError on failure.
// `decoderMessages`: when given, what the decoder printed on stderr (warnings of an image that
// still decoded, joined into one line) is stored there instead of printed as a warning.
Image decodeImage8(const std::vector<uint8_t>& bytes, const std::string& name,
                   std::string* decoderMessages = nullptr);
// Decodes an image file to RGBA8 as decodeImage8 does (a PNG or JPEG file is read into memory and
// decoded by the same path). Throws InputError on failure.
Image readImage8(const std::string& path);

// Reads any image file into linear float RGBA: 8-bit files (PNG, JPEG) are taken as sRGB-encoded
// and decoded to linear; float files (EXR, HDR) as linear; alpha 1 when absent. Throws InputError.
ImageF readImageLinear(const std::string& path);

// Writes a linear float image: .png as 8-bit sRGB-encoded (exact transfer function, rounded),
// .exr as 32-bit float linear. Written to a temporary name beside `path` and renamed when
// complete, so a failure leaves no partial file. Throws InputError for an unknown extension or a
// folder that does not exist.
void writeImage(const ImageF& image, const std::string& path);

// The same decodes through OpenImageIO's readers (the module), whatever the format: the decoder
// moire used for PNG and JPEG before libpng and libjpeg, kept as the reference the tests compare
// them with. Same pre-pass, same limits, same expansion to RGBA8 / linear float.
Image decodeImage8WithOpenImageIO(const std::vector<uint8_t>& bytes, const std::string& name);
ImageF readImageLinearWithOpenImageIO(const std::string& path);

// The string attribute `attribute` as OpenImageIO names it (for example
// "textureformat" of an OpenEXR environment map), read as readImageLinear reads; "" when absent or
// when the file cannot be read.
std::string readImageAttribute(const std::string& path, const std::string& attribute);

// The bytes handed to OpenImageIO's readers (every decoder reads PNG, JPEG, WebP, OpenEXR and
// Radiance HDR only, told by signature): a PNG without its iCCP chunks and ended before a chunk
// whose length runs past the data (libpng gets the same PNG), a JPEG without its APP2
// ICC_PROFILE segments; other data as it is. OIIO 2.4 reads past malformed ICC profiles
// (docs/TESTING.md). Exposed for tests.
std::vector<uint8_t> hardenedImageBytes(const std::vector<uint8_t>& bytes);

// True when the path's extension is one OpenImageIO can read (by name only; opens no file, but
// loads the OpenImageIO module).
bool looksLikeImage(const std::string& path);

}  // namespace moire

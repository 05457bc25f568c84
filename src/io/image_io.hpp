#pragma once
// Image files through OpenImageIO: texture decoding, render output, images for `moire compare`.
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.hpp"

namespace moire {

// Decodes an encoded image (PNG, JPEG, ...) held in memory to RGBA8 (grey/RGB expanded, alpha 1).
// `name` is used in messages. Throws InputError on failure.
Image decodeImage8(const std::vector<uint8_t>& bytes, const std::string& name);
// Decodes an image file to RGBA8. Throws InputError on failure.
Image readImage8(const std::string& path);

// Reads any image file into linear float RGBA: 8-bit files (PNG, JPEG) are taken as sRGB-encoded
// and decoded to linear; float files (EXR, HDR) as linear. Throws InputError.
ImageF readImageLinear(const std::string& path);

// Writes a linear float image: .png as 8-bit sRGB-encoded (exact transfer function, rounded),
// .exr as 32-bit float linear. Written to a temporary name beside `path` and renamed when
// complete, so a failure leaves no partial file. Throws InputError for an unknown extension or a
// folder that does not exist.
void writeImage(const ImageF& image, const std::string& path);

}  // namespace moire

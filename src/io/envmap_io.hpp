#pragma once
// Environment-map files (HDR and OpenEXR through the OpenImageIO module, oiio_module.hpp): HDR
// (.hdr), OpenEXR (.exr) and PNG (.png, sRGB 8-bit). Layouts:
//   lat-long    one 2:1 image (OpenEXR: `envmap = latlong`, which OIIO calls textureformat
//               "LatLong Environment");
//   sphere      one square image;
//   paraboloid  one 2:1 image, the front image in the left half, the back image in the right;
//   cube        six face files (a path with "{face}", replaced by px nx py ny pz nz), a horizontal
//               cross (4:3; row 1 holds -X +Z +X -Z, +Y above +Z, -Y below it, each face as-is in
//               Vulkan's orientation, which makes the cross seamless), or OpenEXR's own layout (six
//               faces stacked vertically, +X -X +Y -Y +Z -Z, `envmap = cube`; ImfEnvmap orients
//               each face as seen from inside in a right-handed frame, which is Vulkan's face
//               mirrored:
//               +-X and +-Z flipped left-right, +-Y flipped top-bottom).
#include <optional>
#include <string>

#include "core/envmap.hpp"

namespace moire {

enum class CubeLayout { Faces, Cross, OpenExr };

// Reads an environment map. The type comes from `type` when given, else from the OpenEXR envmap
// attribute, else from the shape: N x 6N (OpenEXR cube), 4:3 (cross), 2:1 (lat-long), square
// (sphere), a "{face}" path (six faces). Throws InputError naming the file on any problem.
EnvMap readEnvMap(const std::string& path, std::optional<EnvMapType> type = std::nullopt);

// The layout writeEnvMap uses for a cube map at `path`: "{face}" -> six files, .exr -> OpenEXR's
// layout, else the cross.
CubeLayout cubeLayoutFor(const std::string& path);

// Writes `env` to `path` (.exr float, .hdr RGBE, .png sRGB 8-bit), every file through a temporary
// name and a rename so that a failure leaves no partial file. Throws InputError.
void writeEnvMap(const EnvMap& env, const std::string& path,
                 std::optional<CubeLayout> layout = std::nullopt);

// Helpers the tests use to build and take apart the layouts.
ImageF cubeToCross(const EnvMap& cube);
ImageF cubeToOpenExrLayout(const EnvMap& cube);
EnvMap cubeFromCross(const ImageF& cross, const std::string& name);
EnvMap cubeFromOpenExrLayout(const ImageF& strip, const std::string& name);

}  // namespace moire

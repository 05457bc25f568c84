// Environment-map files: layouts on top of OpenImageIO. See envmap_io.hpp for each layout.
#include "io/envmap_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/oiio_loader.hpp"

namespace fs = std::filesystem;

namespace moire {

namespace {

const char* const kFaceNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};
// Horizontal cross: (column, row) of each Vulkan face in a 4 x 3 grid of faces.
const int kCrossCell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};

std::string lowerExt(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

std::string facePath(const std::string& pattern, int face) {
  std::string p = pattern;
  p.replace(p.find("{face}"), 6, kFaceNames[face]);
  return p;
}

ImageF crop(const ImageF& img, int x0, int y0, int w, int h) {
  ImageF out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.set(x, y, img.at(x0 + x, y0 + y));
  return out;
}

void paste(ImageF& dst, const ImageF& src, int x0, int y0) {
  for (int y = 0; y < src.height; ++y)
    for (int x = 0; x < src.width; ++x) dst.set(x0 + x, y0 + y, src.at(x, y));
}

// OpenEXR's face orientation (ImfEnvmap.cpp, CubeMap::pixelPosition) relative to Vulkan's: the
// faces of X and Z mirrored left-right, the faces of Y top-bottom. Its own inverse.
ImageF exrFaceFromVulkan(const ImageF& f, int face) {
  const bool flipY = face == 2 || face == 3;
  ImageF out(f.width, f.height);
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x)
      out.set(x, y, flipY ? f.at(x, f.height - 1 - y) : f.at(f.width - 1 - x, y));
  return out;
}

void checkSquareFaces(const EnvMap& env, const std::string& name) {
  for (const ImageF& f : env.faces)
    if (f.width != f.height || f.width != env.faces[0].width)
      throw InputError(name, "", "cube faces must be square and of equal size");
}

// The OpenEXR envmap attribute as OIIO reports it ("textureformat"), empty when absent. Read
// through image_io like every other image read (signature-checked, one reader, no probing).
std::string exrEnvmapKind(const std::string& path) {
  if (lowerExt(path) != ".exr") return "";
  const std::string tf = readImageAttribute(path, "textureformat");
  if (tf == "CubeFace Environment") return "cube";
  if (tf == "LatLong Environment") return "latlong";
  return "";
}

// One image through a temporary file and a rename; `textureformat` tags an OpenEXR envmap.
void writeOne(const ImageF& image, const std::string& path, const std::string& textureformat) {
  const std::string ext = lowerExt(path);
  if (ext == ".png" || (ext == ".exr" && textureformat.empty())) return writeImage(image, path);
  if (ext != ".exr" && ext != ".hdr")
    throw InputError(path, "",
                     "unsupported output format \"" + ext + "\" (use .exr, .hdr or .png)");
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(path, "", "output folder \"" + folder.string() + "\" does not exist");
  const fs::path tmp =
      folder / (target.stem().string() + ".tmp-" + std::to_string(::getpid()) + ext);
  auto fail = [&](const std::string& why) {
    std::error_code rm;
    fs::remove(tmp, rm);
    throw InputError(path, "", "cannot write image: " + why);
  };
  // Radiance RGBE has no alpha: write RGB.
  const int channels = ext == ".hdr" ? 3 : 4;
  std::vector<float> data(size_t(image.width) * size_t(image.height) * size_t(channels));
  for (size_t i = 0, n = size_t(image.width) * size_t(image.height); i < n; ++i)
    for (int c = 0; c < channels; ++c) data[i * channels + c] = image.pixels[i * 4 + c];
  oiio::WriteSpec spec;
  spec.width = image.width;
  spec.height = image.height;
  spec.channels = channels;
  spec.stringAttributes = {{"oiio:ColorSpace", "Linear"}};
  if (!textureformat.empty()) spec.stringAttributes.push_back({"textureformat", textureformat});
  std::string error;
  if (!oiioModule(path, "writing " + ext.substr(1))
           .writeFloat(tmp.string(), spec, data.data(), &error))
    fail(error);
  fs::rename(tmp, target, ec);
  if (ec) fail("cannot rename " + tmp.string() + ": " + ec.message());
}

}  // namespace

ImageF cubeToCross(const EnvMap& cube) {
  const int n = cube.faces[0].width;
  ImageF out(4 * n, 3 * n, glm::vec4(0, 0, 0, 1));
  for (int f = 0; f < 6; ++f) paste(out, cube.faces[f], kCrossCell[f][0] * n, kCrossCell[f][1] * n);
  return out;
}

ImageF cubeToOpenExrLayout(const EnvMap& cube) {
  const int n = cube.faces[0].width;
  ImageF out(n, 6 * n);
  for (int f = 0; f < 6; ++f) paste(out, exrFaceFromVulkan(cube.faces[f], f), 0, f * n);
  return out;
}

EnvMap cubeFromCross(const ImageF& cross, const std::string& name) {
  if (cross.width * 3 != cross.height * 4 || cross.width % 4 != 0)
    throw InputError(name, "",
                     "a cube cross must be 4:3 with a width divisible by 4, not " +
                         std::to_string(cross.width) + "x" + std::to_string(cross.height));
  const int n = cross.width / 4;
  EnvMap env;
  env.type = EnvMapType::Cube;
  for (int f = 0; f < 6; ++f)
    env.faces.push_back(crop(cross, kCrossCell[f][0] * n, kCrossCell[f][1] * n, n, n));
  return env;
}

EnvMap cubeFromOpenExrLayout(const ImageF& strip, const std::string& name) {
  if (strip.height != 6 * strip.width)
    throw InputError(name, "",
                     "an OpenEXR cube map must be N x 6N, not " + std::to_string(strip.width) +
                         "x" + std::to_string(strip.height));
  const int n = strip.width;
  EnvMap env;
  env.type = EnvMapType::Cube;
  for (int f = 0; f < 6; ++f)
    env.faces.push_back(exrFaceFromVulkan(crop(strip, 0, f * n, n, n), f));
  return env;
}

EnvMap readEnvMap(const std::string& path, std::optional<EnvMapType> type) {
  if (path.find("{face}") != std::string::npos) {
    if (type && *type != EnvMapType::Cube)
      throw InputError(path, "", "a {face} pattern names a cube map's six faces");
    EnvMap env;
    env.type = EnvMapType::Cube;
    for (int f = 0; f < 6; ++f) env.faces.push_back(readImageLinear(facePath(path, f)));
    checkSquareFaces(env, path);
    return env;
  }
  const std::string kind = exrEnvmapKind(path);
  ImageF img = readImageLinear(path);
  EnvMapType t;
  if (type) {
    t = *type;
  } else if (kind == "cube" || img.height == 6 * img.width) {
    t = EnvMapType::Cube;
  } else if (kind == "latlong" || img.width == 2 * img.height) {
    t = EnvMapType::LatLong;
  } else if (img.width * 3 == img.height * 4) {
    t = EnvMapType::Cube;
  } else if (img.width == img.height) {
    t = EnvMapType::Sphere;
  } else {
    throw InputError(path, "",
                     "cannot tell the map type from a " + std::to_string(img.width) + "x" +
                         std::to_string(img.height) +
                         " image: give it (--from latlong|sphere|cube|paraboloid)");
  }
  EnvMap env;
  env.type = t;
  switch (t) {
    case EnvMapType::Cube:
      return img.height == 6 * img.width ? cubeFromOpenExrLayout(img, path)
                                         : cubeFromCross(img, path);
    case EnvMapType::Paraboloid: {
      if (img.width != 2 * img.height)
        throw InputError(path, "", "a paraboloid map must be 2:1 (front left, back right)");
      env.faces.push_back(crop(img, 0, 0, img.height, img.height));
      env.faces.push_back(crop(img, img.height, 0, img.height, img.height));
      return env;
    }
    case EnvMapType::LatLong:
    case EnvMapType::Sphere:
      env.faces.push_back(std::move(img));
      return env;
  }
  return env;
}

CubeLayout cubeLayoutFor(const std::string& path) {
  if (path.find("{face}") != std::string::npos) return CubeLayout::Faces;
  return lowerExt(path) == ".exr" ? CubeLayout::OpenExr : CubeLayout::Cross;
}

void writeEnvMap(const EnvMap& env, const std::string& path, std::optional<CubeLayout> layout) {
  if (env.faces.empty()) throw InputError(path, "", "nothing to write: the map has no images");
  switch (env.type) {
    case EnvMapType::LatLong:
      return writeOne(env.faces[0], path, "LatLong Environment");
    case EnvMapType::Sphere:
      return writeOne(env.faces[0], path, "");
    case EnvMapType::Paraboloid: {
      const int n = env.faces[0].width;
      ImageF both(2 * n, n);
      paste(both, env.faces[0], 0, 0);
      paste(both, env.faces[1], n, 0);
      return writeOne(both, path, "");
    }
    case EnvMapType::Cube: {
      const CubeLayout l = layout.value_or(cubeLayoutFor(path));
      if (l == CubeLayout::Faces) {
        if (path.find("{face}") == std::string::npos)
          throw InputError(path, "", "six face files need a path with {face} in it");
        for (int f = 0; f < 6; ++f) writeOne(env.faces[f], facePath(path, f), "");
        return;
      }
      if (l == CubeLayout::OpenExr)
        return writeOne(cubeToOpenExrLayout(env), path,
                        lowerExt(path) == ".exr" ? "CubeFace Environment" : "");
      return writeOne(cubeToCross(env), path, "");
    }
  }
}

}  // namespace moire

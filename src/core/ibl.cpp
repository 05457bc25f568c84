#include "core/ibl.hpp"
#include "core/ibl_key.hpp"

#include <string>

#include "core/environment.hpp"
#include "core/error.hpp"

namespace moire {

namespace {

// Faces above 2048 or sample counts above 65536 are a typo rather than a study (a 2048 source
// cube is 400 MB of RGBA32F with its chain); the LUT's axes need at least 2 texels.
void checkRange(const std::string& file, const char* field, int v, int lo, int hi) {
  if (v < lo || v > hi)
    throw InputError(file, std::string("render.environment.lighting.") + field,
                     "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                         "], got " + std::to_string(v));
}

bool powerOfTwo(int v) {
  return v > 0 && (v & (v - 1)) == 0;
}

}  // namespace

float iblSourceLod(const EnvMap& env, int size) {
  constexpr float kPi = 3.14159265358979323846f;
  const float cubeTexel = 0.5f * kPi / float(size);
  const float envTexel = envTexelAngle(env);
  return envTexel >= cubeTexel ? 0.0f : std::log2(cubeTexel / envTexel);
}

void checkIblSettings(const IblSettings& s, const std::string& file) {
  checkRange(file, "source_size", s.sourceSize, 1, 2048);
  checkRange(file, "irradiance_size", s.irradianceSize, 1, 256);
  checkRange(file, "specular_size", s.specularSize, 4, 2048);
  checkRange(file, "specular_samples", s.specularSamples, 1, 65536);
  checkRange(file, "lut_size", s.lutSize, 2, 1024);
  checkRange(file, "lut_samples", s.lutSamples, 1, 65536);
  // Sizes are powers of two so that every level of the source chain and of the specular chain
  // halves exactly (the irradiance quadrature and the level rules assume it).
  for (auto [field, v] : {std::pair<const char*, int>{"source_size", s.sourceSize},
                          {"irradiance_size", s.irradianceSize},
                          {"specular_size", s.specularSize}})
    if (!powerOfTwo(v))
      throw InputError(file, std::string("render.environment.lighting.") + field,
                       "must be a power of two, got " + std::to_string(v));
  if (!(s.intensity >= 0.0f) || !std::isfinite(s.intensity))
    throw InputError(file, "render.environment.lighting.intensity", "must be a finite number >= 0");
  if (!std::isfinite(s.rotationDeg))
    throw InputError(file, "render.environment.lighting.rotation", "must be a finite number");
}

namespace {
uint64_t fnv(const void* data, size_t n, uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}
}  // namespace

uint64_t iblBakeKey(const EnvMap& map, const IblSettings& s) {
  uint64_t h = 14695981039346656037ull;
  const int head[8] = {static_cast<int>(map.type),
                       s.sourceSize,
                       s.irradianceSize,
                       s.specularSize,
                       s.specularSamples,
                       s.lutSize,
                       s.lutSamples,
                       static_cast<int>(map.faces.size())};
  h = fnv(head, sizeof head, h);
  const float frame[6] = {map.sphere.toViewer.x, map.sphere.toViewer.y, map.sphere.toViewer.z,
                          map.sphere.up.x,       map.sphere.up.y,       map.sphere.up.z};
  h = fnv(frame, sizeof frame, h);
  for (const ImageF& f : map.faces) {
    const int dims[2] = {f.width, f.height};
    h = fnv(dims, sizeof dims, h);
    h = fnv(f.pixels.data(), f.pixels.size() * sizeof(float), h);
  }
  return h;
}

}  // namespace moire

#include "ref/ibl.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "core/ibl_key.hpp"
#include "ref/envmap.hpp"
#include "ref/parallel.hpp"
#include "ref/pbr.hpp"

namespace moire::ref {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Fills every texel of `out` (a cube) with fn(direction), rows shared among the threads.
template <class Fn>
void fillCube(EnvMap& out, int size, int threads, Fn fn) {
  out.type = EnvMapType::Cube;
  out.faces.assign(6, ImageF(size, size));
  std::atomic<int> next{0};
  runOnThreads(threads, [&] {
    for (int row = next++; row < 6 * size; row = next++) {
      const int f = row / size, y = row % size;
      for (int x = 0; x < size; ++x)
        out.faces[static_cast<size_t>(f)].set(
            x, y, glm::vec4(fn(envTexelDir(EnvMapType::Cube, f, x, y, {size, size}, {})), 1.0f));
    }
  });
}

// Karis 2013 / Krivanek & Colbert 2008 (core/ibl.hpp): the prefiltered radiance around n for
// GGX alpha, N = V = R. Each sample reads the source at lod = 1/2 log2(Os / Op) + 1, Os =
// 1 / (K pdf) the sample's solid angle, Op = 4 pi / (6 S^2) a source texel's, pdf = D / 4 (the
// half-vector density D (n.h) over the Jacobian 4 (v.h), with v.h = n.h when v = n); the +1 is
// Krivanek & Colbert's bias for the box-filtered chain. Samples are weighted by n.l (Karis).
glm::vec3 prefilter(const std::vector<EnvMap>& source, glm::vec3 n, float alpha, int samples) {
  glm::vec3 t, b;
  iblFrame(n, t, b);
  const double sourceSize = source[0].faces[0].width;
  const double texelOmega = 4.0 * kPi / (6.0 * sourceSize * sourceSize);
  glm::dvec3 sum(0.0);
  double weight = 0.0;
  for (int i = 0; i < samples; ++i) {
    const glm::vec3 hl = ggxSampleHalf(hammersley(uint32_t(i), uint32_t(samples)), alpha);
    const glm::vec3 h = glm::normalize(t * hl.x + b * hl.y + n * hl.z);
    const glm::vec3 l = 2.0f * glm::dot(n, h) * h - n;
    const float nl = glm::dot(n, l);
    if (!(nl > 0.0f)) continue;
    const double pdf = double(ggxD(alpha, hl.z)) / 4.0;
    const double sampleOmega = 1.0 / (double(samples) * pdf);
    const float lod = std::max(0.0f, float(0.5 * std::log2(sampleOmega / texelOmega) + 1.0));
    const glm::vec4 c = sampleEnvLod(source, l, lod);
    sum += glm::dvec3(c.x, c.y, c.z) * double(nl);
    weight += nl;
  }
  return weight > 0.0 ? glm::vec3(sum / weight) : glm::vec3(0.0f);
}

// The split sum's second factor at (n.v, alpha) (core/ibl.hpp): with the GGX half-vector pdf
// D (n.h) / (4 v.h), f cos / pdf = F V 4 (n.l) (v.h) / (n.h), F = F0 (1 - Fc) + Fc. Third, the
// diffuse term's Fresnel weight: the mean of 1 - (0.04 + 0.96 (1 - v.h)^5) under cosine-weighted
// l (pdf n.l / pi: the Lambert lobe), glTF Appendix B's fresnel_mix on the diffuse part.
glm::vec3 lutTexel(float nv, float alpha, int samples) {
  const glm::vec3 v(std::sqrt(std::max(0.0f, 1.0f - nv * nv)), 0.0f, nv);
  double a = 0.0, bias = 0.0, diffuse = 0.0;
  for (int i = 0; i < samples; ++i) {
    const glm::vec2 xi = hammersley(uint32_t(i), uint32_t(samples));
    const double rc = std::sqrt(double(xi.x)), phi = 2.0 * kPi * xi.y;
    const glm::vec3 lc(float(rc * std::cos(phi)), float(rc * std::sin(phi)),
                       float(std::sqrt(std::max(0.0, 1.0 - double(xi.x)))));
    const glm::vec3 hc = glm::normalize(lc + v);
    diffuse += 1.0 - (0.04 + 0.96 * std::pow(1.0 - std::abs(double(glm::dot(v, hc))), 5.0));
    const glm::vec3 h = ggxSampleHalf(xi, alpha);
    const float vh = glm::dot(v, h);
    const glm::vec3 l = 2.0f * vh * h - v;
    if (!(l.z > 0.0f) || !(h.z > 0.0f)) continue;
    const double g = double(smithV(alpha, l.z, nv, vh, vh)) * 4.0 * l.z * vh / h.z;
    const double fc = std::pow(1.0 - std::abs(double(vh)), 5.0);
    a += (1.0 - fc) * g;
    bias += fc * g;
  }
  return {float(a / samples), float(bias / samples), float(diffuse / samples)};
}

}  // namespace

std::vector<CubeTexel> cubeTexels(const EnvMap& cube) {
  const int n = cube.faces[0].width;
  std::vector<CubeTexel> out;
  out.reserve(static_cast<size_t>(6 * n * n));
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const glm::vec4 l = cube.faces[static_cast<size_t>(f)].at(x, y);
        out.push_back({envTexelDir(EnvMapType::Cube, f, x, y, {n, n}, {}),
                       cubeTexelSolidAngle(x, y, n), glm::dvec3(l.x, l.y, l.z)});
      }
  return out;
}

double cubeTexelSolidAngle(int x, int y, int size) {
  const auto corner = [](double u, double v) {
    return std::atan2(u * v, std::sqrt(u * u + v * v + 1.0));
  };
  const double s = 2.0 / size;
  const double u0 = -1.0 + x * s, u1 = u0 + s, v0 = -1.0 + y * s, v1 = v0 + s;
  return corner(u0, v0) - corner(u0, v1) - corner(u1, v0) + corner(u1, v1);
}

glm::vec2 hammersley(uint32_t i, uint32_t n) {
  uint32_t bits = i;
  bits = (bits << 16u) | (bits >> 16u);
  bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
  bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
  bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
  bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
  return {float(i) / float(n), float(bits) * 2.3283064365386963e-10f};
}

glm::vec3 ggxSampleHalf(glm::vec2 xi, float alpha) {
  const double a2 = double(alpha) * alpha;
  const double cosT = std::sqrt((1.0 - xi.x) / (1.0 + (a2 - 1.0) * xi.x));
  const double sinT = std::sqrt(std::max(0.0, 1.0 - cosT * cosT));
  const double phi = 2.0 * kPi * xi.y;
  return {float(sinT * std::cos(phi)), float(sinT * std::sin(phi)), float(cosT)};
}

void iblFrame(glm::vec3 n, glm::vec3& t, glm::vec3& b) {
  const glm::vec3 up = std::abs(n.z) < 0.999f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
  t = glm::normalize(glm::cross(up, n));
  b = glm::cross(n, t);
}

std::vector<EnvMap> bakeIblSource(const EnvMap& env, const IblSettings& s) {
  return envMipChain(
      convertEnvLod(env, EnvMapType::Cube, s.sourceSize, iblSourceLod(env, s.sourceSize)));
}

EnvMap bakeIrradianceCube(const std::vector<EnvMap>& source, int size, int threads) {
  // The quadrature level: the first one no wider than the output (irradiance is smooth: a 32^2
  // face resolves its cosine lobe to well under 1 %, docs/techniques/image-based-lighting.md).
  const int level =
      std::min(iblLevelAtMost(source[0].faces[0].width, size), static_cast<int>(source.size()) - 1);
  const std::vector<CubeTexel> nodes = cubeTexels(source[static_cast<size_t>(level)]);
  EnvMap out;
  fillCube(out, size, threads, [&](glm::vec3 n) {
    glm::dvec3 e(0.0);
    for (const CubeTexel& q : nodes) {
      const double c = glm::dot(n, q.dir);
      if (c > 0.0) e += q.radiance * (c * q.omega);
    }
    return glm::vec3(e);
  });
  return out;
}

std::array<float, 9> sh9Basis(glm::vec3 d) {
  // Ramamoorthi & Hanrahan 2001, eq. 3 (the real SH with their normalizations).
  return {0.282095f,
          0.488603f * d.y,
          0.488603f * d.z,
          0.488603f * d.x,
          1.092548f * d.x * d.y,
          1.092548f * d.y * d.z,
          0.315392f * (3.0f * d.z * d.z - 1.0f),
          1.092548f * d.x * d.z,
          0.546274f * (d.x * d.x - d.y * d.y)};
}

std::array<glm::vec3, 9> projectSh9(const EnvMap& cube) {
  // L_lm = integral of L(w) Y_lm(w) dw, by the same texel quadrature as the irradiance cube.
  std::array<glm::dvec3, 9> acc{};
  for (const CubeTexel& q : cubeTexels(cube)) {
    const std::array<float, 9> y = sh9Basis(q.dir);
    for (size_t k = 0; k < 9; ++k) acc[k] += q.radiance * (double(y[k]) * q.omega);
  }
  std::array<glm::vec3, 9> out{};
  for (size_t k = 0; k < 9; ++k) out[k] = glm::vec3(acc[k]);
  return out;
}

glm::vec3 shIrradiance(const std::array<glm::vec3, 9>& sh, glm::vec3 n) {
  const std::array<float, 9> y = sh9Basis(n);
  const float band[9] = {
      float(kPi),       float(2.0 * kPi / 3.0), float(2.0 * kPi / 3.0), float(2.0 * kPi / 3.0),
      float(kPi / 4.0), float(kPi / 4.0),       float(kPi / 4.0),       float(kPi / 4.0),
      float(kPi / 4.0)};
  glm::vec3 e(0.0f);
  for (size_t k = 0; k < 9; ++k) e += band[k] * y[k] * sh[k];
  return e;
}

std::vector<EnvMap> bakeSpecular(const std::vector<EnvMap>& source, const IblSettings& s,
                                 int threads) {
  const int levels = iblSpecularLevels(s.specularSize);
  std::vector<EnvMap> out(static_cast<size_t>(levels));
  // Level 0, the mirror: the source read at the LOD whose texels match the level's.
  const float lod0 = std::max(0.0f, std::log2(float(source[0].faces[0].width) / s.specularSize));
  fillCube(out[0], s.specularSize, threads,
           [&](glm::vec3 d) { return glm::vec3(sampleEnvLod(source, d, lod0)); });
  for (int l = 1; l < levels; ++l) {
    const float r = iblLevelRoughness(l, levels);
    const float alpha = std::max(r * r, 1e-3f);  // as pbr.cpp clamps it
    fillCube(out[static_cast<size_t>(l)], std::max(1, s.specularSize >> l), threads,
             [&](glm::vec3 n) { return prefilter(source, n, alpha, s.specularSamples); });
  }
  return out;
}

ImageF bakeBrdfLut(int size, int samples, int threads) {
  ImageF lut(size, size);
  std::atomic<int> next{0};
  runOnThreads(threads, [&] {
    for (int y = next++; y < size; y = next++) {
      // Texel i holds i / (size - 1): the ends of both axes are texel centres, so that n.v = 1
      // and roughness 1 (where A + B moves fastest) are not read from a clamped edge.
      const float r = float(y) / float(size - 1);
      for (int x = 0; x < size; ++x) {
        const glm::vec3 abd = lutTexel(float(x) / float(size - 1), std::max(r * r, 1e-3f), samples);
        lut.set(x, y, glm::vec4(abd, 1.0f));
      }
    }
  });
  return lut;
}

IblMaps bakeIbl(const EnvMap& env, const IblSettings& s, int threads) {
  checkIblSettings(s, "");
  IblMaps m;
  m.source = bakeIblSource(env, s);
  m.irradiance = bakeIrradianceCube(m.source, s.irradianceSize, threads);
  m.sh = projectSh9(m.source[0]);
  m.specular = bakeSpecular(m.source, s, threads);
  m.lut = bakeBrdfLut(s.lutSize, s.lutSamples, threads);
  return m;
}

namespace {

// A world direction in the environment's frame: the environment turned by +theta about +y is read
// at R_y(-theta) d.
glm::vec3 intoEnvironment(glm::vec3 d, float rotationDeg) {
  const double t = double(rotationDeg) * kPi / 180.0;
  const float c = float(std::cos(t)), sn = float(std::sin(t));
  return {c * d.x - sn * d.z, d.y, sn * d.x + c * d.z};
}

// Bilinear, CLAMP_TO_EDGE, of the LUT at texture coordinates (u, v) (spec "Texel Filtering").
glm::vec3 lutBilinear(const ImageF& lut, float u, float v) {
  // Texel i holds i / (size - 1) (bakeBrdfLut): x = u (size - 1).
  const float x = u * float(lut.width - 1), y = v * float(lut.height - 1);
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  const auto at = [&](int i, int j) {
    return glm::vec3(lut.at(std::clamp(i, 0, lut.width - 1), std::clamp(j, 0, lut.height - 1)));
  };
  const int i = int(fx), j = int(fy);
  return (1.0f - ay) * ((1.0f - ax) * at(i, j) + ax * at(i + 1, j)) +
         ay * ((1.0f - ax) * at(i, j + 1) + ax * at(i + 1, j + 1));
}

}  // namespace

glm::vec3 iblAmbient(const IblMaps& m, const IblSettings& s, glm::vec3 baseColor, float metallic,
                     float roughness, glm::vec3 n, glm::vec3 toEye) {
  const glm::vec3 f0 = glm::vec3(0.04f) * (1.0f - metallic) + baseColor * metallic;
  const glm::vec3 cDiff = baseColor * (1.0f - metallic);
  const glm::vec3 ne = intoEnvironment(n, s.rotationDeg);
  const glm::vec3 e = s.irradiance == IrradianceMode::Sh9 ? shIrradiance(m.sh, ne)
                                                          : glm::vec3(sampleEnv(m.irradiance, ne));
  const float nv = std::clamp(glm::dot(n, toEye), 0.0f, 1.0f);
  // The lookup direction: the mirror direction bent towards n for rough lobes, whose energy peaks
  // off-specular (Lagarde & de Rousiers 2014, "Moving Frostbite to PBR", 4.9.3:
  // lerp(n, r, (1 - a) (sqrt(1 - a) + a)), a = roughness^2), which the N = V = R prefilter cannot
  // represent (docs/techniques/image-based-lighting.md measures with and without).
  const glm::vec3 mirror = 2.0f * glm::dot(n, toEye) * n - toEye;
  const float a = roughness * roughness;
  const float k = (1.0f - a) * (std::sqrt(1.0f - a) + a);
  const glm::vec3 r = intoEnvironment(glm::normalize(n + k * (mirror - n)), s.rotationDeg);
  const float lod = roughness * float(int(m.specular.size()) - 1);
  const glm::vec3 spec(sampleEnvLod(m.specular, r, lod));
  const glm::vec3 abd = lutBilinear(m.lut, nv, roughness);
  return s.intensity * (cDiff * e * (abd.z / float(kPi)) + spec * (f0 * abd.x + abd.y));
}

std::shared_ptr<const IblMaps> cachedIbl(const std::shared_ptr<const EnvMap>& map,
                                         const IblSettings& s, int threads) {
  static std::mutex mutex;
  static uint64_t lastKey = 0;
  static std::shared_ptr<const IblMaps> last;
  // By content (core/ibl_key.hpp): another object with the same texels keeps the bake.
  const uint64_t key = iblBakeKey(*map, s);
  std::lock_guard<std::mutex> lock(mutex);
  if (last && key == lastKey) return last;
  last = std::make_shared<const IblMaps>(bakeIbl(*map, s, threads));
  lastKey = key;
  return last;
}

}  // namespace moire::ref

// Environment-map parameterizations and lookups on the CPU. See envmap.hpp for the conventions;
// each formula cites where it comes from.
#include "ref/envmap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "ref/mip.hpp"

namespace moire::ref {

namespace {

constexpr float kPi = 3.14159265358979323846f;

// The sphere map's orthonormal frame: z towards the viewer, x = up x z, y = z x x.
struct Basis {
  glm::vec3 x, y, z;
};
Basis sphereBasis(const SphereFrame& f) {
  Basis b;
  b.z = glm::normalize(f.toViewer);
  b.x = glm::normalize(glm::cross(f.up, b.z));
  b.y = glm::cross(b.z, b.x);
  return b;
}

glm::vec4 texel(const ImageF& img, int x, int y) {
  x = std::clamp(x, 0, img.width - 1);
  y = std::clamp(y, 0, img.height - 1);
  return img.at(x, y);
}

// Bilinear filtering at LOD 0 (Vulkan spec, "Texel Filtering": i0 = floor(u - 0.5), weights the
// fractions), u wrapped (REPEAT) or clamped (CLAMP_TO_EDGE) per axis.
glm::vec4 bilinear(const ImageF& img, glm::vec2 uv, bool repeatU) {
  const float fu = uv.x * float(img.width) - 0.5f;
  const float fv = uv.y * float(img.height) - 0.5f;
  const float i0f = std::floor(fu), j0f = std::floor(fv);
  const float a = fu - i0f, b = fv - j0f;
  int i0 = int(i0f), i1 = i0 + 1;
  const int j0 = int(j0f), j1 = j0 + 1;
  if (repeatU) {
    auto wrap = [&](int i) { return ((i % img.width) + img.width) % img.width; };
    i0 = wrap(i0);
    i1 = wrap(i1);
  }
  return (1 - a) * (1 - b) * texel(img, i0, j0) + a * (1 - b) * texel(img, i1, j0) +
         (1 - a) * b * texel(img, i0, j1) + a * b * texel(img, i1, j1);
}

// A cube texel that may lie one texel off its face (Vulkan spec, "Cube Map Edge Handling"). Off
// one edge: the texel centre, extrapolated on the face's plane, is selected again (its magnitude
// now exceeds 1 along the neighbour's axis), which lands exactly on the adjacent face's edge texel:
// along the edge, (2j + 1 - N) / (N + 1) maps back to texel floor((j + 1) N / (N + 1)) = j.
glm::vec4 cubeTexel(const EnvMap& env, int face, int i, int j) {
  const int n = env.faces[0].width;
  const bool inI = i >= 0 && i < n, inJ = j >= 0 && j < n;
  if (inI && inJ) return env.faces[face].at(i, j);
  auto across = [&](int ii, int jj) {
    const glm::vec2 st((float(ii) + 0.5f) / float(n), (float(jj) + 0.5f) / float(n));
    const glm::vec3 d = cubeDir(face, st);
    const CubeCoord c = cubeCoord(d);
    const int x = std::clamp(int(std::floor(c.st.x * float(n))), 0, n - 1);
    const int y = std::clamp(int(std::floor(c.st.y * float(n))), 0, n - 1);
    return env.faces[c.face].at(x, y);
  };
  if (inI || inJ) return across(i, j);
  // A corner: the average of the three texels that meet there (what lavapipe does; the spec leaves
  // corners implementation-dependent).
  const int ci = std::clamp(i, 0, n - 1), cj = std::clamp(j, 0, n - 1);
  return (env.faces[face].at(ci, cj) + across(i, cj) + across(ci, j)) / 3.0f;
}

glm::vec4 cubeBilinear(const EnvMap& env, const CubeCoord& c) {
  const int n = env.faces[0].width;
  const float fu = c.st.x * float(n) - 0.5f, fv = c.st.y * float(n) - 0.5f;
  const float i0f = std::floor(fu), j0f = std::floor(fv);
  const float a = fu - i0f, b = fv - j0f;
  const int i0 = int(i0f), j0 = int(j0f);
  return (1 - a) * (1 - b) * cubeTexel(env, c.face, i0, j0) +
         a * (1 - b) * cubeTexel(env, c.face, i0 + 1, j0) +
         (1 - a) * b * cubeTexel(env, c.face, i0, j0 + 1) +
         a * b * cubeTexel(env, c.face, i0 + 1, j0 + 1);
}

}  // namespace

glm::vec2 latlongUv(glm::vec3 d) {
  const float phi = (d.x == 0.0f && d.z == 0.0f) ? 0.0f : std::atan2(d.x, d.z);
  // atan2 of the horizontal length keeps the latitude accurate near the poles, unlike asin.
  const float theta = std::atan2(d.y, std::sqrt(d.x * d.x + d.z * d.z));
  return {0.5f - phi / (2.0f * kPi), 0.5f - theta / kPi};
}

glm::vec3 latlongDir(glm::vec2 uv) {
  const float phi = (0.5f - uv.x) * 2.0f * kPi;
  const float theta = (0.5f - uv.y) * kPi;
  return {std::sin(phi) * std::cos(theta), std::sin(theta), std::cos(phi) * std::cos(theta)};
}

glm::vec2 sphereUv(glm::vec3 dir, const SphereFrame& frame) {
  const Basis b = sphereBasis(frame);
  const glm::vec3 r = glm::normalize(dir);
  const glm::vec3 local(glm::dot(r, b.x), glm::dot(r, b.y), glm::dot(r, b.z));
  const glm::vec3 h = local + glm::vec3(0, 0, 1);
  const float len = glm::length(h);
  if (len == 0.0f) return {0.5f, 0.0f};  // the blind spot itself: a point of the rim
  const glm::vec3 m = h / len;
  return {0.5f + 0.5f * m.x, 0.5f - 0.5f * m.y};
}

bool sphereInDisk(glm::vec2 uv) {
  const float mx = 2.0f * uv.x - 1.0f, my = 1.0f - 2.0f * uv.y;
  return mx * mx + my * my <= 1.0f;
}

glm::vec3 sphereDir(glm::vec2 uv, const SphereFrame& frame) {
  const Basis b = sphereBasis(frame);
  float mx = 2.0f * uv.x - 1.0f, my = 1.0f - 2.0f * uv.y;
  const float r2 = mx * mx + my * my;
  float mz = 0.0f;
  if (r2 > 1.0f) {
    const float s = 1.0f / std::sqrt(r2);
    mx *= s;
    my *= s;
  } else {
    mz = std::sqrt(1.0f - r2);
  }
  // m is the half vector of r and the viewer's z: r = 2 (m.z) m - z.
  const glm::vec3 local(2.0f * mz * mx, 2.0f * mz * my, 2.0f * mz * mz - 1.0f);
  return glm::normalize(local.x * b.x + local.y * b.y + local.z * b.z);
}

CubeCoord cubeCoord(glm::vec3 r) {
  const float ax = std::fabs(r.x), ay = std::fabs(r.y), az = std::fabs(r.z);
  CubeCoord c;
  float sc, tc, ma;
  if (ax >= ay && ax >= az) {
    ma = ax;
    if (r.x >= 0) {
      c.face = 0, sc = -r.z, tc = -r.y;
    } else {
      c.face = 1, sc = r.z, tc = -r.y;
    }
  } else if (ay >= az) {
    ma = ay;
    if (r.y >= 0) {
      c.face = 2, sc = r.x, tc = r.z;
    } else {
      c.face = 3, sc = r.x, tc = -r.z;
    }
  } else {
    ma = az;
    if (r.z >= 0) {
      c.face = 4, sc = r.x, tc = -r.y;
    } else {
      c.face = 5, sc = -r.x, tc = -r.y;
    }
  }
  if (ma == 0.0f) return c;
  c.st = {0.5f * (sc / ma + 1.0f), 0.5f * (tc / ma + 1.0f)};
  return c;
}

glm::vec3 cubeDir(int face, glm::vec2 st) {
  const float sc = 2.0f * st.x - 1.0f, tc = 2.0f * st.y - 1.0f;
  glm::vec3 d;
  switch (face) {
    case 0:
      d = {1.0f, -tc, -sc};
      break;
    case 1:
      d = {-1.0f, -tc, sc};
      break;
    case 2:
      d = {sc, 1.0f, tc};
      break;
    case 3:
      d = {sc, -1.0f, -tc};
      break;
    case 4:
      d = {sc, -tc, 1.0f};
      break;
    case 5:
      d = {-sc, -tc, -1.0f};
      break;
    default:
      throw std::invalid_argument("cubeDir: face out of range");
  }
  return glm::normalize(d);
}

ParaboloidCoord paraboloidCoord(glm::vec3 dir) {
  const glm::vec3 d = glm::normalize(dir);
  ParaboloidCoord c;
  if (d.z >= 0.0f) {
    c.side = 0;
    const glm::vec2 p = glm::vec2(d.x, d.y) / (1.0f + d.z);
    c.uv = {0.5f - 0.5f * p.x, 0.5f - 0.5f * p.y};
  } else {
    c.side = 1;
    const glm::vec2 p = glm::vec2(d.x, d.y) / (1.0f - d.z);
    c.uv = {0.5f + 0.5f * p.x, 0.5f - 0.5f * p.y};
  }
  return c;
}

glm::vec3 paraboloidDir(int side, glm::vec2 uv) {
  const float px = side == 0 ? 1.0f - 2.0f * uv.x : 2.0f * uv.x - 1.0f;
  const float py = 1.0f - 2.0f * uv.y;
  const float r2 = px * px + py * py;
  // Heidrich & Seidel: the point (px, py) of the paraboloid reflects the direction
  // (2 px, 2 py, +-(1 - r^2)) / (1 + r^2).
  const float z = (1.0f - r2) / (1.0f + r2);
  return {2.0f * px / (1.0f + r2), 2.0f * py / (1.0f + r2), side == 0 ? z : -z};
}

glm::vec4 sampleEnv(const EnvMap& env, glm::vec3 dir) {
  switch (env.type) {
    case EnvMapType::LatLong:
      return bilinear(env.faces[0], latlongUv(dir), true);
    case EnvMapType::Sphere:
      return bilinear(env.faces[0], sphereUv(dir, env.sphere), false);
    case EnvMapType::Cube:
      return cubeBilinear(env, cubeCoord(dir));
    case EnvMapType::Paraboloid: {
      const ParaboloidCoord c = paraboloidCoord(dir);
      return bilinear(env.faces[c.side], c.uv, false);
    }
  }
  return glm::vec4(0.0f);
}

glm::ivec2 envFaceExtent(EnvMapType t, int size) {
  return t == EnvMapType::LatLong ? glm::ivec2(2 * size, size) : glm::ivec2(size, size);
}

int envFaceCount(EnvMapType t) {
  return t == EnvMapType::Cube ? 6 : t == EnvMapType::Paraboloid ? 2 : 1;
}

glm::vec3 envTexelDir(EnvMapType t, int face, int x, int y, glm::ivec2 extent,
                      const SphereFrame& frame) {
  const glm::vec2 uv((float(x) + 0.5f) / float(extent.x), (float(y) + 0.5f) / float(extent.y));
  switch (t) {
    case EnvMapType::LatLong:
      return latlongDir(uv);
    case EnvMapType::Sphere:
      return sphereDir(uv, frame);
    case EnvMapType::Cube:
      return cubeDir(face, uv);
    case EnvMapType::Paraboloid:
      return paraboloidDir(face, uv);
  }
  return glm::vec3(0, 0, 1);
}

EnvMap convertEnv(const EnvMap& in, EnvMapType to, int size, const SphereFrame& frame) {
  if (size <= 0) throw std::invalid_argument("convertEnv: size must be positive");
  EnvMap out;
  out.type = to;
  out.sphere = frame;
  const glm::ivec2 ext = envFaceExtent(to, size);
  for (int f = 0; f < envFaceCount(to); ++f) {
    ImageF img(ext.x, ext.y);
    for (int y = 0; y < ext.y; ++y)
      for (int x = 0; x < ext.x; ++x)
        img.set(x, y, sampleEnv(in, envTexelDir(to, f, x, y, ext, frame)));
    out.faces.push_back(std::move(img));
  }
  return out;
}

std::vector<EnvMap> envMipChain(const EnvMap& env) {
  std::vector<EnvMap> chain{env};
  if (env.faces.empty()) return chain;
  const int w = env.faces[0].width, h = env.faces[0].height;
  const int levels = mipLevelCount(w, h);
  for (int l = 1; l < levels; ++l) {
    const glm::ivec2 size = mipLevelSize(w, h, l);
    EnvMap next;
    next.type = env.type;
    next.sphere = env.sphere;
    for (const ImageF& prev : chain.back().faces) {
      MipLevel src;
      src.width = prev.width;
      src.height = prev.height;
      src.texels.resize(static_cast<size_t>(prev.width) * static_cast<size_t>(prev.height));
      for (int y = 0; y < prev.height; ++y)
        for (int x = 0; x < prev.width; ++x)
          src.texels[static_cast<size_t>(y) * static_cast<size_t>(prev.width) +
                     static_cast<size_t>(x)] = prev.at(x, y);
      const MipLevel dst = blitLinear(src, size.x, size.y, TexelEncoding::Float32);
      ImageF img(size.x, size.y);
      for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x) img.set(x, y, dst.at(x, y));
      next.faces.push_back(std::move(img));
    }
    chain.push_back(std::move(next));
  }
  return chain;
}

glm::vec4 sampleEnvLod(const std::vector<EnvMap>& chain, glm::vec3 dir, float lod) {
  const int q = static_cast<int>(chain.size()) - 1;
  const float lambda = std::clamp(lod, 0.0f, float(q));
  const int dl = static_cast<int>(std::floor(lambda));
  const int dh = std::min(dl + 1, q);
  const float delta = lambda - float(dl);
  const glm::vec4 a = sampleEnv(chain[static_cast<size_t>(dl)], dir);
  if (delta == 0.0f) return a;
  return (1.0f - delta) * a + delta * sampleEnv(chain[static_cast<size_t>(dh)], dir);
}

EnvMap convertEnvLod(const EnvMap& in, EnvMapType to, int size, float lod,
                     const SphereFrame& frame) {
  if (lod <= 0.0f) return convertEnv(in, to, size, frame);
  if (size <= 0) throw std::invalid_argument("convertEnvLod: size must be positive");
  const std::vector<EnvMap> chain = envMipChain(in);
  EnvMap out;
  out.type = to;
  out.sphere = frame;
  const glm::ivec2 ext = envFaceExtent(to, size);
  for (int f = 0; f < envFaceCount(to); ++f) {
    ImageF img(ext.x, ext.y);
    for (int y = 0; y < ext.y; ++y)
      for (int x = 0; x < ext.x; ++x)
        img.set(x, y, sampleEnvLod(chain, envTexelDir(to, f, x, y, ext, frame), lod));
    out.faces.push_back(std::move(img));
  }
  return out;
}

}  // namespace moire::ref

#include "ref/lightmap_bake.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "core/error.hpp"
#include "core/splitmix.hpp"
#include "ref/bvh.hpp"
#include "ref/envmap.hpp"
#include "ref/parallel.hpp"

namespace moire::ref {

namespace {

constexpr float kPi = 3.14159265358979323846f;

// One SplitMix64 stream (core/splitmix.hpp) per texel, seeded from (seed, texel), so no texel's
// numbers depend on another's.

// One triangle of the baked material, in world space, with its UVs in texel units.
struct BakeTri {
  glm::vec3 p[3];
  glm::vec3 n[3];
  glm::dvec2 t[3];  // uv * size
};

// What a texel found: the triangle and the barycentrics of its point, and how far the texel
// centre is from the triangle in texels (0 inside).
struct TexelHit {
  int tri = -1;
  double dist = std::numeric_limits<double>::infinity();
  double b[3] = {0.0, 0.0, 0.0};
  bool strict = false;  // the centre lies strictly inside (for the overlap check)
};

// The point of segment ab closest to c, as the parameter s in [0, 1].
double closestOnSegment(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const glm::dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  if (len2 <= 0.0) return 0.0;
  return std::clamp(glm::dot(c - a, ab) / len2, 0.0, 1.0);
}

// Duff et al. 2017, "Building an Orthonormal Basis, Revisited": t, b with (t, b, n) orthonormal.
void basis(glm::vec3 n, glm::vec3& t, glm::vec3& b) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float bb = n.x * n.y * a;
  t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * bb, -sign * n.x);
  b = glm::vec3(bb, sign + n.y * n.y * a, -n.y);
}

std::string uvField(int mesh, int prim, int texcoord) {
  return "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(prim) +
         "].attributes.TEXCOORD_" + std::to_string(texcoord);
}

}  // namespace

glm::vec3 cosineHemisphere(float u1, float u2) {
  // Shirley & Chiu 1997, "A Low Distortion Map Between Disk and Square": the square [-1, 1]^2 to
  // the unit disk by concentric squares, area-preserving, so uniform (stratified) points stay
  // uniform (stratified) on the disk; Malley's method lifts them to a cosine-weighted hemisphere.
  const float a = 2.0f * u1 - 1.0f, b = 2.0f * u2 - 1.0f;
  float r = 0.0f, phi = 0.0f;
  if (a == 0.0f && b == 0.0f) {
    r = 0.0f;
  } else if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = (kPi / 4.0f) * (b / a);
  } else {
    r = b;
    phi = kPi / 2.0f - (kPi / 4.0f) * (a / b);
  }
  const float x = r * std::cos(phi), y = r * std::sin(phi);
  return glm::vec3(x, y, std::sqrt(std::max(0.0f, 1.0f - x * x - y * y)));
}

namespace {

// The baked material's name and its scene-file field, for the messages.
struct BakeNames {
  std::string mat, field;
};

BakeNames checkOptions(const Scene& scene, const BakeOptions& opt) {
  if (opt.material < 0 || opt.material >= static_cast<int>(scene.materials.size()))
    throw InputError(opt.file, "--material",
                     "material " + std::to_string(opt.material) +
                         " does not exist (the scene has " +
                         std::to_string(scene.materials.size()) + ")");
  BakeNames nm;
  nm.mat = scene.materials[static_cast<size_t>(opt.material)].name;
  nm.field = "materials." + (nm.mat.empty() ? std::to_string(opt.material) : nm.mat);
  if (opt.size < 1 || opt.size > 8192)
    throw InputError(opt.file, "--size", std::to_string(opt.size) + " is out of range [1, 8192]");
  if (opt.samples < 1 || opt.samples > 65536)
    throw InputError(opt.file, "--samples",
                     std::to_string(opt.samples) + " is out of range [1, 65536]");
  if (opt.texcoord != 0 && opt.texcoord != 1)
    throw InputError(opt.file, nm.field + ".lightmap.texcoord", "must be 0 or 1");
  if (opt.dilate < 0 || opt.dilate > 64)
    throw InputError(opt.file, "--dilate", std::to_string(opt.dilate) + " is out of range [0, 64]");
  return nm;
}

// Step 1: the material's triangles in world space, their UVs checked to lie in the unit square.
std::vector<BakeTri> gatherTriangles(const Scene& scene, const std::vector<DrawItem>& items,
                                     const BakeOptions& opt, const BakeNames& nm) {
  const double Nd = static_cast<double>(opt.size);
  std::vector<BakeTri> tris;
  for (const DrawItem& it : items) {
    const Primitive& prim =
        scene.meshes[static_cast<size_t>(it.mesh)].primitives[static_cast<size_t>(it.primitive)];
    if (prim.material != opt.material) continue;
    for (size_t i = 0; i + 2 < prim.indices.size(); i += 3) {
      BakeTri t;
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        const uint32_t idx = prim.indices[i + static_cast<size_t>(k)];
        if (idx >= prim.vertices.size()) {
          ok = false;
          break;
        }
        const Vertex& v = prim.vertices[idx];
        const glm::vec2 uv = opt.texcoord == 1 ? v.uv1 : v.uv0;
        if (!(uv.x >= 0.0f && uv.x <= 1.0f && uv.y >= 0.0f && uv.y <= 1.0f))
          throw InputError(opt.file, nm.field + ".lightmap",
                           "material \"" + nm.mat +
                               "\": " + uvField(it.mesh, it.primitive, opt.texcoord) + " vertex " +
                               std::to_string(idx) + " has uv (" + std::to_string(uv.x) + ", " +
                               std::to_string(uv.y) +
                               ") outside [0, 1]; a light map needs UVs inside the unit square");
        t.p[k] = glm::vec3(it.world * glm::vec4(v.position, 1.0f));
        t.n[k] = it.normalMatrix * v.normal;
        t.t[k] = glm::dvec2(uv) * Nd;
      }
      if (ok) tris.push_back(t);
    }
  }
  if (tris.empty())
    throw InputError(opt.file, nm.field,
                     "material \"" + nm.mat + "\" has no triangles in the scene to bake onto");
  return tris;
}

// What texel centre p finds of the UV triangle v (twice its signed area area2, its edge lengths
// len): inside, the barycentrics; outside, the closest point on an edge, or nothing beyond
// `dilate` texels.
std::optional<TexelHit> hitTexel(const glm::dvec2 (&v)[3], double area2, const double (&len)[3],
                                 glm::dvec2 p, int dilate) {
  // Barycentrics: l_k is the signed area opposite vertex k over the whole.
  double l[3];
  for (int k = 0; k < 3; ++k) {
    const glm::dvec2 e0 = v[(k + 1) % 3], e1 = v[(k + 2) % 3];
    l[k] = ((e1.x - e0.x) * (p.y - e0.y) - (e1.y - e0.y) * (p.x - e0.x)) / area2;
  }
  TexelHit h;
  if (l[0] >= 0.0 && l[1] >= 0.0 && l[2] >= 0.0) {
    h.dist = 0.0;
    h.b[0] = l[0];
    h.b[1] = l[1];
    h.b[2] = l[2];
    // Strictly inside: more than 1/1000 texel from every edge (l_k * area2 / |edge| is the
    // distance to edge k's line), so texels on a shared edge are not overlaps.
    h.strict = true;
    for (int k = 0; k < 3; ++k)
      if (l[k] * std::abs(area2) / len[k] <= 1e-3) h.strict = false;
    return h;
  }
  // Outside: the closest point is on one of the edges.
  for (int e = 0; e < 3; ++e) {
    const int i0 = e, i1 = (e + 1) % 3;
    const double s = closestOnSegment(v[i0], v[i1], p);
    const glm::dvec2 q = v[i0] + s * (v[i1] - v[i0]);
    const double d = glm::length(p - q);
    if (d < h.dist) {
      h.dist = d;
      h.b[0] = h.b[1] = h.b[2] = 0.0;
      h.b[i0] = 1.0 - s;
      h.b[i1] = s;
    }
  }
  if (h.dist > dilate) return std::nullopt;
  return h;
}

// Step 2: rasterize every triangle in UV space with dilation; overlaps are refused.
std::vector<TexelHit> rasterizeUv(const std::vector<BakeTri>& tris, const BakeOptions& opt,
                                  const BakeNames& nm, BakeResult& res) {
  const int N = opt.size;
  std::vector<TexelHit> texels(static_cast<size_t>(N) * static_cast<size_t>(N));
  for (size_t ti = 0; ti < tris.size(); ++ti) {
    const BakeTri& t = tris[ti];
    const glm::dvec2 a = t.t[0], b = t.t[1], c = t.t[2];
    const double area2 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    // A triangle with no area in UV space covers no texel (its neighbours' dilation fills in).
    if (std::abs(area2) < 1e-12) continue;
    ++res.triangles;
    const double lo_x = std::min({a.x, b.x, c.x}) - opt.dilate,
                 hi_x = std::max({a.x, b.x, c.x}) + opt.dilate;
    const double lo_y = std::min({a.y, b.y, c.y}) - opt.dilate,
                 hi_y = std::max({a.y, b.y, c.y}) + opt.dilate;
    const int x0 = std::max(0, static_cast<int>(std::floor(lo_x - 0.5))),
              x1 = std::min(N - 1, static_cast<int>(std::ceil(hi_x - 0.5)));
    const int y0 = std::max(0, static_cast<int>(std::floor(lo_y - 0.5))),
              y1 = std::min(N - 1, static_cast<int>(std::ceil(hi_y - 0.5)));
    // Edge lengths for the distance of the centre to each edge line, in texels.
    const glm::dvec2 v[3] = {a, b, c};
    double len[3];
    for (int e = 0; e < 3; ++e) len[e] = glm::length(v[(e + 2) % 3] - v[(e + 1) % 3]);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        std::optional<TexelHit> h = hitTexel(v, area2, len, {x + 0.5, y + 0.5}, opt.dilate);
        if (!h) continue;
        h->tri = static_cast<int>(ti);
        TexelHit& cur =
            texels[static_cast<size_t>(y) * static_cast<size_t>(N) + static_cast<size_t>(x)];
        if (h->strict && cur.strict)
          throw InputError(
              opt.file, nm.field + ".lightmap",
              "material \"" + nm.mat + "\": overlapping light-map UVs (TEXCOORD_" +
                  std::to_string(opt.texcoord) + "): triangles " + std::to_string(cur.tri) +
                  " and " + std::to_string(ti) + " both cover texel (" + std::to_string(x) + ", " +
                  std::to_string(y) + "); every surface point needs a texel of its own" +
                  " (an instanced mesh shares its UVs)");
        // The nearest triangle wins; ties keep the earlier one (triangle order is fixed).
        if (h->dist < cur.dist || (h->strict && !cur.strict)) cur = *h;
      }
  }
  if (res.triangles == 0)
    throw InputError(opt.file, nm.field + ".lightmap",
                     "material \"" + nm.mat + "\": no triangle has an area in TEXCOORD_" +
                         std::to_string(opt.texcoord) + " (does the mesh have that UV set?)");
  return texels;
}

// Step 3: per texel, stratified cosine-weighted rays from the surface point: unoccluded ones
// count 1 (AO, within maxDistance) or the sky / environment radiance they reach.
void traceTexels(const Scene& scene, const std::vector<DrawItem>& items,
                 const std::vector<BakeTri>& tris, const std::vector<TexelHit>& texels,
                 const BakeOptions& opt, BakeResult& res) {
  const int N = opt.size;
  const Bvh bvh(sceneTriangles(scene, items));
  const Aabb bounds = worldBounds(scene);
  const float diag = bounds.valid() ? glm::length(bounds.max - bounds.min) : 1.0f;
  res.maxDistance = opt.maxDistance > 0.0f ? opt.maxDistance : 0.25f * diag;
  // Ray origins leave the surface by a distance relative to the scene's size (float positions
  // carry about 2^-24 of the coordinates' magnitude; 1e-5 of the diagonal is well above that).
  const float eps = std::max(1e-5f * diag, 1e-7f);
  const int nx = std::max(1, static_cast<int>(std::lround(std::sqrt(opt.samples))));
  const int ny = (opt.samples + nx - 1) / nx;
  res.raysPerTexel = nx * ny;
  const bool ao = opt.mode == BakeMode::Ao;

  res.image = ImageF(N, N, glm::vec4(0.0f));
  for (const TexelHit& h : texels)
    if (h.tri >= 0) ++(h.dist == 0.0 ? res.covered : res.dilated);

  auto shadeTexel = [&](int x, int y) {
    const size_t idx = static_cast<size_t>(y) * static_cast<size_t>(N) + static_cast<size_t>(x);
    const TexelHit& h = texels[idx];
    if (h.tri < 0) return;
    const BakeTri& t = tris[static_cast<size_t>(h.tri)];
    const glm::vec3 p = static_cast<float>(h.b[0]) * t.p[0] + static_cast<float>(h.b[1]) * t.p[1] +
                        static_cast<float>(h.b[2]) * t.p[2];
    glm::vec3 n = static_cast<float>(h.b[0]) * t.n[0] + static_cast<float>(h.b[1]) * t.n[1] +
                  static_cast<float>(h.b[2]) * t.n[2];
    glm::vec3 ng = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
    const float ngLen = glm::length(ng);
    ng = ngLen > 0.0f ? ng / ngLen : glm::vec3(0.0f, 0.0f, 1.0f);
    const float nLen = glm::length(n);
    n = nLen > 0.0f ? n / nLen : ng;
    // The side the vertex normals face is the lit side.
    if (glm::dot(ng, n) < 0.0f) ng = -ng;
    const glm::vec3 origin = p + eps * ng;
    glm::vec3 tb, bb;
    basis(n, tb, bb);
    SplitMix64 rng{opt.seed * 0xD1B54A32D192ED03ull ^ (static_cast<uint64_t>(idx) + 1u)};
    glm::vec3 sum(0.0f);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const float u1 = (static_cast<float>(i) + rng.uniform()) / static_cast<float>(nx);
        const float u2 = (static_cast<float>(j) + rng.uniform()) / static_cast<float>(ny);
        const glm::vec3 l = cosineHemisphere(u1, u2);
        const glm::vec3 dir = l.x * tb + l.y * bb + l.z * n;
        Ray ray;
        ray.origin = origin;
        ray.dir = dir;
        ray.tMin = 0.0f;
        ray.tMax = ao ? res.maxDistance : std::numeric_limits<float>::infinity();
        if (bvh.anyHit(ray)) continue;
        if (ao)
          sum += glm::vec3(1.0f);
        else
          sum += opt.env ? opt.envIntensity * glm::vec3(sampleEnv(*opt.env, dir)) : opt.sky;
      }
    const glm::vec3 val = sum / static_cast<float>(nx * ny);
    res.image.set(x, y, glm::vec4(val, 1.0f));
  };

  int threads =
      opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, N);
  std::atomic<int> nextRow{0};
  runOnThreads(threads, [&] {
    for (int y = nextRow.fetch_add(1); y < N; y = nextRow.fetch_add(1))
      for (int x = 0; x < N; ++x) shadeTexel(x, y);
  });
}

}  // namespace

BakeResult bakeLightmap(const Scene& scene, const BakeOptions& opt) {
  const BakeNames nm = checkOptions(scene, opt);
  const std::vector<DrawItem> items = flatten(scene);
  const std::vector<BakeTri> tris = gatherTriangles(scene, items, opt, nm);
  BakeResult res;
  const std::vector<TexelHit> texels = rasterizeUv(tris, opt, nm, res);
  traceTexels(scene, items, tris, texels, opt, res);
  return res;
}

}  // namespace moire::ref

#include "ref/ibl_study.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>

#include "ref/envmap.hpp"
#include "ref/ibl.hpp"
#include "ref/parallel.hpp"
#include "ref/pbr.hpp"

namespace moire::ref {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Texel {
  glm::vec3 dir;
  glm::vec3 radianceOmega;  // L times the solid angle
};

// ref::cubeTexels with L w premultiplied in float, for the brute force's inner loop.
std::vector<Texel> texels(const EnvMap& cube) {
  std::vector<Texel> out;
  for (const CubeTexel& t : cubeTexels(cube))
    out.push_back({t.dir, glm::vec3(t.radiance) * float(t.omega)});
  return out;
}

glm::vec3 bruteForce(const std::vector<Texel>& ts, glm::vec3 c, float metallic, float roughness,
                     glm::vec3 n, glm::vec3 v) {
  // pbrShade returns pi f (n.l) times its light (pbr.cpp's scaling): a texel's term is that over
  // pi.
  PbrInputs in;
  in.baseColor = c;
  in.metallic = metallic;
  in.roughness = roughness;
  in.n = n;
  in.toEye = v;
  in.ambientRgb = glm::vec3(0.0f);
  glm::dvec3 sum(0.0);
  for (const Texel& t : ts) {
    if (glm::dot(n, t.dir) <= 0.0f) continue;
    in.toLight = t.dir;
    in.light = t.radianceOmega;
    sum += glm::dvec3(pbrShade(in));
  }
  return glm::vec3(sum / kPi);
}

// The visible hemisphere of a unit sphere, head-on (v = +z): per pixel inside the disk, n.
std::vector<glm::vec3> sphereNormals(int size) {
  std::vector<glm::vec3> ns;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float px = (2.0f * (float(x) + 0.5f) / float(size) - 1.0f);
      const float py = 1.0f - 2.0f * (float(y) + 0.5f) / float(size);
      const float r2 = px * px + py * py;
      if (r2 < 1.0f) ns.push_back({px, py, std::sqrt(1.0f - r2)});
    }
  return ns;
}

template <class F>
std::vector<glm::vec3> perNormal(const std::vector<glm::vec3>& ns, int threads, F f) {
  std::vector<glm::vec3> out(ns.size());
  std::atomic<size_t> next{0};
  runOnThreads(threads, [&] {
    for (size_t i = next++; i < ns.size(); i = next++) out[i] = f(ns[i]);
  });
  return out;
}

// RMS of |a - b| over the entries selected by `keep`, over the mean of b there.
template <class Keep>
double relRms(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b, Keep keep) {
  double se = 0.0, mean = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!keep(i)) continue;
    const glm::vec3 d = a[i] - b[i];
    se += glm::dot(d, d) / 3.0;
    mean += (b[i].x + b[i].y + b[i].z) / 3.0;
    ++n;
  }
  return n && mean > 0.0 ? std::sqrt(se / double(n)) / (mean / double(n)) : 0.0;
}

IblIrradianceRow irradianceRow(const IblMaps& m, const std::vector<Texel>& ts, int threads) {
  std::vector<glm::vec3> ns;
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x)
        ns.push_back(envTexelDir(EnvMapType::Cube, f, x, y, {32, 32}, {}));
  const auto truth = perNormal(ns, threads, [&](glm::vec3 n) {
    glm::dvec3 e(0.0);
    for (const Texel& t : ts)
      if (const float c = glm::dot(n, t.dir); c > 0.0f) e += glm::dvec3(t.radianceOmega * c);
    return glm::vec3(e);
  });
  std::vector<glm::vec3> sh(ns.size()), cube(ns.size());
  for (size_t i = 0; i < ns.size(); ++i) {
    sh[i] = shIrradiance(m.sh, ns[i]);
    cube[i] = glm::vec3(sampleEnv(m.irradiance, ns[i]));
  }
  IblIrradianceRow r;
  const auto all = [](size_t) { return true; };
  r.sh9 = relRms(sh, truth, all);
  r.cube = relRms(cube, truth, all);
  double meanTruth = 0.0;
  for (const glm::vec3& t : truth) meanTruth += (t.x + t.y + t.z) / 3.0;
  meanTruth /= double(truth.size());
  for (size_t i = 0; i < ns.size(); ++i) {
    r.sh9Max = std::max(r.sh9Max, double(glm::length(sh[i] - truth[i])) / meanTruth);
    r.cubeMax = std::max(r.cubeMax, double(glm::length(cube[i] - truth[i])) / meanTruth);
  }
  return r;
}

}  // namespace

glm::vec3 iblBruteForce(const EnvMap& cube, glm::vec3 baseColor, float metallic, float roughness,
                        glm::vec3 n, glm::vec3 v) {
  return bruteForce(texels(cube), baseColor, metallic, roughness, n, v);
}

IblStudyResult runIblStudy(const EnvMap& env, const std::string& name, const IblStudyOptions& o) {
  IblStudyResult res;
  res.map = name;
  const auto t0 = std::chrono::steady_clock::now();
  const IblMaps m = bakeIbl(env, o.bake, o.threads);
  res.bakeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  IblSettings conv = o.bake;
  conv.specularSamples = o.convergedSamples;
  conv.lutSamples = std::max(conv.lutSamples, o.convergedSamples);
  const IblMaps mc = bakeIbl(env, conv, o.threads);
  // The truth integrates the bake's own source cube (the map as both paths resample it), level 0;
  // level 1 (half the resolution) estimates its own error.
  const std::vector<Texel> fine = texels(m.source[0]), coarse = texels(m.source[1]);
  res.irradiance = irradianceRow(m, fine, o.threads);
  const std::vector<glm::vec3> ns = sphereNormals(o.size);
  const glm::vec3 v(0.0f, 0.0f, 1.0f);
  IblSettings cubeMode = o.bake;
  cubeMode.irradiance = IrradianceMode::Cube;
  for (const IblStudyMaterial& mat : o.materials)
    for (float r : o.roughness) {
      IblStudyCell c;
      c.material = mat.name;
      c.roughness = r;
      const auto truth = perNormal(ns, o.threads, [&](glm::vec3 n) {
        return bruteForce(fine, mat.baseColor, mat.metallic, r, n, v);
      });
      const auto own = perNormal(ns, o.threads, [&](glm::vec3 n) {
        return bruteForce(coarse, mat.baseColor, mat.metallic, r, n, v);
      });
      const auto est = [&](const IblMaps& maps, const IblSettings& s) {
        return perNormal(ns, 1, [&](glm::vec3 n) {
          return iblAmbient(maps, s, mat.baseColor, mat.metallic, r, n, v);
        });
      };
      const auto all = [](size_t) { return true; };
      c.truthOwn = relRms(own, truth, all);
      c.ibl = relRms(est(m, o.bake), truth, all);
      c.iblCube = relRms(est(m, cubeMode), truth, all);
      const auto conv2 = est(mc, conv);
      c.converged = relRms(conv2, truth, all);
      c.convergedRim = relRms(conv2, truth, [&](size_t i) { return ns[i].z < 0.3f; });
      c.convergedCentre = relRms(conv2, truth, [&](size_t i) { return ns[i].z >= 0.7f; });
      res.cells.push_back(c);
    }
  return res;
}

}  // namespace moire::ref

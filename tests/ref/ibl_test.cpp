// Image-based lighting's bake on the CPU reference (ref/ibl.hpp) against closed forms that do not
// come from the code under test: the sphere's 4 pi, the irradiance of a constant and of a linear
// radiance, the furnace test of the prefilter, and the split-sum table against a brute-force
// quadrature of the BRDF over the hemisphere.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "ref/envmap.hpp"
#include "ref/ibl.hpp"
#include "ref/pbr.hpp"

using namespace moire;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A cube map whose texels hold f(direction of the texel centre).
template <class F>
EnvMap cubeOf(int size, F f) {
  EnvMap m;
  m.type = EnvMapType::Cube;
  for (int face = 0; face < 6; ++face) {
    ImageF img(size, size);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        img.set(
            x, y,
            glm::vec4(f(ref::envTexelDir(EnvMapType::Cube, face, x, y, {size, size}, {})), 1.0f));
    m.faces.push_back(img);
  }
  return m;
}

IblSettings small() {
  IblSettings s;
  s.sourceSize = 16;
  s.irradianceSize = 8;
  s.specularSize = 16;
  s.specularSamples = 64;
  s.lutSize = 8;
  s.lutSamples = 64;
  return s;
}

}  // namespace

TEST(Ibl, CubeTexelSolidAnglesSumToTheSphere) {
  for (int n : {1, 3, 16}) {
    double sum = 0.0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) sum += ref::cubeTexelSolidAngle(x, y, n);
    EXPECT_NEAR(6.0 * sum, 4.0 * kPi, 1e-12) << n;
  }
}

TEST(Ibl, ConstantRadianceIsLitByPiTimesItself) {
  // E = integral of L max(0, n.w) dw = pi L for constant L; the prefilter of a constant is it.
  const glm::vec3 c(0.25f, 1.0f, 4.0f);
  const IblMaps m = ref::bakeIbl(cubeOf(16, [&](glm::vec3) { return c; }), small(), 2);
  for (const ImageF& f : m.irradiance.faces)
    for (int i = 0; i < f.width * f.height; ++i)
      // The cube's quadrature (midpoint rule over 6 x 8^2 texels with exact solid angles): the
      // clamped cosine's kink at the horizon cuts texels, up to 5.2e-4 measured.
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(f.pixels[size_t(4 * i + k)], kPi * c[k], 1e-3 * kPi * c[k]);
  for (glm::vec3 n : {glm::vec3(0, 1, 0), glm::normalize(glm::vec3(1, -2, 3))}) {
    const glm::vec3 e = ref::shIrradiance(m.sh, n);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(e[k], kPi * c[k], 1e-4 * c[k]);
  }
  for (const EnvMap& level : m.specular)
    for (const ImageF& f : level.faces)
      for (int i = 0; i < f.width * f.height; ++i)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.pixels[size_t(4 * i + k)], c[k], 1e-5 * c[k]);
}

TEST(Ibl, LinearRadianceHasTheClosedFormIrradiance) {
  // L(w) = 1 + w.y: E(n) = pi + (2 pi / 3) n.y (the integral of w max(0, n.w) dw is
  // (2 pi / 3) n). Band 1 is exact in SH9; the cube (16^2 faces, its quadrature on the 16^2
  // source level, read bilinearly) within 0.3 % of the largest irradiance, pi + 2 pi / 3 (0.16 %
  // measured: the midpoint rule over each texel and the bilinear read between texel centres).
  const EnvMap env = cubeOf(16, [](glm::vec3 d) { return glm::vec3(1.0f + d.y); });
  IblSettings s = small();
  s.irradianceSize = 16;
  const IblMaps m = ref::bakeIbl(env, s, 2);
  const double kMax = kPi + 2.0 * kPi / 3.0;
  for (glm::vec3 n : {glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), glm::normalize(glm::vec3(1, 1, 1)),
                      glm::normalize(glm::vec3(-2, 0.5f, 1))}) {
    const double want = kPi + 2.0 * kPi / 3.0 * n.y;
    EXPECT_NEAR(ref::shIrradiance(m.sh, n).x, want, 1e-3 * want) << n.y;
    EXPECT_NEAR(ref::sampleEnv(m.irradiance, n).x, want, 3e-3 * kMax) << n.y;
  }
}

TEST(Ibl, BrdfLutMatchesABruteForceHemisphereIntegral) {
  // The split sum's second factor: A + B = integral of f cos for F0 = 1 and B for F0 = 0, and the
  // diffuse Fresnel weight = integral of (1 - F_dielectric) cos / pi, here
  // by a 1024 x 2048 midpoint rule in (theta, phi) over moire's BRDF (ref::ggxD, ref::smithV).
  const int size = 4;
  const ImageF lut = ref::bakeBrdfLut(size, 8192, 2);
  for (int yi : {1, 3})
    for (int xi : {1, 3}) {
      const float nv = float(xi) / (size - 1), r = float(yi) / (size - 1);  // bakeBrdfLut's texels
      const float alpha = std::max(r * r, 1e-3f);
      const glm::vec3 v(std::sqrt(1.0f - nv * nv), 0.0f, nv);
      const int nt = 1024, np = 2048;
      double a1 = 0.0, b = 0.0, diffuse = 0.0;
      for (int i = 0; i < nt; ++i)
        for (int j = 0; j < np; ++j) {
          const double t = (i + 0.5) * (kPi / 2) / nt, p = (j + 0.5) * 2 * kPi / np;
          const glm::vec3 l(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)),
                            float(std::cos(t)));
          const glm::vec3 h = glm::normalize(l + v);
          const float vh = glm::dot(v, h);
          const double f =
              double(ref::ggxD(alpha, h.z)) * ref::smithV(alpha, l.z, nv, glm::dot(h, l), vh) * l.z;
          const double dw = std::sin(t) * (kPi / 2 / nt) * (2 * kPi / np);
          const double fc = std::pow(1.0 - vh, 5.0);
          a1 += f * dw;
          b += f * fc * dw;
          diffuse += (1.0 - (0.04 + 0.96 * fc)) * l.z / kPi * dw;
        }
      const glm::vec4 got = lut.at(xi, yi);
      // 8192 Hammersley samples against the quadrature: within 1 % (the rougher lobes' tails
      // are what the importance sampling resolves least well).
      EXPECT_NEAR(got.x + got.y, a1, 0.01 * a1) << nv << " " << r;
      EXPECT_NEAR(got.y, b, 0.01 * a1) << nv << " " << r;
      // The diffuse Fresnel weight: cosine-weighted, smooth in l: within 0.2 %.
      EXPECT_NEAR(got.z, diffuse, 2e-3 * diffuse) << nv << " " << r;
    }
}

TEST(Ibl, RotationTurnsTheEnvironmentAboutY) {
  // A lobe of light around +x; the environment turned by +90 degrees about +y (right-handed:
  // +x goes to -z) lights a -z-facing surface as the unturned one lights a +x-facing one.
  const EnvMap env =
      cubeOf(16, [](glm::vec3 d) { return glm::vec3(std::pow(std::max(d.x, 0.0f), 8.0f)); });
  IblSettings s = small();
  s.irradiance = IrradianceMode::Cube;
  const IblMaps m = ref::bakeIbl(env, s, 2);
  const glm::vec3 white(1.0f);
  const glm::vec3 plusX = ref::iblAmbient(m, s, white, 0.0f, 1.0f, {1, 0, 0}, {1, 0, 0});
  s.rotationDeg = 90.0f;
  const glm::vec3 minusZ = ref::iblAmbient(m, s, white, 0.0f, 1.0f, {0, 0, -1}, {0, 0, -1});
  const glm::vec3 plusZ = ref::iblAmbient(m, s, white, 0.0f, 1.0f, {0, 0, 1}, {0, 0, 1});
  EXPECT_NEAR(minusZ.x, plusX.x, 1e-4 * plusX.x);
  EXPECT_LT(plusZ.x, 0.05f * plusX.x);  // the far side is dark
}

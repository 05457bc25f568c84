// Projection mappings (docs/techniques/projection-mappings.md): each mapping function of
// src/ref/mapping.cpp and the shared proxy of core resolveMapping against points whose texture
// coordinate follows from the definitions in docs/techniques/projection-mappings.md by hand; the
// seam-wrapped derivative; the heat map's ramp and per-triangle values (hand-computed Jacobians).
#include <cmath>

#include <gtest/gtest.h>

#include "core/distortion_field.hpp"
#include "core/mapping.hpp"
#include "core/scene.hpp"
#include "ref/mapping.hpp"

namespace moire {
namespace {

constexpr float kEps = 1e-5f;  // float32 rounding of the few operations per point

const Aabb kUnitBox{glm::vec3(-1.0f), glm::vec3(1.0f)};  // extents 2 along every axis

glm::vec2 at(const ResolvedMapping& r, glm::vec3 p, glm::vec3 n = glm::vec3(0, 0, 1)) {
  return ref::mapPoint(r, p, n).uv;
}

#define EXPECT_UV(actual, u, v)              \
  do {                                       \
    const glm::vec2 a_ = (actual);           \
    EXPECT_NEAR(a_.x, (u), kEps) << #actual; \
    EXPECT_NEAR(a_.y, (v), kEps) << #actual; \
  } while (0)

TEST(Mapping, ProxyFrameIsRightHandedAndPicksTheLeastAlignedAxis) {
  glm::vec3 u, v, a;
  proxyFrame({0, 0, 1}, u, v, a);  // least aligned with z: x (tie with y goes to x)
  EXPECT_EQ(u, glm::vec3(1, 0, 0));
  EXPECT_EQ(v, glm::vec3(0, 1, 0));
  proxyFrame({0, 2, 0}, u, v, a);  // y: U = x, V = y cross x = -z
  EXPECT_EQ(a, glm::vec3(0, 1, 0));
  EXPECT_EQ(u, glm::vec3(1, 0, 0));
  EXPECT_EQ(v, glm::vec3(0, 0, -1));
  proxyFrame({1, 0, 0}, u, v, a);  // x: U = y (tie with z), V = x cross y = z
  EXPECT_EQ(u, glm::vec3(0, 1, 0));
  EXPECT_EQ(v, glm::vec3(0, 0, 1));
}

TEST(Mapping, PlanarFillsTheBoundsOnceUpright) {
  MappingSettings m;
  m.type = MappingType::Planar;  // axis absent: +z, so uv = (0.5 + x/2, 0.5 - y/2)
  const ResolvedMapping r = resolveMapping(m, kUnitBox, glm::mat4(1.0f));
  EXPECT_UV(at(r, {0, 0, 0.7f}), 0.5f, 0.5f);
  EXPECT_UV(at(r, {1, 1, -1}), 1.0f, 0.0f);  // top right of the box seen from +z: u 1, v 0
  EXPECT_UV(at(r, {-1, -1, 1}), 0.0f, 1.0f);
  EXPECT_UV(at(r, {0.5f, -0.5f, 0}), 0.75f, 0.75f);
  // Explicit origin, size and repeat: d = p - (1, 0, 0), u = (0.5 + d.x / 4) * 2.
  m.origin = glm::vec3(1, 0, 0);
  m.size = glm::vec3(4, 1, 1);
  m.repeat = glm::vec2(2, 1);
  const ResolvedMapping r2 = resolveMapping(m, kUnitBox, glm::mat4(1.0f));
  EXPECT_UV(at(r2, {3, 0.25f, 0}), 2.0f, 0.25f);
  // Along y (a floor seen from above, -z up on screen): U = x, V = -z.
  m = MappingSettings{};
  m.type = MappingType::Planar;
  m.axis = glm::vec3(0, 1, 0);
  const ResolvedMapping r3 = resolveMapping(m, kUnitBox, glm::mat4(1.0f));
  EXPECT_UV(at(r3, {1, 0, -1}), 1.0f, 0.0f);
}

TEST(Mapping, CylinderAngleAndHeight) {
  MappingSettings m;
  m.type = MappingType::Cylinder;  // axis +y: U = x, V = -z; height 2
  const ResolvedMapping r = resolveMapping(m, kUnitBox, glm::mat4(1.0f));
  EXPECT_FLOAT_EQ(r.uPeriod, 1.0f);
  // Front (+z): angle atan2(-1, 0) = -pi/2 -> u 0.25; top v 0, bottom v 1.
  EXPECT_UV(at(r, {0, 1, 1}), 0.25f, 0.0f);
  EXPECT_UV(at(r, {1, 0, 0}), 0.5f, 0.5f);     // +x: angle 0
  EXPECT_UV(at(r, {0, -1, -1}), 0.75f, 1.0f);  // back: angle +pi/2
  // Radius does not matter, only the angle.
  EXPECT_UV(at(r, {0.2f, 0, 0.2f}), 0.375f, 0.5f);  // angle -pi/4
  // The seam (-x): u = 1 from above (angle +pi), 0 from below (-pi).
  EXPECT_NEAR(at(r, {-1, 0, -1e-4f}).x, 1.0f, 1e-4f);
  EXPECT_NEAR(at(r, {-1, 0, 1e-4f}).x, 0.0f, 1e-4f);
}

TEST(Mapping, SphereLongitudeAndLatitude) {
  MappingSettings m;
  m.type = MappingType::Sphere;
  m.repeat = glm::vec2(2, 1);
  const ResolvedMapping r = resolveMapping(m, kUnitBox, glm::mat4(1.0f));
  EXPECT_FLOAT_EQ(r.uPeriod, 2.0f);
  EXPECT_NEAR(at(r, {0, 1, 0}).y, 0.0f, kEps);   // north pole
  EXPECT_NEAR(at(r, {0, -3, 0}).y, 1.0f, kEps);  // south pole, any radius
  EXPECT_UV(at(r, {0, 0, 1}), 0.5f, 0.5f);       // front: u 0.25 * 2
  // 45 degrees above the equator on +x: colatitude pi/4 -> v 0.25.
  EXPECT_UV(at(r, {1, 1, 0}), 1.0f, 0.25f);
  EXPECT_UV(at(r, {0, 0, 0}), 1.0f, 0.0f);  // the centre: no NaN (atan2(0, 0) = 0, v 0)
}

TEST(Mapping, CubeFacesFromTheNormalsMajorAxis) {
  EXPECT_EQ(ref::cubeFace({1, 0.2f, -0.3f}), 0);
  EXPECT_EQ(ref::cubeFace({-2, 1, 1}), 1);
  EXPECT_EQ(ref::cubeFace({0.1f, 0.9f, 0}), 2);
  EXPECT_EQ(ref::cubeFace({0, -1, 0.5f}), 3);
  EXPECT_EQ(ref::cubeFace({0, 0, 1}), 4);
  EXPECT_EQ(ref::cubeFace({0.3f, 0.3f, -1}), 5);
  EXPECT_EQ(ref::cubeFace({1, 1, 0}), 0);   // tie x / y: x
  EXPECT_EQ(ref::cubeFace({0, -1, 1}), 3);  // tie y / z: y
  MappingSettings m;
  m.type = MappingType::Cube;
  const Aabb box{glm::vec3(0, 0, 0), glm::vec3(2, 4, 2)};  // centre (1, 2, 1), half (1, 2, 1)
  const ResolvedMapping r = resolveMapping(m, box, glm::mat4(1.0f));
  // p' = ((x-1)/1, (y-2)/2, (z-1)/1). Spec table: +z face sc = x, tc = -y.
  EXPECT_UV(at(r, {1.5f, 3, 2}, {0, 0, 1}), 0.75f, 0.25f);
  EXPECT_UV(at(r, {1.5f, 3, 2}, {1, 0, 0.5f}), 0.0f, 0.25f);    // +x: sc = -z' = -1, tc = -y'
  EXPECT_UV(at(r, {0, 3, 1.5f}, {-1, 0, 0}), 0.75f, 0.25f);     // -x: sc = z', tc = -y'
  EXPECT_UV(at(r, {1.5f, 4, 0.5f}, {0, 1, 0}), 0.75f, 0.25f);   // +y: sc = x', tc = z'
  EXPECT_UV(at(r, {1.5f, 0, 0.5f}, {0, -1, 0}), 0.75f, 0.75f);  // -y: sc = x', tc = -z'
  EXPECT_UV(at(r, {1.5f, 3, 0}, {0, 0, -1}), 0.25f, 0.25f);     // -z: sc = -x', tc = -y'
}

TEST(Mapping, CubeDerivativeIsTheFacesProjection) {
  MappingSettings m;
  m.type = MappingType::Cube;
  m.repeat = glm::vec2(2.0f, 1.0f);
  const ResolvedMapping r = resolveMapping(m, kUnitBox, glm::mat4(1.0f));
  // +z face: (sc, tc) = (x, -y), halved, times the repeat.
  const glm::vec2 d = ref::cubeDerivative(r, 4, {0.2f, 0.4f, 0.3f});
  EXPECT_NEAR(d.x, 0.2f, 1e-6f);
  EXPECT_NEAR(d.y, -0.2f, 1e-6f);
  // Equal to the difference of two mapped points on one face (the map is linear there) ...
  const glm::vec2 a = at(r, {0.1f, 0.1f, 1}), b = at(r, {0.3f, 0.5f, 1});
  const glm::vec2 e = ref::cubeDerivative(r, 4, {0.2f, 0.4f, 0.0f});
  EXPECT_NEAR(b.x - a.x, e.x, 1e-6f);
  EXPECT_NEAR(b.y - a.y, e.y, 1e-6f);
  // ... and small where the plain difference jumps: +z to +x across the edge x = z = 1.
  const glm::vec2 p = at(r, {0.99f, 0, 1}, {0.4f, 0, 1}), q = at(r, {1, 0, 0.99f}, {1, 0, 0.4f});
  EXPECT_GT(std::abs(q.x - p.x), 1.5f);  // 1.99 -> 0.01: the face change
  EXPECT_LT(std::abs(ref::cubeDerivative(r, 4, {0.01f, 0, -0.01f}).x), 0.02f);
}

TEST(Mapping, ProjectiveLikeASlideProjector) {
  MappingSettings m;
  m.type = MappingType::Projective;
  m.projector.position = glm::vec3(0, 0, 5);
  m.projector.target = glm::vec3(0);
  m.projector.fovDegrees = 90.0f;  // tan 45 = 1: the frustum is +-5 wide at the origin
  m.projector.aspect = 2.0f;       // and +-10 across
  const ResolvedMapping r = resolveMapping(m, kUnitBox, glm::mat4(1.0f));
  const ref::MappedUv c = ref::mapPoint(r, {0, 0, 0}, {0, 0, 1});
  EXPECT_TRUE(c.inside);
  EXPECT_UV(c.uv, 0.5f, 0.5f);
  // Up in the world is up in the slide: v = 0.25 above the centre (v runs down the image).
  const ref::MappedUv a = ref::mapPoint(r, {5, 2.5f, 0}, {0, 0, 1});
  EXPECT_TRUE(a.inside);
  EXPECT_UV(a.uv, 0.75f, 0.25f);
  // Twice as far, twice as wide (the perspective divide).
  EXPECT_UV(ref::mapPoint(r, {10, 5, -5}, {0, 0, 1}).uv, 0.75f, 0.25f);
  EXPECT_FALSE(ref::mapPoint(r, {0, 0, 6}, {0, 0, 1}).inside);     // behind
  EXPECT_FALSE(ref::mapPoint(r, {0, 5.5f, 0}, {0, 0, 1}).inside);  // above the frustum
  EXPECT_FALSE(ref::mapPoint(r, {10.5f, 0, 0}, {0, 0, 1}).inside);
  // The item's world transform is applied: an object moved by +x 5 maps its origin to u 0.75.
  glm::mat4 world(1.0f);
  world[3] = glm::vec4(5, 0, 0, 1);
  const ResolvedMapping rw = resolveMapping(m, kUnitBox, world);
  EXPECT_UV(ref::mapPoint(rw, {0, 0, 0}, {0, 0, 1}).uv, 0.75f, 0.5f);
}

TEST(Mapping, WrappedDerivativeAtTheSeam) {
  // A quad straddling the seam: u goes 0.99 -> 0.01, the raw difference -0.98, wrapped +0.02.
  EXPECT_NEAR(ref::wrapDerivative({0.01f - 0.99f, 0.1f}, 1.0f).x, 0.02f, 1e-6f);
  EXPECT_NEAR(ref::wrapDerivative({0.01f - 0.99f, 0.1f}, 1.0f).y, 0.1f, 0.0f);
  EXPECT_NEAR(ref::wrapDerivative({0.3f, 0}, 1.0f).x, 0.3f, 0.0f);    // no seam: unchanged
  EXPECT_NEAR(ref::wrapDerivative({1.9f, 0}, 2.0f).x, -0.1f, 1e-6f);  // repeat 2: period 2
  EXPECT_NEAR(ref::wrapDerivative({0.9f, 0}, 0.0f).x, 0.9f, 0.0f);    // planar: no period
}

TEST(DistortionField, RampStops) {
  const glm::vec3 blue(0.05f, 0.1f, 0.6f), red(0.85f, 0.05f, 0.05f);
  EXPECT_EQ(ref::distortionColour(0.0f), blue);
  // The top stop comes from a + (b - a) * 1: within float rounding of red.
  for (float v : {2.0f, 50.0f})
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(ref::distortionColour(v)[c], red[c], 1e-6f);
  EXPECT_EQ(ref::distortionColour(-1.0f), glm::vec3(1, 0, 1));
  // 1 doubling = x 0.5: halfway between green (0.1, 0.7, 0.2) and yellow (0.95, 0.9, 0.1).
  const glm::vec3 mid = ref::distortionColour(1.0f);
  EXPECT_NEAR(mid.r, 0.525f, 1e-6f);
  EXPECT_NEAR(mid.g, 0.8f, 1e-6f);
  EXPECT_NEAR(mid.b, 0.15f, 1e-6f);
}

Primitive triangles(const std::vector<glm::vec3>& pos, const std::vector<glm::vec2>& uv) {
  Primitive p;
  for (size_t i = 0; i < pos.size(); ++i) {
    Vertex v;
    v.position = pos[i];
    v.uv0 = uv[i];
    v.uv1 = uv[i] * 2.0f;  // a uniform scale: no distortion on either set
    p.vertices.push_back(v);
    p.indices.push_back(static_cast<uint32_t>(i));
  }
  return p;
}

TEST(DistortionField, HandComputedStretch) {
  // One triangle stretched by diag(2, 1): after Sander's normalisation Gamma gamma = 1 and
  // Gamma / gamma = 2, so Gamma = sqrt 2, gamma = 1/sqrt 2: angle log2 2 = 1, area 0,
  // L2 log2 sqrt(1.25), Linf log2 sqrt 2 = 0.5.
  const Primitive p = triangles({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}}, {{0, 0}, {1, 0}, {0, 1}});
  EXPECT_NEAR(distortionField(p, 0, DebugView::DistortionAngle)[0], 1.0f, 1e-6f);
  EXPECT_NEAR(distortionField(p, 0, DebugView::DistortionArea)[0], 0.0f, 1e-6f);
  EXPECT_NEAR(distortionField(p, 0, DebugView::StretchL2)[0], 0.5 * std::log2(1.25), 1e-6);
  EXPECT_NEAR(distortionField(p, 0, DebugView::StretchLinf)[0], 0.5f, 1e-6f);
  EXPECT_TRUE(distortionField(p, 0, DebugView::None).empty());
  // TEXCOORD_1 = 2 TEXCOORD_0: a global scale, which the normalisation removes: the same values.
  EXPECT_NEAR(distortionField(p, 1, DebugView::DistortionAngle)[0], 1.0f, 1e-6f);
}

TEST(DistortionField, AreaShareAndFlippedTriangle) {
  // Two triangles of equal surface area; the second gets 3 times the texture area of the first:
  // shares 1/4 and 3/4 of the texture for 1/2 each of the surface -> |log2| of 1/2 and 3/2.
  const Primitive p =
      triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {3, 0, 0}, {2, 1, 0}},
                {{0, 0}, {1, 0}, {0, 1}, {2, 0}, {2 + std::sqrt(3.0f), 0}, {2, std::sqrt(3.0f)}});
  const std::vector<float> a = distortionField(p, 0, DebugView::DistortionArea);
  EXPECT_NEAR(a[0], 1.0f, 1e-5f);
  EXPECT_NEAR(a[1], std::log2(1.5f), 1e-5f);
  // Mirror the first triangle's texture: flipped against the primitive's dominant winding.
  Primitive f = p;
  f.vertices[1].uv0 = {-1, 0};
  EXPECT_EQ(distortionField(f, 0, DebugView::DistortionAngle)[0], kDistortionInvalid);
  EXPECT_NEAR(distortionField(f, 0, DebugView::DistortionAngle)[1], 0.0f, 1e-5f);
}

}  // namespace
}  // namespace moire

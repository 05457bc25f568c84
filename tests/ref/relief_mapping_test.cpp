// The reference's relief march (ref/relief_mapping.hpp) against hand-derived answers: a flat
// height field at a known depth, seen at 45 degrees, is hit where the ray's depth equals it
// (both methods), the hit's world position lies that far along the view ray, and a ridge
// between the hit and a low light shadows it while the same light from the other side does not.
#include <cmath>

#include <gtest/gtest.h>

#include "ref/mip.hpp"
#include "ref/relief_mapping.hpp"

namespace moire::ref {
namespace {

// A 16 x 16 UNORM height image from a function of the texel column.
MipChain heights(float (*h)(int x)) {
  Image img;
  img.width = img.height = 16;
  img.format = PixelFormat::RGBA8_UNORM;
  img.data.resize(16 * 16 * 4);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const auto v = static_cast<uint8_t>(std::lround(h(x) * 255.0f));
      uint8_t* p = &img.data[static_cast<size_t>(y * 16 + x) * 4];
      p[0] = p[1] = p[2] = v;
      p[3] = 255;
    }
  return buildMipChain(img, false);
}

SamplerDesc clampLinear() {
  SamplerDesc s;
  s.addressModeU = s.addressModeV = AddressMode::ClampToEdge;
  return s;
}

TEST(RefRelief, FlatFieldIsHitAtItsDepth) {
  // Height 51/255 = 0.2: depth 0.8 below the surface.
  const MipChain chain = heights([](int) { return 0.2f; });
  for (ReliefMethod m : {ReliefMethod::Relief, ReliefMethod::Pom}) {
    ReliefMapping r;
    r.method = m;
    r.scale = 0.1f;
    r.linearSteps = 10;
    ReliefInputs in;
    in.uv = {0.5f, 0.5f};
    in.position = {0, 0, 0};
    in.normal = {0, 0, 1};
    in.tangent = {1, 0, 0};
    in.toEye = glm::normalize(glm::vec3(1, 0, 1));  // 45 degrees, leaning toward +u
    const ReliefHit h = marchRelief(r, chain, clampLinear(), 2.0f, in);
    const float depth = 1.0f - 51.0f / 255.0f;
    // Into the surface the ray moves toward -u: depth x scale x (v.x / v.z = 1) texture units.
    EXPECT_NEAR(h.uv.x, 0.5f - depth * 0.1f, 2e-3f) << toString(m);
    EXPECT_NEAR(h.uv.y, 0.5f, 1e-6f);
    // depth x scale x worldPerUv below the plane, along the ray: that over cos 45 from the point.
    const float along = depth * 0.1f * 2.0f / std::sqrt(0.5f);
    EXPECT_NEAR(glm::length(h.position), along, 4e-3f) << toString(m);
    EXPECT_NEAR(h.position.z, -depth * 0.1f * 2.0f, 4e-3f);
    EXPECT_NEAR(h.normal.z, 1.0f, 1e-5f);  // a flat field's normal is the surface's
    EXPECT_FALSE(h.outside);
  }
}

TEST(RefRelief, RidgeShadowsTowardTheLightOnly) {
  // Low (0) for u < 0.6, a full-height ridge beyond.
  const MipChain chain = heights([](int x) { return x >= 10 ? 1.0f : 0.0f; });
  ReliefMapping r;
  r.method = ReliefMethod::Relief;
  r.scale = 0.2f;
  r.linearSteps = 32;
  r.shadow = true;
  ReliefInputs in;
  in.uv = {0.4f, 0.5f};
  in.normal = {0, 0, 1};
  in.tangent = {1, 0, 0};
  in.toEye = {0, 0, 1};  // straight down onto the low floor: the hit is at (0.4, 0.5), depth 1
  in.toLight = glm::normalize(glm::vec3(1, 0, 0.5f));  // low, from +u: the ridge is in the way
  EXPECT_EQ(marchRelief(r, chain, clampLinear(), 1.0f, in).shadow, 0.0f);
  in.toLight = glm::normalize(glm::vec3(-1, 0, 0.5f));  // from -u: open floor
  EXPECT_EQ(marchRelief(r, chain, clampLinear(), 1.0f, in).shadow, 1.0f);
  // A ray that leaves the texture domain is flagged (silhouette).
  in.uv = {0.99f, 0.5f};
  in.toEye = glm::normalize(glm::vec3(-1, 0, 0.05f));  // grazing, marching toward +u
  const MipChain low = heights([](int) { return 0.0f; });
  EXPECT_TRUE(marchRelief(r, low, clampLinear(), 1.0f, in).outside);
}

}  // namespace
}  // namespace moire::ref

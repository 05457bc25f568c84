#include "ref/ray_scene.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "ref/sampler.hpp"

namespace moire::ref {

namespace {

// BLEND layers a ray composites before it stops; the hit after the last is shaded as if opaque.
constexpr int kMaxBlendLayers = 8;

TexelEncoding encodingOf(const Image& img, bool srgb) {
  if (img.format == PixelFormat::RGBA32_SFLOAT) return TexelEncoding::Float32;
  return srgb ? TexelEncoding::Srgb8 : TexelEncoding::Unorm8;
}

}  // namespace

RayScene::RayScene(const Scene& scene, const RenderSettings& settings,
                   const std::function<bool(int draw)>& include)
    : scene_(scene), items_(flatten(scene)) {
  bvh_ = Bvh(sceneTriangles(scene, items_, include));
  lightOn_ = settings.light.enabled;
  const glm::vec3 d = settings.light.direction;
  toLight_ = glm::length(d) > 0.0f ? -glm::normalize(d) : glm::vec3(0.0f);
  lightColor_ = settings.light.intensity * settings.light.color;
  ambient_ = settings.light.ambient;
  // Level 0 of every base-colour texture, decoded as the rasterizer's chain decodes it
  // (buildMipChain's level 0: makeLevel of the stored bytes).
  std::vector<int> used;
  for (const Material& m : scene.materials)
    for (const TextureRef* r : {&m.baseColorTexture, &m.emissiveTexture})
      if (r->valid()) used.push_back(r->texture);
  for (const int t : used) {
    if (t >= static_cast<int>(scene.textures.size())) continue;
    const Texture& tex = scene.textures[t];
    if (tex.image < 0 || tex.image >= static_cast<int>(scene.images.size())) continue;
    const auto key = std::make_pair(tex.image, tex.srgb);
    if (levels_.count(key)) continue;
    const Image& img = scene.images[tex.image];
    const size_t need = static_cast<size_t>(img.width) * static_cast<size_t>(img.height) *
                        static_cast<size_t>(bytesPerPixel(img.format));
    if (img.width <= 0 || img.height <= 0 || img.data.size() < need) continue;
    levels_.emplace(key,
                    makeLevel(img.width, img.height, img.data.data(), encodingOf(img, tex.srgb)));
  }
  query_.cullBackFaces = true;
  // MASK materials: the alpha test of the fragment stage, as an any-hit filter.
  query_.accept = [this](const Hit& h) {
    const Material& m = materialOfDraw(h.draw);
    if (m.alphaMode != AlphaMode::Mask) return true;
    return baseColor(h, surface(h)).a >= m.alphaCutoff;
  };
}

const Material& RayScene::materialOfDraw(int draw) const {
  const DrawItem& it = items_[static_cast<size_t>(draw)];
  return materialOf(scene_, scene_.meshes[it.mesh].primitives[it.primitive]);
}

bool RayScene::closestHit(const Ray& ray, Hit& hit) const {
  return bvh_.closestHit(ray, hit, query_);
}

SurfacePoint RayScene::surface(const Hit& hit) const {
  const DrawItem& it = items_[static_cast<size_t>(hit.draw)];
  const Primitive& prim = scene_.meshes[it.mesh].primitives[it.primitive];
  const size_t t = static_cast<size_t>(hit.triangle);
  const Vertex& v0 = prim.vertices[prim.indices[3 * t]];
  const Vertex& v1 = prim.vertices[prim.indices[3 * t + 1]];
  const Vertex& v2 = prim.vertices[prim.indices[3 * t + 2]];
  const float w0 = 1.0f - hit.b1 - hit.b2, w1 = hit.b1, w2 = hit.b2;
  SurfacePoint sp;
  const BvhTriangle& tri = bvh_.triangles()[static_cast<size_t>(hit.index)];
  sp.position = w0 * tri.p0 + w1 * tri.p1 + w2 * tri.p2;
  // The rasterizer normalizes normalMatrix * n per vertex and again per fragment
  // (docs/RENDERING.md "Transform"); a zero normal stays zero.
  auto worldNormal = [&](const Vertex& v) {
    const glm::vec3 n = it.normalMatrix * v.normal;
    const float len = glm::length(n);
    return len > 0.0f ? n / len : n;
  };
  glm::vec3 n = w0 * worldNormal(v0) + w1 * worldNormal(v1) + w2 * worldNormal(v2);
  const float len = glm::length(n);
  if (len > 0.0f) n /= len;
  sp.normal = hit.front ? n : -n;
  sp.uv0 = w0 * v0.uv0 + w1 * v1.uv0 + w2 * v2.uv0;
  sp.uv1 = w0 * v0.uv1 + w1 * v1.uv1 + w2 * v2.uv1;
  sp.color = w0 * v0.color + w1 * v1.color + w2 * v2.color;
  glm::vec3 g = glm::cross(tri.p1 - tri.p0, tri.p2 - tri.p0);
  const float gl = glm::length(g);
  if (gl > 0.0f) g /= gl;
  // Front (counter-clockwise) side: the side of (p1 - p0) x (p2 - p0), reversed for a mirrored
  // item; the ray came from the front side when hit.front.
  const bool ccwSide = hit.front != tri.mirrored;
  sp.geometricNormal = ccwSide ? g : -g;
  return sp;
}

glm::vec4 RayScene::lookup(const TextureRef& ref, const SurfacePoint& sp) const {
  if (!ref.valid()) return glm::vec4(1.0f);
  const Texture& texture = scene_.textures[static_cast<size_t>(ref.texture)];
  const auto it = levels_.find(std::make_pair(texture.image, texture.srgb));
  if (it == levels_.end()) return glm::vec4(1.0f);
  const glm::vec2 uvN = ref.texCoord == 1 ? sp.uv1 : sp.uv0;
  const glm::vec2 uv = glm::vec2(ref.transform.matrix() * glm::vec3(uvN, 1.0f));
  return sampleLevel(it->second, texture.sampler, Filter::Linear, uv);
}

glm::vec4 RayScene::baseColor(const Hit& hit, const SurfacePoint& sp) const {
  const Material& m = materialOfDraw(hit.draw);
  return m.baseColorFactor * lookup(m.baseColorTexture, sp) * sp.color;
}

glm::vec4 RayScene::shadeHit(const Hit& hit) const {
  const Material& m = materialOfDraw(hit.draw);
  const SurfacePoint sp = surface(hit);
  glm::vec4 base = baseColor(hit, sp);
  // docs/RENDERING.md "Shading": base.rgb *= ambient + intensity * colour * max(n . l, 0).
  if (lightOn_ && !m.unlit) {
    const float ndotl = std::max(glm::dot(sp.normal, toLight_), 0.0f);
    base = glm::vec4(glm::vec3(base) * (glm::vec3(ambient_) + lightColor_ * ndotl), base.a);
  }
  // Emission, not lit (glTF 2.0 3.9.5), as the rasterizer adds it.
  if (m.emissive())
    base = glm::vec4(glm::vec3(base) + m.emission() * glm::vec3(lookup(m.emissiveTexture, sp)),
                     base.a);
  if (m.alphaMode != AlphaMode::Blend) base.a = 1.0f;
  return base;
}

glm::vec4 RayScene::trace(const Ray& ray, const std::function<glm::vec4(glm::vec3)>& miss) const {
  // Front to back compositing of BLEND layers: C = sum_i (prod_{j<i} (1 - a_j)) a_i c_i, the
  // expansion of repeated src-over (docs/RENDERING.md "Shading", BLEND), then the opaque hit or
  // the miss colour under the remaining transmittance.
  glm::vec3 acc(0.0f);
  float trans = 1.0f;
  Ray r = ray;
  for (int layer = 0; layer <= kMaxBlendLayers; ++layer) {
    Hit h;
    if (!closestHit(r, h)) {
      const glm::vec4 bg = miss(ray.dir);
      return glm::vec4(acc + trans * glm::vec3(bg), 1.0f);
    }
    const glm::vec4 c = shadeHit(h);
    if (materialOfDraw(h.draw).alphaMode != AlphaMode::Blend || layer == kMaxBlendLayers)
      return glm::vec4(acc + trans * glm::vec3(c), 1.0f);
    acc += trans * c.a * glm::vec3(c);
    trans *= 1.0f - c.a;
    // Continue behind this layer: same ray, starting just past the hit (relative epsilon so
    // the same triangle is not found again).
    r.tMin = h.t + std::max(1e-6f, h.t * 1e-5f);
  }
  return glm::vec4(acc, 1.0f);
}

}  // namespace moire::ref

#include "parity/procedural.hpp"

#include <cmath>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace moire::test {

Image makeImage(int w, int h, const std::function<glm::u8vec4(int, int)>& texel,
                const std::string& name) {
  Image img;
  img.name = name;
  img.width = w;
  img.height = h;
  img.format = PixelFormat::RGBA8_UNORM;
  img.data.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::u8vec4 c = texel(x, y);
      uint8_t* p =
          &img.data[(static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)) * 4];
      p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = c.a;
    }
  return img;
}

Image checkerImage(int size, int checks, glm::u8vec4 a, glm::u8vec4 b) {
  const int cell = std::max(1, size / checks);
  return makeImage(
      size, size, [&](int x, int y) { return ((x / cell + y / cell) % 2) ? b : a; }, "checker");
}

Image gridImage(int size, int cells, int hueShift) {
  const int cell = std::max(1, size / cells);
  return makeImage(
      size, size,
      [&](int x, int y) -> glm::u8vec4 {
        if (x % cell == 0 || y % cell == 0) return {20, 20, 20, 255};
        const int i = (x / cell + cells * (y / cell) + hueShift) % (cells * cells);
        return {static_cast<uint8_t>(40 + (i * 67) % 216),
                static_cast<uint8_t>(40 + (i * 131) % 216),
                static_cast<uint8_t>(40 + (i * 29) % 216), 255};
      },
      "grid");
}

int addTexture(Scene& s, Image img, const SamplerDesc& sampler, bool srgb) {
  s.images.push_back(std::move(img));
  s.textures.push_back(Texture{static_cast<int>(s.images.size()) - 1, sampler, srgb});
  return static_cast<int>(s.textures.size()) - 1;
}

int addMaterial(Scene& s, int texture, glm::vec4 factor, AlphaMode mode, bool doubleSided) {
  Material m;
  m.baseColorFactor = factor;
  m.baseColorTexture.texture = texture;
  m.alphaMode = mode;
  m.doubleSided = doubleSided;
  s.materials.push_back(m);
  return static_cast<int>(s.materials.size()) - 1;
}

void addPrimitive(Scene& s, Primitive p, const glm::mat4& world) {
  p.bounds = Aabb{};
  for (const Vertex& v : p.vertices) p.bounds.extend(v.position);
  Mesh m;
  m.primitives.push_back(std::move(p));
  s.meshes.push_back(std::move(m));
  Node n;
  n.mesh = static_cast<int>(s.meshes.size()) - 1;
  n.local = world;
  s.nodes.push_back(n);
  s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
}

Primitive quad(glm::vec3 origin, glm::vec3 edgeU, glm::vec3 edgeV, glm::vec2 uvScale,
               int material) {
  // Counter-clockwise seen from the side edgeU x edgeV points to. Texture v runs along edgeV.
  Primitive p;
  const glm::vec3 n = glm::normalize(glm::cross(edgeU, edgeV));
  const glm::vec3 corners[4] = {origin, origin + edgeU, origin + edgeU + edgeV, origin + edgeV};
  const glm::vec2 uvs[4] = {{0, 0}, {uvScale.x, 0}, {uvScale.x, uvScale.y}, {0, uvScale.y}};
  for (int i = 0; i < 4; ++i) {
    Vertex v;
    v.position = corners[i];
    v.normal = n;
    v.uv0 = uvs[i];
    v.uv1 = uvs[i];
    p.vertices.push_back(v);
  }
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = material;
  return p;
}

Primitive uvSphere(glm::vec3 centre, float r, int material, int seg, int rings) {
  Primitive p;
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i <= seg; ++i) {
      const float th = glm::pi<float>() * static_cast<float>(j) / static_cast<float>(rings);
      const float ph = 2.0f * glm::pi<float>() * static_cast<float>(i) / static_cast<float>(seg);
      Vertex v;
      v.normal = glm::vec3(std::sin(th) * std::cos(ph), std::cos(th), -std::sin(th) * std::sin(ph));
      v.position = centre + r * v.normal;
      v.uv0 = v.uv1 = glm::vec2(static_cast<float>(i) / seg, static_cast<float>(j) / rings);
      p.vertices.push_back(v);
    }
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < seg; ++i) {
      const auto a = static_cast<uint32_t>(j * (seg + 1) + i), b = a + 1,
                 d = a + static_cast<uint32_t>(seg + 1), e = d + 1;
      p.indices.insert(p.indices.end(), {a, d, b, b, d, e});
    }
  p.material = material;
  return p;
}

void addPixelCamera(Scene& s, int width, int height) {
  Camera c;
  c.type = Camera::Type::Orthographic;
  c.xmag = static_cast<float>(width) / 2.0f;
  c.ymag = static_cast<float>(height) / 2.0f;
  c.znear = 1.0f;
  c.zfar = 100.0f;
  s.cameras.push_back(c);
  Node n;
  n.camera = 0;
  n.local = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 10));
  s.nodes.push_back(n);
  s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
}

RenderSettings settingsFor(int width, int height, bool lit) {
  RenderSettings r;
  r.width = width;
  r.height = height;
  r.light.enabled = lit;
  r.background = glm::vec4(0.1f, 0.2f, 0.3f, 1.0f);
  return r;
}

Scene texturedQuadScene() {
  Scene s;
  s.sourcePath = "procedural:textured-quad";
  SamplerDesc smp;  // linear, trilinear mips, repeat
  const int tex = addTexture(s, gridImage(64, 8), smp);
  const int mat = addMaterial(s, tex);
  // A unit quad facing +z, tilted a little so both magnification and some perspective show.
  addPrimitive(s, quad({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, {1, 1}, mat),
               glm::rotate(glm::mat4(1.0f), 0.5f, glm::vec3(1, 0.3f, 0)));
  return s;
}

Scene checkerPlaneScene(Filter filter, MipmapMode mip, bool mipmapped) {
  Scene s;
  s.sourcePath = "procedural:checker-plane";
  SamplerDesc smp;
  smp.magFilter = filter;
  smp.minFilter = filter;
  smp.mipmapMode = mip;
  if (!mipmapped) smp.maxLod = 0.25f;  // glTF's non-mipmapped filters, as the loader maps them
  const int tex = addTexture(s, checkerImage(64, 8, {230, 230, 230, 255}, {20, 20, 20, 255}), smp);
  const int mat = addMaterial(s, tex);
  // y = 0 ground, 400 units deep, 50 texture repeats: recedes to the horizon.
  addPrimitive(s, quad({-200, 0, 200}, {400, 0, 0}, {0, 0, -400}, {50, 50}, mat));
  return s;
}

Scene multiTextureCubeScene() {
  Scene s;
  s.sourcePath = "procedural:cube";
  SamplerDesc smp;
  const glm::vec3 axes[6][3] = {
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}}};
  Mesh mesh;
  for (int f = 0; f < 6; ++f) {
    const int tex = addTexture(s, gridImage(32 + 8 * f, 4, 5 * f), smp);
    const int mat = addMaterial(s, tex);
    const glm::vec3 n = axes[f][0], u = axes[f][1], v = axes[f][2];
    Primitive p = quad(0.5f * (n - u - v), u, v, {1, 1}, mat);
    p.bounds = Aabb{};
    for (const Vertex& vx : p.vertices) p.bounds.extend(vx.position);
    mesh.primitives.push_back(std::move(p));
  }
  s.meshes.push_back(std::move(mesh));
  Node node;
  node.mesh = 0;
  node.local =
      glm::rotate(glm::rotate(glm::mat4(1.0f), 0.6f, glm::vec3(0, 1, 0)), 0.4f, glm::vec3(1, 0, 0));
  s.nodes.push_back(node);
  s.roots.push_back(0);
  return s;
}

Scene fanScene(int width, int height, int cx, int cy, int half) {
  Scene s;
  s.sourcePath = "procedural:fan";
  addPixelCamera(s, width, height);
  const int mat = addMaterial(s, -1, glm::vec4(1.0f), AlphaMode::Blend, true);
  // Framebuffer (fx, fy) -> world (fx - w/2, h/2 - fy).
  auto world = [&](float fx, float fy) {
    return glm::vec3(fx - static_cast<float>(width) / 2, static_cast<float>(height) / 2 - fy, 0);
  };
  const glm::vec2 c(static_cast<float>(cx) + 0.5f, static_cast<float>(cy) + 0.5f);
  // Outer vertices walk the square's border in steps of half/2: every edge passes through pixel
  // centres (integer offsets from a centre), the hardest case for the fill rule.
  std::vector<glm::vec2> ring;
  const int h = half, q = half / 2;
  const int pts[16][2] = {{h, 0},  {h, q},  {h, h},  {q, h},   {0, h},   {-q, h},
                          {-h, h}, {-h, q}, {-h, 0}, {-h, -q}, {-h, -h}, {-q, -h},
                          {0, -h}, {q, -h}, {h, -h}, {h, -q}};
  for (auto& p : pts) ring.push_back(c + glm::vec2(p[0], p[1]));
  Primitive prim;
  prim.material = mat;
  for (size_t i = 0; i < ring.size(); ++i) {
    const glm::vec2 a = ring[i], b = ring[(i + 1) % ring.size()];
    // Distinct, well separated colours; alpha 0.5 so double coverage changes the pixel.
    const float k = static_cast<float>(i) / static_cast<float>(ring.size());
    const glm::vec4 col(0.2f + 0.8f * k, 1.0f - 0.9f * k, std::fmod(3.0f * k, 1.0f), 0.5f);
    for (glm::vec2 p : {c, a, b}) {
      Vertex v;
      v.position = world(p.x, p.y);
      v.color = col;
      prim.vertices.push_back(v);
      prim.indices.push_back(static_cast<uint32_t>(prim.indices.size()));
    }
  }
  addPrimitive(s, std::move(prim));
  return s;
}

Scene nearPlaneScene() {
  // A textured floor that extends far behind the camera and a wall that the near plane cuts.
  Scene s;
  s.sourcePath = "procedural:near-plane";
  SamplerDesc smp;
  const int tex = addTexture(s, gridImage(64, 8), smp);
  const int mat = addMaterial(s, tex, glm::vec4(1.0f), AlphaMode::Opaque, true);
  addPrimitive(s, quad({-5, 0, 20}, {10, 0, 0}, {0, 0, -40}, {10, 40}, mat));
  // A wall from behind the camera (z = +3) to in front of it (z = -6), to the camera's left.
  addPrimitive(s, quad({-0.6f, 0, 3}, {0, 0, -9}, {0, 2, 0}, {9, 2}, mat));
  Camera c;
  c.yfov = 1.0f;
  c.znear = 0.1f;
  c.zfar = 100.0f;
  s.cameras.push_back(c);
  Node n;
  n.camera = 0;
  n.local = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0.5f, 0)) *
            glm::rotate(glm::mat4(1.0f), -0.2f, glm::vec3(1, 0, 0));
  s.nodes.push_back(n);
  s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
  return s;
}

}  // namespace moire::test

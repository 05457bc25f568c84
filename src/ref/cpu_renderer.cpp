#include "ref/cpu_renderer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "core/camera.hpp"
#include "core/distortion_field.hpp"
#include "core/error.hpp"
#include "core/frame_plan.hpp"
#include "core/post.hpp"
#include "core/probe.hpp"
#include "core/sample_patterns.hpp"
#include "core/smaa.hpp"
#include "core/taa.hpp"
#include "ref/envelope.hpp"
#include "ref/filters.hpp"
#include "ref/ground_truth.hpp"
#include "ref/ibl.hpp"
#include "ref/lightmap.hpp"
#include "ref/mapping.hpp"
#include "ref/mip.hpp"
#include "ref/normal_map.hpp"
#include "ref/parallel.hpp"
#include "ref/pbr.hpp"
#include "ref/post.hpp"
#include "ref/procedural_texture.hpp"
#include "ref/raster.hpp"
#include "ref/ray_reflection.hpp"
#include "ref/reflection.hpp"
#include "ref/relief_mapping.hpp"
#include "ref/sampler.hpp"
#include "ref/special_maps.hpp"
#include "ref/supersample.hpp"
#include "ref/taa.hpp"

namespace moire {

namespace {

using namespace moire::ref;

// Varying layout (ClipVertex::v): world normal, texture coordinate, vertex colour, then what
// mesh.vert passes at locations 6-9: world position, object-space position and normal, raw
// TEXCOORD_1 (the features that shade from positions read them through inputsAt below).
constexpr int kNormal = 0, kUv = 3, kColor = 5, kWorldPos = 9, kObjPos = 12, kObjNormal = 15,
              kUv1 = 18;
// Light maps: the raw TEXCOORD_0 (mesh.vert location 10, vUv0), for texcoord 0.
constexpr int kUv0 = 20;
// Special texture maps, mesh.vert's vSpecial: x the per-vertex 1D coordinate, yzw the
// wood volume's coordinate.
constexpr int kSpecial = 22;
// Relief mapping: mesh.vert's vTangent, the world tangent and the bitangent's sign.
constexpr int kTangent = 26;
static_assert(kSpecial + 4 == kTangent && kTangent + 4 == kNumVaryings);

// Tiles are multiples of 2 px wide and high, so a 2x2 quad never straddles two tiles.
constexpr int kTileSize = 64;
static_assert(kTileSize % 2 == 0);

// What a fragment adds to the base colour from the material's other slots (materialAt):
// emission, and render.shading = pbr's metallic and roughness.
struct MaterialTerms {
  glm::vec3 emission{0.0f};
  glm::vec2 metalRough{0.0f};
  float occlusion = 1.0f;  // scales the ambient term (glTF 2.0 3.9.6)
  // The shadow of relief mapping scales the direct light.
  float shadow = 1.0f;
  // A shading normal that replaces the interpolated one in the lighting and the reflection
  // (mesh.frag's shadingNormal): the relief's height field's, or the normal map's
  // (ref/normal_map.hpp); a material has at most one of them.
  bool replacesNormal = false;
  glm::vec3 normal{0.0f};
  glm::vec3 shadingNormal(glm::vec3 n) const { return replacesNormal ? normal : n; }
};

// A texture besides the base colour's (emissive, metallic-roughness): its chain and
// render.texture resolution, perspective-correct over its own UV set and transform.
struct TextureSlot {
  const MipChain* chain = nullptr;  // nullptr: none (white)
  ResolvedTexture tex;
  glm::mat3 uvMatrix{1.0f};
  int texCoord = 0;
};

// What the fragment stage needs of a draw item's material.
struct DrawState {
  glm::vec4 baseColorFactor{1.0f};
  const MipChain* chain = nullptr;  // nullptr: no texture, the 1x1 white default
  SamplerDesc sampler;
  ResolvedTexture tex;  // render.texture as resolved for this material (core/texture_settings)
  glm::mat3 uvMatrix{1.0f};
  AlphaMode alphaMode = AlphaMode::Opaque;
  float alphaCutoff = 0.5f;
  bool doubleSided = false;
  bool lit = true;
  bool unlit = false;  // KHR_materials_unlit: neither the light nor the environment lighting
  // The material's light map (core/lightmap.hpp); null: none.
  const ImageF* lightmap = nullptr;
  LightmapMode lightmapMode = LightmapMode::Multiply;
  float lightmapIntensity = 1.0f;
  int lightmapTexcoord = 1;
  ResolvedMapping mapping;  // projection mappings: the draw item's proxy
  // Environment mapping: the material's reflection and its roughness's LOD in the
  // frame's environment (core reflectionLod).
  ReflectionMaterial reflection;
  float reflectionLod = 0.0f;
  int draw = -1;  // index into flatten(scene): the draw's probe cube (core/probe.hpp)
  const SpecialState* special = nullptr;          // the material's `special` block, or none
  const ProceduralTexture* procedural = nullptr;  // the material's `procedural` block, or none
  // Emissive materials (glTF 2.0 3.9.5, docs/techniques/pbr-materials.md): the emission
  // (emissiveFactor x strength) and its texture, a chain and a render.texture resolution of its
  // own like the base colour's; perspective-correct over its own UV set and transform.
  glm::vec3 emission{0.0f};
  TextureSlot emissive;
  // render.shading = pbr (ref/pbr.hpp): metallic and roughness factors and their texture.
  bool pbr = false;
  glm::vec2 metalRough{1.0f};
  TextureSlot metalRoughTex;
  float occlusionStrength = 1.0f;
  TextureSlot occlusionTex;
  // Relief mapping (ref/relief_mapping.hpp): the block, its height map, and the draw's world
  // units per texture unit (core reliefWorldPerUv).
  const ReliefMapping* relief = nullptr;
  TextureSlot height;
  float reliefWorldPerUv = 1.0f;
  // Normal mapping: the material's normalTexture and its scale; none where the material is unlit
  // or relief-mapped, or render.normal_maps is false (the GPU path's plan, gpu/material_sets.cpp).
  TextureSlot normalTex;
  float normalScale = 1.0f;
};

// A triangle after clipping and setup; its varyings follow the RasterTriangle's vertex order.
struct SetupTri {
  RasterTriangle rt;
  std::array<std::array<float, kNumVaryings>, 3> var;
  int state = 0;
  bool front = true;
  float heat = 0.0f;  // render.debug: the source triangle's core distortionField value
  // filter = ground_truth: the vertices before the 1/256 px snap, in pixels (x, y) and 1 / w,
  // in double: the integral is of the scene, not of the rasterizer's grid (the snap moves a
  // far floor's plane by up to 1/512 px, which biased the truth by ~1e-3 px against Mitsuba).
  std::array<glm::dvec3, 3> exact{};
};

// judgeFilteredImage: the image being judged and each pixel's verdict, written by the fragment
// that wrote the pixel last (tiles own disjoint pixels, so no locking).
enum Verdict : uint8_t { kUntouched = 0, kQuick, kInEnvelope, kInvalid, kInvalidNoEnvelope };
struct EnvelopeJob {
  const ImageF* image = nullptr;
  EnvelopeLimits limits;
  std::vector<uint8_t> verdict;  // per pixel
};

// filter = ground_truth: per pixel, the standard error of the colour written last and the
// lookups its estimate took (-1 / 0 where no ground-truth fragment wrote); tiles own disjoint
// pixels, so no locking.
struct TruthJob {
  std::vector<float> stdError;
  std::vector<int> samples;
};

struct Frame {
  int width = 0, height = 0, samples = 1;
  EnvelopeJob* env = nullptr;
  TruthJob* truth = nullptr;
  // render.aa: the sample positions in 1/256 px (core samplePattern, the shared contract), and
  // how often the fragment stage runs.
  std::vector<glm::ivec2> loc;
  bool perSample = false;  // sample-rate shading: once per covered sample, at the sample
  bool centroid = false;
  bool alphaToCoverage = false;  // render.aa.alpha_to_coverage with more than 1 sample
  // render.aa.method = csaa: the `samples` positions are coverage samples sharing this many
  // stored colour/depth entries per pixel (0: every sample stores its own, plain MSAA).
  int colorSlots = 0;
  int tilesX = 0, tilesY = 0;
  glm::vec4 background{0.0f};
  glm::vec3 toLight{0.0f};  // l = -normalize(light.direction)
  glm::vec3 lightColor{1.0f};
  float ambient = 0.0f;
  // render.environment.lighting under render.shading = pbr (ref/ibl.hpp): the baked maps, null
  // when off.
  std::shared_ptr<const IblMaps> ibl;
  IblSettings iblSettings;
  DebugView debug = DebugView::None;  // render.debug (distortion heat map)
  // Environment probes and the ray-traced reflection (ref/ray_reflection.hpp): per
  // draw, the probe cubes, and the ray tracer of render.environment.reflection = raytrace.
  std::unique_ptr<ReflectionSources> reflections;
  // The camera, as FrameData::eye / viewForward / invViewProj on the GPU: the eye in world space
  // (perspective) or the direction of every view ray (orthographic), and clip -> world.
  glm::vec3 eye{0.0f};
  bool orthographic = false;
  glm::vec3 viewForward{0.0f, 0.0f, -1.0f};
  glm::mat4 invViewProj{1.0f};
  glm::mat4 viewProj{1.0f};  // relief mapping's written depth
  // render.environment: the map's lookup chain when a material reflects it or it is
  // the background (ref/reflection.hpp), and whether it replaces the clear colour.
  EnvironmentLookup environment;
  bool envBackground = false;
  std::vector<DrawState> states;
  std::vector<SetupTri> tris;
  std::vector<std::vector<uint32_t>> bins;  // per tile: triangle indices in draw order
};

// Per-worker tile storage, allocated once per worker and reused for every tile.
struct TileBuffers {
  std::vector<glm::vec4> color;  // per sample
  std::vector<float> depth;      // per sample
  // CSAA / EQAA: per coverage sample, the entry (0 .. colorSlots - 1) it points to, or
  // kUnknownSlot. color / depth above then hold a copy of that entry's values per sample, so the
  // depth test and the resolve read them as with MSAA.
  std::vector<int8_t> slot;
};
constexpr int8_t kUnknownSlot = -1;

std::string primitiveField(int mesh, int prim) {
  return "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(prim) + "]";
}

// ---------------------------------------------------------------------------------------------
// Geometry: transform, clip, project, set up, bin. Once per render, single-threaded, in draw
// order, so the triangle list (and hence the image) does not depend on the thread count.

class Setup {
 public:
  Setup(const Scene& scene, const RenderSettings& s, Frame& f) : scene_(scene), s_(s), f_(f) {
    // The reference models lavapipe's anisotropic filter (an EWA, ref/filters) up to 16; caps()
    // keeps reporting samplerAnisotropy false since that scheme is not the spec's.
    textureCaps_.name = "the CPU reference";
    textureCaps_.samplerAnisotropy = true;
    textureCaps_.maxSamplerAnisotropy = 16.0f;
  }

  void run() {
    view_ = resolveView(scene_, s_);
    const ViewSetup& view = view_;
    f_.eye = view.eye;
    f_.orthographic = view.orthographic;
    f_.viewForward = -glm::vec3(glm::transpose(view.view)[2]);  // the camera looks down -z
    f_.invViewProj = glm::inverse(view.proj * view.view);
    f_.viewProj = view.proj * view.view;
    const std::vector<DrawItem> items = flatten(scene_);
    for (int idx : drawOrder(scene_, items, view.view)) {
      if (s_.probe.hidden(idx)) continue;  // a probe capture leaves its object out (core/probe)
      const DrawItem& item = items[idx];
      const Primitive& prim = scene_.meshes[item.mesh].primitives[item.primitive];
      const Material& mat = materialOf(scene_, prim);
      f_.states.push_back(makeState(mat));
      f_.states.back().mapping = resolveMapping(mat.mapping, prim.bounds, item.world);
      f_.states.back().draw = idx;
      if (mat.relief.enabled()) addRelief(f_.states.back(), item, prim, mat);
      addPrimitive(item, prim, mat, static_cast<int>(f_.states.size()) - 1);
    }
    bin();
  }

  std::map<std::pair<int, bool>, MipChain> chains;   // per (image, srgb), per render
  std::set<std::string> notes;                       // resolveTexture's notes, once each
  std::map<const Material*, SpecialState> specials;  // per material with a special block

 private:
  DrawState makeState(const Material& m) {
    DrawState st;
    st.baseColorFactor = m.baseColorFactor;
    st.alphaMode = m.alphaMode;
    st.alphaCutoff = m.alphaCutoff;
    st.doubleSided = m.doubleSided;
    st.lit = s_.light.enabled && !m.unlit;
    st.unlit = m.unlit;
    if (m.lightmap.enabled) {
      st.lightmap = &m.lightmap.require();  // the read error, if the image could not be read
      st.lightmapMode = m.lightmap.mode;
      st.lightmapIntensity = m.lightmap.intensity;
      st.lightmapTexcoord = m.lightmap.texcoord;
    }
    st.reflection = m.reflection;
    if (m.reflection.reflective() && f_.environment.valid())
      st.reflectionLod = reflectionLod(f_.environment.chain.front(), m.reflection.roughness);
    if (m.special.mode != SpecialMode::None) {
      auto it = specials.find(&m);
      if (it == specials.end()) it = specials.emplace(&m, makeSpecialState(m.special)).first;
      st.special = &it->second;  // std::map nodes are stable
    }
    if (m.procedural.enabled()) st.procedural = &m.procedural;  // the scene outlives the frame
    if (m.baseColorTexture.valid()) {
      st.chain = chainFor(m, m.baseColorTexture.texture, "baseColorTexture", st.tex);
      st.sampler = st.tex.sampler;
      st.uvMatrix = m.baseColorTexture.transform.matrix();
    }
    st.emission = m.emission();
    if (m.emissive()) st.emissive = slotFor(m, m.emissiveTexture, "emissiveTexture");
    st.pbr = s_.shading == ShadingModel::Pbr;
    st.metalRough = glm::vec2(m.metallicFactor, m.roughnessFactor);
    st.occlusionStrength = m.occlusionStrength;
    // Also with the light off: render.environment.lighting still lights the material (as the
    // GPU path's plan, which keeps the slots for every pbr material that is not unlit).
    if (st.pbr && !m.unlit) {
      st.metalRoughTex =
          slotFor(m, m.metallicRoughnessTexture, "pbrMetallicRoughness.metallicRoughnessTexture");
      st.occlusionTex = slotFor(m, m.occlusionTexture, "occlusionTexture");
    }
    if (s_.normalMaps && !m.unlit && !m.relief.enabled()) {
      st.normalTex = slotFor(m, m.normalTexture, "normalTexture");
      st.normalScale = m.normalScale;
    }
    return st;
  }

  void addRelief(DrawState& st, const DrawItem& item, const Primitive& prim, const Material& m) {
    st.relief = &m.relief;  // the scene outlives the frame
    TextureRef height;
    height.texture = m.relief.heightTexture;
    st.height = slotFor(m, height, "relief.height_texture");
    st.reliefWorldPerUv = reliefWorldPerUv(prim, m.baseColorTexture.texCoord,
                                           m.baseColorTexture.transform.matrix(), item.world);
  }

  TextureSlot slotFor(const Material& m, const TextureRef& ref, const char* field) {
    TextureSlot slot;
    if (!ref.valid()) return slot;
    slot.chain = chainFor(m, ref.texture, field, slot.tex);
    slot.uvMatrix = ref.transform.matrix();
    slot.texCoord = ref.texCoord;
    return slot;
  }

  // The mip chain of scene texture t (built once per image and encoding) and its render.texture
  // resolution for material m; `slot` names the material's field in messages.
  const MipChain* chainFor(const Material& m, int t, const char* slot, ResolvedTexture& out) {
    if (t >= static_cast<int>(scene_.textures.size()))
      throw InputError(scene_.sourcePath, "materials." + m.name + "." + slot,
                       "texture " + std::to_string(t) + " does not exist");
    const Texture& tex = scene_.textures[t];
    if (tex.image < 0 || tex.image >= static_cast<int>(scene_.images.size()))
      throw InputError(scene_.sourcePath, "textures[" + std::to_string(t) + "].source",
                       "image " + std::to_string(tex.image) + " does not exist");
    auto key = std::make_pair(tex.image, tex.srgb);
    auto it = chains.find(key);
    if (it == chains.end())
      it = chains
               .emplace(key, buildMipChain(scene_.images[tex.image], tex.srgb, mipSpec(s_.texture)))
               .first;
    out = resolveTexture(&tex, m, s_.texture, textureCaps_);
    if (!out.note.empty()) notes.insert(out.note);
    return &it->second;  // std::map nodes are stable
  }

  void addPrimitive(const DrawItem& item, const Primitive& prim, const Material& mat, int state) {
    // docs/RENDERING.md "Transform": clip = proj * view * world * vec4(position, 1).
    const glm::mat4 mvp = view_.proj * view_.view * item.world;
    const int texCoord = mat.baseColorTexture.texCoord;
    const SpecialState* special = f_.states[static_cast<size_t>(state)].special;
    verts_.resize(prim.vertices.size());
    const bool mirror = glm::determinant(glm::mat3(item.world)) < 0.0f;
    for (size_t i = 0; i < prim.vertices.size(); ++i) {
      const Vertex& in = prim.vertices[i];
      ClipVertex& o = verts_[i];
      o.clip = mvp * glm::vec4(in.position, 1.0f);
      // World-space normal, normalize(normalMatrix * normal) (docs/RENDERING.md); interpolated
      // and normalized again per fragment. A zero normal stays zero (no NaN).
      glm::vec3 n = item.normalMatrix * in.normal;
      const float len = glm::length(n);
      if (len > 0.0f) n /= len;
      const glm::vec2 uv = texCoord == 1 ? in.uv1 : in.uv0;
      const glm::vec3 wp = glm::vec3(item.world * glm::vec4(in.position, 1.0f));
      // mesh.vert's vTangent: mat3(world) * tangent, w negated under a mirroring world matrix.
      const glm::vec3 tw = glm::mat3(item.world) * glm::vec3(in.tangent);
      const float tsign = in.tangent.w * (mirror ? -1.0f : 1.0f);
      o.v = {n.x,           n.y,           n.z,           uv.x,        uv.y,        in.color.r,
             in.color.g,    in.color.b,    in.color.a,    wp.x,        wp.y,        wp.z,
             in.position.x, in.position.y, in.position.z, in.normal.x, in.normal.y, in.normal.z,
             in.uv1.x,      in.uv1.y,      in.uv0.x,      in.uv0.y,    0.0f,        0.0f,
             0.0f,          0.0f,          tw.x,          tw.y,        tw.z,        tsign};
      if (special) specialVertex(*special, in, wp, o);
    }
    const size_t n = prim.indices.size() / 3 * 3;
    // render.debug: one value per source triangle, carried by every triangle clipping makes.
    const std::vector<float> heat = distortionField(prim, texCoord, s_.debug);
    for (size_t i = 0; i < n; i += 3) {
      uint32_t idx[3] = {prim.indices[i], prim.indices[i + 1], prim.indices[i + 2]};
      for (uint32_t k : idx)
        if (k >= prim.vertices.size())
          throw InputError(scene_.sourcePath,
                           primitiveField(item.mesh, item.primitive) + ".indices",
                           "index " + std::to_string(k) + " is out of range (" +
                               std::to_string(prim.vertices.size()) + " vertices)");
      addTriangle(verts_[idx[0]], verts_[idx[1]], verts_[idx[2]], item.mirrored, mat.doubleSided,
                  state, heat.empty() ? 0.0f : heat[i / 3]);
    }
  }

  // mesh.vert's special-map outputs: the per-vertex 1D coordinate (contour lines,
  // post-classification), the wood coordinate, and pre-classification's transfer function
  // applied to the vertex colour (level 0: a vertex has no derivatives).
  static void specialVertex(const SpecialState& s, const Vertex& in, glm::vec3 worldPos,
                            ClipVertex& o) {
    const SpecialMode m = s.p.mode;
    if (m == SpecialMode::None) return;
    const float t = vertexCoord(s, in.position, worldPos, in.uv1);
    if (m == SpecialMode::Contour || m == SpecialMode::PostClassification) o.v[kSpecial] = t;
    if (m == SpecialMode::PreClassification) {
      const glm::vec4 c = sample1DLevel0(s, t);
      for (int i = 0; i < 4; ++i) o.v[kColor + i] *= c[i];
    }
    if (m == SpecialMode::Wood) {
      const glm::vec3 uvw = woodCoord(s, in.position);
      for (int i = 0; i < 3; ++i) o.v[kSpecial + 1 + i] = uvw[i];
    }
  }

  // toScreen's viewport transform in double, without the snap.
  glm::dvec3 unsnapped(const glm::vec4& clip) const {
    const double w = clip.w, hw = 0.5 * f_.width, hh = 0.5 * f_.height;
    return {hw * (clip.x / w) + hw, hh * (clip.y / w) + hh, 1.0 / w};
  }

  void addTriangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, bool mirrored,
                   bool doubleSided, int state, float heat) {
    const ClipPolygon poly = clipTriangle(a, b, c);
    if (poly.count < 3) return;
    std::array<ScreenVertex, kMaxClipVertices> sv;
    for (int i = 0; i < poly.count; ++i) sv[i] = toScreen(poly.verts[i].clip, f_.width, f_.height);
    // Spec 28.7.1: facing from the signed area of the (clipped) polygon, a > 0 counter-clockwise.
    // The fan triangles of a clipped polygon share its orientation; one that snapping flipped or
    // flattened is a sliver and is dropped.
    int64_t area2 = 0;
    for (int i = 1; i + 1 < poly.count; ++i) area2 += twiceSignedArea(sv[0], sv[i], sv[i + 1]);
    if (area2 == 0) return;
    // glTF front faces are counter-clockwise; a mirrored item's are clockwise.
    const bool front = mirrored ? area2 < 0 : area2 > 0;
    if (!front && !doubleSided) return;  // back-face culling (spec 28.7.1, cullMode BACK)
    for (int i = 1; i + 1 < poly.count; ++i) {
      const int k[3] = {0, i, i + 1};
      const int64_t sub = twiceSignedArea(sv[0], sv[i], sv[i + 1]);
      if (sub == 0 || (sub > 0) != (area2 > 0)) continue;
      SetupTri t;
      if (!setupTriangle(sv[0], sv[i], sv[i + 1], f_.width, f_.height, t.rt)) continue;
      const int order[3] = {k[0], t.rt.swapped ? k[2] : k[1], t.rt.swapped ? k[1] : k[2]};
      for (int j = 0; j < 3; ++j) {
        t.var[j] = poly.verts[order[j]].v;
        t.exact[j] = unsnapped(poly.verts[order[j]].clip);
      }
      t.state = state;
      t.front = front;
      t.heat = heat;
      f_.tris.push_back(t);
    }
  }

  void bin() {
    f_.tilesX = (f_.width + kTileSize - 1) / kTileSize;
    f_.tilesY = (f_.height + kTileSize - 1) / kTileSize;
    f_.bins.assign(static_cast<size_t>(f_.tilesX) * static_cast<size_t>(f_.tilesY), {});
    for (size_t i = 0; i < f_.tris.size(); ++i) {
      const RasterTriangle& r = f_.tris[i].rt;
      for (int ty = r.minY / kTileSize; ty <= r.maxY / kTileSize; ++ty)
        for (int tx = r.minX / kTileSize; tx <= r.maxX / kTileSize; ++tx)
          f_.bins[static_cast<size_t>(ty * f_.tilesX + tx)].push_back(static_cast<uint32_t>(i));
    }
  }

  const Scene& scene_;
  const RenderSettings& s_;
  Frame& f_;
  DeviceCaps textureCaps_;
  ViewSetup view_;
  std::vector<ClipVertex> verts_;
};

// ---------------------------------------------------------------------------------------------
// Fragments: 2x2 quads, coverage and depth per sample, shading once per pixel.

class TileRenderer {
 public:
  // `depth` (when not null) receives sample 0's depth per pixel in red (1 where nothing wrote
  // depth): what the GPU path's SAMPLE_ZERO depth resolve gives, for SMAA depth edges.
  TileRenderer(const Frame& f, TileBuffers& buf, ImageF* depth = nullptr)
      : f_(f), buf_(buf), depthOut_(depth) {
    loc_ = f.loc.data();
  }

  void render(int tile, ImageF& out) {
    const int tx = tile % f_.tilesX, ty = tile / f_.tilesX;
    x0_ = tx * kTileSize;
    y0_ = ty * kTileSize;
    x1_ = std::min(x0_ + kTileSize, f_.width);  // exclusive
    y1_ = std::min(y0_ + kTileSize, f_.height);
    tw_ = x1_ - x0_;
    const size_t n =
        static_cast<size_t>(tw_) * static_cast<size_t>(y1_ - y0_) * static_cast<size_t>(f_.samples);
    buf_.color.assign(n, f_.background);
    if (f_.envBackground) clearToEnvironment();
    buf_.depth.assign(n, 1.0f);  // depth attachment cleared to 1
    // CSAA: every coverage sample starts on entry 0, the cleared background.
    if (f_.colorSlots > 0) buf_.slot.assign(n, 0);
    for (uint32_t i : f_.bins[tile]) drawTriangle(f_.tris[i]);
    resolve(out);
  }

 private:
  // render.environment.background: every sample of a pixel starts as the environment along the
  // view ray through the pixel centre (LOD 0), what shaders/env_background.frag draws first.
  void clearToEnvironment() {
    for (int y = y0_; y < y1_; ++y)
      for (int x = x0_; x < x1_; ++x) {
        const glm::vec3 d =
            backgroundDir(f_.invViewProj, {float(x) + 0.5f, float(y) + 0.5f}, f_.width, f_.height);
        const glm::vec4 c(shadeReflection(f_.environment, d, 0.0f), 1.0f);
        const size_t base = (static_cast<size_t>(y - y0_) * static_cast<size_t>(tw_) +
                             static_cast<size_t>(x - x0_)) *
                            static_cast<size_t>(f_.samples);
        for (int s = 0; s < f_.samples; ++s) buf_.color[base + static_cast<size_t>(s)] = c;
      }
  }

  void drawTriangle(const SetupTri& t) {
    const RasterTriangle& r = t.rt;
    const int cx0 = std::max(r.minX, x0_), cy0 = std::max(r.minY, y0_);
    const int cx1 = std::min(r.maxX, x1_ - 1), cy1 = std::min(r.maxY, y1_ - 1);
    if (cx1 < cx0 || cy1 < cy0) return;
    // Quads are aligned to even framebuffer coordinates (tiles start on even coordinates).
    for (int qy = cy0 & ~1; qy <= cy1; qy += 2)
      for (int qx = cx0 & ~1; qx <= cx1; qx += 2) {
        uint32_t masks[4];
        float depth[4][kMaxSamples];
        uint32_t any = 0;
        for (int k = 0; k < 4; ++k) {
          const int px = qx + (k & 1), py = qy + (k >> 1);
          masks[k] =
              (px >= cx0 && px <= cx1 && py >= cy0 && py <= cy1) ? cover(r, px, py, depth[k]) : 0u;
          any |= masks[k];
        }
        if (any) shadeQuad(t, qx, qy, masks, depth);
      }
  }

  // Coverage and depth at each sample (spec 28.7.1 and "Multisampling"): a sample is covered
  // iff E_i + bias_i >= 0 for the three edges; its depth is the screen-space linear
  // interpolation z = sum(l_i z_i), l_i = E_i / area2 (spec "Basic Polygon Rasterization",
  // polygon depth).
  uint32_t cover(const RasterTriangle& r, int px, int py, float* depth) const {
    const int64_t bx = int64_t{px} * kSubPixelOne, by = int64_t{py} * kSubPixelOne;
    int64_t e0[3];
    edgeValues(r, bx, by, e0);
    const double inv = 1.0 / static_cast<double>(r.area2);
    uint32_t mask = 0;
    for (int s = 0; s < f_.samples; ++s) {
      int64_t e[3];
      bool in = true;
      for (int i = 0; i < 3; ++i) {
        e[i] = e0[i] + r.a[i] * loc_[s].x + r.b[i] * loc_[s].y;
        in = in && e[i] + r.bias[i] >= 0;
      }
      if (!in) continue;
      mask |= 1u << s;
      const double z = static_cast<double>(e[0]) * inv * r.v[0].z +
                       static_cast<double>(e[1]) * inv * r.v[1].z +
                       static_cast<double>(e[2]) * inv * r.v[2].z;
      depth[s] = static_cast<float>(z);
    }
    return mask;
  }

  void shadeQuad(const SetupTri& t, int qx, int qy, const uint32_t masks[4],
                 const float depth[4][kMaxSamples]) {
    if (f_.perSample) {
      for (int s = 0; s < f_.samples; ++s) shadeQuadAt(t, qx, qy, masks, depth, s);
      return;
    }
    shadeQuadAt(t, qx, qy, masks, depth, -1);
  }

  // Where pixel (px, py) is shaded, in 1/256 px: its centre; sample `sample` under sample-rate
  // shading; with centroid interpolation a covered point (spec "Interpolation Decorations":
  // Centroid must be a point inside both the pixel and the primitive). The reference takes the
  // centre when every sample is covered, else the covered sample of lowest index: llvmpipe's rule
  // (gallivm lp_bld_interp.c calc_centroid_offsets), checked by tests/parity/aa_parity_test.cpp.
  // A pixel of the quad with no coverage (a helper) uses its centre.
  glm::i64vec2 shadingPoint(int px, int py, uint32_t mask, int sample) const {
    const int64_t bx = int64_t{px} * kSubPixelOne, by = int64_t{py} * kSubPixelOne;
    if (sample >= 0) return {bx + loc_[sample].x, by + loc_[sample].y};
    const uint32_t all = f_.samples >= 32 ? ~0u : (1u << f_.samples) - 1u;
    if (f_.centroid && mask != 0 && mask != all) {
      int s = 0;
      while (!(mask >> s & 1u)) ++s;
      return {bx + loc_[s].x, by + loc_[s].y};
    }
    return {bx + kSubPixelOne / 2, by + kSubPixelOne / 2};
  }

  // One shading pass over the quad: sample < 0 shades once per pixel and writes every covered
  // sample that passes; sample >= 0 shades at that sample and writes only it (spec 28.5 "Sample
  // Shading"). The derivatives come from the same kind of point in the four pixels.
  void shadeQuadAt(const SetupTri& t, int qx, int qy, const uint32_t masks[4],
                   const float depth[4][kMaxSamples], int sample) {
    const DrawState& st = f_.states[t.state];
    // Perspective-correct barycentrics at the four shading points (spec "Basic Polygon
    // Rasterization": f = (l_a / w_a) / sum(l_i / w_i) ...). Pixels of the quad outside the
    // triangle are helper invocations: the same plane equations, extrapolated.
    float w[4][3];
    glm::vec2 uv[4];
    for (int k = 0; k < 4; ++k) {
      const int px = qx + (k & 1), py = qy + (k >> 1);
      const glm::i64vec2 p = shadingPoint(px, py, masks[k], sample);
      uv[k] = uvAt(t, st, p.x, p.y, w[k]);
    }
    // Projection mappings: the coordinate from the proxy at each of the four shading
    // points (helpers extrapolate the same planes), as mesh.frag's mapApply.
    bool inside[4] = {true, true, true, true};
    const bool mapped = st.mapping.type != MappingType::Uv;
    glm::vec3 proxy[4], normal[4];
    if (mapped)
      for (int k = 0; k < 4; ++k) {
        const FragInputs in = inputsAt(t, w[k]);
        const glm::vec4 p = st.mapping.toProxy * glm::vec4(in.objPos, 1.0f);
        const MappedUv m = mapFromProxy(st.mapping, p, in.objNormal);
        uv[k] = m.uv;
        inside[k] = m.inside;
        proxy[k] = glm::vec3(p);
        normal[k] = in.objNormal;
      }
    // Coarse derivatives, one pair per quad (lavapipe; spec "Derivative Operations"):
    // ddx = TR - TL, ddy = BL - TL, used for the LOD of all four pixels (projection mappings
    // replace them per pixel below).
    float lambda = 0.0f;
    const glm::vec2 ddx = uv[1] - uv[0], ddy = uv[2] - uv[0];
    if (st.chain) {
      const MipLevel& base = st.chain->levels.front();
      lambda = lodFromDerivatives(st.sampler, ddx, ddy, base.width, base.height);
    }
    // Relief mapping: the march at the four shading points (helpers too: the marched coordinate
    // feeds the procedural pattern's fine derivatives); the texture keeps the undisplaced
    // coordinate's derivatives above, as mesh.frag's textureGrad does.
    ReliefHit relief[4];
    if (st.relief)
      for (int k = 0; k < 4; ++k) {
        relief[k] = reliefAt(t, st, w[k], uv[k]);
        uv[k] = relief[k].uv;
      }
    // Special texture maps: the 1D coordinate at the four shading points, for its fine
    // derivatives: along the pixel's own row and column of the quad (special_maps.glsl
    // smSample1D takes dFdxFine / dFdyFine).
    float sc[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    if (st.special)
      for (int k = 0; k < 4; ++k) sc[k] = specialCoord(t, *st.special, w[k]);
    MaterialTerms terms[4];
    materialAt(t, st, w, terms);
    if (st.relief)
      for (int k = 0; k < 4; ++k) {
        terms[k].replacesNormal = true;
        terms[k].normal = relief[k].normal;
        terms[k].shadow = relief[k].shadow;
      }
    // Procedural textures: the pattern's coordinate at the four shading points, for its fine
    // derivatives (procedural_texture.glsl takes dFdxFine / dFdyFine of the same inputs).
    glm::vec3 pc[4];
    if (st.procedural)
      for (int k = 0; k < 4; ++k)
        pc[k] = st.procedural->space == ProceduralSpace::Object ? inputsAt(t, w[k]).objPos
                                                                : glm::vec3(uv[k], 0.0f);
    const bool depthWrite = st.alphaMode != AlphaMode::Blend;
    for (int k = 0; k < 4; ++k) {
      if (!masks[k]) continue;
      const int px = qx + (k & 1), py = qy + (k >> 1);
      const size_t base = (static_cast<size_t>(py - y0_) * static_cast<size_t>(tw_) +
                           static_cast<size_t>(px - x0_)) *
                          static_cast<size_t>(f_.samples);
      // Relief: the silhouette discard, and the hit's depth for every sample the invocation
      // covers (spec "Fragment Shader Output": FragDepth replaces the fragment's depth).
      float reliefDepth[kMaxSamples];
      const float* fragDepth = depth[k];
      if (st.relief) {
        if (st.relief->silhouette && relief[k].outside) continue;
        const float z = reliefClipDepth(relief[k].position);
        for (int s = 0; s < f_.samples; ++s) reliefDepth[s] = z;
        fragDepth = reliefDepth;
      }
      // Depth test LESS per covered sample (spec "Depth Test"). No side effects happen before
      // the shader runs, so testing first and shading only if a sample passes is equivalent.
      uint32_t pass = 0;
      const uint32_t only = sample >= 0 ? 1u << sample : ~0u;
      for (int s = 0; s < f_.samples; ++s)
        if ((masks[k] & only) >> s & 1u && fragDepth[s] < buf_.depth[base + static_cast<size_t>(s)])
          pass |= 1u << s;
      if (!pass) continue;
      glm::vec4 src;
      SpecialShade sp;
      if (st.special)
        sp = specialShade(*st.special, sc[k], sc[(k & 2) + 1] - sc[k & 2],
                          sc[2 + (k & 1)] - sc[k & 1], interp3(t, w[k], kSpecial + 1));
      // The pattern multiplies the base colour, as mesh.frag applies it after the special map.
      if (st.procedural) sp.factor *= proceduralInQuad(*st.procedural, pc, k);
      TexFrag tf{uv[k], ddx, ddy, lambda, px, py, inside[k], terms[k]};
      if (mapped) mappedDerivatives(st, uv, proxy, normal, k, tf);
      truthSet_ = false;
      if (!shade(t, st, w[k], tf, src, sp)) continue;  // discarded
      if (truthSet_ && f_.truth) recordTruth(t, st, w[k], src, sp, px, py, terms[k]);
      const glm::vec4 before = buf_.color[base];
      if (st.alphaMode == AlphaMode::Mask && f_.alphaToCoverage) {
        // Alpha to coverage (spec "Multisample Coverage": the mask from alpha is
        // implementation-dependent). Modelled on lavapipe: sample s stays covered iff
        // alpha > s * (1 / N) in float, the same at every pixel (no dither); applied before
        // the depth write, as the spec orders it.
        const float step = 1.0f / static_cast<float>(f_.samples);
        for (int s = 0; s < f_.samples; ++s)
          if (!(src.a > step * static_cast<float>(s))) pass &= ~(1u << s);
        if (!pass) continue;
      }
      if (f_.colorSlots > 0) {
        writeShared(base, pass, src, fragDepth, depthWrite, st.alphaMode == AlphaMode::Blend);
        continue;
      }
      for (int s = 0; s < f_.samples; ++s) {
        if (!(pass >> s & 1u)) continue;
        const size_t i = base + static_cast<size_t>(s);
        if (depthWrite) buf_.depth[i] = fragDepth[s];
        glm::vec4& dst = buf_.color[i];
        if (st.alphaMode == AlphaMode::Blend) {
          // VK_BLEND_FACTOR_SRC_ALPHA / ONE_MINUS_SRC_ALPHA for colour, ONE / ONE_MINUS_SRC_ALPHA
          // for alpha (docs/RENDERING.md "Shading").
          const float ia = 1.0f - src.a;
          dst = glm::vec4(src.r * src.a + dst.r * ia, src.g * src.a + dst.g * ia,
                          src.b * src.a + dst.b * ia, src.a + dst.a * ia);
        } else {
          dst = src;
        }
      }
      if (f_.env) judge(t, st, w[k], uv, k, px, py, before, buf_.color[base], terms[k]);
    }
  }

  // The relief march (ref/relief_mapping.hpp) at perspective-correct weights w, from the base
  // colour's coordinate uv: the tangent frame and position interpolated as mesh.vert passes them.
  ReliefHit reliefAt(const SetupTri& t, const DrawState& st, const float w[3], glm::vec2 uv) const {
    ReliefInputs in;
    in.uv = uv;
    in.position = interp3(t, w, kWorldPos);
    in.normal = interp3(t, w, kNormal);
    in.tangent = interp3(t, w, kTangent);
    in.sign = interp(t, w, kTangent + 3);
    in.toEye =
        f_.orthographic ? -glm::normalize(f_.viewForward) : glm::normalize(f_.eye - in.position);
    in.toLight = f_.toLight;
    if (!st.height.chain) return {uv, glm::normalize(in.normal), in.position, 1.0f, false};
    return marchRelief(*st.relief, *st.height.chain, st.height.tex.sampler, st.reliefWorldPerUv,
                       in);
  }

  // The depth a world-space point has in the framebuffer: clip z / w (the projection maps depth
  // to [0, 1]), clamped to the depth range.
  float reliefClipDepth(glm::vec3 p) const {
    const glm::vec4 clip = f_.viewProj * glm::vec4(p, 1.0f);
    return std::clamp(clip.z / clip.w, 0.0f, 1.0f);
  }

  // filter = ground_truth: the texture estimate's standard error carried through the rest of the
  // shading (finish is affine per channel in the texture value with a factor >= 0, so shading
  // value + error gives the colour's error), the worst RGB channel; a blended fragment adds its
  // share to what was below in quadrature (independent estimates).
  void recordTruth(const SetupTri& t, const DrawState& st, const float w[3], const glm::vec4& src,
                   const SpecialShade& sp, int px, int py, const MaterialTerms& mt) const {
    glm::vec4 hi;
    if (!finish(t, st, w, truth_.value + glm::vec4(static_cast<float>(truth_.stdError)), hi, sp,
                mt))
      return;
    float se = 0.0f;
    for (int c = 0; c < 3; ++c) se = std::max(se, std::abs(hi[c] - src[c]));
    const size_t i =
        static_cast<size_t>(py) * static_cast<size_t>(f_.width) + static_cast<size_t>(px);
    float& out = f_.truth->stdError[i];
    if (st.alphaMode == AlphaMode::Blend) {
      const float below = std::max(out, 0.0f) * (1.0f - src.a);
      se = std::sqrt(se * se * src.a * src.a + below * below);
    }
    out = se;
    f_.truth->samples[i] = truth_.samples;
  }

  static glm::vec4 blendOver(const glm::vec4& src, const glm::vec4& dst) {
    const float ia = 1.0f - src.a;
    return {src.r * src.a + dst.r * ia, src.g * src.a + dst.g * ia, src.b * src.a + dst.b * ia,
            src.a + dst.a * ia};
  }

  // CSAA / EQAA (render.aa.method = csaa): the fragment's passing coverage samples `pass` need
  // entries for their new values. The model (docs/RENDERING.md "CSAA / EQAA"): the samples that
  // pass are first taken off their entries; an entry no other sample points to is free. The new
  // values form groups (opaque: one colour; blend: one per old entry, src over that entry's
  // colour); each group reuses its old entry if that is now free, else takes the free entry of
  // lowest index, else -- more distinct surfaces in the pixel than entries -- its samples become
  // unknown: they keep no colour and the resolve leaves them out (AMD's FMASK "unknown" pointer;
  // the course's failure case). An entry's depth is the group's depth at its first sample (one
  // depth per entry, not per coverage sample).
  void writeShared(size_t base, uint32_t pass, const glm::vec4& src, const float* fragDepth,
                   bool depthWrite, bool blend) {
    const int n = f_.samples, m = f_.colorSlots;
    int8_t* slot = &buf_.slot[base];
    int refs[kMaxSamples] = {};
    for (int s = 0; s < n; ++s)
      if (!(pass >> s & 1u) && slot[s] >= 0) ++refs[slot[s]];
    bool taken[kMaxSamples] = {};
    int8_t before[kMaxSamples];  // the entries before this fragment (groups are formed on these)
    std::copy(slot, slot + n, before);
    // Groups by old entry (kUnknownSlot last); opaque merges them all into one.
    const int kGroups = kMaxSamples + 1;
    for (int g = 0; g < kGroups; ++g) {
      const int8_t old = g < kMaxSamples ? static_cast<int8_t>(g) : kUnknownSlot;
      uint32_t members = 0;
      for (int s = 0; s < n; ++s)
        if (pass >> s & 1u && (!blend || before[s] == old)) members |= 1u << s;
      if (!members) continue;
      int first = 0;
      while (!(members >> first & 1u)) ++first;
      const size_t i0 = base + static_cast<size_t>(first);
      // Blending onto an unknown sample has no destination: it stays unknown.
      const bool unknownDst = blend && old == kUnknownSlot;
      const glm::vec4 value = blend ? blendOver(src, buf_.color[i0]) : src;
      const float z = depthWrite ? fragDepth[first] : buf_.depth[i0];
      int8_t to = kUnknownSlot;
      if (!unknownDst) {
        if (blend && refs[old] == 0 && !taken[old]) to = old;
        if (!blend)
          for (int s = 0; s < n && to < 0; ++s)  // an old entry of these samples, now free
            if (members >> s & 1u && slot[s] >= 0 && refs[slot[s]] == 0 && !taken[slot[s]])
              to = slot[s];
        for (int e = 0; e < m && to < 0; ++e)
          if (refs[e] == 0 && !taken[e]) {
            bool used = false;  // still pointed to by a sample of a later group
            for (int s = 0; s < n; ++s)
              used = used ||
                     (before[s] == e && slot[s] == e && !(members >> s & 1u) && pass >> s & 1u);
            if (!used) to = static_cast<int8_t>(e);
          }
      }
      if (to >= 0) taken[to] = true;
      for (int s = 0; s < n; ++s) {
        if (!(members >> s & 1u)) continue;
        const size_t i = base + static_cast<size_t>(s);
        slot[s] = to;
        buf_.color[i] = value;
        // An unknown sample holds no depth either: later fragments pass there.
        buf_.depth[i] = to >= 0 ? z : 1.0f;
      }
      if (!blend) break;
    }
  }

  // judgeFilteredImage: the pixel's quick check against the value just written, else the
  // envelope of ref/envelope.hpp pushed through the rest of the shading. `finish` is affine in
  // the texture value per channel, so a segment of texture values maps to a segment of colours;
  // a blended fragment is judged over the reference's destination colour (the blend of a
  // segment is not a segment; its two blended ends are used).
  void judge(const SetupTri& t, const DrawState& st, const float w[3], const glm::vec2 quadUv[4],
             int k, int x, int y, glm::vec4 dstBefore, glm::vec4 value,
             const MaterialTerms& mt) const {
    EnvelopeJob& e = *f_.env;
    uint8_t& v =
        e.verdict[static_cast<size_t>(y) * static_cast<size_t>(f_.width) + static_cast<size_t>(x)];
    const glm::vec4 g = e.image->at(x, y);
    const float thr = e.limits.threshold;
    if (segmentWithin(g, value, value, thr)) {
      v = kQuick;
      return;
    }
    const bool plain = st.chain && st.tex.debug == TextureDebug::None && !st.tex.groundTruth &&
                       !st.sampler.unnormalizedCoordinates;
    const bool hardware =
        plain && st.tex.impl == FilterImpl::Hardware && !st.sampler.anisotropyEnable;
    const bool shaderPoint =
        plain && st.tex.impl == FilterImpl::Shader &&
        (st.tex.filter == TextureFilter::Nearest || st.tex.filter == TextureFilter::Bilinear);
    // The shader's anisotropic and EWA filters: the same float formulas on both paths, but
    // discrete decisions (major axis, probe count, EWA level) that the GPU's rounding may take
    // the other way when their quantity is within 2^-10 (relative) of its boundary. The same
    // decisions for anisotropic_lod, whose probes are sampler lookups (the threshold covers
    // their rounding, as for hardware trilinear).
    const bool shaderChoice =
        plain && st.tex.impl == FilterImpl::Shader &&
        (st.tex.filter == TextureFilter::Anisotropic || st.tex.filter == TextureFilter::Ewa ||
         st.tex.filter == TextureFilter::AnisotropicLod);
    if (!hardware && !shaderPoint && !shaderChoice) {
      v = kInvalidNoEnvelope;
      return;
    }
    std::vector<TexSegment> segs;
    if (hardware) {
      allowedLookups(*st.chain, st.sampler, quadUv[k], quadUv, e.limits, segs);
    } else if (shaderChoice) {
      const glm::vec2 ddx = quadUv[1] - quadUv[0], ddy = quadUv[2] - quadUv[0];
      for (const FilterChoice& c : nearbyChoices(*st.chain, st.sampler, st.tex.filter, ddx, ddy,
                                                 st.tex.shaderMaxAnisotropy, 1.0f / 1024)) {
        const glm::vec4 t = shaderFilter(*st.chain, st.sampler, st.tex.filter, quadUv[k], ddx, ddy,
                                         st.tex.shaderMaxAnisotropy, c);
        segs.push_back({t, t});
      }
    } else {
      const glm::vec2 ddx = quadUv[1] - quadUv[0], ddy = quadUv[2] - quadUv[0];
      const MipLevel& base = st.chain->levels.front();
      auto lookup = [&](glm::vec2 c) {
        return shaderFilter(*st.chain, st.sampler, st.tex.filter, c, ddx, ddy,
                            st.tex.shaderMaxAnisotropy);
      };
      if (st.tex.filter == TextureFilter::Bilinear) {
        // Continuous over the box: its exact per-channel range.
        segs.push_back(bilinearRange(lookup, base, st.sampler, quadUv[k],
                                     interpolationReach(quadUv, e.limits)));
      } else {
        for (const glm::vec2 off : interpolationOffsets(quadUv, base, e.limits)) {
          const glm::vec4 v = lookup(quadUv[k] + off);
          segs.push_back({v, v});
        }
      }
    }
    for (const TexSegment& sg : segs) {
      glm::vec4 a, b;
      // The other slots' terms are the reference's (their textures' envelopes are not modelled).
      if (!finish(t, st, w, sg.a, a, {}, mt) || !finish(t, st, w, sg.b, b, {}, mt))
        continue;  // discarded
      if (st.alphaMode == AlphaMode::Blend) {
        a = blendOver(a, dstBefore);
        b = blendOver(b, dstBefore);
      }
      // finish() scales each channel by a factor >= 0, so a range maps to a range.
      if (sg.range ? rangeWithin(g, a, b, thr) : segmentWithin(g, a, b, thr)) {
        v = kInEnvelope;
        return;
      }
    }
    v = kInvalid;
  }

  // One varying at perspective-correct weights w (sum 1): a_0 + w_1 (a_1 - a_0) + w_2 (a_2 - a_0),
  // the plane form, so an attribute that is constant over the triangle comes out exactly (the
  // weights' float sum is not exactly 1), as a GPU's plane-equation interpolation does.
  static float interp(const SetupTri& t, const float w[3], int at) {
    const float a0 = t.var[0][at];
    return a0 + w[1] * (t.var[1][at] - a0) + w[2] * (t.var[2][at] - a0);
  }
  static glm::vec2 interp2(const SetupTri& t, const float w[3], int at) {
    return {interp(t, w, at), interp(t, w, at + 1)};
  }
  static glm::vec3 interp3(const SetupTri& t, const float w[3], int at) {
    return {interp(t, w, at), interp(t, w, at + 1), interp(t, w, at + 2)};
  }

  // The position-like inputs at a shading point (perspective-correct weights w), as mesh.frag's
  // worldPosIn / objPosIn / objNormalIn / uv1In: the object-space normal is not normalized.
  struct FragInputs {
    glm::vec3 worldPos, objPos, objNormal;
    glm::vec2 uv1;
  };
  static FragInputs inputsAt(const SetupTri& t, const float w[3]) {
    return {interp3(t, w, kWorldPos), interp3(t, w, kObjPos), interp3(t, w, kObjNormal),
            interp2(t, w, kUv1)};
  }

  // The transformed texture coordinate at a point given in 1/256 px, and the perspective-correct
  // weights there (spec "Basic Polygon Rasterization": f = (l_a / w_a) / sum(l_i / w_i) ...).
  // Points outside the triangle (helper invocations, supersamples) extrapolate the same planes.
  // render.texture.interpolation = affine interpolates the texture coordinate with the
  // screen-space weights l_i = E_i / area2 instead (GLSL noperspective); the other varyings stay
  // perspective-correct.
  static glm::vec2 uvAt(const SetupTri& t, const DrawState& st, int64_t fx, int64_t fy,
                        float w[3]) {
    const RasterTriangle& r = t.rt;
    int64_t e[3];
    edgeValues(r, fx, fy, e);
    double p[3], sum = 0.0;
    for (int i = 0; i < 3; ++i) {
      p[i] = static_cast<double>(e[i]) / static_cast<double>(r.area2) *
             static_cast<double>(r.v[i].invW);
      sum += p[i];
    }
    for (int i = 0; i < 3; ++i) w[i] = static_cast<float>(p[i] / sum);
    glm::vec2 uvN;
    if (st.tex.interpolation == TexInterpolation::Affine) {
      float l[3];
      for (int i = 0; i < 3; ++i)
        l[i] = static_cast<float>(static_cast<double>(e[i]) / static_cast<double>(r.area2));
      uvN = interp2(t, l, kUv);
    } else {
      uvN = interp2(t, w, kUv);
    }
    // KHR_texture_transform before the derivatives: uv = (M * vec3(uvN, 1)).xy.
    return glm::vec2(st.uvMatrix * glm::vec3(uvN, 1.0f));
  }

  // What a fragment knows about its texture footprint.
  struct TexFrag {
    glm::vec2 uv, ddx, ddy;
    float lambda;
    int px, py;
    bool inside = true;   // projective mapping: the projector reaches the fragment
    MaterialTerms terms;  // emission, metallic / roughness (materialAt)
  };

  // Projection mappings sample with explicit derivatives (mesh.frag mapApply + textureGrad), and
  // lavapipe executes dFdxCoarse / dFdyCoarse as fine derivatives -- ddx per row of the quad, ddy
  // per column (measured, docs/techniques/projection-mappings.md) -- and takes the LOD of explicit
  // derivatives per pixel: modelled so for pixel k of the quad. u is wrapped across the cylinder's
  // or sphere's seam; the cube takes the position differences through this pixel's face.
  void mappedDerivatives(const DrawState& st, const glm::vec2 uv[4], const glm::vec3 proxy[4],
                         const glm::vec3 normal[4], int k, TexFrag& tf) const {
    const int r = k >> 1, c = k & 1;
    tf.ddx = wrapDerivative(uv[2 * r + 1] - uv[2 * r], st.mapping.uPeriod);
    tf.ddy = wrapDerivative(uv[2 + c] - uv[c], st.mapping.uPeriod);
    if (st.mapping.type == MappingType::Cube) {
      const int face = cubeFace(normal[k]);
      tf.ddx = cubeDerivative(st.mapping, face, proxy[2 * r + 1] - proxy[2 * r]);
      tf.ddy = cubeDerivative(st.mapping, face, proxy[2 + c] - proxy[c]);
    }
    if (st.chain) {
      const MipLevel& l0 = st.chain->levels.front();
      tf.lambda = lodFromDerivatives(st.sampler, tf.ddx, tf.ddy, l0.width, l0.height);
    }
  }

  // render.texture.filter = ground_truth (ref/ground_truth.hpp): the texture coordinate at a
  // point of the framebuffer given in pixels, all in double and unsnapped: the barycentrics of
  // the point in the triangle's unsnapped vertices (SetupTri::exact), then uvAt's formulas. False
  // where the perspective denominator sum(l_i / w_i) is not positive (beyond the plane's horizon).
  static bool uvAtPoint(const SetupTri& t, const DrawState& st, double x, double y,
                        glm::dvec2& uv) {
    const std::array<glm::dvec3, 3>& e = t.exact;
    // Spec 28.7.1: l_i = a_i / a, the signed areas of the sub-triangles opposite vertex i.
    auto cross = [&](int i, int j) {
      return (e[i].x - x) * (e[j].y - y) - (e[j].x - x) * (e[i].y - y);
    };
    const double area =
        (e[1].x - e[0].x) * (e[2].y - e[0].y) - (e[2].x - e[0].x) * (e[1].y - e[0].y);
    if (area == 0.0) return false;
    double l[3] = {cross(1, 2) / area, cross(2, 0) / area, cross(0, 1) / area};
    double p[3], sum = 0.0;
    for (int i = 0; i < 3; ++i) {
      p[i] = l[i] * e[i].z;
      sum += p[i];
    }
    if (!(sum > 0.0)) return false;
    const bool affine = st.tex.interpolation == TexInterpolation::Affine;
    double w[3];
    for (int i = 0; i < 3; ++i) w[i] = affine ? l[i] : p[i] / sum;
    glm::dvec2 a[3];
    for (int i = 0; i < 3; ++i) a[i] = {t.var[i][kUv], t.var[i][kUv + 1]};
    const glm::dvec2 uvN = a[0] + w[1] * (a[1] - a[0]) + w[2] * (a[2] - a[0]);
    uv = glm::dvec2(glm::dmat3(st.uvMatrix) * glm::dvec3(uvN, 1.0));
    return true;
  }

  // The integral of the texture over the pixel's square: magnification lookups (bilinear, level
  // 0) at stratified jittered points, each at its own interpolated coordinate; the strata follow
  // the texels the pixel spans (measured between its corners). Seeded by the pixel and the draw.
  TruthEstimate groundTruth(const SetupTri& t, const DrawState& st, int px, int py) const {
    const MipLevel& l0 = st.chain->levels.front();
    const glm::dvec2 size(l0.width, l0.height);
    glm::dvec2 c00, c10, c01, c11;
    glm::vec2 footprint(1e6f);  // a corner beyond the horizon: as many strata as allowed
    if (uvAtPoint(t, st, px, py, c00) && uvAtPoint(t, st, px + 1.0, py, c10) &&
        uvAtPoint(t, st, px, py + 1.0, c01) && uvAtPoint(t, st, px + 1.0, py + 1.0, c11)) {
      auto texels = [&](glm::dvec2 d0, glm::dvec2 d1) {
        return static_cast<float>(std::max(glm::length(d0 * size), glm::length(d1 * size)));
      };
      footprint = {texels(c10 - c00, c11 - c01), texels(c01 - c00, c11 - c10)};
    }
    const PixelIntegrand f = [&](double fx, double fy, glm::vec4& v) {
      glm::dvec2 uv;
      if (!uvAtPoint(t, st, px + fx, py + fy, uv)) return false;
      v = filterBilinear(l0, st.sampler, glm::vec2(uv));
      return true;
    };
    const uint64_t seed =
        (static_cast<uint64_t>(static_cast<uint32_t>(py)) << 32 | static_cast<uint32_t>(px)) ^
        (static_cast<uint64_t>(t.state) * 0x9E3779B97F4A7C15ull);
    return integratePixel(f, footprint, seed);
  }

  glm::vec4 sampleTexture(const SetupTri& t, const DrawState& st, const TexFrag& f) const {
    if (!st.chain) return glm::vec4(1.0f);
    const MipChain& c = *st.chain;
    if (st.tex.groundTruth) {
      truth_ = groundTruth(t, st, f.px, f.py);
      truthSet_ = true;
      return truth_.value;
    }
    return filterTexture(c, st.tex, f.uv, f.ddx, f.ddy, f.lambda);
  }

  // One lookup as render.texture resolved it: the shader filter, else the hardware sampler.
  static glm::vec4 filterTexture(const MipChain& c, const ResolvedTexture& rt, glm::vec2 uv,
                                 glm::vec2 ddx, glm::vec2 ddy, float lambda) {
    if (rt.impl == FilterImpl::Shader)
      return shaderFilter(c, rt.sampler, rt.filter, uv, ddx, ddy, rt.shaderMaxAnisotropy);
    // Hardware anisotropic filtering is implementation-defined (spec "Texel Anisotropic
    // Filtering"); lavapipe's is an EWA on one level (docs/CONVENTIONS.md), modelled by filterEwa.
    if (rt.sampler.anisotropyEnable && lambda > 0.0f)
      return filterEwa(c, rt.sampler, uv, ddx, ddy, rt.sampler.maxAnisotropy);
    return sampleAtLod(c, rt.sampler, uv, lambda);
  }

  // A texture slot's lookups at the quad's four shading points (weights w), with the quad's
  // coarse derivatives (mesh.frag's dFdxCoarse / dFdyCoarse: TR - TL, BL - TL) as the base
  // colour's; white without a texture. The ground-truth filter integrates the base colour only;
  // these slots then take the resolved sampler.
  void slotAt(const SetupTri& t, const TextureSlot& slot, const float w[4][3],
              glm::vec4 out[4]) const {
    for (int k = 0; k < 4; ++k) out[k] = glm::vec4(1.0f);
    if (!slot.chain) return;
    glm::vec2 uv[4];
    for (int k = 0; k < 4; ++k)
      uv[k] = glm::vec2(slot.uvMatrix *
                        glm::vec3(interp2(t, w[k], slot.texCoord == 1 ? kUv1 : kUv0), 1.0f));
    const glm::vec2 ddx = uv[1] - uv[0], ddy = uv[2] - uv[0];
    const MipLevel& l0 = slot.chain->levels.front();
    const float lambda = lodFromDerivatives(slot.tex.sampler, ddx, ddy, l0.width, l0.height);
    ResolvedTexture rt = slot.tex;
    if (rt.groundTruth) rt.impl = FilterImpl::Hardware;
    for (int k = 0; k < 4; ++k) out[k] = filterTexture(*slot.chain, rt, uv[k], ddx, ddy, lambda);
  }

  // Emission (glTF 2.0 3.9.5), metallic / roughness (3.9.2: B and G of the texture times the
  // factors) and occlusion (3.9.6: 1 + strength (R - 1)) at the quad's four shading points.
  void materialAt(const SetupTri& t, const DrawState& st, const float w[4][3],
                  MaterialTerms out[4]) const {
    glm::vec4 e[4], r[4], o[4], nm[4];
    slotAt(t, st.emissive, w, e);
    slotAt(t, st.metalRoughTex, w, r);
    slotAt(t, st.occlusionTex, w, o);
    slotAt(t, st.normalTex, w, nm);
    for (int k = 0; k < 4; ++k) {
      out[k] = {st.emission * glm::vec3(e[k]), st.metalRough * glm::vec2(r[k].b, r[k].g),
                st.occlusionTex.chain ? 1.0f + st.occlusionStrength * (o[k].r - 1.0f) : 1.0f};
      // Normal mapping (glTF 2.0 3.9.3) in the interpolated frame (mesh.vert's vNormal, vTangent).
      if (st.normalTex.chain) {
        out[k].replacesNormal = true;
        out[k].normal =
            mappedNormal(interp3(t, w[k], kNormal), interp3(t, w[k], kTangent),
                         interp(t, w[k], kTangent + 3), glm::vec3(nm[k]), st.normalScale);
      }
    }
  }

  // docs/RENDERING.md "Shading". Returns false when the fragment is discarded.
  // The 1D coordinate of a special map at weights w: from the facing-corrected normal for
  // isophotes and toon, else mesh.vert's per-vertex coordinate, interpolated.
  float specialCoord(const SetupTri& t, const SpecialState& s, const float w[3]) const {
    if (s.p.mode != SpecialMode::Isophote && s.p.mode != SpecialMode::Toon)
      return interp(t, w, kSpecial);
    glm::vec3 n = interp3(t, w, kNormal);
    const float len = glm::length(n);
    if (len > 0.0f) n /= len;
    if (!t.front) n = -n;  // back face of a double-sided material
    return fragmentCoord(s, n, f_.toLight);
  }

  bool shade(const SetupTri& t, const DrawState& st, const float w[3], const TexFrag& f,
             glm::vec4& out, const SpecialShade& sp = {}) const {
    if (f_.debug != DebugView::None) {
      // render.debug: the triangle's distortion through the ramp, unlit, opaque.
      out = glm::vec4(distortionColour(t.heat), 1.0f);
      return true;
    }
    if (st.chain && st.tex.debug != TextureDebug::None) {
      // render.texture.debug: the visualisation replaces the shading (opaque, unlit).
      const MipLevel& l0 = st.chain->levels.front();
      out = debugColor(st.tex.debug, st.sampler, f.ddx, f.ddy, l0.width, l0.height);
      return true;
    }
    // Where a projector does not reach: black (docs/techniques/projection-mappings.md "Projection
    // mappings").
    return finish(t, st, w, f.inside ? sampleTexture(t, st, f) : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f),
                  out, sp, f.terms);
  }

  // The shading after the texture lookup: base colour factor x texture x vertex colour, light,
  // alpha mode. Returns false when the fragment is discarded.
  bool finish(const SetupTri& t, const DrawState& st, const float w[3], const glm::vec4& tex,
              glm::vec4& out, const SpecialShade& sp = {}, const MaterialTerms& mt = {}) const {
    const glm::vec4 color(interp(t, w, kColor), interp(t, w, kColor + 1), interp(t, w, kColor + 2),
                          interp(t, w, kColor + 3));
    glm::vec3 n(interp(t, w, kNormal), interp(t, w, kNormal + 1), interp(t, w, kNormal + 2));
    n = mt.shadingNormal(n);  // the height field's (relief mapping) or the normal map's
    const glm::vec3 direct = f_.lightColor * mt.shadow;  // relief self-shadowing
    glm::vec4 base = st.baseColorFactor * tex * color;
    base = glm::vec4(glm::vec3(base) * sp.factor, base.a);  // special maps
    const bool lit = st.lit && !sp.unlit;                   // as mesh.frag's `lit`
    if (st.lightmap) {
      // Light maps (ref/lightmap.hpp): L over the material's UV set replaces or scales
      // the lighting below.
      const glm::vec3 L =
          st.lightmapIntensity *
          sampleLightmap(*st.lightmap, interp2(t, w, st.lightmapTexcoord ? kUv1 : kUv0));
      glm::vec3 lambert(0.0f);
      if (lit && st.lightmapMode == LightmapMode::Ambient) {
        const float len = glm::length(n);
        if (len > 0.0f) n /= len;
        if (!t.front) n = -n;
        lambert = f_.lightColor * std::max(glm::dot(n, f_.toLight), 0.0f);
      }
      const glm::vec3 k = lightmapFactor(st.lightmapMode, L, lit, f_.ambient, lambert);
      base = glm::vec4(st.lightmapMode == LightmapMode::Only ? k : glm::vec3(base) * k, base.a);
    } else if (lit || (st.pbr && f_.ibl && !st.unlit && !sp.unlit)) {
      // The environment lighting lights pbr materials with the directional light off too (as
      // mesh.frag's iblLit).
      const float len = glm::length(n);
      if (len > 0.0f) n /= len;
      if (!t.front) n = -n;  // back face of a double-sided material
      const float ndotl = std::max(glm::dot(n, f_.toLight), 0.0f);
      if (st.pbr) {
        base = glm::vec4(pbrAt(t, w, glm::vec3(base), n, mt, lit), base.a);
      } else {
        // Toon shading replaces the Lambert term by its ramp.
        const glm::vec3 lambert = sp.replaceLambert ? sp.lambert : glm::vec3(ndotl);
        const glm::vec3 k = glm::vec3(f_.ambient) + direct * lambert;
        base = glm::vec4(glm::vec3(base) * k, base.a);
      }
    }
    if (st.reflection.reflective()) base = addReflection(t, st, w, base, mt);
    base = glm::vec4(glm::vec3(base) + mt.emission, base.a);  // emission is not lit (3.9.5)
    switch (st.alphaMode) {
      case AlphaMode::Opaque:
        out = glm::vec4(glm::vec3(base), 1.0f);
        return true;
      case AlphaMode::Mask:
        // With alpha to coverage the alpha is kept (stored as is, no alphaToOne) and becomes
        // the coverage in shadeQuadAt instead of the alphaCutoff discard.
        if (f_.alphaToCoverage) {
          out = base;
          return true;
        }
        if (base.a < st.alphaCutoff) return false;
        out = glm::vec4(glm::vec3(base), 1.0f);
        return true;
      case AlphaMode::Blend:
        out = base;
        return true;
    }
    return true;
  }

  // render.shading = pbr (ref/pbr.hpp) at weights w: the view direction towards the eye, or
  // against the orthographic camera's rays.
  glm::vec3 pbrAt(const SetupTri& t, const float w[3], glm::vec3 base, glm::vec3 n,
                  const MaterialTerms& mt, bool lit) const {
    PbrInputs in;
    in.baseColor = base;
    in.metallic = mt.metalRough.x;
    in.roughness = mt.metalRough.y;
    in.n = n;
    in.toLight = f_.toLight;
    in.toEye = f_.orthographic ? -glm::normalize(f_.viewForward)
                               : glm::normalize(f_.eye - inputsAt(t, w).worldPos);
    in.light = lit ? f_.lightColor * mt.shadow : glm::vec3(0.0f);  // relief self-shadowing
    in.ambient = f_.ambient * mt.occlusion;  // occlusion darkens indirect light only (3.9.6)
    if (f_.ibl)
      in.ambientRgb = mt.occlusion * iblAmbient(*f_.ibl, f_.iblSettings, base, in.metallic,
                                                in.roughness, n, in.toEye);
    return pbrShade(in);
  }

  // Environment mapping (docs/techniques/projection-mappings.md "Environment mapping"): mix(base,
  // env(r), factor) with r = reflect(v, n), v from the eye to the surface point (orthographic: the
  // view direction), n the shading normal (negated on a back face). The environment is the draw's
  // probe cube, else the file's; with reflection = raytrace r is traced into the scene, the file
  // environment answering a miss (ref/ray_reflection.hpp).
  glm::vec4 addReflection(const SetupTri& t, const DrawState& st, const float w[3], glm::vec4 base,
                          const MaterialTerms& mt) const {
    glm::vec3 n(interp(t, w, kNormal), interp(t, w, kNormal + 1), interp(t, w, kNormal + 2));
    n = mt.shadingNormal(n);  // mesh.frag's shadingNormal: the relief's or the normal map's
    const float len = glm::length(n);
    if (len > 0.0f) n /= len;
    if (!t.front) n = -n;
    const glm::vec3 p = inputsAt(t, w).worldPos;
    const glm::vec3 v =
        f_.orthographic ? glm::normalize(f_.viewForward) : glm::normalize(p - f_.eye);
    const EnvironmentLookup* probe = f_.reflections ? f_.reflections->probeFor(st.draw) : nullptr;
    if (f_.reflections && f_.reflections->raytrace()) {
      const glm::vec3 c =
          f_.reflections->trace(p, n, reflectView(v, n), f_.environment, st.reflectionLod);
      const glm::vec3 rgb(base);
      return glm::vec4(rgb + st.reflection.factor * (c - rgb), base.a);  // GLSL mix
    }
    if (!probe)
      return glm::vec4(
          applyReflection(glm::vec3(base), f_.environment, st.reflection, st.reflectionLod, v, n),
          base.a);
    const float lod = reflectionLod(probe->chain.front(), st.reflection.roughness);
    return glm::vec4(applyReflection(glm::vec3(base), *probe, st.reflection, lod, v, n), base.a);
  }

  // Resolve (spec "Multisample Resolve" / lavapipe: the float average of the samples).
  void resolve(ImageF& out) const {
    const float inv = 1.0f / static_cast<float>(f_.samples);
    for (int y = y0_; y < y1_; ++y)
      for (int x = x0_; x < x1_; ++x) {
        const size_t base = (static_cast<size_t>(y - y0_) * static_cast<size_t>(tw_) +
                             static_cast<size_t>(x - x0_)) *
                            static_cast<size_t>(f_.samples);
        glm::vec4 sum(0.0f);
        if (f_.colorSlots > 0) {
          // CSAA: each entry weighted by the coverage samples that point to it, unknown samples
          // left out (all unknown cannot happen: the last group always finds an entry when
          // every sample of the pixel passes, since then every entry is free).
          int known = 0;
          for (int s = 0; s < f_.samples; ++s)
            if (buf_.slot[base + static_cast<size_t>(s)] >= 0) {
              sum += buf_.color[base + static_cast<size_t>(s)];
              ++known;
            }
          out.set(x, y, known ? sum / static_cast<float>(known) : f_.background);
          continue;
        }
        for (int s = 0; s < f_.samples; ++s) sum += buf_.color[base + static_cast<size_t>(s)];
        out.set(x, y, f_.samples == 1 ? sum : sum * inv);
        if (depthOut_) depthOut_->set(x, y, glm::vec4(buf_.depth[base], 0.0f, 0.0f, 1.0f));
      }
  }

  const Frame& f_;
  TileBuffers& buf_;
  ImageF* depthOut_ = nullptr;
  const glm::ivec2* loc_ = nullptr;
  int x0_ = 0, y0_ = 0, x1_ = 0, y1_ = 0, tw_ = 0;
  // The ground-truth estimate of the fragment being shaded (set by sampleTexture).
  mutable TruthEstimate truth_;
  mutable bool truthSet_ = false;
};

class CpuRenderer final : public Renderer {
 public:
  explicit CpuRenderer(const CpuOptions& o) : options_(o) {
    caps_.name = "moire CPU reference";
    caps_.driver = "moire ref (software)";
    caps_.apiVersion = "1.3";
    caps_.deviceType = "cpu";
    caps_.colorSampleCounts = {1, 2, 4, 8, 16};
    caps_.depthSampleCounts = {1, 2, 4, 8, 16};
    caps_.sampleLocations = false;
    caps_.csaa = true;
    caps_.samplerAnisotropy = false;
    caps_.maxSamplerAnisotropy = 1.0f;
    caps_.subPixelPrecisionBits = kSubPixelBits;
    caps_.subTexelPrecisionBits = 8;
    caps_.mipmapPrecisionBits = 4;
    caps_.maxImageDimension2D = 16384;
  }

  std::string name() const override { return "cpu"; }
  const DeviceCaps& caps() const override { return caps_; }

  ImageF render(const Scene& scene, const RenderSettings& settings) override {
    return render(scene, settings, nullptr);
  }

  // With `env`, every written pixel is also judged against env->image (judgeFilteredImage).
  ImageF render(const Scene& scene, const RenderSettings& settings, EnvelopeJob* env) {
    truth_.reset();
    validateAgainstDevice(settings, caps_, "");
    // render.environment.source = probe: the cubes are captured with this renderer first (six
    // renders per reflective object, core/probe.hpp), every call.
    if (probesWanted(settings)) return render(scene, resolveProbes(*this, scene, settings), env);
    if (settings.post.method == PostMethod::Taa) return renderTaa(scene, settings, env);
    // render.post.smaa.edge_detection = depth: the frame's depth goes to the post pass, as
    // `moire post --depth` hands it in; otherwise none is kept.
    ImageF depth;
    ImageF* const want = smaaNeedsDepth(settings.post) ? &depth : nullptr;
    ImageF frame = renderFrame(scene, settings, want, env);
    // Without render.post `frame` is moved out, not copied (peak memory).
    if (!postActive(settings.post)) return frame;
    return postProcess(frame, settings.post, want);  // render.post
  }

 private:
  // render.post.method = taa: the frame rasterized with this frame's jitter and its depth, then
  // the resolve against the history kept here (ref/taa.hpp); the HUD after it.
  ImageF renderTaa(const Scene& scene, const RenderSettings& settings, EnvelopeJob* env) {
    ImageF depth;
    const ImageF frame = renderFrame(scene, taaFrameSettings(settings), &depth, env);
    RenderSettings centred = settings;
    centred.jitter = glm::vec2(0.0f);
    const ViewSetup view = resolveView(scene, centred);
    const TaaParams p = taaTracker_.begin(view, settings);
    ImageF out = taaHistory_.resolve(frame, depth, p);
    taaTracker_.end(view, settings);
    return settings.post.overlay ? postProcess(out, settings.post, nullptr) : out;
  }

  ImageF renderFrame(const Scene& scene, const RenderSettings& settings, ImageF* depth,
                     EnvelopeJob* env) {
    if (const FsaaPlan fsaa = planFsaa(settings); fsaa.active()) {
      // FSAA (core/frame_plan): the k-times frame, then the mean of each k x k block, a box
      // filter over the output pixel; the depth: the block's top-left large pixel (core
      // smaaFsaaDepth, the GPU path's rule).
      ImageF bigDepth;
      const ImageF hi = renderFrame(scene, fsaa.raster, depth ? &bigDepth : nullptr, nullptr);
      if (depth) *depth = smaaFsaaDepth(bigDepth, fsaa.factor);
      return ref::boxDownsample(hi, fsaa.factor);
    }
    if (settings.width <= 0 || settings.height <= 0)
      throw InputError("", "image",
                       std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                           " is not a valid image size");
    Frame f;
    f.width = settings.width;
    f.height = settings.height;
    f.samples = settings.aa.rasterSamples();
    f.env = env;
    const size_t pixels = static_cast<size_t>(f.width) * static_cast<size_t>(f.height);
    TruthJob truth{std::vector<float>(pixels, -1.0f), std::vector<int>(pixels, 0)};
    f.truth = &truth;
    if (f.samples > kMaxSamples)
      throw InputError("", "render.aa.samples",
                       std::to_string(f.samples) + " samples: the CPU reference stores at most " +
                           std::to_string(kMaxSamples) + " per pixel");
    for (const glm::vec2 p : samplePattern(settings.aa))
      f.loc.emplace_back(static_cast<int>(p.x * kSubPixelOne),
                         static_cast<int>(p.y * kSubPixelOne));
    // Sample-rate shading: at least ceil(N * minSampleShading) invocations per pixel (spec 28.5);
    // like lavapipe (docs/CONVENTIONS.md), every sample when that exceeds 1, else once per pixel.
    f.perSample = settings.aa.sampleShading && f.samples > 1 &&
                  std::ceil(static_cast<float>(f.samples) * settings.aa.minSampleShading) > 1.0f;
    f.centroid = settings.aa.centroid;
    f.alphaToCoverage = settings.aa.alphaToCoverage && f.samples > 1;
    f.colorSlots = settings.aa.method == AaMethod::Csaa ? settings.aa.colorSamples : 0;
    if (settings.aa.method == AaMethod::Csaa &&
        (f.colorSlots < 1 || f.colorSlots >= f.samples || f.perSample))
      throw InputError("", "render.aa.color_samples",
                       "csaa needs 1 <= color_samples < samples (" +
                           std::to_string(settings.aa.colorSamples) + ", " +
                           std::to_string(f.samples) + ") and no sample shading");
    f.background = settings.background;
    f.debug = settings.debug;
    const glm::vec3 d = settings.light.direction;
    f.toLight = glm::length(d) > 0.0f ? -glm::normalize(d) : glm::vec3(0.0f);
    f.lightColor = settings.light.intensity * settings.light.color;
    f.ambient = settings.light.ambient;
    const EnvironmentSettings& es = settings.environment;
    if (settings.shading == ShadingModel::Pbr && es.lighting.enabled && es.map) {
      f.ibl =
          cachedIbl(es.map, es.lighting,
                    options_.threads > 0 ? options_.threads
                                         : static_cast<int>(std::thread::hardware_concurrency()));
      f.iblSettings = es.lighting;
    }
    // render.environment: built only when something reads it (a reflective material or the
    // background), once per render.
    f.envBackground = settings.environment.background && settings.environment.map != nullptr;
    const bool reflective =
        std::any_of(scene.materials.begin(), scene.materials.end(),
                    [](const Material& m) { return m.reflection.reflective(); });
    if (reflective || f.envBackground)
      f.environment = makeEnvironmentLookup(settings.environment, settings.background);
    // Per-draw probe cubes and the ray tracer (render.environment.source / reflection).
    if (reflective) f.reflections = std::make_unique<ReflectionSources>(scene, settings);
    Setup setup(scene, settings, f);
    setup.run();
    for (const std::string& n : setup.notes) std::cerr << "moire: note: " << n << "\n";

    ImageF out(f.width, f.height, f.background);
    if (depth) *depth = ImageF(f.width, f.height, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    const int tiles = f.tilesX * f.tilesY;
    int threads = options_.threads > 0 ? options_.threads
                                       : static_cast<int>(std::thread::hardware_concurrency());
    threads = std::clamp(threads, 1, std::max(1, tiles));
    std::atomic<int> next{0};
    runOnThreads(threads, [&] {
      TileBuffers buf;
      TileRenderer tr(f, buf, depth);
      for (int t = next.fetch_add(1); t < tiles; t = next.fetch_add(1)) tr.render(t, out);
    });
    summarize(truth, f.width, f.height);
    return out;
  }

  // The frame's ground-truth error, kept when any pixel has one (FSAA: the large frame's).
  void summarize(TruthJob& job, int width, int height) {
    TruthErrorReport r;
    double sum = 0.0;
    for (size_t i = 0; i < job.stdError.size(); ++i) {
      if (job.stdError[i] < 0.0f) continue;
      ++r.pixels;
      sum += job.stdError[i];
      r.worst = std::max(r.worst, static_cast<double>(job.stdError[i]));
      r.samples += job.samples[i];
    }
    if (r.pixels == 0) return;
    r.mean = sum / r.pixels;
    r.width = width;
    r.height = height;
    r.perPixel = std::move(job.stdError);
    truth_ = std::move(r);
  }

 public:
  const std::optional<TruthErrorReport>& truthReport() const { return truth_; }

 private:
  CpuOptions options_;
  DeviceCaps caps_;
  std::optional<TruthErrorReport> truth_;
  // render.post.method = taa: the camera and the history of the frame before.
  TaaTracker taaTracker_;
  ref::TaaHistory taaHistory_;
};

}  // namespace

std::unique_ptr<Renderer> makeCpuRenderer(const CpuOptions& options) {
  return std::make_unique<CpuRenderer>(options);
}

std::optional<TruthErrorReport> groundTruthError(const Renderer& renderer) {
  const auto* cpu = dynamic_cast<const CpuRenderer*>(&renderer);
  return cpu ? cpu->truthReport() : std::nullopt;
}

namespace ref {

EnvelopeReport judgeFilteredImage(const Scene& scene, const RenderSettings& settings,
                                  const ImageF& image, const EnvelopeLimits& limits) {
  if (settings.aa.method == AaMethod::Fsaa || settings.aa.rasterSamples() != 1)
    throw InputError("", "render.aa", "the filtering envelope judges single-sample renders only");
  if (settings.post.method != PostMethod::None || settings.post.overlay)
    throw InputError("", "render.post", "the filtering envelope judges renders without post");
  if (image.width != settings.width || image.height != settings.height)
    throw InputError("", "image",
                     "the judged image is " + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + ", the settings " +
                         std::to_string(settings.width) + "x" + std::to_string(settings.height));
  EnvelopeJob job;
  job.image = &image;
  job.limits = limits;
  job.verdict.assign(static_cast<size_t>(image.width) * static_cast<size_t>(image.height),
                     kUntouched);
  EnvelopeReport r;
  r.reference = CpuRenderer(CpuOptions{}).render(scene, settings, &job);
  r.pixels = static_cast<long long>(job.verdict.size());
  auto verdictAt = [&](int x, int y) {
    return job.verdict[static_cast<size_t>(y) * static_cast<size_t>(image.width) +
                       static_cast<size_t>(x)];
  };
  // On the rim of what the reference covered: its 3x3 neighbourhood has pixels with and
  // without a fragment (coverage, not filtering, decides such a pixel).
  auto onSilhouette = [&](int x, int y) {
    bool covered = false, empty = false;
    for (int j = std::max(0, y - 1); j <= std::min(image.height - 1, y + 1); ++j)
      for (int i = std::max(0, x - 1); i <= std::min(image.width - 1, x + 1); ++i)
        (verdictAt(i, j) == kUntouched ? empty : covered) = true;
    return covered && empty;
  };
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      uint8_t v = verdictAt(x, y);
      // No fragment: the background, which only the quick threshold can explain.
      if (v == kUntouched)
        v = segmentWithin(image.at(x, y), r.reference.at(x, y), r.reference.at(x, y),
                          limits.threshold)
                ? kQuick
                : kInvalidNoEnvelope;
      if (v != kQuick) ++r.quickFailed;
      if (v == kInvalid || v == kInvalidNoEnvelope) {
        ++r.invalid;
        if (v == kInvalidNoEnvelope) ++r.notJudged;
        if (onSilhouette(x, y)) ++r.silhouette;
        r.invalidPixels.emplace_back(x, y);
        r.invalidValues.push_back(image.at(x, y));
      }
    }
  return r;
}

}  // namespace ref

ImageF renderAaGroundTruth(const Scene& scene, RenderSettings settings, int k) {
  settings.aa = AaSettings{};
  settings.aa.method = AaMethod::Fsaa;
  settings.aa.fsaaFactor = k;
  settings.post = PostSettings{};
  return CpuRenderer(CpuOptions{}).render(scene, settings);
}

}  // namespace moire

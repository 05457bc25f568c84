#pragma once
// Cube maps rendered from the scene ("reflection mapping": the environment seen from within the
// reflective object) and the ray-traced reflection reference
// (docs/techniques/reflection-probes.md). Scene file: render.environment.source, .probe_point,
// .probe_size, .reflection.
//
// A probe capture renders the scene six times with the same Renderer (GPU or CPU): a 90 degree,
// square view from the probe point along each cube face's major axis, without the reflective
// object itself; the six images become a cube EnvMap (Vulkan face order and orientation, the
// convention of ref::cubeCoord / envCubeCoord) which that object then reflects instead of the
// file environment. Renderers call resolveProbes at the start of render(), so every frame (the
// viewer's included) captures afresh.
#include <memory>
#include <optional>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/envmap.hpp"
#include "core/image.hpp"
#include "core/scene.hpp"

namespace moire {

class Renderer;
struct RenderSettings;

// render.environment.source: what a reflective material reflects.
enum class EnvSource {
  File,   // render.environment.file (or the background colour without one)
  Probe,  // a cube captured from the scene at the object's probe point, every render
};
// render.environment.reflection: how the reflected ray r = reflect(v, n) finds its colour.
enum class ReflectionMethod {
  Lookup,    // an environment-map lookup in direction r (the approximation)
  Raytrace,  // trace r into the scene (a BVH, CPU reference only), the environment on a miss
};
const char* toString(EnvSource s);
const char* toString(ReflectionMethod m);

struct ProbeSettings {
  EnvSource source = EnvSource::File;
  // The capture point for every reflective object; absent: each object's world bounding-box
  // centre.
  std::optional<glm::vec3> point;
  int size = 128;  // face size in texels
  ReflectionMethod reflection = ReflectionMethod::Lookup;

  // Filled by resolveProbes, never by the scene file. One capture per reflective object: the
  // draws (indices into flatten(scene)) that use it and the cube.
  struct Capture {
    std::vector<int> draws;
    glm::vec3 point{0.0f};
    std::shared_ptr<const EnvMap> cube;
  };
  std::vector<Capture> captures;
  // Draws left out of this render (a capture does not see the object it is made for), sorted.
  std::vector<int> hiddenDraws;
  bool resolved = false;  // captures are filled (or none are needed); no capture is made again

  bool hidden(int draw) const;
  // The captured cube for `draw`, or nullptr (then the file environment applies).
  const EnvMap* cubeFor(int draw) const;
};

// A reflective object: its draws (indices into flatten(scene)) and their world bounds. Draws of
// one mesh placed by one node (same mesh, same world matrix) form one object.
struct ProbeObject {
  std::vector<int> draws;
  Aabb bounds;
};
// The objects whose draws have a reflective material (Material::reflection), in draw order.
std::vector<ProbeObject> probeObjects(const Scene& scene, const std::vector<DrawItem>& items);

// Camera of cube face `face` (Vulkan layer order +X, -X, +Y, -Y, +Z, -Z) seen from `p`: looking
// along the face's major axis, up = minus the axis the face's t coordinate grows along (the
// spec's table "Cube map face selection": +X tc = -ry, ... so t grows downwards in the image).
// The renderer's camera is right-handed, the spec's faces are seen mirrored from inside (sc runs
// along -forward x up), so a face is the render with its columns reversed (mirrorColumns).
glm::vec3 probeFaceForward(int face);
glm::vec3 probeFaceUp(int face);
ImageF mirrorColumns(const ImageF& img);

// The settings of one face's render: `base` with a square size x size image, a 90 degree look-at
// camera at `p`, near plane `znear`, one sample and no post-processing, environment source file
// (no capture inside a capture).
RenderSettings probeFaceSettings(const RenderSettings& base, glm::vec3 p, int face, int size,
                                 float znear);

// When base.probe asks for captures (source probe, reflection lookup, not resolved) and the scene
// has reflective objects: captures each object's cube with `renderer` and returns the settings
// with the captures filled and resolved set; otherwise `base` with resolved set.
RenderSettings resolveProbes(Renderer& renderer, const Scene& scene, const RenderSettings& base);
// True when resolveProbes would capture anything (cheap: settings only).
bool probesWanted(const RenderSettings& s);

}  // namespace moire

#pragma once
// Procedural scenes the parity tests build themselves (no files, no third-party content).
#include <functional>

#include "core/scene.hpp"
#include "core/settings.hpp"

namespace moire::test {

// An RGBA8 image from a function of the texel; values are stored as given (already encoded).
Image makeImage(int w, int h, const std::function<glm::u8vec4(int, int)>& texel,
                const std::string& name);
Image checkerImage(int size, int checks, glm::u8vec4 a, glm::u8vec4 b);
// Each cell a distinct colour, dark grid lines: orientation and texel positions are visible.
Image gridImage(int size, int cells, int hueShift = 0);

// Adds an image + texture; returns the texture index.
int addTexture(Scene& s, Image img, const SamplerDesc& sampler, bool srgb = true);
int addMaterial(Scene& s, int texture, glm::vec4 factor = glm::vec4(1.0f),
                AlphaMode mode = AlphaMode::Opaque, bool doubleSided = false);
// Adds a mesh with one primitive and a root node with the given transform.
void addPrimitive(Scene& s, Primitive p, const glm::mat4& world = glm::mat4(1.0f));
Primitive quad(glm::vec3 origin, glm::vec3 edgeU, glm::vec3 edgeV, glm::vec2 uvScale, int material);
// A UV sphere (TEXCOORD_0 = TEXCOORD_1: u around, v pole to pole) with smooth normals, `seg`
// segments around and `rings` from pole to pole.
Primitive uvSphere(glm::vec3 centre, float r, int material, int seg = 32, int rings = 16);

// Orthographic glTF camera looking down -z from z = 10 with one world unit per pixel over a
// width x height image: world (x, y) is framebuffer (x + w/2, h/2 - y).
void addPixelCamera(Scene& s, int width, int height);

// The scenes of the parity suite.
Scene texturedQuadScene();
Scene checkerPlaneScene(Filter filter, MipmapMode mip, bool mipmapped);
Scene multiTextureCubeScene();
// A fan of `n` triangles meeting at the centre of pixel (cx, cy), each a distinct colour,
// BLEND with alpha 0.5 so a pixel drawn twice shows; outer vertices on a square of half size
// `half` px around the centre. Uses addPixelCamera.
Scene fanScene(int width, int height, int cx, int cy, int half);
Scene nearPlaneScene();

RenderSettings settingsFor(int width, int height, bool lit = true);

}  // namespace moire::test

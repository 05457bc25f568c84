#pragma once
// The CPU reference's procedural textures (docs/techniques/procedural-textures.md), written on
// their own from the same rules as shaders/include/procedural_texture.glsl: the scaled
// coordinate, the footprint's axis-aligned bounding box from the fine derivatives, the point or
// box-filtered checker and stripes, the point or frequency-clamped noise. The only code both
// share is core's valueNoise3 lattice (the GPU evaluates its own GLSL copy of it).
#include <glm/vec3.hpp>

#include "core/procedural_texture.hpp"

namespace moire::ref {

// The average of a pulse train of period 1 that is 1 on [0, duty) and 0 elsewhere, over the
// interval [x - w/2, x + w/2] (w >= 0; w = 0: the value at x). Exact box filter (Apodaca and
// Gritz, "Advanced RenderMan", 1999, ch. 11 "Shader Antialiasing", filteredpulsetrain: the
// integral of the pulse train is floor(t) duty + min(fract(t), duty), so the average is a
// difference of two integrals over the width).
float pulseTrainAverage(float x, float w, float duty);

// The pattern's colour (linear RGB) at `coord` (the texture coordinate as (u, v, 0), or the
// object-space position) with its fine screen-space derivatives ddx (along the pixel's row of its
// 2x2 quad) and ddy (along its column), for the analytic filter.
glm::vec3 proceduralColor(const ProceduralTexture& p, glm::vec3 coord, glm::vec3 ddx,
                          glm::vec3 ddy);

// The colour of pixel k (0 TL, 1 TR, 2 BL, 3 BR) of a 2x2 quad from the coordinates at the
// quad's four shading points: dFdxFine / dFdyFine as lavapipe computes them (the difference along
// the pixel's own row, and along its own column), which the GPU shader takes.
glm::vec3 proceduralInQuad(const ProceduralTexture& p, const glm::vec3 coord[4], int k);

}  // namespace moire::ref

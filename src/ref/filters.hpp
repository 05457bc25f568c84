#pragma once
// Texture filters written out by hand (render.texture.filter_impl = shader), the CPU reference's
// own implementation of what shaders/include/filters.glsl does on the GPU, plus the two the
// hardware sampler needs that the spec leaves open: the EWA that lavapipe uses for anisotropic
// filtering, and the debug visualisations. All work on decoded (linear) texels of a MipChain
// built by ref/mip, address modes and border colour from the SamplerDesc, LOD bias and clamp from
// it too (spec "LOD Operation").
//
// Footprint: the texture-coordinate derivatives (ddx, ddy, normalized units, one pair per 2x2
// quad) scaled to texels of level 0 form the Jacobian J = [[ux uy] [vx vy]]; rho_x = |J e_x|,
// rho_y = |J e_y| (spec "Scale Factor Operation").
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "core/sampler.hpp"
#include "core/texture_settings.hpp"
#include "ref/mip.hpp"

namespace moire::ref {

// Nearest texel of level 0: i = floor(u * w) (spec "Texel Selection", NEAREST), wrapped.
glm::vec4 filterNearest(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv);
// Bilinear on one level by the course's formulas: u' = u * w - 1/2, i = floor(u'),
// alpha = u' - i (the fractional weight), the four texels (i, j), (i+1, j), (i, j+1), (i+1, j+1)
// addressed periodically (repeat), clamped, mirrored or as border per the sampler, then
// lerp(lerp(t00, t10, alpha), lerp(t01, t11, alpha), beta).
glm::vec4 filterBilinear(const MipLevel& level, const SamplerDesc& s, glm::vec2 uv);
// The LOD of the isotropic filters: lambda = log2(max(rho_x, rho_y)) + bias, clamped to
// [minLod, maxLod] (spec "LOD Operation").
float isotropicLod(const SamplerDesc& s, glm::vec2 ddx, glm::vec2 ddy, int w, int h);
// Trilinear: bilinear on levels floor(lambda) and floor(lambda) + 1, blended by frac(lambda);
// lambda <= 0: bilinear on level 0.
glm::vec4 filterTrilinearAt(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv,
                            float lambda);
glm::vec4 filterTrilinear(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv, glm::vec2 ddx,
                          glm::vec2 ddy);
// The spec's example anisotropic scheme (spec "Texel Anisotropic Filtering"): rho_max, rho_min
// from rho_x, rho_y; eta = min(rho_max / rho_min, maxAniso); N = ceil(eta) trilinear probes at
// lambda = log2(rho_max / eta) + bias, spaced evenly along the major axis' derivative over the
// footprint: uv + d_major * ((i + 1/2) / N - 1/2), averaged.
glm::vec4 filterAnisotropic(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv,
                            glm::vec2 ddx, glm::vec2 ddy, float maxAniso);
// The same scheme with each probe a lookup of the sampler `s` itself (ref/sampler
// sampleExplicitLod, what textureLod does on the GPU: filter_impl = shader, filter =
// anisotropic_lod) at lambda_base = log2(rho_max / eta); the sampler's bias, clamp, filters and
// mipmap mode apply (trilinear probes for a LINEAR / LINEAR / LINEAR sampler).
glm::vec4 filterAnisotropicLod(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv,
                               glm::vec2 ddx, glm::vec2 ddy, float maxAniso);
// Heckbert's elliptical weighted average (P. Heckbert, "Fundamentals of Texture Mapping and Image
// Warping", 1989, 3.5.8): the ellipse of the footprint's Jacobian, widened by a unit circle (the
// reconstruction filter), Q(du, dv) = A du^2 + B du dv + C dv^2 with A = vx^2 + vy^2 + 1,
// B = -2 (ux vx + uy vy), C = ux^2 + uy^2 + 1, F = A C - B^2 / 4; texels with Q < F weigh
// exp(-2 Q / F) (a Gaussian). One level, chosen from the minor axis: lambda = log2(rho_max / eta)
// + bias (eta as above) rounded to the nearest level; J is scaled to that level's texels.
glm::vec4 filterEwa(const MipChain& chain, const SamplerDesc& s, glm::vec2 uv, glm::vec2 ddx,
                    glm::vec2 ddy, float maxAniso);
// render.texture.filter for filter_impl = shader (not ground_truth, which the renderer does).
glm::vec4 shaderFilter(const MipChain& chain, const SamplerDesc& s, TextureFilter f, glm::vec2 uv,
                       glm::vec2 ddx, glm::vec2 ddy, float maxAniso);

// The discrete decisions of the anisotropic and EWA filters, each taken from a float quantity
// compared with a boundary: which derivative is the major axis (rho_x >= rho_y), how many
// probes (ceil(eta)), which level EWA reads (lambda rounded). The GPU computes the same
// quantities in its own float arithmetic, so near a boundary it may decide the other way;
// the filtering envelope (ref/envelope) evaluates the filter with each nearby decision.
// -1 / 0: decide as filterAnisotropic / filterEwa do.
struct FilterChoice {
  int major = -1;  // 0: ddx, 1: ddy
  int probes = 0;
  int level = -1;
};
glm::vec4 shaderFilter(const MipChain& chain, const SamplerDesc& s, TextureFilter f, glm::vec2 uv,
                       glm::vec2 ddx, glm::vec2 ddy, float maxAniso, const FilterChoice& choice);
// Every combination of the decisions whose quantity lies within a relative `tolerance` of its
// boundary (rho_x vs rho_y, eta vs an integer, lambda vs x.5), the default decision first.
std::vector<FilterChoice> nearbyChoices(const MipChain& chain, const SamplerDesc& s,
                                        TextureFilter f, glm::vec2 ddx, glm::vec2 ddy,
                                        float maxAniso, float tolerance);

// render.texture.debug colours (docs/techniques/texture-filtering.md), from the same footprint:
// mip_level: lambda (isotropic, with bias and clamp) rounded to a level, a distinct colour per
// level (debugPalette); anisotropy: heat(log2(rho_max / rho_min) / 4); texel_density: texels per
// pixel rho = max(rho_x, rho_y), heat((log2(rho) + 4) / 8): blue = 1/16 texel per pixel
// (magnified), green = 1, red = 16 (minified).
glm::vec4 debugColor(TextureDebug d, const SamplerDesc& s, glm::vec2 ddx, glm::vec2 ddy, int w,
                     int h);
glm::vec4 debugPalette(int level);
glm::vec4 heat(float t);  // t in [0, 1] -> blue, cyan, green, yellow, red

}  // namespace moire::ref

#pragma once
// The conformance tests' judgement of a filtered image (VK-GL-CTS, tcuTexLookupVerifier; see
// docs/CONVENTIONS.md "How the conformance tests judge filtering"): a pixel is valid
// when it is within the colour threshold of the ideal value, or else of any value the spec
// allows a conforming sampler to return for it:
// - texel coordinates carry an error of 2^-subTexelPrecisionBits texel (spec "Texel Filtering":
//   the fractional coordinate may be rounded to that many bits) on each level, independently;
// - the interpolated coordinate itself is the reference's double-precision value, the GPU's is
//   float arithmetic on plane equations: its error is modelled as evaluating the coordinate up
//   to 2^-subPixelPrecisionBits px from the pixel centre, the precision the rasterizer works to
//   (a uv offset of up to (|duv/dx| + |duv/dy|) 2^-subPixelPrecisionBits, shared by the levels).
//   This term is moire's, not the conformance tests'. It matters only under extreme
//   minification without mips (the horizon of the checker floor, 50-1000 texels per pixel:
//   lavapipe's point and bilinear samples there differ from the reference on 15 and 431 of
//   76800 px, every one explained by it); below 1/64 texel it is ignored;
// - the scale factor may be any f with max(|m_ux|, |m_vx|) <= f_x <= sqrt(2) (|m_ux| + |m_vx|)
//   (spec "Scale Factor Operation"; likewise f_y, and rho_max = max(f_x, f_y)), so lambda_base
//   lies in [log2 max|m|, log2 (sqrt(2) max(|m_ux| + |m_vx|, |m_uy| + |m_vy|))];
// - that range is widened by 2^-mipmapPrecisionBits (the LOD and the mip blend weight may be
//   rounded to mipmapPrecisionBits, spec "Image Level(s) Selection");
// - the derivatives may come from either row / column of the 2x2 quad (spec "Derivative
//   Operations": coarse derivatives may be computed from any pair of the quad's pixels);
// - NEAREST mipmap mode may round a level selection of x.5 either way.
// With LINEAR mipmap mode the values over a lambda interval inside one level pair form a segment
// (the blend is linear in delta), tested exactly; the sub-texel error is sampled at the centre,
// edges and corners of its box on each level (enough for NEAREST: the box is smaller than a
// texel, so its corners reach every texel it touches). Where the interpolation error counts,
// each level contributes the exact per-channel range of its lookups over the larger box
// (bilinearRange / texelRange) and the mip blend the range those span: looser (channels bounded
// independently), exact for grey textures.
#include <functional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "core/caps.hpp"
#include "core/image.hpp"
#include "core/renderer.hpp"
#include "core/sampler.hpp"
#include "ref/mip.hpp"

namespace moire::ref {

struct EnvelopeLimits {
  int subTexelPrecisionBits = 8;    // VkPhysicalDeviceLimits
  int mipmapPrecisionBits = 4;      // VkPhysicalDeviceLimits
  int subPixelPrecisionBits = 8;    // VkPhysicalDeviceLimits
  float threshold = 4.0f / 255.0f;  // per channel, linear units, on the shaded value
  static EnvelopeLimits of(const DeviceCaps& caps, float threshold);
};

// Texture values a conforming sampler may return: every point of every segment [a, b].
struct TexSegment {
  glm::vec4 a, b;
  // true: every value whose channels each lie between a's and b's (a per-channel range).
  bool range = false;
};

// The largest offset of the interpolated coordinate, in normalized units per axis:
// (|duv/dx| + |duv/dy|) 2^-subPixelPrecisionBits over the quad's derivative choices.
glm::vec2 interpolationReach(const glm::vec2 quadUv[4], const EnvelopeLimits& lim);

// The per-channel range of the texels of `level` a lookup may touch when its coordinate is
// anywhere in uv +- e (normalized): the texels in that box, one more on each side for LINEAR,
// wrapped by desc (border texels give the border colour). The filtered value is continuous
// over the box, so each channel stays within this range (a superset: the channels are bounded
// independently). Used where the box spans so many texels that a grid of lookups would be
// coarse: extreme minification without mips.
TexSegment texelRange(const MipLevel& level, const SamplerDesc& desc, glm::vec2 uv, glm::vec2 e,
                      bool linear);

// lambda_base's allowed interval for the four texture coordinates of a 2x2 quad (TL, TR, BL,
// BR, normalized), level 0 being width x height, before bias and clamp, widened by
// 2^-mipmapPrecisionBits. NaN derivatives give [+inf, +inf] (as finalLod treats NaN).
glm::vec2 lodRange(const glm::vec2 quadUv[4], int width, int height, const EnvelopeLimits& lim);

// Every texture value the spec allows for a lookup at `uv` in the quad `quadUv` (hardware,
// isotropic, normalized coordinates), appended to `out`.
void allowedLookups(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv,
                    const glm::vec2 quadUv[4], const EnvelopeLimits& lim,
                    std::vector<TexSegment>& out);

// The interpolation error's offsets for the quad's lookup at its pixel (see above: up to
// (|duv/dx| + |duv/dy|) 2^-subPixelPrecisionBits, on a grid fine enough for NEAREST), {0} when
// negligible. Filters written in the shader take the coordinate as it is interpolated (their
// floor() and weights are the same float arithmetic on both paths), so this is their whole
// envelope: `filter_impl = shader` nearest and bilinear are judged with it.
// `step` is the largest spacing of the grid in level-0 texels (1/2 reaches every texel for
// NEAREST; LINEAR varies within a texel and needs a finer one), at most 2 maxHalf + 1 points
// per axis.
std::vector<glm::vec2> interpolationOffsets(const glm::vec2 quadUv[4], const MipLevel& base,
                                            const EnvelopeLimits& lim, float step = 0.5f,
                                            int maxHalf = 8);

// True when some point of the segment [a, b] is within `threshold` of g in every channel.
bool segmentWithin(glm::vec4 g, glm::vec4 a, glm::vec4 b, float threshold);
// The exact per-channel range of a bilinear lookup `f` (on a level width x height) over the box
// uv +- e: on each rectangle between texel-centre lines f is bilinear in each channel, so its
// extremes lie at the corners of those rectangles inside the box; evaluated there (at most 64
// lines per axis, beyond that texelRange's bound is used).
TexSegment bilinearRange(const std::function<glm::vec4(glm::vec2)>& f, const MipLevel& level,
                         const SamplerDesc& desc, glm::vec2 uv, glm::vec2 e);
// True when every channel of g is within `threshold` of [min(a, b), max(a, b)].
bool rangeWithin(glm::vec4 g, glm::vec4 a, glm::vec4 b, float threshold);

// The result of judging an image against the reference's envelope.
struct EnvelopeReport {
  ImageF reference;           // the reference's own render of the same scene and settings
  long long pixels = 0;       // every pixel of the image
  long long quickFailed = 0;  // beyond the threshold of the reference value
  long long invalid = 0;      // of those, no allowed combination explains the pixel
  long long notJudged = 0;    // of the invalid: fragments whose filter has no envelope here
  long long silhouette = 0;   // of the invalid: on the rim of the reference's coverage
  std::vector<glm::ivec2> invalidPixels;
  std::vector<glm::vec4> invalidValues;  // the judged image's value at each invalid pixel
  ImageF invalidMask() const;            // white where invalid, the reference darkened elsewhere
  std::string toText() const;
};

// Renders the scene on the CPU reference and judges `image` (the GPU's render of the same scene
// and settings) pixel by pixel. The envelope covers hardware isotropic sampling (every min / mag
// filter and mipmap mode, bias, clamp) and the shader's nearest and bilinear (interpolation
// error only); fragments using other filters (anisotropy, the shader's trilinear, N-probe and
// EWA filters, ground truth, debug views) get the quick threshold only. Single-sample renders only
// (render.aa.samples 1, no FSAA, no post-processing); blended fragments are judged over the
// reference's destination colour. Throws InputError for settings outside that.
EnvelopeReport judgeFilteredImage(const Scene& scene, const RenderSettings& settings,
                                  const ImageF& image, const EnvelopeLimits& limits);

}  // namespace moire::ref

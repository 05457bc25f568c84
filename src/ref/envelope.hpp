#pragma once
// The conformance tests' judgement of a filtered image (VK-GL-CTS, tcuTexLookupVerifier; see
// ../shared/REFERENCE-NOTES.md "How the conformance tests judge filtering"): a pixel is valid
// when it is within the colour threshold of the ideal value, or else of any value the spec
// allows a conforming sampler to return for it:
// - texel coordinates carry an error of 2^-subTexelPrecisionBits texel (spec "Texel Filtering":
//   the fractional coordinate may be rounded to that many bits) on each level, independently;
// - the interpolated coordinate itself is the reference's double-precision value, the GPU's is
//   float arithmetic on plane equations: its error is modelled as evaluating the coordinate up
//   to 2^-subPixelPrecisionBits px from the pixel centre, the precision the rasterizer works to
//   (a uv offset of up to (|duv/dx| + |duv/dy|) 2^-subPixelPrecisionBits, shared by the levels).
//   It matters only under extreme minification: point sampling at the horizon of the checker
//   floor (thousands of texels per pixel) flips texels there (measured: 15 px of 76800);
// - the scale factor may be any f with max(|m_ux|, |m_vx|) <= f_x <= sqrt(2) (|m_ux| + |m_vx|)
//   (spec "Scale Factor Operation"; likewise f_y, and rho_max = max(f_x, f_y)), so lambda_base
//   lies in [log2 max|m|, log2 (sqrt(2) max(|m_ux| + |m_vx|, |m_uy| + |m_vy|))];
// - that range is widened by 2^-mipmapPrecisionBits (the LOD and the mip blend weight may be
//   rounded to mipmapPrecisionBits, spec "Image Level(s) Selection");
// - the derivatives may come from either row / column of the 2x2 quad (spec "Derivative
//   Operations": coarse derivatives may be computed from any pair of the quad's pixels);
// - NEAREST mipmap mode may round a level selection of x.5 either way.
// With LINEAR mipmap mode the values over a lambda interval inside one level pair form a segment
// (the blend is linear in delta), tested exactly; the coordinate error is sampled at the centre,
// edges and corners of its box on each level (enough for NEAREST: the box is smaller than a
// texel, so its corners reach every texel it touches).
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
};

// lambda_base's allowed interval for the four texture coordinates of a 2x2 quad (TL, TR, BL,
// BR, normalized), level 0 being width x height, before bias and clamp, widened by
// 2^-mipmapPrecisionBits. NaN derivatives give [+inf, +inf] (as finalLod treats NaN).
glm::vec2 lodRange(const glm::vec2 quadUv[4], int width, int height, const EnvelopeLimits& lim);

// Every texture value the spec allows for a lookup at `uv` in the quad `quadUv` (hardware,
// isotropic, normalized coordinates), appended to `out`.
void allowedLookups(const MipChain& chain, const SamplerDesc& desc, glm::vec2 uv,
                    const glm::vec2 quadUv[4], const EnvelopeLimits& lim,
                    std::vector<TexSegment>& out);

// True when some point of the segment [a, b] is within `threshold` of g in every channel.
bool segmentWithin(glm::vec4 g, glm::vec4 a, glm::vec4 b, float threshold);

// The result of judging an image against the reference's envelope.
struct EnvelopeReport {
  ImageF reference;           // the reference's own render of the same scene and settings
  long long pixels = 0;       // every pixel of the image
  long long quickFailed = 0;  // beyond the threshold of the reference value
  long long invalid = 0;      // of those, no allowed combination explains the pixel
  long long notJudged = 0;    // of the invalid: fragments whose filter has no envelope here
  std::vector<glm::ivec2> invalidPixels;
  std::vector<glm::vec4> invalidValues;  // the judged image's value at each invalid pixel
  ImageF invalidMask() const;            // white where invalid, the reference darkened elsewhere
  std::string toText() const;
};

// Renders the scene on the CPU reference and judges `image` (the GPU's render of the same scene
// and settings) pixel by pixel. The envelope covers hardware isotropic sampling (every min / mag
// filter and mipmap mode, bias, clamp); fragments using other filters (anisotropy, the shader
// filters, ground truth, debug views) get the quick threshold only. Single-sample renders only
// (render.aa.samples 1, no FSAA, no post-processing); blended fragments are judged over the
// reference's destination colour. Throws InputError for settings outside that.
EnvelopeReport judgeFilteredImage(const Scene& scene, const RenderSettings& settings,
                                  const ImageF& image, const EnvelopeLimits& limits);

}  // namespace moire::ref

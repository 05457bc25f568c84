#include "core/distortion_field.hpp"

#include <algorithm>
#include <cmath>

#include "core/param_distortion.hpp"

namespace moire {

std::vector<float> distortionField(const Primitive& p, int texCoord, DebugView view) {
  if (view == DebugView::None) return {};
  std::vector<glm::dvec3> pos(p.vertices.size());
  std::vector<glm::dvec2> uv(p.vertices.size());
  for (size_t i = 0; i < p.vertices.size(); ++i) {
    pos[i] = glm::dvec3(p.vertices[i].position);
    uv[i] = glm::dvec2(texCoord == 1 ? p.vertices[i].uv1 : p.vertices[i].uv0);
  }
  std::vector<uint32_t> idx(p.indices.begin(), p.indices.begin() + p.indices.size() / 3 * 3);
  for (uint32_t& i : idx)
    if (i >= p.vertices.size()) i = 0;  // out of range: the renderers refuse the primitive
  const param::MeshDistortion d = param::measure(pos, uv, idx);
  std::vector<float> out(d.triangles.size());
  for (size_t t = 0; t < d.triangles.size(); ++t) {
    const param::TriangleDistortion& td = d.triangles[t];
    if (td.degenerate || td.flipped) {
      out[t] = kDistortionInvalid;
      continue;
    }
    double m = 1.0;
    switch (view) {
      case DebugView::None:
      case DebugView::DistortionAngle:
        m = td.angle;
        break;
      case DebugView::DistortionArea:
        m = td.area;
        break;
      case DebugView::StretchL2:
        m = td.stretchL2;
        break;
      case DebugView::StretchLinf:
        m = td.stretchLinf;
        break;
    }
    // An infinite angle (gamma 0 within the degenerate threshold) is simply off the ramp.
    const double v = std::abs(std::log2(m));
    out[t] = static_cast<float>(std::isfinite(v) ? std::min(v, 1e6) : 1e6);
  }
  return out;
}

}  // namespace moire

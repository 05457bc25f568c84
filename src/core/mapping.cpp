#include "core/mapping.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/camera.hpp"
#include "core/scene.hpp"

namespace moire {

void proxyFrame(glm::vec3 axis, glm::vec3& u, glm::vec3& v, glm::vec3& a) {
  a = glm::normalize(axis);
  // The object axis least aligned with A (x before y before z on ties), Gram-Schmidt against A:
  // for A = +z this gives U = +x, V = +y (a planar map seen from +z is upright); for A = +y,
  // U = +x, V = -z.
  const glm::vec3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(a[i]) < std::abs(a[best])) best = i;
  u = glm::normalize(e[best] - glm::dot(e[best], a) * a);
  v = glm::cross(a, u);
}

namespace {

// Rows of the object -> proxy frame matrix: p' = (d.U, d.V, d.A), d = p - origin, each row
// divided by the matching entry of `div`.
glm::mat4 frameMatrix(glm::vec3 u, glm::vec3 v, glm::vec3 a, glm::vec3 origin, glm::vec3 div) {
  glm::mat4 m(1.0f);
  const glm::vec3 rows[3] = {u / div.x, v / div.y, a / div.z};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[c][r] = rows[r][c];  // glm is column-major: m[col][row]
    m[3][r] = -glm::dot(rows[r], origin);
  }
  return m;
}

// Extents of the box along the frame's three directions (the box of its 8 corners there).
glm::vec3 extentsIn(const Aabb& b, glm::vec3 u, glm::vec3 v, glm::vec3 a) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 c((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y,
                      (i & 4) ? b.max.z : b.min.z);
    const glm::vec3 p(glm::dot(c, u), glm::dot(c, v), glm::dot(c, a));
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return hi - lo;
}

// A zero extent (a flat mesh seen edge-on) would divide by zero; 1 keeps the map finite.
glm::vec3 nonZero(glm::vec3 s) {
  for (int i = 0; i < 3; ++i)
    if (!(s[i] > 0.0f)) s[i] = 1.0f;
  return s;
}

}  // namespace

ResolvedMapping resolveMapping(const MappingSettings& m, const Aabb& bounds,
                               const glm::mat4& world) {
  ResolvedMapping r;
  r.type = m.type;
  r.repeat = m.repeat;
  const Aabb b = bounds.valid() ? bounds : Aabb{glm::vec3(-1.0f), glm::vec3(1.0f)};
  const glm::vec3 origin = m.origin.value_or(b.center());
  switch (m.type) {
    case MappingType::Uv:
      break;
    case MappingType::Planar:
    case MappingType::Cylinder:
    case MappingType::Sphere: {
      glm::vec3 u, v, a;
      const glm::vec3 dflt =
          m.type == MappingType::Planar ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
      proxyFrame(m.axis.value_or(dflt), u, v, a);
      const glm::vec3 size = nonZero(m.size.value_or(extentsIn(b, u, v, a)));
      glm::vec3 div(1.0f);
      if (m.type == MappingType::Planar) div = glm::vec3(size.x, size.y, 1.0f);
      if (m.type == MappingType::Cylinder) div = glm::vec3(1.0f, 1.0f, size.z);
      r.toProxy = frameMatrix(u, v, a, origin, div);
      if (m.type != MappingType::Planar) r.uPeriod = m.repeat.x;
      break;
    }
    case MappingType::Cube: {
      const glm::vec3 size = nonZero(m.size.value_or(b.max - b.min));
      r.toProxy = frameMatrix({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, origin, 0.5f * size);
      break;
    }
    case MappingType::Projective: {
      const ProjectorSettings& p = m.projector;
      // The camera conventions of resolveView (Vulkan clip space, y down), so v = 0 is the top
      // of the projected image as it is of a rendered one; an infinite far plane: every point
      // in front of the projector is lit.
      const glm::mat4 view = glm::lookAtRH(p.position, p.target, p.up);
      const glm::mat4 proj =
          perspectiveVk(glm::radians(p.fovDegrees), p.aspect, 1e-3f, std::nullopt);
      r.toProxy = proj * view * world;
      break;
    }
  }
  return r;
}

}  // namespace moire

// Ear clipping of the OBJ loader's polygons (obj_triangulate.h).
#include "scene/obj_triangulate.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace phong::obj_detail {

void triangulate_polygon(const std::vector<int>& corners, const std::vector<Vec3>& positions,
                         std::vector<glm::ivec3>& out, std::size_t& budget) {
  const std::size_t n = corners.size();
  const auto p = [&](std::size_t k) { return positions[static_cast<std::size_t>(corners[k])]; };
  Vec3 normal{0, 0, 0};
  for (std::size_t k = 0; k < n; ++k) normal += glm::cross(p(k) - p(0), p((k + 1) % n) - p(0));
  // Project by dropping the dominant axis; `sign` makes counter-clockwise (about the normal)
  // positive in the projected plane.
  int drop = 2;
  if (std::abs(normal.x) >= std::abs(normal.y) && std::abs(normal.x) >= std::abs(normal.z))
    drop = 0;
  else if (std::abs(normal.y) >= std::abs(normal.z))
    drop = 1;
  const double sign = normal[drop] >= 0 ? 1.0 : -1.0;
  const int u_axis = (drop + 1) % 3;
  const int v_axis = (drop + 2) % 3;
  const auto cross2 = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    return sign * ((b[u_axis] - a[u_axis]) * (c[v_axis] - a[v_axis]) -
                   (b[v_axis] - a[v_axis]) * (c[u_axis] - a[u_axis]));
  };

  std::vector<std::size_t> rest(n);
  for (std::size_t k = 0; k < n; ++k) rest[k] = k;
  const bool metered = n > kSmallPolygon;
  std::size_t unmetered = 0;
  std::size_t& work_left = metered ? budget : unmetered;
  std::size_t work = 0;  // spent on this polygon
  const auto spent = [&] { return metered && work > work_left; };
  while (rest.size() > 3) {
    const std::size_t m = rest.size();
    if (spent()) {
      for (std::size_t k = 1; k + 1 < m; ++k)
        out.emplace_back(corners[rest[0]], corners[rest[k]], corners[rest[k + 1]]);
      work_left = 0;
      return;
    }
    work += m;  // the erase below
    std::size_t clip = 1;
    for (std::size_t t = 0; t < m && !spent(); ++t) {
      const std::size_t i = (1 + t) % m;
      const Vec3 a = p(rest[(i + m - 1) % m]);
      const Vec3 b = p(rest[i]);
      const Vec3 c = p(rest[(i + 1) % m]);
      if (!(cross2(a, b, c) > 0)) continue;
      bool blocked = false;
      work += m;
      for (std::size_t k = 0; k < m && !blocked; ++k) {
        const Vec3 q = p(rest[k]);
        if (q == a || q == b || q == c) continue;
        blocked = cross2(a, b, q) >= 0 && cross2(b, c, q) >= 0 && cross2(c, a, q) >= 0;
      }
      if (!blocked) {
        clip = i;
        break;
      }
    }
    out.emplace_back(corners[rest[(clip + m - 1) % m]], corners[rest[clip]],
                     corners[rest[(clip + 1) % m]]);
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(clip));
  }
  out.emplace_back(corners[rest[0]], corners[rest[1]], corners[rest[2]]);
  work_left -= std::min(work, work_left);
}


}  // namespace phong::obj_detail

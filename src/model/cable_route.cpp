#include "cdcr/model/cable_route.hpp"

#include <algorithm>
#include <cmath>

namespace cdcr {

std::vector<double> sheetPositions(const Module& m) {
  const SheetSpec& sh = m.sheets;
  std::vector<double> at;
  at.reserve(static_cast<std::size_t>(std::max(0, sh.count)));
  for (int i = 0; i < sh.count; ++i)
    at.push_back(sh.positions.empty() ? m.length * (i + 1) / sh.count : sh.positions[static_cast<std::size_t>(i)]);
  return at;
}

Eigen::Vector3d straightOffset(const Robot& robot, int cable) {
  const Module& mk = robot.modules.at(static_cast<std::size_t>(cable / 2));
  const Eigen::Vector3d e(std::cos(mk.plane_angle), std::sin(mk.plane_angle), 0.0);
  return (cable % 2 == 0 ? 0.5 : -0.5) * mk.cable_distance * e;
}

bool hasCableRoutes(const Robot& robot) {
  return std::any_of(robot.modules.begin(), robot.modules.end(), [](const Module& m) { return !m.routes.empty(); });
}

CablePath cablePath(const Robot& robot, int cable) {
  CablePath path;
  const Eigen::Vector3d straight = straightOffset(robot, cable);
  const int k = cable / 2;
  double base = 0.0;  // arc length of module j's base
  for (int j = 0; j <= k; ++j) {
    const Module& m = robot.modules[static_cast<std::size_t>(j)];
    const CableRoute* route = nullptr;
    for (const CableRoute& rt : m.routes)
      if (rt.cable == cable) route = &rt;
    path.routed = path.routed || route != nullptr;
    const std::vector<double> at = sheetPositions(m);
    for (std::size_t i = 0; i < at.size(); ++i) {
      path.s.push_back(base + at[i]);
      path.r.push_back(route ? Eigen::Vector3d(route->holes[i].x(), route->holes[i].y(), 0.0) : straight);
    }
    base += m.length;
  }
  path.end = base;
  if (path.s.empty()) {
    path.s.push_back(0.0);
    path.r.push_back(straight);
  }
  return path;
}

namespace {
// The piece [s_i, s_{i+1}) that holds x: i in -1 (before the first hole) .. n-1 (after the last).
long pieceOf(const CablePath& p, double x) { return static_cast<long>(std::upper_bound(p.s.begin(), p.s.end(), x) - p.s.begin()) - 1; }
}  // namespace

Eigen::Vector3d CablePath::at(double x) const {
  const long i = pieceOf(*this, x);
  if (i < 0) return r.front();
  if (i + 1 >= static_cast<long>(s.size())) return r.back();
  const auto a = static_cast<std::size_t>(i);
  const double w = (x - s[a]) / (s[a + 1] - s[a]);
  return (1.0 - w) * r[a] + w * r[a + 1];
}

Eigen::Vector3d CablePath::slope(double x) const {
  const long i = pieceOf(*this, x);
  if (i < 0 || i + 1 >= static_cast<long>(s.size())) return Eigen::Vector3d::Zero();
  const auto a = static_cast<std::size_t>(i);
  return (r[a + 1] - r[a]) / (s[a + 1] - s[a]);
}

}  // namespace cdcr

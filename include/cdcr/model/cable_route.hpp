// The path of a cable through the sheets' holes as the cosserat model takes it (docs/models.md,
// "Cable routes"): its offset r(s) from the backbone, in the backbone's frame, as a function of
// the arc length s from the robot's base. r is linear between the holes of consecutive sheets
// (module boundaries included), constant before the first hole (the cable leaves the base plate
// parallel to the backbone) and after the last (up to its anchor, its module's tip). A cable with
// no route in any module keeps its straight offset +-d_k/2 e_k all along.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "cdcr/model/robot.hpp"

namespace cdcr {

struct CablePath {
  std::vector<double> s;           ///< arc positions of the holes from the robot's base, ascending [m]
  std::vector<Eigen::Vector3d> r;  ///< the offset at each (z = 0) [m]
  double end = 0.0;                ///< the anchor: the arc length of the cable's module's tip [m]
  bool routed = false;             ///< some module gives this cable a route (else r is the straight offset)

  /// r(x) and its slope dr/ds on the piece that holds x (the right-hand piece at a hole) [m, -].
  Eigen::Vector3d at(double x) const;
  Eigen::Vector3d slope(double x) const;
};

/// The straight offset of cable c: +d_k/2 e_k for cable k_1, -d_k/2 e_k for k_2, e_k = Rz(phi_k) e_x [m].
Eigen::Vector3d straightOffset(const Robot& robot, int cable);

/// The path of cable c (0 <= c < 2N) through the holes of the sheets of modules 1..k(c).
CablePath cablePath(const Robot& robot, int cable);

/// Whether any module gives any cable a route.
bool hasCableRoutes(const Robot& robot);

/// The arc positions of a module's sheets from its base (SheetSpec::positions, or evenly spaced) [m].
std::vector<double> sheetPositions(const Module& module);

}  // namespace cdcr

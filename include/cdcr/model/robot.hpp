// Robot description: a serial chain of constant-curvature modules (a value type).
//
// The description says what the robot *is*; it holds no state and no scratch memory.
// Algorithms take it by const reference together with a `Data` workspace built from it
// (see data.hpp), so that many simulations can share one description.
//
// Conventions (docs/conventions.md): SI units; base frame z up, the robot stands along +z;
// module k bends in the plane at angle phi_k about its local z axis,
//   R_k,lcl(s) = Rz(phi_k) Ry(theta_k s / l_k) Rz(-phi_k),
// which is the paper's Eq. (2) for phi = (0, 90 deg).
#pragma once

#include "cdcr/eigen_abi.hpp"  // the Eigen configuration check (before any other Eigen header)
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "cdcr/errors.hpp"

namespace cdcr {

/// The rigid sheets a module's backbone carries (used by the pcc model's `sheets` mass
/// distribution; the cc model lumps them into the module's mass and inertia).
struct SheetSpec {
  int count = 0;                     ///< number of sheets on the module (0: none described) [-]
  double mass = 0.0;                 ///< mass of one sheet [kg]
  Eigen::Vector3d inertia{0, 0, 0};  ///< principal inertia of one sheet (I_x, I_y, I_z) about its centre,
                                     ///< in the backbone's local frame at the sheet [kg m^2]
  /// Arc positions of the sheets from the module's base, ascending, in (0, length] [m].
  /// Empty: evenly spaced, s_i = i length / count, i = 1..count (the last at the module's tip).
  std::vector<double> positions;
};

/// A cable's holes in one module's sheets (the cosserat model's cable routes): the cable passes
/// through the hole of every sheet of the module at an offset from the backbone. Straight,
/// helical or converging routes are lists of offsets (model/cable_route.hpp).
struct CableRoute {
  int cable = 0;  ///< the cable (0-based, 2(k-1) + (j-1) for cable k_j), of this module or of a distal one [-]
  /// (x, y) of the hole in every sheet of the module, base to tip, in the backbone's frame (the
  /// base frame's x and y carried along the strip, as the plane angles are measured) [m]
  std::vector<Eigen::Vector2d> holes;
};

/// One constant-curvature module: a bendable backbone with its movable mass and one
/// antagonistic cable pair in its bending plane.
struct Module {
  double length = 0.0;                 ///< l_k: backbone length (inextensible) [m]
  double plane_angle = 0.0;            ///< phi_k: bending-plane angle about the local z axis [rad]
  double mass = 0.0;                   ///< m_k: movable mass (sheets + backbone) [kg]
  Eigen::Vector3d inertia{0, 0, 0};    ///< (I_x, I_y, I_z): principal inertia of the movable part at
                                       ///< its mid-point frame, Eq. (11) [kg m^2]
  double bending_stiffness = 0.0;      ///< E I_b: flexural rigidity of the backbone [N m^2]
  double damping = 0.0;                ///< c_k: viscous structural damping, torque -c_k dtheta_k [N m s/rad]
  double cable_distance = 0.0;         ///< d_k: distance between the module's two cables; each runs at
                                       ///< d_k/2 from the backbone in the bending plane [m]
  SheetSpec sheets;                    ///< the sheets on the backbone (pcc model, `sheets` distribution)
  double bending_stiffness_out = 0.0;  ///< cosserat: E I about the bending direction, out of the plane [N m^2]; 0: not given
  double torsional_stiffness = 0.0;    ///< cosserat: G J about the tangent [N m^2]; 0: not given
  double friction_coefficient =
      0.0;  ///< cosserat: Coulomb coefficient of every cable in the holes of this module's sheets (capstan friction) [-]; 0: none
  /// cosserat: the holes of cables in this module's sheets, for the cables that do not run
  /// straight; a cable without a route here passes this module's sheets at its straight offset
  /// (+-cable_distance/2 of its own module, in that module's plane). Needs sheets.count > 0.
  std::vector<CableRoute> routes;
};

/// Which model of the robot's mechanics the simulation, statics and controllers use.
enum class ModelType {
  cc,        ///< one constant-curvature arc per module, the mass at the arc's centre of mass (the paper's model)
  pcc,       ///< piecewise constant curvature: `segments` arcs per module, distributed mass (models/pcc.hpp)
  cosserat,  ///< a Kirchhoff rod with tendons: statics by shooting (models/cosserat.hpp), dynamics by the strain rod
             ///< (models/strain_rod.hpp)
};

/// How the pcc model distributes a module's mass along its arc.
enum class MassDistribution {
  automatic,  ///< `sheets` when every module describes its sheets (sheets.count > 0), else `uniform`
  uniform,    ///< the module's mass and rotary inertia spread evenly along the arc
  sheets,     ///< the strip's own mass (module mass - sheets) spread evenly, plus the rigid sheets
};

/// The model choice and its resolution.
struct ModelSpec {
  ModelType type = ModelType::cc;
  int segments = 1;  ///< pcc: sub-segments per module, >= 1 [-]
  MassDistribution mass_distribution = MassDistribution::automatic;
  int nodes = 60;  ///< cosserat: Runge-Kutta steps per module, >= 1 [-]
};

/// A serial robot of N >= 1 constant-curvature modules, plus gravity.
struct Robot {
  std::string name;                      ///< free text, for reports
  std::vector<Module> modules;           ///< base to tip
  Eigen::Vector3d gravity{0, 0, -9.81};  ///< gravitational acceleration in the base frame [m/s^2]
  ModelSpec model;                       ///< the mechanics model (default: the paper's cc)

  /// Number of modules N = number of generalized coordinates (bending angles).
  int nq() const { return static_cast<int>(modules.size()); }
  /// Number of cables, 2N: cable (k, j), j = 1, 2, has index 2(k-1) + (j-1).
  int ncables() const { return 2 * nq(); }

  /// Throws InvalidParameter naming the first non-physical field and its value.
  void validate() const;
};

/// Name of cable `index` (0-based) as "<k>_<j>", k the 1-based module, j = 1 or 2.
std::string cableName(int index);
/// The 0-based index of the cable named "<k>_<j>" (k >= 1 a module's number, j = 1 or 2, in
/// decimal digits), or -1 if the text is not such a name; whether the robot has that module is
/// the caller's check.
int cableIndexOf(std::string_view name);

}  // namespace cdcr

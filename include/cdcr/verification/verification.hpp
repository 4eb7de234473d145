// The verification suite: the models against exact results of continuum mechanics.
//
// Each check builds its robot, runs a model at one or more resolutions, and compares with a
// reference computed here independently of the models (a root of the Euler-Bernoulli
// frequency equation, a shooting solution of the elastica or of the heavy column), so that a
// wrong model fails the check. `cdcr verify` prints them; the tests assert them.
// The cases and their literature values: docs/verification.md.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdcr/model/robot.hpp"

namespace cdcr::verification {

/// One comparison of a computed value with its continuum-mechanics value.
struct Check {
  std::string name;        ///< e.g. "cantilever.f1"
  std::string model;       ///< "cc" or "pcc"
  int segments = 1;        ///< resolution: sub-segments per module [-]
  double computed = 0.0;   ///< the model's value [unit]
  double reference = 0.0;  ///< the continuum value [unit]
  double error = 0.0;      ///< |computed - reference| / |reference| (relative), or / length for positions [-]
  double tolerance = 0.0;  ///< the error a passing check must stay below [-]; 0: reported only
  std::string unit;        ///< of computed and reference
  bool passed = true;
};

/// A check of `model` at `segments` with its error: it passes when error <= tolerance, and
/// whatever the error when the tolerance is 0 (a value reported only; a NaN error fails).
Check makeCheck(std::string name, std::string model, int segments, double computed, double reference, double error, double tolerance,
                std::string unit);

/// The r-th root (r = 1, 2, ...) of cos x cosh x = -1, the clamped-free Euler-Bernoulli beam's
/// beta_r l (1.8751, 4.6941, 7.8548, ...), by Newton's method from the asymptotic guess.
double cantileverBeta(int r);

/// Tip (x, z) / l of a cantilever of length l clamped upright at the origin under a dead tip
/// force F perpendicular to its undeformed axis (along +x), alpha = F l^2 / (E I), without
/// gravity: the elastica EI phi'' = -F cos phi, phi(0) = 0, phi'(l) = 0, solved by shooting on
/// phi'(0) (bisection, RK4 with 4000 steps).
Eigen::Vector2d elasticaTip(double alpha);

/// Greenhill's heavy column: the smallest w l^3 / (E I) at which an upright clamped-free
/// column of weight w per unit length buckles (7.837), from EI theta'' + w (l - s) theta = 0,
/// theta(0) = 0, theta'(l) = 0 by shooting on the load.
double greenhillCriticalLoad();

/// A single uniform module of the paper's robot's length, mass and E I, upright, bending in
/// the x-z plane, without rotary inertia and without gravity: the verification cases' robot.
Robot uniformModule(ModelType type, int segments);

/// Natural frequencies [Hz] about the straight rest pose (ascending; 0 for an unstable mode)
/// of `robot`'s model, from the generalized eigenproblem dK/dq(0) v = omega^2 M(0) v.
std::vector<double> restFrequencies(const Robot& robot);

/// The checks of docs/verification.md. `quick` runs the coarse resolutions only (for tests
/// that need the table's shape, not its finest point).
std::vector<Check> runAll(bool quick = false);

}  // namespace cdcr::verification

// Cable-tension inputs of an open-loop run: profiles of time, one cable each, summed per cable.
#pragma once

#include "cdcr/eigen_abi.hpp"  // the Eigen configuration check (before any other Eigen header)
#include <Eigen/Core>
#include <string>
#include <vector>

namespace cdcr {

/// One tension profile on one cable [N]. Every profile is non-negative for all t
/// (cables only pull); validate() enforces it.
struct TensionProfile {
  enum class Kind { Constant, Step, Ramp, Sine, Table };
  Kind kind = Kind::Constant;
  int cable = 0;                         ///< 0-based cable index, 2(k-1) + (j-1) for cable (k, j)
  double value = 0.0;                    ///< Constant: the tension; Step: the tension from t0 on [N]
  double before = 0.0;                   ///< Step: the tension before t0 [N]
  double t0 = 0.0;                       ///< Step: switching time; Ramp: start [s]
  double t1 = 0.0;                       ///< Ramp: end [s]
  double from = 0.0, to = 0.0;           ///< Ramp: tension before t0 and after t1 [N]
  double offset = 0.0, amplitude = 0.0;  ///< Sine: offset + amplitude sin(2 pi f t + phase) [N]
  double frequency = 0.0;                ///< Sine [Hz]
  double phase = 0.0;                    ///< Sine [rad]
  std::vector<double> times, values;     ///< Table: knots [s] and tensions [N], linear in between,
                                         ///< held constant outside
  double operator()(double t) const;
  /// Times where the profile jumps or kinks (the integrator restarts there).
  std::vector<double> breakpoints() const;
  /// Throws std::invalid_argument naming the field for a non-finite, negative or
  /// inconsistent profile; `where` prefixes the message (e.g. "inputs[2]").
  void validate(const std::string& where, int ncables) const;
};

/// All inputs of a run.
struct InputSchedule {
  int ncables = 0;
  std::vector<TensionProfile> profiles;
  /// Tensions of every cable at time t into F (size ncables) [N].
  void tensions(double t, Eigen::Ref<Eigen::VectorXd> F) const;
  std::vector<double> breakpoints() const;
};

}  // namespace cdcr

// Open-loop simulation of a robot under cable-tension inputs (paper Sec. 5.1-5.2).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdcr/integration/integrator.hpp"
#include "cdcr/model/robot.hpp"
#include "cdcr/simulation/inputs.hpp"

namespace cdcr {

/// Everything that defines one run.
struct Scenario {
  std::string name;
  Robot robot;
  Eigen::VectorXd q0;     ///< initial bending angles [rad]
  Eigen::VectorXd qd0;    ///< initial bending rates [rad/s]
  InputSchedule inputs;   ///< cable tensions [N]
  double duration = 1.0;  ///< [s], > 0
  double dt_out = 1e-3;   ///< output grid spacing [s], > 0
  IntegratorOptions integrator;
  /// Throws std::invalid_argument / InvalidParameter naming the bad field.
  void validate() const;
  /// The output grid 0, dt, 2 dt, ..., duration (the last point is `duration` itself).
  std::vector<double> outputTimes() const;
};

/// The state on the output grid. Row i of q, qd, F is sample i.
struct Trajectory {
  std::vector<double> t;  ///< [s]
  Eigen::MatrixXd q;      ///< samples x N: the module bending angles theta_k [rad]
  Eigen::MatrixXd qd;     ///< samples x N: their rates [rad/s]
  /// samples x nq: the model's own coordinates and rates when it has more than the module
  /// angles (the pcc model's segment angles); empty for the cc model, whose coordinates are q.
  Eigen::MatrixXd x, xd;
  Eigen::MatrixXd F;  ///< samples x 2N cable tensions applied [N]
  IntegrationResult integration;
};

/// Integrates the forward dynamics M qdd + c + K + D qd = Q(F(t)) of the robot's model
/// (plant/plant.hpp); q0, qd0 are module angles and rates. On divergence the
/// trajectory holds the finite samples before it and integration.status says so.
Trajectory simulate(const Scenario& scenario);

/// A table of named columns on the output grid.
struct Table {
  std::vector<std::string> names;
  Eigen::MatrixXd values;                              ///< samples x columns
  Eigen::Index column(const std::string& name) const;  ///< -1 if absent
};

/// The time series of a run: t, theta<k>, dtheta<k>, F<k>_<j>, L<k>_<j>, tip_x/y/z (robot
/// tip), tip<k>_x/y/z (end tip of every module), T, U. All SI.
Table timeSeries(const Robot& robot, const Trajectory& trajectory);

/// Reductions of a run that a report quotes.
struct RunSummary {
  std::vector<double> tip_max_displacement;     ///< per module: max_t |tip_k(t) - tip_k(0)| [m]
  std::vector<Eigen::Vector3d> tip_final;       ///< per module: end tip at the last sample [m]
  double energy_initial = 0, energy_final = 0;  ///< T + U [J]
  double energy_max_drift = 0;                  ///< max_t |E(t) - E(0)| [J]; a conservation error when `conservative`
  bool conservative = false;                    ///< no inputs and no damping: E must stay constant
  std::vector<double> peak_angle;               ///< per module: max_t |theta_k(t)| [rad]
  std::vector<double> peak_time;                ///< per module: the first sample time at which peak_angle is reached [s]
  /// per module: the frequency of the largest spectral peak of theta_k(t) minus its mean (Hann
  /// window, zero-padded FFT, parabolic interpolation between bins) [Hz]; 0 if theta_k is
  /// constant (below 1e-12 rad) or the run has fewer than 4 samples
  std::vector<double> dominant_frequency;
};
RunSummary summarize(const Scenario& scenario, const Table& series);

}  // namespace cdcr

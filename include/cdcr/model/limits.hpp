// Resource limits: the largest inputs any entry point accepts, checked up front (before any
// work) so that a run can neither exhaust memory nor run without end. Each limit is far above
// what the paper's experiments need; the table with the reasons is in docs/scenario-file.md,
// "Limits".
#pragma once

#include <cstddef>
#include <string>

namespace cdcr::limits {

/// Modules of a robot: Data holds N dM/dq_k matrices of N x N, i.e. N^3 numbers (8 MB at 100).
inline constexpr int kModules = 100;
/// Coordinates of the pcc model (modules x model.segments): its workspace holds a few dense
/// S x S matrices (M, dK/dq, the Cholesky factor; 0.7 GB measured at 4096) and every solve costs S^3/3.
inline constexpr int kCoordinates = 4096;
/// Sheets of a robot (the sum of every module's sheets.count): the pcc model's bodies.
inline constexpr int kSheets = 100000;
/// Values (samples x columns) of a run's time series, held in memory and written as CSV:
/// 400 MB as doubles, about 1.2 GB as text (a 1000 s closed loop at 1 ms holds 2.8e7).
inline constexpr double kOutputValues = 5e7;
/// Controller samples of a sampled loop (duration / sample_time): each is one integrator
/// restart; ten times the longest whole-run fractional memory (10^7 samples).
inline constexpr double kControllerSamples = 1e8;
/// integrator.max_steps: the largest step budget a file may ask for.
inline constexpr long kIntegratorSteps = 1'000'000'000;
/// Knots of a path reference (trajectory.duration / knot_spacing): one IK solve each.
inline constexpr double kPathKnots = 1e6;
/// ik.max_iterations and ik.max_starts: Gauss-Newton steps and starts per IK target.
inline constexpr double kIkIterations = 10000;
inline constexpr double kIkStarts = 10000;
/// Grid points of a workspace sample (workspace.samples ^ N): one forward kinematics each.
inline constexpr double kWorkspacePoints = 1e7;
/// Bytes of one input file (robot, scenario, comparison, tuning, tracking or CSV file).
inline constexpr std::size_t kInputFileBytes = 64u << 20;

/// Throws InvalidParameter (a std::invalid_argument) "<key>: <what> is <amount>, above the limit of <limit>" unless
/// amount <= limit (a NaN amount fails too). The one message format of every limit.
void require(const std::string& key, double amount, double limit, const std::string& what);

}  // namespace cdcr::limits

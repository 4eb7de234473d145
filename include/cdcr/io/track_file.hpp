// Tracking files (YAML) for `cdcr track`: a reference trajectory, the IK settings, the
// tracking mode and controller, and the run settings. Schema, units and defaults:
// docs/scenario-file.md, "Tracking files". Strict like the scenario files: unknown or
// duplicate keys and bad values are InvalidParameters naming the source, line and key path.
#pragma once

#include <string>
#include <vector>

#include "cdcr/kinematics/inverse_kinematics.hpp"
#include "cdcr/simulation/simulate.hpp"
#include "cdcr/trajectory/tracking.hpp"

namespace cdcr::io {

struct TrackFile {
  TrackingScenario scenario;     ///< ready to run (reference built, validated)
  std::string trajectory;        ///< what the reference is, for reports: "path circle", "waypoints joint", ...
  IkOptions ik;                  ///< as used to build the reference
  PathShape path;                ///< trajectory type path: the curve (with every default)
  double knot_spacing = 0.005;   ///< trajectory type path: the largest knot spacing [s]
  TrajectoryIkReport ik_report;  ///< how the IK went (zero points for joint waypoints)
  int workspace_samples = 41;    ///< per module, for workspace.csv
  double build_time = 0.0;       ///< IK and trajectory construction [s]
};

/// Loads a tracking file after applying `overrides` ("key.path=value", as for scenarios).
TrackFile loadTrackFile(const std::string& path, const std::vector<std::string>& overrides = {});
TrackFile parseTrackYaml(const std::string& text, const std::string& source, const std::string& base_dir,
                         const std::vector<std::string>& overrides = {});

/// summary.json of `cdcr track` (docs/scenario-file.md).
std::string trackingSummaryJson(const TrackFile& file, const TrackingRun& run, const TrackingSummary& summary);

/// workspace.csv: theta1..thetaN [rad], tip_x, tip_y, tip_z [m].
Table workspaceTable(const Robot& robot, const WorkspaceSample& sample);

}  // namespace cdcr::io

// Provenance of a run folder: DIR/provenance.json (which cdcr, which command, where, when,
// on what machine) and DIR/inputs/ (the inputs as resolved, in the schema the loaders read),
// so that `cdcr rerun DIR` can run them again and compare. Keys and rules: docs/cli.md,
// "Provenance".
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "cdcr/control/controller.hpp"
#include "cdcr/model/robot.hpp"
#include "cdcr/simulation/simulate.hpp"

namespace cdcr::io {

struct TrackFile;  // cdcr/io/track_file.hpp

/// How this cdcr was built (the revision at build time: cmake/build_info.cmake).
struct BuildInfo {
  std::string version;     ///< cdcr's version (project(VERSION))
  std::string revision;    ///< the git commit of the source tree, or "unknown" outside a checkout
  bool dirty = false;      ///< tracked files differed from that commit
  std::string compiler;    ///< "GNU 12.2.0"
  std::string build_type;  ///< CMAKE_BUILD_TYPE ("none" if unset)
  std::string yaml_cpp;    ///< the yaml-cpp package found at configure time
  std::string pagmo;       ///< the pagmo2 package found at configure time (cdcr tune)
};
BuildInfo buildInfo();

/// The inputs of a run as files of inputs/, and the arguments that run them again.
struct ResolvedInputs {
  std::vector<std::pair<std::string, std::string>> files;  ///< (path under inputs/, content)
  /// The command and its arguments, without --out, with file arguments under inputs/:
  /// run from the run folder, they reproduce it (`cdcr rerun`).
  std::vector<std::string> rerun;
};

/// What provenance.json records about one run of a command.
struct RunRecord {
  bool active = false;  ///< beginRun was called: OutputDir::commit writes provenance.json and inputs/
  std::string command;  ///< the subcommand ("simulate", ...)
  std::vector<std::string> argv;
  std::string working_directory;
  std::chrono::system_clock::time_point start;
  std::chrono::steady_clock::time_point start_steady;
  int threads = 1;
  std::vector<std::pair<std::string, unsigned long>> seeds;  ///< (name, value)
  ResolvedInputs inputs;
};

/// Starts the record of this process's run (the command line's dispatcher calls it once).
void beginRun(int argc, const char* const* argv, const std::string& command);
/// The record of this process's run (inactive unless beginRun was called).
RunRecord& currentRun();

/// provenance.json of `record`, ended now. Keys: docs/cli.md, "Provenance".
std::string provenanceJson(const RunRecord& record);

/// The files OutputDir::commit adds to a run's own: inputs/<file> for every resolved input,
/// then provenance.json (empty unless the run record is active).
std::vector<std::pair<std::string, std::string>> provenanceFiles();

/// inputs/ of `cdcr simulate` (`command` "simulate", file scenario.yaml) or `cdcr track`
/// ("track", track.yaml): the file at `path` with `overrides` applied, the robot actually run
/// (`plant.robot`, after the file's `model` key) as robot.yaml, CSV files it names copied
/// beside it, and the defaults it leaves out written out from `plant` (the loaded file):
/// name, output.dt, every integrator setting, initial.q and initial.qd, the tension profiles'
/// optional numbers, the zero tensions of reference.equilibrium_of; with `controller` (the
/// loaded closed loop's), every module's gains and every controller setting too (infinite
/// output limits as .inf and -.inf). `extra` is appended to the rerun arguments (--workspace).
/// `later`: key paths that will be set on top of the file (a campaign's keys): the defaults
/// such an assignment could change stay implicit.
ResolvedInputs resolvedScenarioInputs(const std::string& command, const std::string& path, const std::vector<std::string>& overrides,
                                      const Scenario& plant, const std::vector<std::string>& extra = {},
                                      const ControllerSpec* controller = nullptr, const std::vector<std::string>& later = {});

/// inputs/ of `cdcr track`: track.yaml resolved as above from `loaded` (the file loaded with
/// `overrides`), with the tracking file's own defaults written out too: duration, mode, every
/// `ik` setting, a path's every setting, workspace.samples and the controller's (but
/// `feedforward`, which tracking files do not take).
ResolvedInputs resolvedTrackInputs(const std::string& path, const std::vector<std::string>& overrides, const TrackFile& loaded,
                                   const std::vector<std::string>& extra = {}, const std::vector<std::string>& later = {});

/// inputs/ of `cdcr compare`: comparison.yaml naming scenarios/<k>-<stem>.yaml, each resolved
/// as above (with its robot as scenarios/<k>-<stem>.robot.yaml), but for the defaults that a
/// controller's `set` could change (docs/cli.md, "Provenance"), or an assignment of `later`
/// (scenario key paths); `overrides` (--set) applied to the comparison file first.
ResolvedInputs resolvedComparisonInputs(const std::string& path, const std::vector<std::string>& overrides = {},
                                        const std::vector<std::string>& later = {});

/// inputs/ of `cdcr tune`: tuning.yaml with `overrides` (--seed, --threads, --set) applied,
/// its scenarios resolved as for compare (the tuning file's `set` in place of the
/// controllers', and `later`); io::writeTuningDefaults (cdcr::tuning) then writes the tuning
/// file's own defaults out.
ResolvedInputs resolvedTuningInputs(const std::string& path, const std::vector<std::string>& overrides,
                                    const std::vector<std::string>& later = {});

/// inputs/ of a command whose inputs are a robot and options: robot.yaml, `copies`
/// ((name under inputs/, source file): CSV files read verbatim), and `args`.
ResolvedInputs resolvedRobotInputs(const Robot& robot, const std::vector<std::pair<std::string, std::string>>& copies,
                                   std::vector<std::string> args);

/// The name a summary gives `robot`: its own, or "<name> (modified)" when it carries a
/// built-in preset's name but differs from that preset in any parameter (the model it is
/// computed on, cc, pcc or cosserat, does not count).
std::string robotLabel(const Robot& robot);

// --- cdcr rerun ----------------------------------------------------------------------

/// What provenance.json of a run folder says to run again.
struct RerunPlan {
  std::string command;            ///< the recorded subcommand
  std::vector<std::string> args;  ///< its arguments (command first, no --out), run from the folder
};
/// Reads DIR/provenance.json; InvalidParameter naming the folder when it is missing, not
/// JSON, or has no rerun arguments.
RerunPlan loadRerunPlan(const std::string& dir);

/// The first difference between two run folders.
struct FolderDiff {
  bool equal = true;
  std::string file;    ///< the first file that differs ("" when equal)
  std::string column;  ///< its column (CSV) or key path (JSON), "" for a whole-file difference
  long sample = -1;    ///< the CSV row (1 = first data row), -1 when not a row
  std::string old_value, new_value;
  std::vector<std::string> differing;  ///< every file that differs
  std::vector<std::string> compared;   ///< files compared
  std::vector<std::string> skipped;    ///< files not compared, with why
};

/// Compares the files of run folder `old_dir` (its .cdcr-run list, provenance.json excepted)
/// with those of `new_dir`: CSV column by column and JSON key by key, cell texts exactly (the
/// writers print 17 significant digits, so equal text is equal doubles: bit for bit), other
/// files byte by byte. Timing values are skipped (columns and keys wall_time, wall_time_s, build_time,
/// evaluations_per_second, simulations_per_second), and so are the files that restate the
/// inputs by absolute path (tuned/*.yaml, tuned_compare.yaml: their gains are best.json's).
FolderDiff compareRunFolders(const std::string& old_dir, const std::string& new_dir);

}  // namespace cdcr::io

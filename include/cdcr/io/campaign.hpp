// Campaign files (YAML): parameter sweeps and Monte-Carlo studies over a scenario,
// comparison, tracking or tuning file, each point one run of that command with `--set`-style
// overrides, run in-process on a thread pool into one results table. Schema, determinism and
// resume rules: docs/campaigns.md.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cdcr/io/provenance.hpp"
#include "cdcr/splitmix.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/simulation/metrics.hpp"

namespace cdcr::io {

/// The command every point runs on the base file (the campaign's `command` key).
enum class CampaignCommand { Simulate, Compare, Track, Tune };
/// "simulate", "compare", "track", "tune".
const char* toString(CampaignCommand command);

/// Which files of every run are kept in DIR/runs/<index>/.
enum class CampaignKeep { Summary, All, None };

/// How the points are made: the Cartesian product of the grid's lists, or n random draws
/// (independent, or a Latin hypercube: every key's values fall one in each of n strata).
enum class CampaignDesign { Grid, Random, LatinHypercube };

/// A random key's distribution: uniform on [a, b], normal (mean a, standard deviation b),
/// log-uniform on [a, b] (0 < a < b), or relative: uniform on [v - a|v|, v + a|v|] about the
/// base file's value v at that key.
struct CampaignDistribution {
  enum class Kind { Uniform, Normal, LogUniform, Relative };
  Kind kind = Kind::Uniform;
  double a = 0, b = 0;
  double base_value = 0;  ///< v of a relative distribution
};

/// One varied key: its key path (the `--set` syntax) and its grid values (YAML text) or
/// its distribution.
struct CampaignKey {
  std::string path;
  std::vector<std::string> values;  ///< grid
  CampaignDistribution dist;        ///< random, latin_hypercube
};

struct CampaignSpec {
  std::string source;                                   ///< the campaign file
  std::string base;                                     ///< the base file (resolved against the campaign's folder)
  CampaignCommand command = CampaignCommand::Simulate;  ///< what the base is and every point runs
  CampaignKeep keep = CampaignKeep::Summary;
  CampaignDesign design = CampaignDesign::Grid;
  std::vector<std::string> set;   ///< fixed overrides of every point ("key.path=value")
  std::vector<CampaignKey> keys;  ///< in the file's order: the columns of runs.csv
  long n = 0;                     ///< random, latin_hypercube: the number of points
  std::uint64_t seed = 0;
  /// "robot=<the base's robot as an inline mapping>" when a key path under robot needs the
  /// preset or file the base names written out (applied before `set` and the point's values).
  std::string robot_override;
  /// latin_hypercube: per key, the stratum of every point (strataPermutation).
  std::vector<std::vector<long>> strata;
  /// compare: the cells "<controller>/<scenario>" (controller-major); tune: the tuned
  /// parameters' names; of the base with `set`: every point must have the same (they name
  /// columns of runs.csv). Empty for simulate and track.
  std::vector<std::string> labels;
};

/// One point of a campaign: its index and one value per key (YAML text, as written into
/// runs.csv and applied with the key's path).
struct CampaignPoint {
  long index = 0;
  std::vector<std::string> values;
};

/// Loads and checks a campaign file: unknown keys, an empty grid or list, n <= 0, a bad
/// distribution and a base file that does not load are InvalidParameter naming the key and
/// the value. Every point is not yet checked (checkCampaignPoints does).
CampaignSpec loadCampaignFile(const std::string& path);
CampaignSpec parseCampaignYaml(const std::string& text, const std::string& source, const std::string& base_dir);

/// The number of points (the grid's product, or n).
long campaignSize(const CampaignSpec& spec);

/// Point `index` (0 <= index < campaignSize): for a grid the mixed-radix digits of the index
/// (the first key varies slowest); for random and latin_hypercube values that depend only on
/// (seed, index, key) (and for a Latin hypercube on n: the strata).
CampaignPoint campaignPoint(const CampaignSpec& spec, long index);

/// The overrides that make a point's base: robot_override, set, then "path=value" per key (and
/// for tune "threads=1" last: a tuning point runs on one thread).
std::vector<std::string> campaignOverrides(const CampaignSpec& spec, const CampaignPoint& point);

/// The scenario of a point (loadScenario of the base with its overrides); for a campaign of
/// command simulate.
ScenarioFile campaignScenario(const CampaignSpec& spec, const CampaignPoint& point);

/// Loads the base of every point as its command's file (on `threads` threads); the lowest
/// index that fails (or, for compare and tune, whose cells or parameters differ from `labels`)
/// is an InvalidParameter "<campaign>: point <i> (<key>=<value>, ...): <why>". Returns the
/// largest number of modules and whether any point is a closed loop (simulate), which decide
/// the columns of runs.csv with the command and `labels`.
struct CampaignShape {
  int modules = 0;
  bool closed_loop = false;
};
CampaignShape checkCampaignPoints(const CampaignSpec& spec, int threads = 1);

/// The header line of runs.csv (with its '\n').
std::string campaignHeader(const CampaignSpec& spec, const CampaignShape& shape);

struct CampaignProgress {
  long done = 0;       ///< points complete (those of an earlier run included)
  long total = 0;      ///< points of the campaign
  long this_run = 0;   ///< points completed by this run
  double elapsed = 0;  ///< [s] since this run started
};

struct CampaignOptions {
  std::string out;  ///< DIR
  int threads = 1;  ///< >= 1
  bool resume = false;
  const std::atomic<bool>* stop = nullptr;  ///< once true: no new point starts, the runs in progress end early and are not recorded
  std::function<void(const CampaignProgress&)> progress;  ///< after every row written (under the writer's lock)
};

struct CampaignResult {
  long total = 0, done_before = 0, done = 0;  ///< done: rows in runs.csv at the end
  long diverged = 0, failed = 0;              ///< among the rows of this run
  bool stopped = false;                       ///< the stop request ended it before every point was done
};

/// One finished point: its row of runs.csv and the files of its folder DIR/runs/<index>/.
struct CampaignPointResult {
  long index = 0;
  std::string row;                                         ///< the row of runs.csv, without its newline
  std::vector<std::pair<std::string, std::string>> files;  ///< (name under runs/<index>/, content), per `keep`
  RunStatus status = RunStatus::Ok;
};

/// Runs point `index` (0 <= index < campaignSize) of a campaign whose columns are `shape`
/// (checkCampaignPoints): its row exactly as runs.csv gets it (17 significant digits, RFC 4180
/// quotes) and its files per `keep`. A run that throws is a row with status failed. Once
/// `stop` is true the run ends at its next integrator step with status interrupted (a point
/// not to record). The one function that makes a row: runCampaign and runCampaignPoints call it.
CampaignPointResult runCampaignPoint(const CampaignSpec& spec, const CampaignShape& shape, long index,
                                     const std::atomic<bool>* stop = nullptr);

/// What one point's run gives its row (the cells between wall_time and message, the status,
/// the message) and its files per `keep`.
struct CampaignRunCells {
  std::vector<std::string> metrics;
  RunStatus status = RunStatus::Ok;
  std::string message;
  std::vector<std::pair<std::string, std::string>> files;
};

/// The part of campaigns of command tune that needs the tuning component (cdcr::tuning:
/// pagmo2, TBB), which cdcr::io does not link: enableTuningCampaigns() (cdcr/io/tuning_yaml.hpp)
/// installs it. Without it a campaign of command tune is refused when loaded (InvalidParameter
/// naming `command`).
struct CampaignTuning {
  /// The tuned parameters' names of the tuning file `base` loaded with `overrides`.
  std::vector<std::string> (*parameters)(const std::string& base, const std::vector<std::string>& overrides) = nullptr;
  /// One optimisation: best_cost, start_cost, evaluations, generations, stopped_by, then the best value of each parameter.
  CampaignRunCells (*run)(const std::string& base, const std::vector<std::string>& overrides, CampaignKeep keep,
                          const std::atomic<bool>* stop) = nullptr;
  /// inputs/ of `cdcr tune` for `base` with `overrides`, its defaults written out but those an
  /// assignment of the scenario key paths `later` could change.
  ResolvedInputs (*inputs)(const std::string& base, const std::vector<std::string>& overrides,
                           const std::vector<std::string>& later) = nullptr;
};
void setCampaignTuning(const CampaignTuning& tuning);
bool campaignTuningEnabled();

/// The command a campaign file names (its `command` key), or simulate when it names none or
/// does not read as YAML (loadCampaignFile reports that): what lets a program without the
/// tuning part hand a campaign of command tune to one with it.
CampaignCommand campaignCommandOf(const std::string& path);

/// Runs the points `indices` one after another on the calling thread (runCampaignPoint each):
/// the unit of work a remote worker gets. Throws std::out_of_range for an index outside the campaign.
std::vector<CampaignPointResult> runCampaignPoints(const CampaignSpec& spec, const CampaignShape& shape, const std::vector<long>& indices,
                                                   const std::atomic<bool>* stop = nullptr);

/// The results table of a campaign folder DIR, as runCampaign keeps it, for any runner of
/// its points (the thread pool of runCampaign, or a driver whose workers return results):
/// the constructor checks DIR and every point and prepares DIR (without `resume`: DIR must
/// be missing or empty, it gets the header; with it: DIR/runs.csv must have this campaign's
/// header and rows, a trailing partial line is dropped); `todo()` are the points without a
/// row; add() takes a finished point in any order. Thread-safe.
class CampaignTable {
 public:
  /// Throws InvalidParameter (a bad DIR, a point that does not load, a table that is not
  /// this campaign's) before anything is written; `threads` check the points.
  CampaignTable(const CampaignSpec& spec, const std::string& out, bool resume, int threads = 1);
  ~CampaignTable();
  CampaignTable(const CampaignTable&) = delete;
  CampaignTable& operator=(const CampaignTable&) = delete;

  const CampaignShape& shape() const;
  const std::string& header() const;
  /// The points without a row, ascending.
  const std::vector<long>& todo() const;
  long total() const;
  /// Called after every row written (under the table's lock).
  void setProgress(std::function<void(const CampaignProgress&)> progress);

  /// Writes the point's files under runs/<index>/ (each atomically), then, once every point
  /// of todo() before it has its row, its row as one complete line with one write, synced
  /// (rows that come early wait in memory). Returns false, writing nothing, for a point that
  /// already has a row or whose result is being added (a task run twice); throws
  /// std::invalid_argument for an index outside todo() or a row that does not carry the
  /// point's index and values, std::runtime_error on I/O failure.
  bool add(CampaignPointResult result);
  /// add() of several results, the rows they make next written together: complete lines in
  /// one write, synced once (a driver that receives a chunk of points at a time saves a sync
  /// per row). Returns how many were taken.
  long addAll(std::vector<CampaignPointResult> results);

  /// The counts so far; `stopped` is true while some point of todo() has no row. When every
  /// point has its row and rows were resumed out of order, the table is rewritten sorted.
  CampaignResult finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Runs the campaign into DIR: DIR/runs.csv (one row per point, sorted by index, written as
/// complete lines in index order and synced) and DIR/runs/<index>/ per `keep`. Without
/// `resume` DIR must be missing or empty; with it, DIR/runs.csv must have this campaign's
/// header and rows (a trailing partial line is dropped), and only the missing points run.
/// Throws InvalidParameter for a DIR that does not fit, std::runtime_error on I/O failure.
CampaignResult runCampaign(const CampaignSpec& spec, const CampaignOptions& options);

/// inputs/ of `cdcr campaign`: campaign.yaml with `base: base/<file>` and the base resolved
/// under base/ as its command resolves it (its `set` applied): base/scenario.yaml (simulate),
/// base/comparison.yaml (compare), base/track.yaml (track), base/tuning.yaml (tune).
ResolvedInputs resolvedCampaignInputs(const std::string& path);

/// Writes DIR/provenance.json and DIR/inputs/ of the process's run record (provenance.hpp),
/// each file atomically (nothing when the record is inactive); when the campaign is
/// `complete`, then the marker .cdcr-run listing every file of DIR (cdcr rerun compares them).
void finishCampaignFolder(const std::string& dir, bool complete);

namespace campaign_detail {
/// splitmix64's output function of `x` (Steele, Lea and Flood 2014; cdcr/splitmix.hpp).
using cdcr::splitmix64;
/// A uniform number in (0, 1) from (seed, index, stream) alone: counter-based.
double uniform01(std::uint64_t seed, std::uint64_t index, std::uint64_t stream);
/// The standard normal quantile Phi^-1(p), 0 < p < 1 (Acklam's rational approximation,
/// refined by one Halley step on erfc: full double precision).
double normalQuantile(double p);
/// The permutation of 0..n-1 that a Latin hypercube gives key `key` (Fisher-Yates drawn
/// from (seed, key)).
std::vector<long> strataPermutation(std::uint64_t seed, std::uint64_t key, long n);
}  // namespace campaign_detail

}  // namespace cdcr::io

// The output folder of a run (--out DIR) and the names that become paths inside it.
//
// A run's folder appears complete or not at all: it is checked and a staging folder is made
// beside it before any work starts; at the end every file is written there and the staging
// folder takes the place of DIR in one rename (renameat2 RENAME_EXCHANGE, then the previous
// run's folder is removed). So a reader never sees a new timeseries.csv beside an old
// summary.json, a re-run never keeps a file of the previous one, and a run killed at any
// point leaves DIR as it was. Staging folders of killed runs are removed by the next run
// into the same DIR. Format of the marker and rules: docs/cli.md, "Output folders".
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace cdcr::io {

/// The file that marks a folder as a complete result of cdcr (written last into every run
/// folder; it lists the run's files). A folder without it is never replaced, except an empty
/// one or one holding only files that earlier versions of cdcr wrote.
inline constexpr const char* kRunMarker = ".cdcr-run";

/// The one check of a name that becomes a file or folder name inside an output folder (a
/// comparison label, a scenario name under runs/ or tuned/): 1 to 100 bytes of UTF-8, not
/// "." or "..", not starting with '.', no '/', '\' or control characters. Throws
/// InvalidParameter "<key>: '<name>' cannot name a file or folder: <why>".
void checkPathName(const std::string& key, const std::string& name);

class OutputDir {
 public:
  /// Checks that `path` can hold the run's results and makes the staging folder beside it
  /// (creating missing parent folders). Throws InvalidParameter naming `option` and the path
  /// when it is empty, the root or the current folder (or one of its parents), a symbolic
  /// link, a file or device rather than a folder, a folder holding files that cdcr did not
  /// write, or a place where no folder can be made (/proc/x, a read-only file system).
  OutputDir(std::string option, const std::string& path);
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  /// Removes the staging folder (and the parent folders the constructor made) unless committed.
  ~OutputDir();

  /// The folder as given on the command line.
  const std::string& path() const { return given_; }

  /// Writes every (relative path, content) pair into the staging folder, each file synced to
  /// disk, then the marker, then swaps the staging folder into place. Relative paths use '/'
  /// and every component must pass checkPathName. When the process's run record is active
  /// (io::beginRun, provenance.hpp), its inputs/ and provenance.json are written with them.
  /// Throws std::runtime_error on failure (DIR is then unchanged).
  void commit(const std::vector<std::pair<std::string, std::string>>& files);

  /// The checks of the constructor that need nothing created (for a folder another program
  /// fills, such as the figures of cdcr plot): empty, root, symbolic link, not a folder.
  static void check(const std::string& option, const std::string& path);

 private:
  std::string option_, given_;
  std::filesystem::path target_, staging_;
  std::vector<std::filesystem::path> created_;  // parent folders made by the constructor, outermost first
  bool committed_ = false;
};

}  // namespace cdcr::io

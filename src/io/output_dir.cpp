#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>
#include <vector>

#include "cdcr/io/input_file.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr::io {
namespace fs = std::filesystem;

void checkPathName(const std::string& key, const std::string& name) {
  auto bad = [&](const std::string& why) {
    const std::string shown =
        invalidUtf8(name) == std::string::npos && name.find('\0') == std::string::npos ? shortText(name) : "(not UTF-8 text)";
    throw InvalidParameter(fmt::format("{}: '{}' cannot name a file or folder: {}", key, shown, why));
  };
  if (name.empty()) bad("it is empty");
  if (name.size() > 100) bad(fmt::format("longer than 100 bytes ({})", name.size()));
  if (invalidUtf8(name) != std::string::npos) bad("not valid UTF-8");
  if (name == "." || name == "..") bad("it names a folder itself");
  if (name[0] == '.') bad("names starting with '.' are hidden (and reserved for temporary files)");
  for (const char c : name) {
    if (c == '/' || c == '\\') bad(fmt::format("'{}' separates folders", c));
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) bad(fmt::format("control character 0x{:02X}", static_cast<unsigned char>(c)));
  }
}

namespace {

const char* kStaging = ".cdcr-partial.";  // .<name>.cdcr-partial.<pid>
const char* kOld = ".cdcr-old.";          // .<name>.cdcr-old.<pid> (fallback swap only)

[[noreturn]] void refuse(const std::string& option, const std::string& given, const std::string& why) {
  throw InvalidParameter(fmt::format("{} {}: {}", option, given.empty() ? "''" : given, why));
}

std::string typeName(fs::file_type t) {
  switch (t) {
    case fs::file_type::regular: return "a file";
    case fs::file_type::symlink: return "a symbolic link";
    case fs::file_type::block:
    case fs::file_type::character: return "a device";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::socket: return "a socket";
    default: return "not a folder";
  }
}

// The absolute, normalised target without a trailing separator; refuses what can never be a
// run folder.
fs::path normalise(const std::string& option, const std::string& given) {
  if (given.empty()) refuse(option, given, "empty: give the folder for the results");
  try {
    requireText(given, option);
  } catch (const InvalidParameter& e) {
    throw InvalidParameter(std::string(e.what()) + " (folder names must be UTF-8 text)");
  }
  std::error_code ec;
  fs::path p = fs::absolute(given, ec).lexically_normal();
  if (ec) refuse(option, given, ec.message());
  while (!p.empty() && p.filename().empty() && p.has_relative_path()) p = p.parent_path();
  if (!p.has_relative_path()) refuse(option, given, "the root folder cannot hold a run's results");
  const fs::file_status st = fs::symlink_status(p, ec);
  if (st.type() == fs::file_type::symlink) refuse(option, given, "a symbolic link: give the folder it points to");
  if (fs::exists(st) && st.type() != fs::file_type::directory) refuse(option, given, typeName(st.type()) + ", not a folder");
  // Replacing the current folder or one of its parents would pull the ground from under the run.
  const fs::path cwd = fs::current_path(ec), real = fs::weakly_canonical(p, ec);
  if (!ec && !cwd.empty()) {
    auto c = cwd.begin();
    auto r = real.begin();
    for (; r != real.end() && c != cwd.end() && *r == *c; ++r, ++c) {
    }
    if (r == real.end()) refuse(option, given, "the current folder or one of its parents cannot be replaced by a run's results");
  }
  return p;
}

bool alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

// Staging and old folders of runs into `target` whose process is gone: one pass over the
// parent folder, which may be large (/tmp; a campaign's runs/ of thousands of points), by
// readdir: only the names starting with '.' are looked at further. (std::filesystem's
// iterator builds and splits a path for every entry: 44 000 instructions each, 0.1 s of
// CPU for a parent of a few thousand entries, more than the Fig. 7c run itself.)
void removeStale(const fs::path& target) {
  const std::string name = target.filename().string();
  const std::string prefixes[] = {"." + name + kStaging, "." + name + kOld};
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  DIR* dir = ::opendir(parent.c_str());
  if (dir == nullptr) return;
  std::vector<std::string> stale;
  while (const dirent* e = ::readdir(dir)) {
    const char* f = e->d_name;
    if (f[0] != '.') continue;
    for (const std::string& prefix : prefixes) {
      if (std::strncmp(f, prefix.c_str(), prefix.size()) != 0) continue;
      const std::string digits = f + prefix.size();
      if (digits.empty() || digits.size() > 10 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
      if (!alive(std::stol(digits))) stale.emplace_back(f);
    }
  }
  ::closedir(dir);
  std::error_code ec;
  for (const std::string& f : stale) fs::remove_all(parent / f, ec);
}

// What earlier versions of cdcr wrote into a run folder: a folder holding only these (and a
// summary at its top) may be replaced although it has no marker.
bool legacyFile(const fs::path& rel) {
  static const std::set<std::string> names = {
      "timeseries.csv", "summary.json",    "static.csv",    "calibration.json", "residuals.csv", "robot.yaml", "comparison.csv",
      "comparison.md",  "comparison.json", "best.json",     "run.json",         "history.csv",   "pareto.csv", "tuned_compare.yaml",
      "workspace.csv",  "index.md",        "geometry.json", "view.html",        kRunMarker};
  const std::string f = rel.filename().string(), ext = rel.extension().string();
  if (names.count(f)) return true;
  if (ext == ".png" || ext == ".pdf" || ext == ".svg") return true;  // figures of cdcr plot
  if (ext == ".yaml" && rel.has_parent_path() && rel.parent_path().filename() == "tuned") return true;
  if (f.rfind(".view.html.", 0) == 0 && ext == ".tmp") return true;  // cdcr view's interrupted write
  const auto tmp = f.rfind(".tmp.");                                 // .<file>.tmp.<pid> of an interrupted write
  return f[0] == '.' && tmp != std::string::npos && f.find_first_not_of("0123456789", tmp + 5) == std::string::npos;
}

enum class Occupant { Absent, Replaceable, Foreign };

Occupant occupant(const fs::path& target, std::string& why) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!fs::exists(st)) return Occupant::Absent;
  if (st.type() != fs::file_type::directory) {
    why = typeName(st.type()) + ", not a folder";
    return Occupant::Foreign;
  }
  if (fs::is_empty(target, ec) || fs::exists(target / kRunMarker, ec)) return Occupant::Replaceable;
  bool summary = false;
  for (const char* s : {"summary.json", "static.csv", "calibration.json", "comparison.json", "best.json"})
    summary = summary || fs::exists(target / s, ec);
  long seen = 0;
  fs::recursive_directory_iterator it(target, ec), end;
  for (; summary && !ec && it != end; it.increment(ec)) {
    if (++seen > 100000) break;
    const fs::file_status s = it->symlink_status(ec);
    if (s.type() == fs::file_type::directory) {
      if (fs::exists(it->path() / kRunMarker, ec)) it.disable_recursion_pending();  // a nested run folder
      continue;
    }
    if (s.type() != fs::file_type::regular || !legacyFile(fs::relative(it->path(), target, ec))) {
      why = fmt::format("holds {}, which cdcr did not write", fs::relative(it->path(), target, ec).string());
      return Occupant::Foreign;
    }
  }
  if (summary && !ec && seen <= 100000) return Occupant::Replaceable;
  why = "a folder that holds files cdcr did not write (no " + std::string(kRunMarker) + ")";
  return Occupant::Foreign;
}

void syncPath(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot open to sync: {}", p.string(), std::strerror(errno)));
  const int r = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (r != 0 && !(directory && err == EINVAL))
    throw std::runtime_error(fmt::format("{}: fsync failed: {}", p.string(), std::strerror(err)));
}

}  // namespace

void OutputDir::check(const std::string& option, const std::string& path) { normalise(option, path); }

OutputDir::OutputDir(std::string option, const std::string& path) : option_(std::move(option)), given_(path) {
  target_ = normalise(option_, given_);
  std::string why;
  if (occupant(target_, why) == Occupant::Foreign) refuse(option_, given_, why + ": give a new or empty folder, or remove it first");
  // The nearest existing ancestor must be a folder; make the missing ones.
  std::vector<fs::path> missing;
  std::error_code ec;
  fs::path up = target_.parent_path();
  while (!fs::exists(fs::symlink_status(up, ec))) {
    missing.push_back(up);
    up = up.parent_path();
  }
  if (!fs::is_directory(up, ec))
    refuse(option_, given_, fmt::format("{} is {}, not a folder", up.string(), typeName(fs::status(up, ec).type())));
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST) {
      const int err = errno;
      for (auto c = created_.rbegin(); c != created_.rend(); ++c) fs::remove(*c, ec);
      created_.clear();
      refuse(option_, given_, fmt::format("cannot create {}: {}", it->string(), std::strerror(err)));
    }
    created_.push_back(*it);
  }
  removeStale(target_);
  staging_ = target_.parent_path() / fmt::format(".{}{}{}", target_.filename().string(), kStaging, ::getpid());
  fs::remove_all(staging_, ec);  // a leftover of this very pid (a previous OutputDir in-process)
  if (::mkdir(staging_.c_str(), 0777) != 0) {
    const int err = errno;
    for (auto c = created_.rbegin(); c != created_.rend(); ++c) fs::remove(*c, ec);
    created_.clear();
    refuse(option_, given_, fmt::format("cannot create a folder in {}: {}", target_.parent_path().string(), std::strerror(err)));
  }
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  for (auto c = created_.rbegin(); c != created_.rend(); ++c) fs::remove(*c, ec);  // only if still empty
}

void OutputDir::commit(const std::vector<std::pair<std::string, std::string>>& results) {
  if (committed_) throw std::logic_error("OutputDir::commit: called twice");
  // The run's provenance (inputs/, provenance.json) goes into the same atomic swap.
  std::vector<std::pair<std::string, std::string>> files = results;
  for (auto& f : provenanceFiles()) files.push_back(std::move(f));
  std::set<std::string> seen;
  std::string listing;
  for (const auto& [rel, content] : files) {
    // Every component is checked again here: whatever a caller forgot, nothing leaves the folder.
    const fs::path r(rel);
    if (rel.empty() || r.is_absolute()) throw std::runtime_error(fmt::format("writing results: '{}' is not a relative file name", rel));
    for (const fs::path& part : r) checkPathName("output file " + rel, part.string());
    if (rel == kRunMarker || !seen.insert(rel).second) throw std::runtime_error(fmt::format("writing results: two files named '{}'", rel));
    listing += rel + "\n";
  }
  try {
    for (const auto& [rel, content] : files) {
      const fs::path p = staging_ / rel;
      fs::create_directories(p.parent_path());
      std::ofstream out(p, std::ios::binary | std::ios::trunc);
      out << content;
      out.close();
      if (!out) throw std::runtime_error(fmt::format("{}: write failed", p.string()));
      syncPath(p, false);  // on disk before the folder takes its name: never a truncated file
    }
    {
      const fs::path m = staging_ / kRunMarker;
      std::ofstream out(m, std::ios::binary | std::ios::trunc);
      out << "# A complete run of cdcr: these files were written together.\n" << listing;
      out.close();
      if (!out) throw std::runtime_error(fmt::format("{}: write failed", m.string()));
      syncPath(m, false);
    }
    for (const auto& [rel, content] : files)
      for (fs::path d = fs::path(rel).parent_path(); !d.empty(); d = d.parent_path()) syncPath(staging_ / d, true);
    syncPath(staging_, true);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("writing results: {}", e.what()));
  }
  // The folder may have changed during the run: check again, and keep the results if it did.
  std::string why;
  const Occupant now = occupant(target_, why);
  if (now == Occupant::Foreign) {
    committed_ = true;  // keep the staging folder: it holds the results
    throw std::runtime_error(
        fmt::format("{} {}: {} (it changed during the run); the results are in {}", option_, given_, why, staging_.string()));
  }
  std::error_code ec;
  if (now == Occupant::Absent && ::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) == 0) {
    committed_ = true;
  } else if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    fs::remove_all(staging_, ec);  // now the previous run's folder
  } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {
    // A file system without the atomic exchange: move the old folder aside first.
    const fs::path old = target_.parent_path() / fmt::format(".{}{}{}", target_.filename().string(), kOld, ::getpid());
    fs::remove_all(old, ec);
    if (fs::exists(fs::symlink_status(target_, ec)) && ::rename(target_.c_str(), old.c_str()) != 0)
      throw std::runtime_error(
          fmt::format("writing results: cannot move the previous {} aside: {}", target_.string(), std::strerror(errno)));
    if (::rename(staging_.c_str(), target_.c_str()) != 0) {
      const int err = errno;
      ::rename(old.c_str(), target_.c_str());
      throw std::runtime_error(
          fmt::format("writing results: cannot rename {} to {}: {}", staging_.string(), target_.string(), std::strerror(err)));
    }
    committed_ = true;
    fs::remove_all(old, ec);
  } else {
    throw std::runtime_error(
        fmt::format("writing results: cannot rename {} to {}: {}", staging_.string(), target_.string(), std::strerror(errno)));
  }
  try {
    syncPath(target_.parent_path(), true);
  } catch (const std::exception&) {
    // The results are in place; a parent that cannot be synced (some file systems) is no failure.
  }
}

}  // namespace cdcr::io

// cdcr rerun: run a folder's resolved inputs again (provenance.json's `rerun` arguments, from
// the folder) into a new folder and compare the results file by file (io::compareRunFolders).
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

namespace fs = std::filesystem;

struct RerunOptions {
  std::string dir, out;
};

int runRerun(const RerunOptions& o) {
  io::RerunPlan plan;
  try {
    plan = io::loadRerunPlan(o.dir);
  } catch (const InvalidParameter& e) {
    throw UsageError(e.what());
  }
  std::error_code ec;
  const fs::path dir = fs::absolute(fs::path(o.dir), ec).lexically_normal();
  const fs::path old_dir = dir.filename().empty() ? dir.parent_path() : dir;  // "out/x/" or "out/x/." -> out/x
  const fs::path fresh = o.out.empty() ? fs::path(old_dir.string() + ".rerun") : fs::absolute(fs::path(o.out), ec).lexically_normal();
  const fs::path fresh_dir = fresh.filename().empty() ? fresh.parent_path() : fresh;
  if (fs::weakly_canonical(fresh_dir, ec) == fs::weakly_canonical(old_dir, ec))
    throw UsageError(fmt::format("--out {}: the folder being run again; give another (rerun never overwrites it)", fresh_dir.string()));
  const std::string inside = fs::weakly_canonical(old_dir, ec).string() + "/";
  if (fs::weakly_canonical(fresh_dir, ec).string().rfind(inside, 0) == 0)
    throw UsageError(fmt::format("--out {}: inside the folder being run again; give one outside it", fresh_dir.string()));
  io::OutputDir::check("--out", fresh_dir.string());

  std::vector<std::string> args = {"cdcr"};
  args.insert(args.end(), plan.args.begin(), plan.args.end());
  args.insert(args.end(), {"--out", fresh_dir.string()});
  std::string shown;
  for (std::size_t i = 1; i < args.size(); ++i) shown += (i > 1 ? " " : "") + args[i];
  std::cout << fmt::format("rerun: in {}: cdcr {}\n", old_dir.string(), shown) << std::flush;
  std::cerr << std::flush;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("rerun: cannot find this executable (/proc/self/exe)");
  // The child's argument vector, built before the fork (the child only calls chdir and execv).
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("rerun: cannot start the run (fork failed)");
  if (pid == 0) {
    if (::chdir(old_dir.c_str()) == 0) ::execv(self.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == kUsage || code == 127 || code < 0) {
    std::cerr << fmt::format("cdcr: rerun: the recorded command refused the folder's inputs (exit {}); nothing compared\n", code);
    return kUsage;
  }
  const io::FolderDiff d = io::compareRunFolders(old_dir.string(), fresh_dir.string());
  std::cout << fmt::format("rerun: {} files compared bit for bit (timing values excepted), {} skipped -> {}\n", d.compared.size(),
                           d.skipped.size(), fresh_dir.string());
  for (const std::string& s : d.skipped) std::cout << fmt::format("  skipped: {}\n", s);
  if (d.equal) {
    std::cout << "rerun: equal: the results reproduce\n";
    return kOk;
  }
  std::string where;
  if (d.column == "(line)")
    where = fmt::format(", line {}", d.sample);
  else if (!d.column.empty())
    where = d.sample >= 0 ? fmt::format(", column {}, sample {}", d.column, d.sample) : fmt::format(", {}", d.column);
  std::cout << fmt::format("rerun: DIFFERENT: {}{}: {} (was) vs {} (now)\n", d.file, where, d.old_value, d.new_value);
  for (std::size_t i = 1; i < d.differing.size(); ++i) std::cout << fmt::format("  also differs: {}\n", d.differing[i]);
  return kFailure;
}

}  // namespace

Command addRerunCommand(CLI::App& app) {
  auto o = std::make_shared<RerunOptions>();
  CLI::App* sub = app.add_subcommand("rerun", "Run a result folder's recorded inputs again and compare the results file by file");
  sub->add_option("dir", o->dir, "A run folder with provenance.json and inputs/")->required();
  sub->add_option("--out", o->out, "Folder for the new run (default: DIR.rerun beside DIR; never DIR itself)");
  return {sub, [o] { return runRerun(*o); }};
}

}  // namespace cdcr::cli

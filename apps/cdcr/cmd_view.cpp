// cdcr view: one self-contained HTML file showing a run folder in 3D. Thin: the page is
// assembled by the Python package (python/cdcr/viewer.py: the frames along the backbone come
// from the library's kinematics through the Python module, the page script and three.js
// are inlined); this command runs `python3 -m cdcr.viewer` and passes the arguments through
// (the build's package first on PYTHONPATH in a build tree: cli_util.hpp).
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

struct ViewOptions {
  std::string run_dir, out, max_frames;
};

int runView(const ViewOptions& o) {
#if defined(CDCR_PYTHON_EXECUTABLE) && defined(CDCR_PYTHON_DIR_FROM_EXE)
  useBuildTreePythonPackage();
  std::vector<std::string> args = {CDCR_PYTHON_EXECUTABLE, "-m", "cdcr.viewer", o.run_dir};
  if (!o.out.empty()) args.insert(args.end(), {"--out", o.out});
  if (!o.max_frames.empty()) args.insert(args.end(), {"--max-frames", o.max_frames});
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  ::execv(CDCR_PYTHON_EXECUTABLE, argv.data());
  std::cerr << fmt::format("cdcr: view: cannot run {}\n", CDCR_PYTHON_EXECUTABLE);
  return kFailure;
#else
  (void)o;
  std::cerr << "cdcr: view: this build has no Python module (configure with -DCDCR_BUILD_PYTHON=ON)\n";
  return kFailure;
#endif
}

}  // namespace

Command addViewCommand(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* sub = app.add_subcommand("view", "An interactive 3D view of a run folder: one self-contained HTML file");
  sub->add_option("run_dir", o->run_dir, "A folder written by simulate, compare, track or static")->required();
  sub->add_option("--out", o->out, "The HTML file to write (default RUN_DIR/view.html)");
  sub->add_option("--max-frames", o->max_frames,
                  "Most 3D frames kept in the file (default 12000); longer runs keep every n-th sample for the scene");
  return {sub, [o] { return runView(*o); }};
}

}  // namespace cdcr::cli

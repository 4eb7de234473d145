// cdcr plot: the figures of a run folder. Thin: the figures are drawn by the Python package
// (python/cdcr/plot.py, matplotlib); this command runs `python3 -m cdcr.plot` and passes the
// arguments through (the build's package first on PYTHONPATH in a build tree: cli_util.hpp).
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cdcr/io/output_dir.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

struct PlotOptions {
  std::string run_dir, out, format, robot, window;
  bool index = false, out_given = false;
};

int runPlot(const PlotOptions& o) {
  if (o.out_given) io::OutputDir::check("--out", o.out);  // the checks of every --out that need nothing created
#if defined(CDCR_PYTHON_EXECUTABLE) && defined(CDCR_PYTHON_DIR_FROM_EXE)
  useBuildTreePythonPackage();
  ::setenv("MPLBACKEND", "Agg", 1);
  std::vector<std::string> args = {CDCR_PYTHON_EXECUTABLE, "-m", o.index ? "cdcr.figures" : "cdcr.plot", o.run_dir};
  if (!o.out.empty()) args.insert(args.end(), {"--out", o.out});
  if (!o.format.empty()) args.insert(args.end(), {"--format", o.format});
  if (!o.robot.empty()) args.insert(args.end(), {"--robot", o.robot});
  if (!o.window.empty()) args.insert(args.end(), {"--window", o.window});
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  ::execv(CDCR_PYTHON_EXECUTABLE, argv.data());
  std::cerr << fmt::format("cdcr: plot: cannot run {}\n", CDCR_PYTHON_EXECUTABLE);
  return kFailure;
#else
  (void)o;
  std::cerr << "cdcr: plot: this build has no Python module (configure with -DCDCR_BUILD_PYTHON=ON)\n";
  return kFailure;
#endif
}

}  // namespace

Command addPlotCommand(CLI::App& app) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* sub = app.add_subcommand("plot", "Figures of a run folder (matplotlib, via python3 -m cdcr.plot)");
  sub->add_option("run_dir", o->run_dir, "A folder written by simulate, static, compare, track, tune, ...")->required();
  sub->add_option("--out", o->out, "Folder for the figures (default RUN_DIR/figures)")->each([o](const std::string&) {
    o->out_given = true;
  });
  sub->add_option("--format", o->format, "Comma-separated image formats (default png,pdf)");
  sub->add_option("--robot", o->robot, "Robot file for the 3D drawings (default: the preset the run names)");
  sub->add_option("--window", o->window, "Comparison panels: the time shown [s] (default: 3 x the longest settling time)");
  sub->add_flag("--index", o->index, "RUN_DIR holds many runs (e.g. out/paper): all figures and an index.md");
  return {sub, [o] { return runPlot(*o); }};
}

}  // namespace cdcr::cli

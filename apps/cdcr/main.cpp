// cdcr: the command line of the toolkit. Thin: it parses arguments, calls the library and
// prints; no physics lives here. Exit codes: 0 ok, 1 run failed, 2 bad input. `cdcr tune`
// runs the executable cdcr-tune (tune_main.cpp), the one that loads pagmo2 and TBB.
#include <CLI/CLI.hpp>
#include <vector>
#include <string>

#include "cdcr/version.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace cdcr::cli;
  CLI::App app{"cdcr: modelling, simulation and control of cable-driven continuum robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("cdcr ") + cdcr::kVersion);
  const std::vector<Command> commands = {addEvalCommand(app), addInfoCommand(app), addSimulateCommand(app), addStaticCommand(app),
                                          addCalibrateCommand(app), addCompareCommand(app), addTuneLauncher(app),
                                          addPlotCommand(app), addTrackCommand(app), addVerifyCommand(app), addViewCommand(app)};

  return runApp(app, commands, argc, argv);
}

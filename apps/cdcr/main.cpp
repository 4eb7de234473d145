// cdcr: the command line of the toolkit. Thin: it parses arguments, calls the library and
// prints; no physics lives here. Exit codes: 0 ok, 1 run failed, 2 bad input (a UsageError or
// the library's InvalidParameter), 3 internal error (any other std::logic_error, e.g. a library
// function called with arguments that do not fit: a bug, not the user's input).
// `cdcr tune` runs the executable cdcr-tune (tune_main.cpp), the one that loads pagmo2 and TBB.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <vector>
#include <string>

#include "cdcr/version.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "signals.hpp"

int main(int argc, char** argv) {
  // runApp turns every error of a run into its exit code; this catches what could escape
  // before it (building the command-line parser: memory), so that main never throws.
  try {
    using namespace cdcr::cli;
    installStopHandlers();  // first: a SIGINT/SIGTERM in the first milliseconds is not lost
    CLI::App app{"cdcr: modelling, simulation and control of cable-driven continuum robots"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("cdcr ") + cdcr::kVersion);
    app.option_defaults()->disable_flag_override();  // a flag takes no value: --json=3 is an error
    const std::vector<Command> commands = {addEvalCommand(app),      addInfoCommand(app),    addSimulateCommand(app), addStaticCommand(app),
                                           addCalibrateCommand(app), addCompareCommand(app), addTuneLauncher(app),    addPlotCommand(app),
                                           addTrackCommand(app),     addVerifyCommand(app),  addViewCommand(app),     addRerunCommand(app),
                                           addCampaignCommand(app)};

    return runApp(app, commands, argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdcr: internal error: %s\n", e.what());
    return 3;
  } catch (...) {
    std::fputs("cdcr: internal error\n", stderr);
    return 3;
  }
}

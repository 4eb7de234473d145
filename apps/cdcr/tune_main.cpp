// cdcr-tune: the `cdcr tune` command (cmd_tune.cpp) as its own executable, the only one
// linked with the tuning component (pagmo2, TBB), so that no other command pays for
// loading them. `cdcr tune ARGS` runs `cdcr-tune tune ARGS` (cmd_tune_launch.cpp); it
// parses, runs and exits exactly as the other commands do (runApp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cdcr/io/tuning_yaml.hpp"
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
    cdcr::io::enableTuningCampaigns();               // `cdcr campaign` of tuning files runs here
    const std::vector<Command> commands = {addTuneCommand(app), addCampaignCommand(app)};
    return runApp(app, commands, argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdcr: internal error: %s\n", e.what());
    return 3;
  } catch (...) {
    std::fputs("cdcr: internal error\n", stderr);
    return 3;
  }
}

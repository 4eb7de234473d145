// cdcr: the command line of the toolkit. Thin: it parses arguments, calls the library and
// prints; no physics lives here. Exit codes: 0 ok, 1 run failed, 2 bad input (a UsageError or
// the library's InvalidParameter), 3 internal error (any other std::logic_error, e.g. a library
// function called with arguments that do not fit: a bug, not the user's input).
#include <CLI/CLI.hpp>
#include <iostream>
#include <vector>
#include <string>

#include "cdcr/version.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "signals.hpp"

int main(int argc, char** argv) {
  using namespace cdcr::cli;
  installStopHandlers();  // first: a SIGINT/SIGTERM in the first milliseconds is not lost
  CLI::App app{"cdcr: modelling, simulation and control of cable-driven continuum robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("cdcr ") + cdcr::kVersion);
  app.option_defaults()->disable_flag_override();  // a flag takes no value: --json=3 is an error
  const std::vector<Command> commands = {addEvalCommand(app), addInfoCommand(app), addSimulateCommand(app), addStaticCommand(app),
                                          addCalibrateCommand(app), addCompareCommand(app), addTuneCommand(app),
                                          addPlotCommand(app), addTrackCommand(app), addVerifyCommand(app), addViewCommand(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    if (const auto nl = what.find('\n'); nl != std::string::npos) what.resize(nl);
    std::cerr << "cdcr: " << what << " (see cdcr --help)\n";
    return kUsage;
  }
  try {
    for (const Command& c : commands)
      if (c.app->parsed()) {
        rejectEmptyValues(*c.app);
        armStop(c.app->get_name());  // tune, compare, track stop cleanly; the others end at a signal
        return c.run();
      }
  } catch (const UsageError& e) {
    std::cerr << "cdcr: " << e.what() << "\n";
    return kUsage;
  } catch (const cdcr::InvalidParameter& e) {
    std::cerr << "cdcr: " << e.what() << "\n";
    return kUsage;
  } catch (const std::logic_error& e) {
    std::cerr << "cdcr: internal error: " << e.what() << "\n";
    return kInternal;
  } catch (const std::exception& e) {
    std::cerr << "cdcr: error: " << e.what() << "\n";
    return kFailure;
  }
  return kUsage;
}

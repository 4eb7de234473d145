// cdcr tune, as the cdcr executable sees it: the arguments go unparsed to cdcr-tune (next to
// this executable, in the build tree and the installed one alike), which parses and runs
// them (tune_main.cpp, cmd_tune.cpp). `cdcr tune --help` is cdcr-tune's help.
#include <string>
#include <vector>

#include "commands.hpp"

namespace cdcr::cli {

Command addTuneLauncher(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("tune", kTuneDescription);
  sub->set_help_flag();  // --help goes to cdcr-tune with the rest
  sub->prefix_command();
  sub->allow_extras();
  return {sub, [&app, sub] {
            // argv[0] as the user typed it, so that usage lines read "cdcr tune ...".
            std::vector<std::string> args = {app.get_name(), "tune"};
            for (const std::string& a : sub->remaining()) args.push_back(a);
            return runTuner("tune", std::move(args));
          }};
}

}  // namespace cdcr::cli

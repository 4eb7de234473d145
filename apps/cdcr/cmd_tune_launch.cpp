// cdcr tune, as the cdcr executable sees it: the arguments go unparsed to cdcr-tune (next to
// this executable, in the build tree and the installed one alike), which parses and runs
// them (tune_main.cpp, cmd_tune.cpp). `cdcr tune --help` is cdcr-tune's help.
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "commands.hpp"
#include "signals.hpp"

namespace cdcr::cli {

Command addTuneLauncher(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("tune", kTuneDescription);
  sub->set_help_flag();  // --help goes to cdcr-tune with the rest
  sub->prefix_command();
  sub->allow_extras();
  return {sub, [&app, sub] {
            namespace fs = std::filesystem;
            std::error_code ec;
            const fs::path tuner = fs::read_symlink("/proc/self/exe", ec).parent_path() / "cdcr-tune";
            // argv[0] as the user typed it, so that usage lines read "cdcr tune ...".
            std::vector<std::string> args = {app.get_name(), "tune"};
            for (const std::string& a : sub->remaining()) args.push_back(a);
            std::vector<char*> argv;
            argv.reserve(args.size() + 1);
            for (std::string& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            std::cout.flush();
            holdStopSignalsForExec();  // a Ctrl-C from here on reaches cdcr-tune's handler
            if (!ec) ::execv(tuner.c_str(), argv.data());
            releaseStopSignals();
            std::cerr << fmt::format("cdcr: tune: cannot run {} (it is installed next to cdcr)\n", tuner.string());
            return static_cast<int>(kFailure);
          }};
}

}  // namespace cdcr::cli

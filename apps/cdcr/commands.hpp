// The subcommands of `cdcr`. Each registers its options on the app and returns the
// function that runs it (returning the exit code).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace cdcr::cli {

/// A registered subcommand and the function that runs it once parsed.
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

Command addEvalCommand(CLI::App& app);
Command addInfoCommand(CLI::App& app);
Command addSimulateCommand(CLI::App& app);
Command addStaticCommand(CLI::App& app);
Command addCalibrateCommand(CLI::App& app);
Command addCompareCommand(CLI::App& app);
Command addTuneCommand(CLI::App& app);   // in cdcr-tune (tune_main.cpp)
Command addTuneLauncher(CLI::App& app);  // in cdcr: `cdcr tune` runs cdcr-tune
/// In cdcr: replaces this process by cdcr-tune (next to it) with `args` (argv[0] first); returns
/// only when that fails (exit 1, saying so for `command`).
int runTuner(const std::string& command, std::vector<std::string> args);
inline constexpr const char* kTuneDescription = "Tune controller gains by PSO, CMA-ES, DE or NSGA-II (pagmo2) on closed-loop scenarios";
Command addPlotCommand(CLI::App& app);
Command addTrackCommand(CLI::App& app);
Command addVerifyCommand(CLI::App& app);
Command addViewCommand(CLI::App& app);
Command addRerunCommand(CLI::App& app);
Command addCampaignCommand(CLI::App& app);

/// Parses the command line into one of `commands` and runs it: help, version, usage errors
/// (exit 2), bad input (exit 2) and failures (exit 1) handled alike in every executable.
int runApp(CLI::App& app, const std::vector<Command>& commands, int argc, char** argv);

}  // namespace cdcr::cli

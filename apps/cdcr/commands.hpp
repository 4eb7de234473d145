// The subcommands of `cdcr`. Each registers its options on the app and returns the
// function that runs it (returning the exit code).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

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
Command addTuneCommand(CLI::App& app);
Command addPlotCommand(CLI::App& app);
Command addTrackCommand(CLI::App& app);
Command addVerifyCommand(CLI::App& app);
Command addViewCommand(CLI::App& app);

}  // namespace cdcr::cli

// SIGINT (Ctrl-C) and SIGTERM (what `timeout`, `kill` and batch schedulers send).
//
// Both are caught from the first instruction of main, before the arguments are parsed, so
// that a signal in the first milliseconds is not lost. Commands that stop cleanly (tune,
// compare, track, campaign) poll stopRequested(): the first signal asks them to stop and write what is
// done (exit 1); a second one ends the process as usual. Every other command ends at the
// signal as without a handler (and a signal that came before it started ends it at once).
#pragma once

#include <atomic>
#include <string>

namespace cdcr::cli {

/// Installs the handlers (once, first thing in main), then unblocks both signals: one that
/// came before the process replaced itself (holdStopSignalsForExec) is delivered now.
void installStopHandlers();

/// Just before an exec (cdcr tune runs cdcr-tune): blocks both signals, and re-raises one
/// already caught, so that it stays pending across the exec and reaches the new program's
/// handler instead of being lost. releaseStopSignals() undoes the block if the exec fails.
void holdStopSignalsForExec();
void releaseStopSignals();

/// Called with the parsed command's name before it runs: tune, compare, track and campaign keep the
/// clean stop; any other command ends now if a signal came, and at any later one.
void armStop(const std::string& command);

/// Set by the first SIGINT or SIGTERM.
const std::atomic<bool>& stopRequested();

/// "SIGINT" or "SIGTERM": the signal that set stopRequested() (empty if none).
std::string stopSignalName();

}  // namespace cdcr::cli

#include "signals.hpp"

#include <csignal>

namespace cdcr::cli {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
std::atomic<bool> g_immediate{false};

extern "C" void onStopSignal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
  if (g_immediate.load()) {  // as if there were no handler (SA_RESETHAND restored the default)
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

}  // namespace

void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // a second signal ends the process
  // Also when inherited as ignored: a shell starts background jobs with SIGINT ignored, yet
  // `kill -INT` to such a job must stop it cleanly.
  for (int sig : {SIGINT, SIGTERM}) sigaction(sig, &action, nullptr);
  releaseStopSignals();
}

namespace {
sigset_t stopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}
}  // namespace

void holdStopSignalsForExec() {
  const sigset_t set = stopSignals();
  sigprocmask(SIG_BLOCK, &set, nullptr);
  // Blocked, a raised signal stays pending, and pending signals survive execve.
  if (const int sig = g_signal.load()) std::raise(sig);
}

void releaseStopSignals() {
  const sigset_t set = stopSignals();
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
}

void armStop(const std::string& command) {
  if (command == "tune" || command == "compare" || command == "track" || command == "campaign") return;
  g_immediate.store(true);
  if (const int sig = g_signal.load()) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

const std::atomic<bool>& stopRequested() { return g_stop; }

std::string stopSignalName() {
  switch (g_signal.load()) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return {};
  }
}

}  // namespace cdcr::cli

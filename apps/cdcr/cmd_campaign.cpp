// cdcr campaign: a parameter sweep or Monte-Carlo study over a scenario, comparison, tracking or
// tuning file, every point run in-process on a thread pool into DIR/runs.csv (docs/campaigns.md).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <thread>

#include "cdcr/io/campaign.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/provenance.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "signals.hpp"

namespace cdcr::cli {
namespace {

struct CampaignCliOptions {
  std::string file, out;
  long threads = 0;  // 0: the hardware threads
  bool resume = false;
};

std::string elapsedText(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  return t >= 3600 ? fmt::format("{}h{:02}m", t / 3600, t / 60 % 60) : fmt::format("{}m{:02}s", t / 60, t % 60);
}

int runCampaignCommand(const CampaignCliOptions& o, const std::string& program) {
  // A campaign of tuning files runs in cdcr-tune, the one executable with the tuning component
  // (pagmo2, TBB), as `cdcr tune` does; it has this command too.
  if (!io::campaignTuningEnabled() && io::campaignCommandOf(o.file) == io::CampaignCommand::Tune) {
    std::vector<std::string> args = {program, "campaign", o.file, "--out", o.out};
    if (o.threads > 0) args.insert(args.end(), {"--threads", std::to_string(o.threads)});
    if (o.resume) args.emplace_back("--resume");
    return runTuner("campaign", std::move(args));
  }
  io::CampaignSpec spec;
  try {
    spec = io::loadCampaignFile(o.file);
    io::currentRun().inputs = io::resolvedCampaignInputs(o.file);
  } catch (const InvalidParameter& e) {
    throw UsageError(e.what());
  }
  const int threads = o.threads > 0 ? static_cast<int>(o.threads) : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  io::currentRun().threads = threads;
  if (spec.design != io::CampaignDesign::Grid) io::currentRun().seeds = {{"seed", spec.seed}};
  const bool tty = isatty(STDERR_FILENO) == 1;
  double last_print = -1;
  io::CampaignOptions options;
  options.out = o.out;
  options.threads = threads;
  options.resume = o.resume;
  // The first SIGINT or SIGTERM (signals.hpp) stops cleanly: no new point starts, the rows
  // written stay, --resume completes the table; a second one ends the process as usual.
  options.stop = &stopRequested();
  options.progress = [&](const io::CampaignProgress& p) {
    if (p.done < p.total && p.elapsed - last_print < (tty ? 0.2 : 5.0)) return;  // a line per 5 s in a log
    last_print = p.elapsed;
    const double rate = p.elapsed > 0 ? p.this_run / p.elapsed : 0.0;
    const std::string line = fmt::format("campaign {}/{} points  {:.2f} points/s  {} elapsed  {} left", p.done, p.total, rate,
                                         elapsedText(p.elapsed), elapsedText(rate > 0 ? (p.total - p.done) / rate : NAN));
    if (tty)
      std::cerr << "\r\033[K" << line << std::flush;
    else
      std::cerr << line << "\n";
  };
  std::cerr << fmt::format("cdcr campaign: {} points of {} ({} threads){}\n", io::campaignSize(spec), spec.base, threads,
                           o.resume ? ", resuming" : "");
  io::CampaignResult r;
  try {
    r = io::runCampaign(spec, options);
  } catch (const InvalidParameter& e) {
    throw UsageError(e.what());
  }
  if (tty && r.done > r.done_before) std::cerr << "\n";
  io::finishCampaignFolder(o.out, !r.stopped);
  if (r.stopped) {
    std::cerr << fmt::format("cdcr campaign: stopped by {} after {} of {} points (runs.csv holds them; --resume completes it)\n",
                             stopSignalName().empty() ? "a signal" : stopSignalName(), r.done, r.total);
    return kFailure;
  }
  std::cout << fmt::format("campaign: {} points ({} run now, {} before){} -> {}/runs.csv\n", r.total, r.done - r.done_before, r.done_before,
                           r.diverged || r.failed ? fmt::format(", {} diverged, {} failed", r.diverged, r.failed) : "", o.out);
  return kOk;
}

}  // namespace

Command addCampaignCommand(CLI::App& app) {
  auto o = std::make_shared<CampaignCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "campaign", "Run a parameter sweep or Monte-Carlo campaign over a scenario, comparison, tracking or tuning file; write runs.csv");
  sub->add_option("campaign", o->file, "Campaign file (YAML, see docs/campaigns.md)")->required();
  sub->add_option("--out", o->out, "Output folder (created if missing; must be empty unless --resume)")->required();
  sub->add_option("--threads", o->threads, "Worker threads (default: the hardware threads)")->check(wholeNumberAtLeast(1));
  sub->add_flag("--resume", o->resume, "Complete the campaign already in --out: run only the points runs.csv lacks");
  return {sub, [o, &app] { return runCampaignCommand(*o, app.get_name()); }};
}

}  // namespace cdcr::cli

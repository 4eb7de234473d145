// cdcr verify: the verification suite (models against continuum mechanics), printed as a
// table or as JSON. Exit 0 when every check passes, 1 otherwise.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cdcr/verification/verification.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

struct VerifyOptions {
  bool json = false;
  bool quick = false;
};

int runVerify(const VerifyOptions& o) {
  const std::vector<verification::Check> checks = verification::runAll(o.quick);
  bool all = true;
  for (const auto& c : checks) all = all && c.passed;
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& c : checks)
      j.push_back({{"check", c.name},
                   {"model", c.model},
                   {"segments", c.segments},
                   {"computed", c.computed},
                   {"reference", c.reference},
                   {"error", c.error},
                   {"tolerance", c.tolerance},
                   {"unit", c.unit},
                   {"passed", c.passed}});
    std::cout << nlohmann::json{{"checks", j}, {"passed", all}}.dump(2) << "\n";
    return all ? kOk : kFailure;
  }
  std::cout << fmt::format("{:<26} {:>5} {:>5} {:>15} {:>15} {:>10} {:>9}  {}\n", "check", "model", "n", "computed", "continuum", "error",
                           "tolerance", "");
  for (const auto& c : checks)
    std::cout << fmt::format("{:<26} {:>5} {:>5} {:>15.9g} {:>15.9g} {:>10.2e} {:>9}  {}{}\n", c.name, c.model, c.segments, c.computed,
                             c.reference, c.error, c.tolerance > 0 ? fmt::format("{:.0e}", c.tolerance) : "-",
                             c.tolerance > 0 ? (c.passed ? "pass" : "FAIL") : "", c.unit == "-" ? "" : " [" + c.unit + "]");
  std::cout << (all ? "all checks passed\n" : "some checks FAILED\n");
  return all ? kOk : kFailure;
}

}  // namespace

Command addVerifyCommand(CLI::App& app) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* sub = app.add_subcommand("verify", "Check the models against exact results of continuum mechanics");
  sub->add_flag("--json", o->json, "Print the checks as JSON");
  sub->add_flag("--quick", o->quick, "Coarse resolutions only (seconds instead of tens of seconds)");
  return {sub, [o] { return runVerify(*o); }};
}

}  // namespace cdcr::cli

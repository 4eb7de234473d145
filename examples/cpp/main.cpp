// cdcr from C++: a closed-loop scenario file (docs/scenario-file.md) run as written and with
// module 1's backbone half as stiff, and the metrics of both (the numbers `cdcr compare`
// reports). Headers: cdcr/io/scenario_yaml.hpp loads scenario files (io::loadScenario),
// cdcr/io/robot_yaml.hpp robot files (io::loadRobotFile); cdcr/simulation/metrics.hpp holds
// controlMetrics. Link cdcr::io (examples/cpp/CMakeLists.txt).
//   cdcr_example SCENARIO.yaml [--set key=value ...]
#include <cdcr/errors.hpp>
#include <cdcr/io/scenario_yaml.hpp>
#include <cdcr/simulation/closed_loop.hpp>
#include <cdcr/simulation/metrics.hpp>
#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: cdcr_example SCENARIO.yaml [--set key=value ...]\n");
    return 2;
  }
  std::vector<std::string> overrides;
  for (int i = 2; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--set") overrides.push_back(argv[i + 1]);
  cdcr::io::ScenarioFile file;
  try {
    file = cdcr::io::loadScenario(argv[1], overrides);
  } catch (const cdcr::InvalidParameter& e) {  // a bad file: the field and the value
    std::fprintf(stderr, "cdcr_example: %s\n", e.what());
    return 2;
  }
  if (!file.closed_loop) {
    std::fprintf(stderr, "cdcr_example: %s has no controller (a closed-loop scenario is needed)\n", argv[1]);
    return 2;
  }
  cdcr::ClosedLoopScenario softer = *file.closed_loop;
  softer.plant.robot.modules[0].bending_stiffness *= 0.5;  // module 1 of the files is modules[0]
  int status = 0;
  for (const auto& [name, scenario] : {std::pair{"nominal", &*file.closed_loop}, std::pair{"softer", &softer}}) {
    const cdcr::ClosedLoopTrajectory run = cdcr::simulateClosedLoop(*scenario);
    if (run.plant.integration.status != cdcr::IntegrationStatus::Ok) {
      std::printf("%s: diverged: %s\n", name, run.plant.integration.message.c_str());
      status = 1;
      continue;
    }
    const cdcr::ControlMetrics m = cdcr::controlMetrics(*scenario, run);
    std::printf("%s: ITAE %.6g rad s^2, overshoot %.3g %%, steady-state error %.3g rad, peak tension %.3g N\n", name, m.itae, m.overshoot,
                m.steady_state_error, m.peak_tension);
  }
  return status;
}

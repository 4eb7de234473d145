// cdcr info: the robot's parameters and its linearisation about the upright pose.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <numbers>
#include <nlohmann/json.hpp>

#include "cdcr/dynamics/modes.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

struct InfoOptions {
  RobotOptions robot;
  bool yaml = false;
  bool json = false;
};

const char* modelText(const ModelSpec& m) { return m.type == ModelType::pcc ? "pcc" : m.type == ModelType::cosserat ? "cosserat" : "cc"; }

int runInfo(const InfoOptions& o) {
  const Robot robot = o.robot.load();
  if (o.yaml) {
    std::cout << io::robotToYaml(robot);
    return kOk;
  }
  if (o.json) {
    nlohmann::json modes = nlohmann::json::array();
    for (const NaturalMode& m : naturalModes(robot))
      modes.push_back({{"eigenvalue", m.omega_squared},
                       {"frequency_hz", m.omega_squared > 0 ? m.frequency : 0.0},
                       {"stable", m.omega_squared > 0},
                       {"dominant_module", m.dominant_module + 1},
                       {"deformation", deformationName(m.deformation)}});
    std::cout << nlohmann::json{{"robot", robot.name},
                                {"model", modelText(robot.model)},
                                {"segments", robot.model.type == ModelType::cc ? 1 : robot.model.segments},
                                {"modes", modes}}
                     .dump(2)
              << "\n";
    return kOk;
  }
  const int n = robot.nq();
  std::cout << fmt::format("robot {}: {} modules, gravity ({}, {}, {}) m/s^2\n", robot.name, n, robot.gravity.x(), robot.gravity.y(),
                           robot.gravity.z());
  std::cout << fmt::format("{:>3} {:>9} {:>9} {:>10} {:>11} {:>11} {:>11} {:>10} {:>9} {:>9}\n", "k", "l [m]", "phi [deg]", "m [kg]",
                           "Ix [kg m2]", "Iy [kg m2]", "Iz [kg m2]", "EI [N m2]", "c [Nms]", "d [m]");
  for (int k = 0; k < n; ++k) {
    const Module& m = robot.modules[k];
    std::cout << fmt::format("{:>3} {:>9.5g} {:>9.4g} {:>10.5g} {:>11.5g} {:>11.5g} {:>11.5g} {:>10.5g} {:>9.3g} {:>9.4g}\n", k + 1,
                             m.length, m.plane_angle * 180.0 / std::numbers::pi, m.mass, m.inertia.x(), m.inertia.y(), m.inertia.z(),
                             m.bending_stiffness, m.damping, m.cable_distance);
  }
  if (robot.model.type != ModelType::cc)
    std::cout << fmt::format("\nmodel {}: {} segments per module\n", robot.model.type == ModelType::pcc ? "pcc" : "cosserat (strain rod)",
                             robot.model.segments);
  std::cout << "\nlinearisation about the upright pose q = 0:\n";
  const std::vector<NaturalMode> modes = naturalModes(robot);
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const NaturalMode& m = modes[i];
    if (m.omega_squared > 0)
      std::cout << fmt::format("  mode {}: {:10.4f} Hz ({:10.3f} rad/s), mostly module {}{}\n", i + 1, m.frequency, m.omega,
                               m.dominant_module + 1,
                               m.deformation == Deformation::in_plane ? "" : fmt::format(", {}", deformationName(m.deformation)));
    else
      std::cout << fmt::format("  mode {}: unstable (w^2 = {:.4g} rad^2/s^2): gravity exceeds the stiffness\n", i + 1, m.omega_squared);
  }
  return kOk;
}

}  // namespace

Command addInfoCommand(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "Show a robot's parameters and its natural frequencies at rest");
  o->robot.add(*sub);
  CLI::Option* yaml = sub->add_flag("--yaml", o->yaml, "Print the robot as a robot file instead");
  sub->add_flag("--json", o->json, "Print the natural modes as JSON: {\"modes\": [{eigenvalue, frequency_hz, stable, ...}]}")
      ->excludes(yaml);
  return {sub, [o] { return runInfo(*o); }};
}

}  // namespace cdcr::cli

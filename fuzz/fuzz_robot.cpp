// Robot files: parseRobotYaml on any bytes; an accepted robot survives robotToYaml and back
// (modules, sheets and the model block).
#include <cstdint>

#include "cdcr/io/robot_yaml.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cdcr::fuzz::expectLoadOrReject([&] {
    const cdcr::Robot r = cdcr::io::parseRobotYaml(text, "robot.yaml");
    // What cdcr writes (calibrate's robot.yaml, info --yaml) it must read back unchanged.
    const cdcr::Robot back = cdcr::io::parseRobotYaml(cdcr::io::robotToYaml(r), "round-trip.yaml");
    if (back.name != r.name || back.nq() != r.nq() || back.gravity != r.gravity) __builtin_trap();
    if (back.model.type != r.model.type || back.model.segments != r.model.segments ||
        back.model.mass_distribution != r.model.mass_distribution)
      __builtin_trap();
    for (int k = 0; k < r.nq(); ++k) {
      const cdcr::Module &a = r.modules[k], &b = back.modules[k];
      if (a.length != b.length || a.plane_angle != b.plane_angle || a.mass != b.mass || a.inertia != b.inertia ||
          a.bending_stiffness != b.bending_stiffness || a.damping != b.damping || a.cable_distance != b.cable_distance)
        __builtin_trap();
      if (a.sheets.count != b.sheets.count || a.sheets.mass != b.sheets.mass || a.sheets.inertia != b.sheets.inertia ||
          a.sheets.positions != b.sheets.positions)
        __builtin_trap();
    }
  });
  return 0;
}

#include "cdcr/model/presets.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <numbers>

namespace cdcr::presets {
namespace {

Module dcmModule(double plane_angle) {
  Module m;
  m.length = 0.090;                    // l, Table 1: 90 mm
  m.plane_angle = plane_angle;
  m.mass = 0.02621;                    // m, Table 1: 26.21e-3 kg
  const double ix = 1.7570e-7;         // Table 1: 175.70e-3 kg mm^2
  const double iy = 1.7313e-7;         // Table 1: 173.13e-3 kg mm^2
  m.inertia = {ix, iy, ix + iy};       // I_z: thin-plate rule (docs/conventions.md, "Table 1 in SI")
  m.bending_stiffness = 2.0e11 * 8.1797e-13;  // E = 2e11 Pa, I_b = 0.81797 mm^4 = 8.1797e-13 m^4
  m.damping = 0.0;
  m.cable_distance = 0.046;            // d, Table 1: 46 mm
  return m;
}

}  // namespace

Robot dcmCdcr() {
  Robot r;
  r.name = "dcm-cdcr";
  r.modules = {dcmModule(0.0), dcmModule(std::numbers::pi / 2)};
  r.gravity = {0.0, 0.0, -9.81};
  return r;
}

Robot uniform(int n, const std::vector<double>& plane_angles) {
  if (n < 1) throw InvalidParameter(fmt::format("modules: a robot needs at least one module, got {}", n));
  if (static_cast<int>(plane_angles.size()) != n)
    throw InvalidParameter(fmt::format("plane_angles: expected {} values, got {}", n, plane_angles.size()));
  Robot r;
  r.name = fmt::format("uniform-{}", n);
  for (double phi : plane_angles) r.modules.push_back(dcmModule(phi));
  return r;
}

std::vector<std::string> names() { return {"dcm-cdcr"}; }

Robot byName(const std::string& name) {
  if (name == "dcm-cdcr") return dcmCdcr();
  throw InvalidParameter(fmt::format("robot preset: unknown name '{}' (known: {})", name, fmt::join(names(), ", ")));
}

}  // namespace cdcr::presets

#include "cdcr/model/presets.hpp"

#include <fmt/format.h>

#include "cdcr/model/limits.hpp"
#include <fmt/ranges.h>

#include <numbers>

namespace cdcr::presets {
namespace {

Module dcmModule(double plane_angle) {
  Module m;
  m.length = 0.090;  // l, Table 1: 90 mm
  m.plane_angle = plane_angle;
  m.mass = 0.02621;                           // m, Table 1: 26.21e-3 kg
  const double ix = 1.7570e-7;                // Table 1: 175.70e-3 kg mm^2
  const double iy = 1.7313e-7;                // Table 1: 173.13e-3 kg mm^2
  m.inertia = {ix, iy, ix + iy};              // I_z: thin-plate rule (docs/conventions.md, "Table 1 in SI")
  m.bending_stiffness = 2.0e11 * 8.1797e-13;  // E = 2e11 Pa, I_b = 0.81797 mm^4 = 8.1797e-13 m^4
  m.damping = 0.0;
  m.cable_distance = 0.046;  // d, Table 1: 46 mm
  // The 15 cross-shaped sheets (Sec. 2 of the paper), for the pcc model. Each has Table 1's
  // I_x, I_y ("local inertia moment of the cross-shaped sheet"); its mass is what the module's
  // movable mass leaves after the 90 x 26 x 0.6 mm steel strip (7850 kg/m^3: 0.0110214 kg):
  // (0.02621 - 0.0110214) / 15 kg. Evenly spaced, the last at the module's tip. docs/models.md.
  m.sheets.count = 15;
  m.sheets.mass = (0.02621 - 7850.0 * 0.090 * 0.026 * 0.0006) / 15.0;
  m.sheets.inertia = {ix, iy, ix + iy};
  // The strip's other stiffnesses, for the cosserat model: E = 200 GPa (Table 1), Poisson's
  // ratio 0.3, 26 x 0.6 mm: E w^3 t / 12 and G w t^3 (1 - 0.63 t/w) / 3 (docs/models.md).
  m.bending_stiffness_out = 175.76;
  m.torsional_stiffness = 0.14190646153846148;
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
  limits::require("modules", n, limits::kModules, "the number of modules");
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

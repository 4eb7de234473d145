// Built-in robots.
#pragma once

#include <string>
#include <vector>

#include "cdcr/model/robot.hpp"

namespace cdcr::presets {

/// The DCM-CDCR of Djedili, Amouri, Belkhir (2025), Table 1 read in SI as in
/// docs/conventions.md ("Table 1 in SI"): two 90 mm modules, phi = (0, 90 deg), d = 46 mm,
/// E I_b = 2e11 Pa * 8.1797e-13 m^4, m = 26.21 g, I_x = 1.7570e-7, I_y = 1.7313e-7,
/// I_z = I_x + I_y kg m^2 (thin-plate rule, not in the paper), no damping, g = 9.81 m/s^2.
Robot dcmCdcr();

/// `n` identical modules with the DCM-CDCR's parameters and the given bending-plane
/// angles [rad] (a robot for scaling studies and tests). `plane_angles.size()` must be n.
Robot uniform(int n, const std::vector<double>& plane_angles);

/// The preset called `name` ("dcm-cdcr"); throws InvalidParameter listing the known names.
Robot byName(const std::string& name);

/// Names accepted by byName().
std::vector<std::string> names();

}  // namespace cdcr::presets

#include "cdcr/model/robot.hpp"

#include <fmt/format.h>

#include <cmath>

#include "cdcr/model/limits.hpp"

namespace cdcr {
namespace {

[[noreturn]] void fail(const std::string& field, double value, const char* rule) {
  throw InvalidParameter(fmt::format("{}: {}, got {}", field, rule, value));
}

void requirePositive(const std::string& field, double v, const char* unit) {
  if (!std::isfinite(v) || !(v > 0.0)) fail(field, v, fmt::format("must be a finite number > 0 [{}]", unit).c_str());
}

void requireNonNegative(const std::string& field, double v, const char* unit) {
  if (!std::isfinite(v) || !(v >= 0.0)) fail(field, v, fmt::format("must be a finite number >= 0 [{}]", unit).c_str());
}

}  // namespace

std::string cableName(int index) { return fmt::format("{}_{}", index / 2 + 1, index % 2 + 1); }

int cableIndexOf(std::string_view name) {
  const std::size_t sep = name.find('_');
  if (sep == 0 || sep == std::string_view::npos || sep > 6 || name.size() != sep + 2) return -1;
  long k = 0;
  for (std::size_t i = 0; i < sep; ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    k = 10 * k + (name[i] - '0');
  }
  const char j = name[sep + 1];
  if (k < 1 || (j != '1' && j != '2')) return -1;
  return static_cast<int>(2 * (k - 1) + (j - '1'));
}

void Robot::validate() const {
  if (modules.empty()) throw InvalidParameter("modules: a robot needs at least one module, got 0");
  limits::require("modules", static_cast<double>(modules.size()), limits::kModules, "the number of modules");
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(gravity[c])) fail(fmt::format("gravity[{}]", c), gravity[c], "must be finite [m/s^2]");

  double sheets = 0.0;  // of modules 0..k
  for (std::size_t k = 0; k < modules.size(); ++k) {
    const Module& m = modules[k];
    const std::string p = fmt::format("modules[{}].", k);
    requirePositive(p + "length", m.length, "m");
    if (!std::isfinite(m.plane_angle)) fail(p + "plane_angle", m.plane_angle, "must be finite [rad]");
    requirePositive(p + "mass", m.mass, "kg");
    static const char* axes[3] = {"inertia_x", "inertia_y", "inertia_z"};
    for (int a = 0; a < 3; ++a) requireNonNegative(p + axes[a], m.inertia[a], "kg m^2");
    // Principal moments of a rigid body obey the triangle inequalities I_a <= I_b + I_c.
    for (int a = 0; a < 3; ++a) {
      const double others = m.inertia[(a + 1) % 3] + m.inertia[(a + 2) % 3];
      if (m.inertia[a] > others * (1.0 + 1e-12))
        throw InvalidParameter(fmt::format("{}{}: principal moments must satisfy the triangle inequality ({} <= {} + {}), got {} > {}", p,
                                           axes[a], axes[a], axes[(a + 1) % 3], axes[(a + 2) % 3], m.inertia[a], others));
    }
    requirePositive(p + "bending_stiffness", m.bending_stiffness, "N m^2");
    requireNonNegative(p + "damping", m.damping, "N m s/rad");
    requirePositive(p + "cable_distance", m.cable_distance, "m");
    const SheetSpec& sh = m.sheets;
    if (sh.count < 0) fail(p + "sheets.count", sh.count, "must be an integer >= 0");
    sheets += sh.count;
    limits::require(p + "sheets.count", sheets, limits::kSheets,
                    k == 0 ? std::string("the number of sheets") : fmt::format("the number of sheets of modules[0..{}]", k));
    if (sh.count > 0) {
      requirePositive(p + "sheets.mass", sh.mass, "kg");
      for (int a = 0; a < 3; ++a) requireNonNegative(p + "sheets." + axes[a], sh.inertia[a], "kg m^2");
      if (sh.count * sh.mass > m.mass * (1.0 + 1e-12))
        throw InvalidParameter(
            fmt::format("{}sheets: {} sheets of {} kg do not fit in the module's mass {} kg "
                        "(count * mass must be <= modules[{}].mass)",
                        p, sh.count, sh.mass, m.mass, k));
      if (!sh.positions.empty()) {
        if (static_cast<int>(sh.positions.size()) != sh.count)
          throw InvalidParameter(
              fmt::format("{}sheets.positions: expected {} positions (sheets.count), got {}", p, sh.count, sh.positions.size()));
        double prev = 0.0;
        for (std::size_t i = 0; i < sh.positions.size(); ++i) {
          const double s = sh.positions[i];
          if (!std::isfinite(s) || !(s > prev) || s > m.length * (1.0 + 1e-12))
            fail(fmt::format("{}sheets.positions[{}]", p, i), s,
                 fmt::format("must be ascending arc positions in (0, {}] (the module's length) [m]", m.length).c_str());
          prev = s;
        }
      }
    } else if (!sh.positions.empty()) {
      throw InvalidParameter(p + "sheets.positions: given without sheets.count");
    }
  }
  for (std::size_t k = 0; k < modules.size(); ++k) {
    const double mu = modules[k].friction_coefficient;
    if (!std::isfinite(mu) || mu < 0 || mu > 10)
      fail(fmt::format("modules[{}].friction_coefficient", k), mu, "must be a number in [0, 10] [-]");
  }
  for (std::size_t k = 0; k < modules.size(); ++k) {
    const Module& m = modules[k];
    if (m.routes.empty()) continue;
    const std::string p = fmt::format("modules[{}].routes", k);
    if (model.type != ModelType::cosserat)
      throw InvalidParameter(
          fmt::format("{}: cable routes need model: {{type: cosserat}} (the cc and pcc models take every cable straight "
                      "at +-cable_distance/2 of its module)",
                      p));
    if (m.sheets.count == 0)
      throw InvalidParameter(fmt::format("{}: the holes are in the module's sheets, and it has none (sheets.count)", p));
    for (std::size_t i = 0; i < m.routes.size(); ++i) {
      const CableRoute& rt = m.routes[i];
      const int ncab = 2 * static_cast<int>(modules.size());
      if (rt.cable < 2 * static_cast<int>(k) || rt.cable >= ncab)
        throw InvalidParameter(fmt::format("{}: cable {} does not pass through module {} (its cables are those of modules {}..{})", p,
                                           rt.cable >= 0 ? cableName(rt.cable) : fmt::format("index {}", rt.cable), k + 1, k + 1,
                                           modules.size()));
      const std::string pc = fmt::format("{}.{}", p, cableName(rt.cable));
      for (std::size_t j = 0; j < i; ++j)
        if (m.routes[j].cable == rt.cable) throw InvalidParameter(fmt::format("{}: given twice", pc));
      if (static_cast<int>(rt.holes.size()) != m.sheets.count)
        throw InvalidParameter(
            fmt::format("{}: expected {} holes (one per sheet, sheets.count), got {}", pc, m.sheets.count, rt.holes.size()));
      for (std::size_t h = 0; h < rt.holes.size(); ++h)
        for (int a = 0; a < 2; ++a) {
          const double v = rt.holes[h][a];
          if (!std::isfinite(v)) fail(fmt::format("{}[{}][{}]", pc, h, a), v, "must be finite [m]");
        }
    }
  }
  if (model.type == ModelType::cosserat) {
    if (model.nodes < 1 || model.nodes > 100000) fail("model.nodes", model.nodes, "must be an integer in 1..100000");
    for (std::size_t k = 0; k < modules.size(); ++k) {
      const std::string p = fmt::format("modules[{}].", k);
      if (!(modules[k].bending_stiffness_out > 0) || !std::isfinite(modules[k].bending_stiffness_out))
        fail(p + "bending_stiffness_out", modules[k].bending_stiffness_out, "must be a finite number > 0 for the cosserat model [N m^2]");
      if (!(modules[k].torsional_stiffness > 0) || !std::isfinite(modules[k].torsional_stiffness))
        fail(p + "torsional_stiffness", modules[k].torsional_stiffness, "must be a finite number > 0 for the cosserat model [N m^2]");
    }
  }
  if (model.segments < 1) fail("model.segments", model.segments, "must be an integer >= 1");
  if (model.segments > 4096) fail("model.segments", model.segments, "must be <= 4096 (the largest supported resolution)");
  if (model.type == ModelType::pcc)
    limits::require("model.segments", static_cast<double>(model.segments) * static_cast<double>(modules.size()), limits::kCoordinates,
                    fmt::format("{} segments x {} modules: the pcc model's coordinates", model.segments, modules.size()));
  if (model.mass_distribution == MassDistribution::sheets)
    for (std::size_t k = 0; k < modules.size(); ++k)
      if (modules[k].sheets.count == 0)
        throw InvalidParameter(
            fmt::format("model.mass_distribution: sheets needs every module's sheets (modules[{}].sheets.count is 0)", k));
}

}  // namespace cdcr

#include "cdcr/control/controller.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace cdcr {

void ControllerSpec::validate(int nq) const {
  if (static_cast<int>(modules.size()) != nq)
    throw InvalidParameter("controller.gains", fmt::format("expected {} modules, got {}", nq, modules.size()));
  for (std::size_t k = 0; k < modules.size(); ++k) {
    const PidGains& g = modules[k];
    auto check = [&](const char* field, double v, bool nonneg) {
      if (!std::isfinite(v) || (nonneg && v < 0))
        throw InvalidParameter(fmt::format("controller.gains[{}].{}", k, field),
                               fmt::format("must be a finite number{}, got {}", nonneg ? " >= 0" : "", v));
    };
    check("kp", g.kp, true);
    check("ki", g.ki, true);
    check("kd", g.kd, true);
    if (!(g.lambda > 0 && g.lambda < 2))
      throw InvalidParameter(fmt::format("controller.gains[{}].lambda", k), fmt::format("must be in (0, 2), got {}", g.lambda));
    if (!(g.mu > 0 && g.mu < 2))
      throw InvalidParameter(fmt::format("controller.gains[{}].mu", k), fmt::format("must be in (0, 2), got {}", g.mu));
  }
  if (std::isnan(u_min) || std::isnan(u_max) || !(u_max > u_min))
    throw InvalidParameter("controller.u_max", fmt::format("must exceed u_min = {}, got {}", u_min, u_max));
  allocation.validate();
  fractional.validate();
  if (!std::isfinite(derivative_filter) || derivative_filter < 0)
    throw InvalidParameter("controller.derivative_filter", fmt::format("must be a finite time >= 0 [s], got {}", derivative_filter));
  if (!std::isfinite(sample_time) || sample_time < 0)
    throw InvalidParameter("controller.sample_time", fmt::format("must be a finite time >= 0 [s], got {}", sample_time));
  if (gl_memory < 0 || gl_memory > GrunwaldLetnikov::kMaxMemory)
    throw InvalidParameter("controller.gl_memory",
                           fmt::format("must be 0 (the whole run) or in 1..{} samples, got {}", GrunwaldLetnikov::kMaxMemory, gl_memory));
}

ControllerSpec paperController(const std::string& name, int nq) {
  PidGains g;
  if (name == "PID")
    g = {6.186, 3.725, 1.175, 1.0, 1.0};  // Table 2 (K_P, K_I, K_D)
  else if (name == "OPID")
    g = {1.0964, 0.7885, 5.7056, 1.0, 1.0};
  else if (name == "FOPID")
    g = {2.1635, 11.2252, 5.2320, 0.778, 0.712};
  else
    throw InvalidParameter("controller", fmt::format("unknown paper controller '{}' (PID, OPID or FOPID)", name));
  ControllerSpec s;
  s.name = name;
  s.modules.assign(nq, g);
  return s;
}

}  // namespace cdcr

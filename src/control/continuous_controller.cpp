#include "cdcr/control/continuous_controller.hpp"

#include <algorithm>

namespace cdcr {

std::vector<ModuleLaw> buildLaws(const ControllerSpec& c) {
  std::vector<ModuleLaw> laws;
  int offset = 0;
  for (const PidGains& g : c.modules) {
    ModuleLaw m;
    m.g = g;
    m.exact_integrator = g.lambda >= 1.0;
    m.integral_filter = g.lambda != 1.0;
    if (m.integral_filter) m.fi = realize(Oustaloup(g.lambda < 1.0 ? -g.lambda : 1.0 - g.lambda, c.fractional));
    m.derivative_filter = g.mu != 1.0;
    if (m.derivative_filter) m.fd = realize(Oustaloup(g.mu - 1.0, c.fractional));
    m.tf = c.derivative_filter;
    m.offset = offset;
    offset += m.states();
    laws.push_back(m);
  }
  return laws;
}

int controllerStates(const std::vector<ModuleLaw>& laws) { return laws.empty() ? 0 : laws.back().offset + laws.back().states(); }

LawOutput::LawOutput(int modules, int states)
    : u(modules),
      integral(modules),
      cdot(Eigen::VectorXd::Zero(states)),
      clipped(static_cast<std::size_t>(modules)),
      held(static_cast<std::size_t>(modules)) {}

void law(const ControllerSpec& c, const std::vector<ModuleLaw>& laws, const Eigen::VectorXd& e, const Eigen::VectorXd& edot,
         const Eigen::Ref<const Eigen::VectorXd>& cs, LawOutput& out) {
  out.saturated = false;
  for (std::size_t k = 0; k < laws.size(); ++k) {
    const ModuleLaw& m = laws[k];
    int at = m.offset;
    // Integral term D^-lambda e and the rates of its states.
    double I = 0.0, z = 0.0;
    if (m.exact_integrator) z = cs[at];
    const int zi = at;
    if (m.exact_integrator) ++at;
    const int xi = at;
    if (m.integral_filter) {
      const double in = m.exact_integrator ? z : e[k];
      const auto x = cs.segment(xi, m.fi.states());
      I = m.fi.C.dot(x) + m.fi.D * in;
      auto rate = out.cdot.segment(xi, m.fi.states());  // no temporaries: this runs at every evaluation
      rate.noalias() = m.fi.A * x;
      rate += m.fi.B * in;
      at += m.fi.states();
    } else {
      I = z;
    }
    // Derivative term D^mu e.
    double Dt = edot[k];
    if (m.derivative_filter) {
      const auto y = cs.segment(at, m.fd.states());
      Dt = m.fd.C.dot(y) + m.fd.D * edot[k];
      auto rate = out.cdot.segment(at, m.fd.states());
      rate.noalias() = m.fd.A * y;
      rate += m.fd.B * edot[k];
      at += m.fd.states();
    }
    if (m.tf > 0) {  // first-order low-pass on the D term
      const double y = cs[at];
      out.cdot[at] = (Dt - y) / m.tf;
      Dt = y;
    }
    const double raw = m.g.kp * e[k] + m.g.ki * I + m.g.kd * Dt;  // Eq. 17
    const double u = std::clamp(raw, c.u_min, c.u_max);
    out.u[k] = u;
    out.integral[k] = I;
    const bool clipped = u != raw;
    out.saturated = out.saturated || clipped;
    // Conditional integration: hold every integral state while the output is clipped and
    // the error would drive it further into the limit.
    const bool hold = clipped && e[k] * (raw - u) > 0;
    out.clipped[k] = clipped;
    out.held[k] = hold;
    if (m.exact_integrator) out.cdot[zi] = hold ? 0.0 : e[k];
    if (hold && m.integral_filter) out.cdot.segment(xi, m.fi.states()).setZero();
  }
}

void lawJacobian(const std::vector<ModuleLaw>& laws, const LawOutput& lo, Eigen::Ref<Eigen::MatrixXd> du, Eigen::Ref<Eigen::MatrixXd> dc) {
  const int n = static_cast<int>(laws.size());
  du.setZero();
  dc.setZero();
  const int zoff = 2 * n;  // controller states start here among the inputs
  for (int k = 0; k < n; ++k) {
    const ModuleLaw& m = laws[k];
    const int ie = k, ied = n + k;
    int at = m.offset;
    // The integral term I and the rates of its states.
    Eigen::RowVectorXd dI = Eigen::RowVectorXd::Zero(du.cols());
    const bool hold = lo.held[k];
    const int zi = at;
    if (m.exact_integrator) {
      if (!hold) dc(zi, ie) = 1.0;
      ++at;
    }
    if (m.integral_filter) {
      const int xs = m.fi.states();
      const int in_col = m.exact_integrator ? zoff + zi : ie;  // the filter's input: z or e
      if (!hold) {
        dc.block(at, zoff + at, xs, xs) = m.fi.A;
        dc.block(at, in_col, xs, 1) = m.fi.B;
      }
      dI.segment(zoff + at, xs) = m.fi.C;
      dI[in_col] += m.fi.D;
      at += xs;
    } else {
      dI[zoff + zi] = 1.0;
    }
    // The derivative term.
    Eigen::RowVectorXd dD = Eigen::RowVectorXd::Zero(du.cols());
    if (m.derivative_filter) {
      const int ys = m.fd.states();
      dc.block(at, zoff + at, ys, ys) = m.fd.A;
      dc.block(at, ied, ys, 1) = m.fd.B;
      dD.segment(zoff + at, ys) = m.fd.C;
      dD[ied] += m.fd.D;
      at += ys;
    } else {
      dD[ied] = 1.0;
    }
    if (m.tf > 0) {  // w' = (D - w) / T_f, and the law uses w
      dc.row(at) = dD / m.tf;
      dc(at, zoff + at) -= 1.0 / m.tf;
      dD.setZero();
      dD[zoff + at] = 1.0;
    }
    if (!lo.clipped[k]) {
      du.row(k) = m.g.ki * dI + m.g.kd * dD;
      du(k, ie) += m.g.kp;
    }
  }
}

}  // namespace cdcr

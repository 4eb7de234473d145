// Statics of the tendon-driven Cosserat rod (include/cdcr/models/cosserat.hpp).
#include "cdcr/models/cosserat.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "cdcr/model/cable_route.hpp"

namespace cdcr {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d hat(const Vector3d& v) {
  Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Matrix3d rz(double phi) { return Eigen::AngleAxisd(phi, Vector3d::UnitZ()).toRotationMatrix(); }

// The rod's state along s: the backbone point, the material frame, and the distal resultants.
struct State {
  Vector3d p = Vector3d::Zero();
  Matrix3d R = Matrix3d::Identity();
  Vector3d n = Vector3d::Zero(), m = Vector3d::Zero();
  double twist = 0.0;  // the integral of the torsional curvature u_3 over the current module
  // With friction: every cable's friction exponent, the integral of mu |t'| from the base
  // (the capstan: the tension changes by a factor exp(-+lambda)); empty without friction.
  Eigen::VectorXd lambda;
  State& operator+=(const State& o) {
    p += o.p, R += o.R, n += o.n, m += o.m, twist += o.twist;
    if (lambda.size()) lambda += o.lambda;
    return *this;
  }
  State scaled(double a) const {
    State s;
    s.p = a * p, s.R = a * R, s.n = a * n, s.m = a * m, s.twist = a * twist;
    if (lambda.size()) s.lambda = a * lambda;
    return s;
  }
};

// One classical Runge-Kutta step of length h from y at arc length s on interval iv; the rates
// are evaluated at the grid points row (the start), row + 1 (the half step) and row + 2 (the end).
template <class Rates>
void rk4Step(const Rates& rates, int iv, double s, State& y, double h, int row) {
  const State k1 = rates(iv, s, y, row);
  State y2 = y;
  y2 += k1.scaled(0.5 * h);
  const State k2 = rates(iv, s + 0.5 * h, y2, row + 1);
  State y3 = y;
  y3 += k2.scaled(0.5 * h);
  const State k3 = rates(iv, s + 0.5 * h, y3, row + 1);
  State y4 = y;
  y4 += k3.scaled(h);
  const State k4 = rates(iv, s + h, y4, row + 2);
  State inc = k1;
  inc += k2.scaled(2.0);
  inc += k3.scaled(2.0);
  inc += k4;
  y += inc.scaled(h / 6.0);
}

// Keeps the frame orthonormal (RK4 drifts by O(h^5) per step): Gram-Schmidt from the
// tangent, which the drift moves by as little as the other axes.
void reorthonormalise(Matrix3d& R) {
  const Vector3d z = R.col(2).normalized();
  Vector3d x = R.col(0) - z.dot(R.col(0)) * z;
  x.normalize();
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
}

}  // namespace

CosseratSection stripSection(const Module& m, double width, double thickness, double poisson) {
  if (!(width > 0) || !(thickness > 0) || !(thickness <= width))
    throw InvalidParameter(fmt::format("backbone: width {} m and thickness {} m: need 0 < thickness <= width", width, thickness));
  if (!(poisson > -1 && poisson < 0.5)) throw InvalidParameter(fmt::format("backbone.poisson: must be in (-1, 0.5), got {}", poisson));
  const double I = width * thickness * thickness * thickness / 12.0;
  const double E = m.bending_stiffness / I;
  const double G = E / (2.0 * (1.0 + poisson));
  const double J = width * thickness * thickness * thickness * (1.0 - 0.630 * thickness / width) / 3.0;
  return {m.bending_stiffness * (width / thickness) * (width / thickness), G * J};
}

std::vector<CosseratSection> moduleSections(const Robot& robot) {
  std::vector<CosseratSection> sections;
  sections.reserve(robot.modules.size());
  for (const Module& m : robot.modules) sections.push_back({m.bending_stiffness_out, m.torsional_stiffness});
  return sections;
}

CosseratRod::CosseratRod(const Robot& robot, std::vector<CosseratSection> sections, CosseratOptions options)
    : robot_(robot), sections_(std::move(sections)), options_(options) {
  robot_.validate();
  const int N = robot_.nq();
  if (static_cast<int>(sections_.size()) != N)
    throw InvalidParameter(fmt::format("sections: expected {} (one per module), got {}", N, sections_.size()));
  if (options_.steps_per_module < 1)
    throw InvalidParameter(fmt::format("steps_per_module: must be >= 1, got {}", options_.steps_per_module));
  for (int k = 0; k < N; ++k) {
    const Module& mk = robot_.modules[static_cast<std::size_t>(k)];
    const CosseratSection& sec = sections_[static_cast<std::size_t>(k)];
    if (!(sec.bending_stiffness_out > 0) || !(sec.torsional_stiffness > 0))
      throw InvalidParameter(fmt::format("modules[{}]: the Cosserat section needs E I_out > 0 and G J > 0 [N m^2]", k));
    // Bending about the bending direction e (out of the plane) is the strong one, about the
    // bending axis w (in the plane) the paper's E I, about the tangent the torsion.
    const Matrix3d Rp = rz(mk.plane_angle);
    K_.push_back(Rp * Vector3d(sec.bending_stiffness_out, mk.bending_stiffness, sec.torsional_stiffness).asDiagonal() * Rp.transpose());
    Kinv_.push_back(K_.back().inverse());
    friction_.push_back(mk.friction_coefficient);
    has_friction_ = has_friction_ || mk.friction_coefficient > 0;
    // The strip's mass spread along the module, the sheets at their arc positions.
    const SheetSpec& sh = mk.sheets;
    const double sheets_mass = sh.count * sh.mass;
    mu_.push_back((mk.mass - sheets_mass) / mk.length);
    const std::vector<double> at = sheetPositions(mk);
    double s = 0.0;
    std::size_t next = 0;
    while (s < mk.length) {
      double end = mk.length, weight = 0.0;
      while (next < at.size() && at[next] <= s) ++next;  // a sheet at the module's base: none in this version of the data
      if (next < at.size() && at[next] < mk.length) end = at[next];
      // every sheet exactly at `end` adds its weight there
      for (std::size_t j = next; j < at.size() && at[j] <= end; ++j) weight += sh.mass;
      while (next < at.size() && at[next] <= end) ++next;
      const int steps = std::max(1, static_cast<int>(std::ceil(options_.steps_per_module * (end - s) / mk.length - 1e-9)));
      intervals_.push_back({k, total_length_ + s, total_length_ + end, steps, weight});
      total_steps_ += steps;
      s = end;
    }
    total_length_ += mk.length;
  }
  // The routes: every hole is at a sheet, i.e. at an interval's end, so each cable's r(s) is
  // linear on every interval (routeOn).
  ncables_ = 2 * N;
  for (int c = 0; c < ncables_; ++c) {
    paths_.push_back(cablePath(robot_, c));
    max_offset_.push_back(0.0);
    for (const Vector3d& r : paths_.back().r) max_offset_.back() = std::max(max_offset_.back(), r.norm());
  }
}

void CosseratRod::routeOn(int iv, std::vector<Vector3d>& r0, std::vector<Vector3d>& dr) const {
  const Interval& in = intervals_[static_cast<std::size_t>(iv)];
  const double mid = 0.5 * (in.s0 + in.s1);
  for (int c = 2 * in.module; c < ncables_; ++c) {
    const CablePath& path = paths_[static_cast<std::size_t>(c)];
    const auto cs = static_cast<std::size_t>(c);
    if (!path.routed) {
      r0[cs] = path.r.front();
      dr[cs].setZero();
    } else {
      dr[cs] = path.slope(mid);
      r0[cs] = path.at(mid) - (mid - in.s0) * dr[cs];
    }
  }
}

Vector3d CosseratRod::curvatureAt(int k, const Vector3d& b, const Eigen::VectorXd& tau, const std::vector<Vector3d>& r,
                                  const std::vector<Vector3d>& dr, const Vector3d* start) const {
  const Vector3d e3 = Vector3d::UnitZ();
  const Matrix3d& K = K_[static_cast<std::size_t>(k)];
  Vector3d u;
  if (start) {
    u = *start;
  } else {
    u = b;
    for (int c = 2 * k; c < ncables_; ++c) {
      const Vector3d a0 = e3 + dr[static_cast<std::size_t>(c)];
      u -= tau[c] * r[static_cast<std::size_t>(c)].cross(a0 / a0.norm());
    }
    u = Kinv_[static_cast<std::size_t>(k)] * u;
  }
  for (int it = 0; it < 30; ++it) {
    Vector3d res = K * u - b;
    Matrix3d J = K;
    bool active = false;
    for (int c = 2 * k; c < ncables_; ++c) {
      if (tau[c] == 0.0) continue;
      const Vector3d& rc = r[static_cast<std::size_t>(c)];
      const Vector3d a = e3 + u.cross(rc) + dr[static_cast<std::size_t>(c)];
      const double na = a.norm();
      const Vector3d t = a / na;
      res += tau[c] * rc.cross(t);
      // d t / d u = -(I - t t^T) [r]x / |a|
      J -= tau[c] * hat(rc) * (Matrix3d::Identity() - t * t.transpose()) * hat(rc) / na;
      active = true;
    }
    const Vector3d du = active ? Vector3d(J.inverse() * res) : Vector3d(Kinv_[static_cast<std::size_t>(k)] * res);
    u -= du;
    if (du.norm() <= 1e-14 * (1.0 + u.norm())) break;
  }
  return u;
}

Vector3d CosseratRod::shoot(const Vector3d& m0, const Eigen::VectorXd& F, const Vector3d& n0, const Eigen::MatrixXd* previous,
                            CosseratStatics* out) const {
  const Vector3d e3 = Vector3d::UnitZ();
  const Vector3d& g = robot_.gravity;
  const int ncables = ncables_;
  // The tension of cable c at grid point `row` (the half steps): without friction the pull F_c
  // all along; with it, the previous tension where that lies within the capstan band
  // [F e^-lambda, F e^lambda] (the cable sticks), else the band's nearer edge (it slips).
  Eigen::VectorXd tau = F;
  const auto tensions = [&](int k, const State& y, int row) {
    for (int c = 0; c < ncables; ++c) {
      if (c < 2 * k || F[c] == 0.0) {
        tau[c] = c < 2 * k ? 0.0 : F[c];
        continue;
      }
      if (!has_friction_) continue;
      const double lo = F[c] * std::exp(-y.lambda[c]), hi = F[c] * std::exp(y.lambda[c]);
      const double old = previous ? (*previous)(row, c) : 0.0;
      tau[c] = std::clamp(old, lo, hi);
    }
    if (out) out->tension.row(row) = tau.transpose();
  };
  // The rates at a state in module k: the curvature u from the constitutive law with the
  // tendons (Newton on K u + sum tau r x t(u) = R^T m), then the kinematics and equilibrium.
  // The iteration starts from the last point's curvature (the first: the tendons' moment on
  // the straight rod); the result does not depend on the start beyond the iteration's tolerance.
  Vector3d u_last = Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int iv_last = -1;
  std::vector<Vector3d> r(static_cast<std::size_t>(ncables));  // the routes' offsets at the current point
  // every cable's route on the current interval: r(s) = r0 + (s - s0) dr (body frame) [m, -]
  std::vector<Vector3d> r0(r.size()), dr(r.size()), dr_next(r.size()), scratch(r.size());
  // The curvature at a state at arc length s of interval iv, with the tensions tau.
  const auto curvature = [&](int iv, double s, const State& y) {
    const Interval& in = intervals_[static_cast<std::size_t>(iv)];
    const int k = in.module;
    for (int c = 2 * k; c < ncables; ++c)
      r[static_cast<std::size_t>(c)] = r0[static_cast<std::size_t>(c)] + (s - in.s0) * dr[static_cast<std::size_t>(c)];
    u_last = curvatureAt(k, y.R.transpose() * y.m, tau, r, dr, iv == iv_last ? &u_last : nullptr);
    iv_last = iv;
    return u_last;
  };
  const auto rates = [&](int iv, double s, const State& y, int row) {
    const int k = intervals_[static_cast<std::size_t>(iv)].module;
    tensions(k, y, row);
    const Vector3d u = curvature(iv, s, y);
    State d;
    d.p = y.R * e3;
    d.R = y.R * hat(u);
    d.n = -mu_[static_cast<std::size_t>(k)] * g;
    d.m = -d.p.cross(y.n);
    d.twist = u.z();
    if (has_friction_) {
      // The cable's direction turns at |u x t| per unit length (body frame; exact in a plane,
      // where t does not change relative to the frame), and the capstan grows the friction
      // exponent by mu per radian of turning.
      d.lambda = Eigen::VectorXd::Zero(ncables);
      const double mu = friction_[static_cast<std::size_t>(k)];
      if (mu > 0)
        for (int c = 2 * k; c < ncables; ++c) {
          if (F[c] == 0.0) continue;
          const Vector3d a = e3 + u.cross(r[static_cast<std::size_t>(c)]) + dr[static_cast<std::size_t>(c)];
          d.lambda[c] = mu * u.cross(a).norm() / a.norm();
        }
    }
    return d;
  };
  State y;
  y.n = n0;
  y.m = m0;
  if (has_friction_) y.lambda = Eigen::VectorXd::Zero(ncables);
  if (out) out->tension = Eigen::MatrixXd::Zero(tensionPoints(), ncables);
  int row = 0;  // the grid point of the step's start
  if (out) {
    out->twist = Eigen::VectorXd::Zero(robot_.nq());
    out->s.assign(1, 0.0);
    out->module.assign(1, 0);
    out->p.assign(1, y.p);
    out->R.assign(1, y.R);
  }
  for (std::size_t ivi = 0; ivi < intervals_.size(); ++ivi) {
    const Interval& iv = intervals_[ivi];
    routeOn(static_cast<int>(ivi), r0, dr);
    const double h = (iv.s1 - iv.s0) / iv.steps;
    for (int i = 0; i < iv.steps; ++i) {
      rk4Step(rates, static_cast<int>(ivi), iv.s0 + i * h, y, h, row);
      row += 2;
      if (out) {
        out->s.push_back(iv.s0 + (i + 1) * h);
        out->module.push_back(iv.module);
        out->p.push_back(y.p);
        out->R.push_back(y.R);
      }
    }
    // At a hole where the route bends, the cable turns by the angle between its directions on
    // the two sides (the same curvature: the kink of the route): the capstan's exponent grows
    // by the module's mu times that angle.
    if (has_friction_ && iv.weight_at_end > 0 && ivi + 1 < intervals_.size()) {
      const Interval& next = intervals_[ivi + 1];
      const double mu = friction_[static_cast<std::size_t>(iv.module)];
      if (mu > 0) {
        const Vector3d u = curvature(static_cast<int>(ivi), iv.s1, y);
        routeOn(static_cast<int>(ivi) + 1, scratch, dr_next);
        for (int c = 2 * next.module; c < ncables; ++c) {
          const auto cs = static_cast<std::size_t>(c);
          if (F[c] == 0.0 || dr[cs] == dr_next[cs]) continue;
          const Vector3d base = e3 + u.cross(r[cs]);
          const Vector3d before = (base + dr[cs]).normalized(), after = (base + dr_next[cs]).normalized();
          y.lambda[c] += mu * std::atan2(before.cross(after).norm(), before.dot(after));
        }
      }
    }
    // Past a sheet its weight is no longer distal.
    y.n -= iv.weight_at_end * g;
    if (out) out->twist[iv.module] += y.twist;
    y.twist = 0.0;
    reorthonormalise(y.R);
  }
  if (out && !intervals_.empty()) tensions(intervals_.back().module, y, row);  // the tip, from the accepted state
  return y.m;
}

CosseratStatics CosseratRod::solve(const Eigen::VectorXd& F, const Vector3d& tip_force, const Vector3d& tip_moment, const Vector3d& guess,
                                   const Eigen::MatrixXd* previous) const {
  if (previous && (previous->rows() != tensionPoints() || previous->cols() != ncables_))
    throw InvalidParameter(fmt::format("previous tension profile: expected {} x {} (points x cables), got {} x {}", tensionPoints(),
                                       ncables_, previous->rows(), previous->cols()));
  if (previous && !previous->allFinite()) throw InvalidParameter("previous tension profile: must be finite [N]");
  if (!has_friction_) previous = nullptr;  // without friction the history does not matter
  CosseratStatics st = solveFrom(F, tip_force, tip_moment, guess, previous);
  // Far from the guess Newton's method can fail: continue the loads from zero instead.
  for (int parts : {8, 64}) {
    if (st.converged) break;
    Vector3d m0 = Vector3d::Zero();
    int iterations = st.iterations;
    for (int i = 1; i <= parts; ++i) {
      const double a = static_cast<double>(i) / parts;
      st = solveFrom(a * F, a * tip_force, a * tip_moment, m0, previous);
      iterations += st.iterations;
      if (!st.converged) break;
      m0 = st.base_moment;
    }
    st.iterations = iterations;
  }
  return st;
}

CosseratStatics CosseratRod::solveFrom(const Eigen::VectorXd& F, const Vector3d& tip_force, const Vector3d& tip_moment,
                                       const Vector3d& guess, const Eigen::MatrixXd* previous) const {
  const int N = robot_.nq();
  if (F.size() != 2 * N) throw InvalidParameter(fmt::format("tensions: expected {} values (two per module), got {}", 2 * N, F.size()));
  for (Eigen::Index c = 0; c < F.size(); ++c)
    if (!std::isfinite(F[c]) || F[c] < 0) throw InvalidParameter(fmt::format("tensions[{}]: must be finite and >= 0 [N], got {}", c, F[c]));
  if (!tip_force.allFinite() || !tip_moment.allFinite()) throw InvalidParameter("tip load: must be finite");
  // n(0): every external force (the tendons are internal).
  double mass = 0.0;
  for (const Module& m : robot_.modules) mass += m.mass;
  const Vector3d n0 = tip_force + mass * robot_.gravity;
  double scale = std::max({1.0, tip_force.norm() * total_length_, tip_moment.norm(), mass * robot_.gravity.norm() * total_length_});
  for (int c = 0; c < 2 * N; ++c) scale = std::max(scale, F[c] * max_offset_[static_cast<std::size_t>(c)]);
  const double tol = options_.tolerance * scale;

  CosseratStatics st;
  Vector3d m0 = guess;
  // The shots at the iterates are recorded (the shape of the accepted one is the result).
  CosseratStatics trial;
  Vector3d r = shoot(m0, F, n0, previous, &st) - tip_moment;
  // Newton's method on the tip condition with a forward-difference Jacobian (3 shots), kept and
  // updated by Broyden's rank-one formula while full steps reduce the residual fast (1 shot an
  // iteration); refreshed by differences when a step has to backtrack or stalls.
  Matrix3d J;
  bool fresh = false, have = false;
  int iterations = 0;
  for (; iterations < options_.max_iterations; ++iterations) {
    const double residual = r.norm();
    if (!std::isfinite(residual) || residual <= tol) break;
    if (!have) {
      const Vector3d m_at = r + tip_moment;  // the shot at m0
      for (int j = 0; j < 3; ++j) {          // forward differences of the shot
        const double h = 1e-7 * std::max(scale, m0.norm());
        Vector3d mp = m0;
        mp[j] += h;
        J.col(j) = (shoot(mp, F, n0, previous, nullptr) - m_at) / h;
      }
      fresh = have = true;
    }
    const Vector3d step = -J.fullPivLu().solve(r);
    if (!step.allFinite()) {
      if (fresh) break;
      have = false;
      continue;
    }
    double alpha = 1.0;
    Vector3d m_new, r_new;
    const int tries = fresh ? 30 : 1;                   // a Broyden step that does not pay is not searched along
    for (int ls = 0; ls < tries; ++ls, alpha *= 0.5) {  // backtracking on |r|
      m_new = m0 + alpha * step;
      r_new = shoot(m_new, F, n0, previous, &trial) - tip_moment;
      if (r_new.allFinite() && r_new.norm() < (1.0 - 1e-4 * alpha) * r.norm()) break;
    }
    const bool decreased = r_new.allFinite() && r_new.norm() < r.norm();
    if (!decreased) {
      if (fresh) break;  // stagnated with a fresh Jacobian
      have = false;      // retry from m0 with differences
      continue;
    }
    const Vector3d dm = m_new - m0, dr = r_new - r;
    const bool fast = alpha == 1.0 && r_new.norm() <= 0.5 * r.norm();
    m0 = m_new;
    r = r_new;
    std::swap(st, trial);
    if (fast) {
      J += (dr - J * dm) * dm.transpose() / dm.squaredNorm();
      fresh = false;
    } else {
      have = false;
    }
  }
  st.iterations = iterations;
  st.residual = r.norm();
  st.converged = std::isfinite(st.residual) && st.residual <= tol;
  st.base_moment = m0;
  st.tip = st.p.back();
  // theta_k from the frames at the module's two ends: the tangent's angle in the module's plane.
  // (The twist, the integral of the torsional curvature, comes from the integration.)
  st.theta.resize(N);
  std::size_t start = 0;
  for (int k = 0; k < N; ++k) {
    std::size_t end = start;
    while (end + 1 < st.s.size() && st.module[end + 1] == k) ++end;
    const Matrix3d Rrel = st.R[start].transpose() * st.R[end];
    const Matrix3d Rp = rz(robot_.modules[static_cast<std::size_t>(k)].plane_angle);
    const Vector3d t = Rrel.col(2), e = Rp.col(0);
    st.theta[k] = std::atan2(t.dot(e), t.dot(Vector3d::UnitZ()));
    start = end;
  }
  return st;
}

}  // namespace cdcr

// The pcc model: see include/cdcr/models/pcc.hpp and docs/models.md for the derivation.
#include "cdcr/models/pcc.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cassert>
#include <cmath>

#include "cdcr/kinematics/arc_functions.hpp"

namespace cdcr {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Three-point Gauss-Legendre rule on [0, 1]: exact for polynomials of degree 5, so the
// kinetic energy of a segment's mass (a polynomial of degree 4 in the arc length at
// small bending) is integrated exactly there.
constexpr double kGaussSigma[3] = {0.5 - 0.5 * 0.7745966692414834, 0.5, 0.5 + 0.5 * 0.7745966692414834};
constexpr double kGaussWeight[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

// Rotation by an angle with sine s and cosine c about the unit axis a (Rodrigues).
Matrix3d rotation(const Vector3d& a, double s, double c) {
  Matrix3d K;
  K << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return Matrix3d::Identity() + s * K + (1.0 - c) * (K * K);
}

// The parallel-axis matrix |x|^2 1 - x x^T.
Matrix3d shift(const Vector3d& x) { return x.squaredNorm() * Matrix3d::Identity() - x * x.transpose(); }

// Momentum of a body set (mass m, first moment h = sum m x, inertia J about the origin)
// moving with the spatial twist (omega, v0): p = m v0 + omega x h, L = J omega + h x v0.
struct Composite {
  double m = 0.0;
  Vector3d h = Vector3d::Zero();
  Matrix3d J = Matrix3d::Zero();
  void add(double mass, const Vector3d& x, const Matrix3d& I) {
    m += mass;
    h += mass * x;
    J += I + mass * shift(x);
  }
  void momentum(const Vector3d& om, const Vector3d& v0, Vector3d& L, Vector3d& p) const {
    p = m * v0 + om.cross(h);
    L = J * om + h.cross(v0);
  }
};

// A wrench about the origin: moment n and force f. Power with a twist: omega . n + v0 . f.
struct Wrench {
  Vector3d n = Vector3d::Zero(), f = Vector3d::Zero();
};

}  // namespace

PccModel::PccModel(const Robot& robot) {
  robot.validate();
  const ModelSpec& spec = robot.model;
  const int n = spec.segments;
  nmodules_ = robot.nq();
  gravity_ = robot.gravity;
  MassDistribution dist = spec.mass_distribution;
  if (dist == MassDistribution::automatic) {
    const bool all = std::all_of(robot.modules.begin(), robot.modules.end(), [](const Module& m) { return m.sheets.count > 0; });
    dist = all ? MassDistribution::sheets : MassDistribution::uniform;
  }

  for (int k = 0; k < nmodules_; ++k) {
    const Module& mod = robot.modules[static_cast<std::size_t>(k)];
    first_segment_.push_back(static_cast<int>(segments_.size()));
    const double h = mod.length / n;
    const int first = static_cast<int>(segments_.size());
    for (int i = 0; i < n; ++i) segments_.push_back({k, h, mod.plane_angle, mod.bending_stiffness / h, mod.damping * mod.length / h});

    // The distributed part: the whole module (uniform) or the strip alone (sheets).
    double strip_mass = mod.mass;
    Vector3d strip_inertia = mod.inertia;
    if (dist == MassDistribution::sheets) {
      strip_mass = std::max(0.0, mod.mass - mod.sheets.count * mod.sheets.mass);
      strip_inertia.setZero();  // a thin strip: its rotary inertia is negligible beside the sheets'
    }
    for (int i = 0; i < n; ++i)
      for (int g = 0; g < 3; ++g)
        if (strip_mass > 0.0)
          bodies_.push_back({first + i, kGaussSigma[g], strip_mass / n * kGaussWeight[g], strip_inertia / n * kGaussWeight[g], false});

    if (dist == MassDistribution::sheets) {
      const SheetSpec& sh = mod.sheets;
      for (int i = 0; i < sh.count; ++i) {
        const double s = sh.positions.empty() ? mod.length * (i + 1) / sh.count : sh.positions[static_cast<std::size_t>(i)];
        // The segment that holds arc position s; a sheet on a segment boundary rides with the
        // proximal segment's tip (sigma = 1), which is the same point.
        const double t = s / h;
        int j = static_cast<int>(std::ceil(t - 1e-9)) - 1;
        j = std::clamp(j, 0, n - 1);
        const double sigma = std::clamp(t - j, 0.0, 1.0);
        bodies_.push_back({first + j, sigma, sh.mass, sh.inertia, true});
      }
    }
  }
  first_segment_.push_back(static_cast<int>(segments_.size()));
  std::stable_sort(bodies_.begin(), bodies_.end(), [](const PccBody& a, const PccBody& b) { return a.segment < b.segment; });
  const int S = nq();
  body_begin_.assign(static_cast<std::size_t>(S) + 1, 0);
  {
    int b = 0;
    for (int j = 0; j <= S; ++j) {
      while (b < static_cast<int>(bodies_.size()) && bodies_[static_cast<std::size_t>(b)].segment < j) ++b;
      body_begin_[static_cast<std::size_t>(j)] = b;
    }
  }

  // Arc-offset cables: cable (k, 1) at +d_k/2 along module k's bending direction, (k, 2) at
  // -d_k/2; inside a segment of module j the offset's component along that segment's bending
  // direction is (d_k/2) cos(phi_k - phi_j), and the parallel curve's length is h - delta theta.
  cable_jacobian_ = Eigen::MatrixXd::Zero(ncables(), S);
  cable_rest_ = Eigen::VectorXd::Zero(ncables());
  for (int k = 0; k < nmodules_; ++k) {
    const Module& mk = robot.modules[static_cast<std::size_t>(k)];
    for (int j = 0; j < first_segment_[static_cast<std::size_t>(k) + 1]; ++j) {
      const PccSegment& sg = segments_[static_cast<std::size_t>(j)];
      const double delta = 0.5 * mk.cable_distance * std::cos(mk.plane_angle - sg.plane_angle);
      cable_jacobian_(2 * k, j) = -delta;
      cable_jacobian_(2 * k + 1, j) = delta;
      cable_rest_(2 * k) += sg.length;
      cable_rest_(2 * k + 1) += sg.length;
    }
  }
  module_map_ = Eigen::MatrixXd::Zero(nmodules_, S);
  for (int j = 0; j < S; ++j) module_map_(segments_[static_cast<std::size_t>(j)].module, j) = 1.0;
}

PccData::PccData(const PccModel& model) : llt(model.nq()) {
  const auto S = static_cast<std::size_t>(model.nq());
  const std::size_t B = model.bodies().size();
  p.assign(S + 1, Vector3d::Zero());
  R.assign(S + 1, Matrix3d::Identity());
  e.assign(S, Vector3d::Zero());
  z = w = u = ud = e;
  x.assign(B, Vector3d::Zero());
  a = ad = xd = om = x;
  Rb.assign(B, Matrix3d::Identity());
  Ib = Rb;
  const auto n = static_cast<Eigen::Index>(S);
  M = Eigen::MatrixXd::Zero(n, n);
  dK = M;
  c = Eigen::VectorXd::Zero(n);
  K = tau = qdd = c;
  llt.compute(Eigen::MatrixXd::Identity(n, n));  // a valid factor (and state) before the first solve
  F_lin.assign(S, Vector3d::Zero());
  F_ang = F_lin;
  v_seg.assign(S + 1, Vector3d::Zero());
  om_seg = acc_seg = alp_seg = v_seg;
}

void pccKinematics(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> q) {
  const int S = model.nq();
  assert(q.size() == S);
  const auto& segs = model.segments();
  const auto& bodies = model.bodies();
  d.p[0].setZero();
  d.R[0].setIdentity();
  for (int j = 0; j < S; ++j) {
    const auto js = static_cast<std::size_t>(j);
    const PccSegment& sg = segs[js];
    const double cphi = std::cos(sg.plane_angle), sphi = std::sin(sg.plane_angle);
    const Matrix3d& Rj = d.R[js];
    d.e[js] = Rj * Vector3d(cphi, sphi, 0.0);
    d.w[js] = Rj * Vector3d(-sphi, cphi, 0.0);
    d.z[js] = Rj.col(2);
    const double th = q(j), h = sg.length;
    const double sth = std::sin(th), cth = std::cos(th);
    const arc::ArcFunctions af = arc::arcFunctions(th, sth, cth);
    d.p[js + 1] = d.p[js] + h * (af.f1.v * d.e[js] + af.f0.v * d.z[js]);
    d.R[js + 1] = rotation(d.w[js], sth, cth) * Rj;
    d.u[js] = h * (af.f1.d1 * d.e[js] + af.f0.d1 * d.z[js]);
    d.ud[js] = h * (af.f1.d2 * d.e[js] + af.f0.d2 * d.z[js]);
    for (int b = model.bodyBegin(j); b < model.bodyBegin(j + 1); ++b) {
      const auto bs = static_cast<std::size_t>(b);
      const PccBody& body = bodies[bs];
      const double sg_ = body.sigma, al = sg_ * th;
      const double sal = std::sin(al), cal = std::cos(al);
      const arc::ArcFunctions ab = arc::arcFunctions(al, sal, cal);
      d.x[bs] = d.p[js] + sg_ * h * (ab.f1.v * d.e[js] + ab.f0.v * d.z[js]);
      d.a[bs] = sg_ * sg_ * h * (ab.f1.d1 * d.e[js] + ab.f0.d1 * d.z[js]);
      d.ad[bs] = sg_ * sg_ * sg_ * h * (ab.f1.d2 * d.e[js] + ab.f0.d2 * d.z[js]);
      d.Rb[bs] = rotation(d.w[js], sal, cal) * Rj;
      d.Ib[bs] = d.Rb[bs] * body.inertia.asDiagonal() * d.Rb[bs].transpose();
    }
  }
}

// M_il = xi_i . F_l (i < l), M_ll = xi_l . F_l^rigid + sum_b eta_b . mom_b(eta_b), where xi_l is
// segment l's twist (omega = w_l, v0 = u_l - w_l x p_{l+1}) that moves everything distal of
// its tip rigidly, eta_b the own-segment twist of body b (omega = sigma w_l, v0 = a_b - sigma w_l x x_b),
// and F_l the momentum of all bodies moved by theta_l under its motion.
void pccBackbonePoint(const PccModel& model, const PccData& d, Eigen::Ref<const Eigen::VectorXd> q, int k, double s, Eigen::Vector3d& p,
                      Eigen::Matrix3d& R) {
  const int first = model.firstSegment(k), n = model.firstSegment(k + 1) - first;
  // The segments of a module are equally long: s falls in segment first + floor(s / h).
  const double h = model.segments()[static_cast<std::size_t>(first)].length;
  const int i = std::clamp(static_cast<int>(std::floor(s / h)), 0, n - 1);
  const auto js = static_cast<std::size_t>(first) + static_cast<std::size_t>(i);
  const double sigma = std::clamp((s - i * h) / h, 0.0, 1.0), al = sigma * q(first + i);
  const double sal = std::sin(al), cal = std::cos(al);
  const arc::ArcFunctions ab = arc::arcFunctions(al, sal, cal);
  p = d.p[js] + sigma * h * (ab.f1.v * d.e[js] + ab.f0.v * d.z[js]);
  R = rotation(d.w[js], sal, cal) * d.R[js];
}

namespace {
void massMatrixAtKinematics(const PccModel& model, PccData& d);
void coriolisAtKinematics(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> qd);
void potentialAtKinematics(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> q, const Eigen::Vector3d& tip_force);
}  // namespace

const Eigen::MatrixXd& pccMassMatrix(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> q) {
  pccKinematics(model, d, q);
  massMatrixAtKinematics(model, d);
  return d.M;
}

const Eigen::VectorXd& pccCoriolis(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> q,
                                   Eigen::Ref<const Eigen::VectorXd> qd) {
  pccKinematics(model, d, q);
  coriolisAtKinematics(model, d, qd);
  return d.c;
}

const Eigen::VectorXd& pccPotentialForces(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> q,
                                          const Eigen::Vector3d& tip_force) {
  pccKinematics(model, d, q);
  potentialAtKinematics(model, d, q, tip_force);
  return d.K;
}

namespace {

void massMatrixAtKinematics(const PccModel& model, PccData& d) {
  const int S = model.nq();
  const auto& bodies = model.bodies();
  Composite distal;  // bodies on segments > l
  for (int l = S - 1; l >= 0; --l) {
    const auto ls = static_cast<std::size_t>(l);
    const Vector3d om = d.w[ls], v0 = d.u[ls] - d.w[ls].cross(d.p[ls + 1]);
    Vector3d L, P;
    distal.momentum(om, v0, L, P);
    double Mll = om.dot(L) + v0.dot(P);
    for (int b = model.bodyBegin(l); b < model.bodyBegin(l + 1); ++b) {
      const auto bs = static_cast<std::size_t>(b);
      const PccBody& body = bodies[bs];
      const Vector3d eom = body.sigma * d.w[ls];
      // Body momentum under its own twist: linear m a_b, angular about the origin
      // I_b eom + x_b x (m a_b).
      const Vector3d pb = body.mass * d.a[bs];
      const Vector3d Lb = d.Ib[bs] * eom + d.x[bs].cross(pb);
      L += Lb;
      P += pb;
      Mll += eom.dot(d.Ib[bs] * eom) + body.mass * d.a[bs].squaredNorm();
    }
    d.F_ang[ls] = L;
    d.F_lin[ls] = P;
    d.M(l, l) = Mll;
    for (int b = model.bodyBegin(l); b < model.bodyBegin(l + 1); ++b) {
      const auto bs = static_cast<std::size_t>(b);
      distal.add(bodies[bs].mass, d.x[bs], d.Ib[bs]);
    }
  }
  for (int l = 0; l < S; ++l)
    for (int i = 0; i < l; ++i) {
      const auto is = static_cast<std::size_t>(i), ls = static_cast<std::size_t>(l);
      const Vector3d om = d.w[is], v0 = d.u[is] - d.w[is].cross(d.p[is + 1]);
      d.M(i, l) = d.M(l, i) = om.dot(d.F_ang[ls]) + v0.dot(d.F_lin[ls]);
    }
}

// Kane's form: c_l = sum over the bodies moved by theta_l of (their Jacobian column) . (their
// inertial wrench at qdd = 0), with the velocity-product accelerations propagated base to tip.
void coriolisAtKinematics(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> qd) {
  const int S = model.nq();
  const auto& bodies = model.bodies();
  d.v_seg[0].setZero();
  d.om_seg[0].setZero();
  d.acc_seg[0].setZero();
  d.alp_seg[0].setZero();
  // Forward: velocity and acceleration at qdd = 0 of a point of segment j whose own-segment
  // column is av and second derivative a2 (x = p_j + r, r rotating with the segment's base).
  auto point = [&](int j, const Vector3d& x, const Vector3d& av, const Vector3d& a2, Vector3d& xd, Vector3d& acc) {
    const auto js = static_cast<std::size_t>(j);
    const Vector3d r = x - d.p[js];
    const Vector3d& om = d.om_seg[js];
    const double thd = qd(j);
    xd = d.v_seg[js] + om.cross(r) + av * thd;
    acc = d.acc_seg[js] + d.alp_seg[js].cross(r) + om.cross(om.cross(r)) + 2.0 * thd * om.cross(av) + a2 * (thd * thd);
  };
  for (int j = 0; j < S; ++j) {
    const auto js = static_cast<std::size_t>(j);
    const double thd = qd(j);
    Vector3d xd_tip, acc_tip;
    point(j, d.p[js + 1], d.u[js], d.ud[js], xd_tip, acc_tip);
    d.v_seg[js + 1] = xd_tip;
    d.acc_seg[js + 1] = acc_tip;
    d.om_seg[js + 1] = d.om_seg[js] + thd * d.w[js];
    d.alp_seg[js + 1] = d.alp_seg[js] + thd * d.om_seg[js].cross(d.w[js]);
  }
  // Backward: accumulate the inertial wrenches of the distal bodies and project.
  Wrench distal;
  for (int l = S - 1; l >= 0; --l) {
    const auto ls = static_cast<std::size_t>(l);
    const double thd = qd(l);
    const Vector3d om_l = d.w[ls], v0_l = d.u[ls] - d.w[ls].cross(d.p[ls + 1]);
    double cl = om_l.dot(distal.n) + v0_l.dot(distal.f);
    for (int b = model.bodyBegin(l); b < model.bodyBegin(l + 1); ++b) {
      const auto bs = static_cast<std::size_t>(b);
      const PccBody& body = bodies[bs];
      Vector3d acc;
      point(l, d.x[bs], d.a[bs], d.ad[bs], d.xd[bs], acc);
      d.om[bs] = d.om_seg[ls] + body.sigma * thd * d.w[ls];
      const Vector3d& omb = d.om[bs];
      const Vector3d alpb = d.alp_seg[ls] + body.sigma * thd * d.om_seg[ls].cross(d.w[ls]);
      const Vector3d f = body.mass * acc;
      const Vector3d nb = d.Ib[bs] * alpb + omb.cross(d.Ib[bs] * omb);
      cl += body.sigma * d.w[ls].dot(nb) + d.a[bs].dot(f);
      distal.f += f;
      distal.n += nb + d.x[bs].cross(f);
    }
    d.c(l) = cl;
  }
}

// K_l = k_l theta_l - (generalized force of the dead loads m_b g and the tip load f).
void potentialAtKinematics(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> q, const Eigen::Vector3d& tip_force) {
  const int S = model.nq();
  const auto& bodies = model.bodies();
  const Vector3d& g = model.gravity();
  Wrench distal;
  distal.f = tip_force;
  distal.n = d.p[static_cast<std::size_t>(S)].cross(tip_force);
  for (int l = S - 1; l >= 0; --l) {
    const auto ls = static_cast<std::size_t>(l);
    const Vector3d om_l = d.w[ls], v0_l = d.u[ls] - d.w[ls].cross(d.p[ls + 1]);
    double Ql = om_l.dot(distal.n) + v0_l.dot(distal.f);
    for (int b = model.bodyBegin(l); b < model.bodyBegin(l + 1); ++b) {
      const auto bs = static_cast<std::size_t>(b);
      const Vector3d f = bodies[bs].mass * g;
      Ql += d.a[bs].dot(f);
      distal.f += f;
      distal.n += d.x[bs].cross(f);
    }
    d.K(l) = model.segments()[ls].stiffness * q(l) - Ql;
  }
}

}  // namespace

// d^2U/dq_i dq_l = k_l delta_il - sum_b f_b . d^2 x_b / dq_i dq_l over the dead loads f_b
// (m_b g at every body, the tip load at the tip). With y = x - p_{l+1} and the column
// col_l(x) = u_l + w_l x y of the rigid motion of segment l:
//   i < l, body beyond l:   d^2x = w_i x col_l(x)
//   i < l, body on l:       d^2x = w_i x a_b
//   i = l, body beyond l:   d^2x = u'_l + w_l x (w_l x y)
//   i = l, body on l:       d^2x = a'_b
// summed with the composite sums F = sum f_b and Y = sum y_b f_b^T of the loads beyond l.
const Eigen::MatrixXd& pccStiffnessMatrix(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> q,
                                          const Eigen::Vector3d& tip_force) {
  pccKinematics(model, d, q);
  const int S = model.nq();
  const auto& bodies = model.bodies();
  const Vector3d& g = model.gravity();
  // Composite sums of the loads beyond segment l: Fsum and P = sum x_b f_b^T.
  Vector3d Fsum = tip_force;
  Matrix3d P = d.p[static_cast<std::size_t>(S)] * tip_force.transpose();
  for (int l = S - 1; l >= 0; --l) {
    const auto ls = static_cast<std::size_t>(l);
    const Matrix3d Y = P - d.p[ls + 1] * Fsum.transpose();
    const double trY = Y.trace();
    // Loads on segment l itself.
    Vector3d A = Vector3d::Zero();  // sum_b a_b x f_b
    double own2 = 0.0;              // sum_b f_b . a'_b
    Vector3d Fown = Vector3d::Zero();
    Matrix3d Pown = Matrix3d::Zero();
    for (int b = model.bodyBegin(l); b < model.bodyBegin(l + 1); ++b) {
      const auto bs = static_cast<std::size_t>(b);
      const Vector3d f = bodies[bs].mass * g;
      A += d.a[bs].cross(f);
      own2 += f.dot(d.ad[bs]);
      Fown += f;
      Pown += d.x[bs] * f.transpose();
    }
    const Vector3d& wl = d.w[ls];
    const double Hll = d.ud[ls].dot(Fsum) + wl.dot(Y * wl) - trY + own2;
    d.dK(l, l) = model.segments()[ls].stiffness - Hll;
    for (int i = 0; i < l; ++i) {
      const Vector3d& wi = d.w[static_cast<std::size_t>(i)];
      // sum f . (w_i x u_l) = u_l . (F x w_i); sum f . (w_i x (w_l x y)) = w_i^T Y w_l - tr(Y) (w_i . w_l)
      const double H = d.u[ls].dot(Fsum.cross(wi)) + wi.dot(Y * wl) - trY * wi.dot(wl) + wi.dot(A);
      d.dK(i, l) = d.dK(l, i) = -H;
    }
    Fsum += Fown;
    P += Pown;
  }
  return d.dK;
}

const Eigen::VectorXd& pccForwardDynamics(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> q,
                                          Eigen::Ref<const Eigen::VectorXd> qd, Eigen::Ref<const Eigen::VectorXd> Q) {
  pccKinematics(model, d, q);
  massMatrixAtKinematics(model, d);
  coriolisAtKinematics(model, d, qd);
  potentialAtKinematics(model, d, q, Eigen::Vector3d::Zero());
  const auto& segs = model.segments();
  for (int j = 0; j < model.nq(); ++j) d.tau(j) = Q(j) - d.c(j) - d.K(j) - segs[static_cast<std::size_t>(j)].damping * qd(j);
  d.llt.compute(d.M);
  d.qdd = d.llt.solve(d.tau);
  return d.qdd;
}

double pccKineticEnergy(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> q, Eigen::Ref<const Eigen::VectorXd> qd) {
  pccCoriolis(model, d, q, qd);  // fills the body velocities
  double T = 0.0;
  const auto& bodies = model.bodies();
  for (std::size_t b = 0; b < bodies.size(); ++b) T += 0.5 * (bodies[b].mass * d.xd[b].squaredNorm() + d.om[b].dot(d.Ib[b] * d.om[b]));
  return T;
}

double pccPotentialEnergy(const PccModel& model, PccData& d, Eigen::Ref<const Eigen::VectorXd> q) {
  pccKinematics(model, d, q);
  double U = 0.0;
  const auto& bodies = model.bodies();
  for (std::size_t b = 0; b < bodies.size(); ++b) U -= bodies[b].mass * model.gravity().dot(d.x[b]);
  const auto& segs = model.segments();
  for (int j = 0; j < model.nq(); ++j) U += 0.5 * segs[static_cast<std::size_t>(j)].stiffness * q(j) * q(j);
  return U;
}

Eigen::VectorXd pccGeneralizedForce(const PccModel& model, Eigen::Ref<const Eigen::VectorXd> F) {
  return -model.cableJacobian().transpose() * F;
}

Eigen::VectorXd pccCableLengths(const PccModel& model, Eigen::Ref<const Eigen::VectorXd> q) {
  return model.cableRestLengths() + model.cableJacobian() * q;
}

Eigen::Matrix3Xd pccTipJacobian(const PccModel& model, const PccData& d) {
  const int S = model.nq();
  Eigen::Matrix3Xd J(3, S);
  const Vector3d& tip = d.p[static_cast<std::size_t>(S)];
  for (int l = 0; l < S; ++l) {
    const auto ls = static_cast<std::size_t>(l);
    J.col(l) = d.u[ls] + d.w[ls].cross(tip - d.p[ls + 1]);
  }
  return J;
}

}  // namespace cdcr

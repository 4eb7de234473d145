// The strain rod: see include/cdcr/models/strain_rod.hpp and docs/models.md ("The strain rod").
#include "cdcr/models/strain_rod.hpp"

#include "cdcr/model/cable_route.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include "../kinematics/local_geometry.hpp"

namespace cdcr {
namespace strain_rod_detail {

// A second-order jet along one direction t of q: (value, d/dt, d^2/dt^2).
struct Jet {
  double v = 0.0, d = 0.0, s = 0.0;
  Jet() = default;
  Jet(double value) : v(value) {}  // NOLINT(google-explicit-constructor): constants mix with jets
  Jet(double value, double first, double second) : v(value), d(first), s(second) {}
};
inline Jet operator+(const Jet& a, const Jet& b) { return {a.v + b.v, a.d + b.d, a.s + b.s}; }
inline Jet operator-(const Jet& a, const Jet& b) { return {a.v - b.v, a.d - b.d, a.s - b.s}; }
inline Jet operator*(const Jet& a, const Jet& b) { return {a.v * b.v, a.d * b.v + a.v * b.d, a.s * b.v + 2.0 * a.d * b.d + a.v * b.s}; }
inline Jet operator*(double k, const Jet& a) { return {k * a.v, k * a.d, k * a.s}; }
inline Jet operator*(const Jet& a, double k) { return {k * a.v, k * a.d, k * a.s}; }
inline Jet& operator+=(Jet& a, const Jet& b) { return a = a + b; }

// g(x) for a function with value f, first and second derivative f1, f2 at x.v.
inline double compose(double f, double /*f1*/, double /*f2*/, double /*x*/) { return f; }
inline Jet compose(double f, double f1, double f2, const Jet& x) { return {f, f1 * x.d, f2 * x.d * x.d + f1 * x.s}; }
inline double valueOf(double x) { return x; }
inline double valueOf(const Jet& x) { return x.v; }

// The three functions of the rotation vector's squared angle x = theta^2 (entire in x):
//   a(x) = sin(theta)/theta,  b(x) = (1 - cos theta)/theta^2,  c(x) = (theta - sin theta)/theta^3,
// with their first two derivatives in x: Taylor series below x = 4 (4 to 20 terms), the closed forms of g(x) = F(sqrt x) above (g' = F'/(2
// theta), g'' = (F'' - F'/theta)/(4 theta^2)).
struct Fn {
  double f, f1, f2;
};
struct RotationFunctions {
  Fn a, b, c;
};
RotationFunctions rotationFunctions(double x) {
  RotationFunctions r{};
  if (x < 4.0) {
    // a: (-1)^n / (2n+1)!,  b: (-1)^n / (2n+2)!,  c: (-1)^n / (2n+3)!
    double ca = 1.0, cb = 0.5, cc = 1.0 / 6.0;  // n = 0
    double xn = 1.0, xn1 = 0.0, xn2 = 0.0;      // x^n, n x^(n-1), n (n-1) x^(n-2)
    // Enough terms that the remainder (with the derivatives' factors n^2) is below 1e-20.
    const int terms = x <= 1e-4 ? 4 : x <= 1e-2 ? 6 : x <= 0.25 ? 9 : x <= 1.0 ? 12 : 20;
    for (int n = 0; n < terms; ++n) {
      r.a.f += ca * xn, r.a.f1 += ca * xn1, r.a.f2 += ca * xn2;
      r.b.f += cb * xn, r.b.f1 += cb * xn1, r.b.f2 += cb * xn2;
      r.c.f += cc * xn, r.c.f1 += cc * xn1, r.c.f2 += cc * xn2;
      // next: x^(n+1), (n+1) x^n, (n+1) n x^(n-1)
      xn2 = (n + 1) * xn1;
      xn1 = (n + 1) * xn;
      xn *= x;
      ca *= -1.0 / ((2.0 * n + 2) * (2.0 * n + 3));
      cb *= -1.0 / ((2.0 * n + 3) * (2.0 * n + 4));
      cc *= -1.0 / ((2.0 * n + 4) * (2.0 * n + 5));
    }
    return r;
  }
  const double t = std::sqrt(x), s = std::sin(t), c = std::cos(t), t2 = x, t3 = x * t, t4 = x * x, t5 = t4 * t;
  const auto g = [&](double F, double F1, double F2) { return Fn{F, F1 / (2.0 * t), (F2 - F1 / t) / (4.0 * t2)}; };
  r.a = g(s / t, (t * c - s) / t2, -s / t - 2.0 * c / t2 + 2.0 * s / t3);
  r.b = g((1.0 - c) / t2, s / t2 - 2.0 * (1.0 - c) / t3, c / t2 - 4.0 * s / t3 + 6.0 * (1.0 - c) / t4);
  r.c = g((t - s) / t3, (1.0 - c) / t3 - 3.0 * (t - s) / t4, s / t3 - 6.0 * (1.0 - c) / t4 + 12.0 * (t - s) / t5);
  return r;
}

template <class S>
using V3 = std::array<S, 3>;
template <class S>
using M3 = std::array<S, 9>;  // row-major

template <class S>
V3<S> cross(const V3<S>& a, const V3<S>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class S, class T>
M3<S> mul(const M3<S>& A, const M3<T>& B) {
  M3<S> C{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
  return C;
}
template <class S>
V3<S> mul(const M3<S>& A, const V3<S>& x) {
  return {A[0] * x[0] + A[1] * x[1] + A[2] * x[2], A[3] * x[0] + A[4] * x[1] + A[5] * x[2], A[6] * x[0] + A[7] * x[1] + A[8] * x[2]};
}

template <class S>
M3<S> fromEigen(const Eigen::Matrix3d& R) {
  M3<S> A{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) A[3 * i + j] = S(R(i, j));
  return A;
}

// The frame and the point at arc fraction sigma of a segment whose base frame W (the strip's:
// R_j Rz(phi_k)) and point p are given: exp(sigma [phi]) and sigma h V(sigma phi) e3.
template <class S>
void segmentMap(const V3<S>& phi, double sigma, double h, M3<S>& E, V3<S>& Ve3) {
  const V3<S> w = {sigma * phi[0], sigma * phi[1], sigma * phi[2]};
  const S x = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const RotationFunctions rf = rotationFunctions(valueOf(x));
  const S a = compose(rf.a.f, rf.a.f1, rf.a.f2, x), b = compose(rf.b.f, rf.b.f1, rf.b.f2, x), c = compose(rf.c.f, rf.c.f1, rf.c.f2, x);
  // exp = I + a [w] + b [w]^2, with [w]^2 = w w^T - x I.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) E[3 * i + j] = b * (w[i] * w[j]) + S(i == j ? 1.0 : 0.0) - (i == j ? b * x : S(0.0));
  E[1] += (-1.0) * a * w[2], E[2] += a * w[1], E[3] += a * w[2], E[5] += (-1.0) * a * w[0], E[6] += (-1.0) * a * w[1], E[7] += a * w[0];
  // V e3 = e3 + b (w x e3) + c w x (w x e3), with w x e3 = (w1, -w0, 0) and w x (w x e3) = w w2 - x e3.
  Ve3 = {sigma * h * (b * w[1] + c * (w[0] * w[2])), sigma * h * ((-1.0) * b * w[0] + c * (w[1] * w[2])),
         sigma * h * (S(1.0) + c * (w[2] * w[2]) - c * x)};
}

// The chain from segment j0 (its base frame R0 and point p0 given as numbers) to the tip, on
// scalars S: the base frames of segments > j0 and the tip (ps, Rs: S + 1 entries), and every
// body of segments >= j0. q3 holds 3 S values.
template <class S>
struct Chain {
  explicit Chain(const StrainRodModel& model)
      : ps(static_cast<std::size_t>(model.nsegments()) + 1), Rs(ps.size()), x(model.pcc().bodies().size()), R(x.size()) {}
  std::vector<V3<S>> ps;
  std::vector<M3<S>> Rs;
  std::vector<V3<S>> x;
  std::vector<M3<S>> R;
};

template <class S>
void chain(const StrainRodModel& model, const std::vector<S>& q3, int j0, int j1, const Eigen::Matrix3d& R0, const Eigen::Vector3d& p0,
           Chain<S>& out) {
  const PccModel& pcc = model.pcc();
  const auto& segs = pcc.segments();
  const auto& bodies = pcc.bodies();
  auto j0s = static_cast<std::size_t>(j0);
  out.Rs[j0s] = fromEigen<S>(R0);
  out.ps[j0s] = {S(p0.x()), S(p0.y()), S(p0.z())};
  for (int j = j0; j < j1; ++j) {
    const auto js = static_cast<std::size_t>(j);
    const PccSegment& sg = segs[js];
    const detail::PlaneSinCos sc = detail::planeSinCos(sg.plane_angle);
    const M3<double> Cz = {sc.c, -sc.s, 0.0, sc.s, sc.c, 0.0, 0.0, 0.0, 1.0}, CzT = {sc.c, sc.s, 0.0, -sc.s, sc.c, 0.0, 0.0, 0.0, 1.0};
    const M3<S> W = mul(out.Rs[js], Cz);
    const V3<S>& p = out.ps[js];
    const V3<S> phi = {q3[3 * js], q3[3 * js + 1], q3[3 * js + 2]};
    M3<S> E{};
    V3<S> Ve3{};
    for (int b = pcc.bodyBegin(j); b < pcc.bodyBegin(j + 1); ++b) {
      const auto bs = static_cast<std::size_t>(b);
      segmentMap(phi, bodies[bs].sigma, sg.length, E, Ve3);
      const V3<S> dx = mul(W, Ve3);
      out.x[bs] = {p[0] + dx[0], p[1] + dx[1], p[2] + dx[2]};
      out.R[bs] = mul(mul(W, E), CzT);
    }
    segmentMap(phi, 1.0, sg.length, E, Ve3);
    const V3<S> dx = mul(W, Ve3);
    out.ps[js + 1] = {p[0] + dx[0], p[1] + dx[1], p[2] + dx[2]};
    out.Rs[js + 1] = mul(mul(W, E), CzT);
  }
}

// vee of the skew part of A (row-major).
inline Eigen::Vector3d veeSkew(const M3<double>& A) { return {0.5 * (A[7] - A[5]), 0.5 * (A[2] - A[6]), 0.5 * (A[3] - A[1])}; }

// First and second directional derivatives of the bodies' frames: R' R^T and R'' R^T.
struct Directional {
  std::vector<Eigen::Vector3d> v, a;   // d x / dt, d^2 x / dt^2
  std::vector<Eigen::Vector3d> w, al;  // vee(R' R^T), vee(skew(R'' R^T))
  Eigen::Vector3d tip_v = Eigen::Vector3d::Zero(), tip_a = Eigen::Vector3d::Zero();
};

}  // namespace strain_rod_detail

// The workspace's chains and buffers: allocated once, with the data.
struct StrainRodScratch {
  explicit StrainRodScratch(const StrainRodModel& model)
      : values(model), jets(model), qv(static_cast<std::size_t>(model.nq())), qj(qv.size()) {
    const std::size_t B = model.pcc().bodies().size();
    dir.v.assign(B, Eigen::Vector3d::Zero());
    dir.a = dir.w = dir.al = dir.v;
  }
  strain_rod_detail::Chain<double> values;
  strain_rod_detail::Chain<strain_rod_detail::Jet> jets;
  std::vector<double> qv;
  std::vector<strain_rod_detail::Jet> qj;
  strain_rod_detail::Directional dir;
};

namespace strain_rod_detail {

// Derivatives of everything distal of segment j0 along direction t (a vector of 3S values;
// its entries proximal of j0 must be zero), at q.
// Into d.scratch->dir, with d.scratch->jets.
void directional(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q, const Eigen::VectorXd& t, int j0) {
  Chain<Jet>& scratch = d.scratch->jets;
  Directional& out = d.scratch->dir;
  std::vector<Jet>& q3 = d.scratch->qj;
  for (std::size_t i = 0; i < q3.size(); ++i) q3[i] = Jet(q(static_cast<Eigen::Index>(i)), t(static_cast<Eigen::Index>(i)), 0.0);
  chain(model, q3, j0, model.nsegments(), d.R[static_cast<std::size_t>(j0)], d.p[static_cast<std::size_t>(j0)], scratch);
  const PccModel& pcc = model.pcc();
  for (int b = pcc.bodyBegin(j0); b < static_cast<int>(pcc.bodies().size()); ++b) {
    const auto bs = static_cast<std::size_t>(b);
    out.v[bs] = {scratch.x[bs][0].d, scratch.x[bs][1].d, scratch.x[bs][2].d};
    out.a[bs] = {scratch.x[bs][0].s, scratch.x[bs][1].s, scratch.x[bs][2].s};
    M3<double> R{}, Rd{}, Rs{};
    for (int i = 0; i < 9; ++i) R[i] = scratch.R[bs][i].v, Rd[i] = scratch.R[bs][i].d, Rs[i] = scratch.R[bs][i].s;
    const M3<double> RT = {R[0], R[3], R[6], R[1], R[4], R[7], R[2], R[5], R[8]};
    out.w[bs] = veeSkew(mul(Rd, RT));
    out.al[bs] = veeSkew(mul(Rs, RT));
  }
  const V3<Jet>& tip = scratch.ps.back();
  out.tip_v = {tip[0].d, tip[1].d, tip[2].d};
  out.tip_a = {tip[0].s, tip[1].s, tip[2].s};
}

int segmentOf(int coordinate) { return coordinate / 3; }

}  // namespace strain_rod_detail

using namespace strain_rod_detail;

StrainRodModel::StrainRodModel(const Robot& robot) : pcc_(robot) {
  const int S = pcc_.nq();
  stiffness_ = Eigen::VectorXd::Zero(3 * S);
  damping_ = stiffness_;
  for (int j = 0; j < S; ++j) {
    const PccSegment& sg = pcc_.segments()[static_cast<std::size_t>(j)];
    const Module& m = robot.modules[static_cast<std::size_t>(sg.module)];
    const auto key = [&](const char* name) { return fmt::format("modules[{}].{}", sg.module, name); };
    if (!(m.bending_stiffness_out > 0))
      throw InvalidParameter(key("bending_stiffness_out"), "must be > 0 for the strain rod (E I out of the plane)");
    if (!(m.torsional_stiffness > 0)) throw InvalidParameter(key("torsional_stiffness"), "must be > 0 for the strain rod (G J)");
    const double h = sg.length;
    stiffness_.segment(3 * j, 3) << m.bending_stiffness_out / h, m.bending_stiffness / h, m.torsional_stiffness / h;
    // Kelvin-Voigt: the same ratio of damping to stiffness about every axis.
    const double ratio = sg.damping / sg.stiffness;
    damping_.segment(3 * j, 3) = ratio * stiffness_.segment(3 * j, 3);
  }
  // A twist of segment j turns the bodies from there on about the tangent: without rotary
  // inertia about it on every segment, two twists of a straight rod move the same bodies alike
  // and M is singular.
  for (int j = 0; j < S; ++j) {
    bool inertia = false;
    for (int b = pcc_.bodyBegin(j); b < pcc_.bodyBegin(j + 1); ++b) {
      const PccBody& body = pcc_.bodies()[static_cast<std::size_t>(b)];
      inertia = inertia || (body.sigma > 0 && body.inertia.z() > 0);
    }
    if (!inertia) {
      const PccSegment& sg = pcc_.segments()[static_cast<std::size_t>(j)];
      throw InvalidParameter("model.segments",
                             fmt::format("segment {} of module {} carries no rotary inertia about the backbone (no sheet on it, and the "
                                         "strip's is not described), which the strain rod's twist needs: use fewer segments than "
                                         "sheets, or the uniform mass distribution with the module's inertia_z",
                                         j - pcc_.firstSegment(sg.module) + 1, sg.module + 1));
    }
  }
  // Cable (k, 1) at r = +d_k/2 (cos D, sin D, 0) in segment j's strip frame, D = phi_k - phi_j;
  // (k, 2) at -r. dL/dphi_j = r x e3 = (r_y, -r_x, 0).
  const int N = pcc_.nmodules();
  cable_jacobian_ = Eigen::MatrixXd::Zero(2 * N, 3 * S);
  for (int k = 0; k < N; ++k) {
    const Module& mk = robot.modules[static_cast<std::size_t>(k)];
    for (int j = 0; j < pcc_.firstSegment(k + 1); ++j) {
      const PccSegment& sg = pcc_.segments()[static_cast<std::size_t>(j)];
      const detail::PlaneSinCos sc = detail::planeSinCos(mk.plane_angle - sg.plane_angle);
      const double rx = 0.5 * mk.cable_distance * sc.c, ry = 0.5 * mk.cable_distance * sc.s;
      cable_jacobian_(2 * k, 3 * j) = ry;
      cable_jacobian_(2 * k, 3 * j + 1) = -rx;
      cable_jacobian_(2 * k + 1, 3 * j) = -ry;
      cable_jacobian_(2 * k + 1, 3 * j + 1) = rx;
    }
  }
  // A routed cable (model/cable_route.hpp): its length is the integral of |e3 + u x r + r'|, to
  // first order in u the integral of |e3 + r'| + u . (r x t0), t0 = (e3 + r') / |e3 + r'|; with
  // u = phi_j / h_j on segment j, dL/dphi_j = (1/h_j) * integral over the segment of r x t0, in
  // the strip frame. r is linear and t0 constant between two holes: the midpoint rule is exact.
  rest_lengths_ = pcc_.cableRestLengths();
  for (int c = 0; c < 2 * N; ++c) {
    const CablePath path = cablePath(robot, c);
    if (!path.routed) continue;
    std::vector<double> cuts = path.s;  // the holes and the segments' ends split the pieces
    double a = 0.0;
    for (int j = 0; j < pcc_.firstSegment(c / 2 + 1); ++j) {
      a += pcc_.segments()[static_cast<std::size_t>(j)].length;
      cuts.push_back(a);
    }
    cuts.push_back(0.0);
    std::sort(cuts.begin(), cuts.end());
    cable_jacobian_.row(c).setZero();
    rest_lengths_[c] = 0.0;
    int j = 0;
    double seg_end = pcc_.segments()[0].length;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double x0 = cuts[i], x1 = std::min(cuts[i + 1], path.end);
      if (!(x1 > x0)) continue;
      const double mid = 0.5 * (x0 + x1);
      while (mid > seg_end && j + 1 < S) seg_end += pcc_.segments()[static_cast<std::size_t>(++j)].length;
      const PccSegment& sg = pcc_.segments()[static_cast<std::size_t>(j)];
      const Eigen::Vector3d a0 = Eigen::Vector3d::UnitZ() + path.slope(mid);
      const Eigen::Vector3d m = (x1 - x0) * path.at(mid).cross(a0 / a0.norm());
      const detail::PlaneSinCos sc = detail::planeSinCos(sg.plane_angle);
      cable_jacobian_(c, 3 * j) += (sc.c * m.x() + sc.s * m.y()) / sg.length;  // Rz(-phi_j) m
      cable_jacobian_(c, 3 * j + 1) += (-sc.s * m.x() + sc.c * m.y()) / sg.length;
      cable_jacobian_(c, 3 * j + 2) += m.z() / sg.length;
      rest_lengths_[c] += (x1 - x0) * a0.norm();
    }
  }
  module_map_ = Eigen::MatrixXd::Zero(N, 3 * S);
  for (int j = 0; j < S; ++j) module_map_(pcc_.segments()[static_cast<std::size_t>(j)].module, 3 * j + 1) = 1.0;
}

StrainRodData::~StrainRodData() = default;

StrainRodData::StrainRodData(const StrainRodModel& model) : llt(model.nq()), scratch(std::make_unique<StrainRodScratch>(model)) {
  const auto S = static_cast<std::size_t>(model.nsegments());
  const auto B = model.pcc().bodies().size();
  const auto n = static_cast<Eigen::Index>(model.nq());
  p.assign(S + 1, Eigen::Vector3d::Zero());
  R.assign(S + 1, Eigen::Matrix3d::Identity());
  x.assign(B, Eigen::Vector3d::Zero());
  Rb.assign(B, Eigen::Matrix3d::Identity());
  Jv = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(B), n);
  Jw = Jv;
  Jtip = Eigen::Matrix3Xd::Zero(3, n);
  M = Eigen::MatrixXd::Zero(n, n);
  dK = M;
  c = Eigen::VectorXd::Zero(n);
  K = qdd = c;
  llt.compute(Eigen::MatrixXd::Identity(n, n));
}

void strainRodKinematics(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q) {
  assert(q.size() == model.nq());
  Chain<double>& c = d.scratch->values;
  d.scratch->qv.assign(q.data(), q.data() + q.size());
  chain(model, d.scratch->qv, 0, model.nsegments(), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), c);
  const auto toEigen = [](const M3<double>& A) {
    Eigen::Matrix3d m;
    m << A[0], A[1], A[2], A[3], A[4], A[5], A[6], A[7], A[8];
    return m;
  };
  for (std::size_t j = 0; j < c.ps.size(); ++j) {
    d.p[j] = Eigen::Vector3d(c.ps[j][0], c.ps[j][1], c.ps[j][2]);
    d.R[j] = toEigen(c.Rs[j]);
  }
  for (std::size_t b = 0; b < c.x.size(); ++b) {
    d.x[b] = Eigen::Vector3d(c.x[b][0], c.x[b][1], c.x[b][2]);
    d.Rb[b] = toEigen(c.R[b]);
  }
}

void strainRodJacobians(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q) {
  strainRodKinematics(model, d, q);
  const int n = model.nq();
  const PccModel& pcc = model.pcc();
  const int B = static_cast<int>(pcc.bodies().size());
  Chain<Jet>& scratch = d.scratch->jets;
  std::vector<Jet>& q3 = d.scratch->qj;
  for (int i = 0; i < n; ++i) q3[static_cast<std::size_t>(i)] = Jet(q(i));
  d.Jv.setZero();
  d.Jw.setZero();
  const auto angular = [](const M3<Jet>& R) {
    M3<double> v{}, dv{};
    for (int i = 0; i < 9; ++i) v[i] = R[i].v, dv[i] = R[i].d;
    const M3<double> vT = {v[0], v[3], v[6], v[1], v[4], v[7], v[2], v[5], v[8]};
    return veeSkew(mul(dv, vT));
  };
  for (int i = 0; i < n; ++i) {
    // Coordinate i bends its own segment j: jets there; everything distal moves rigidly with
    // the segment's end frame (velocity v_e, angular velocity w_e).
    const int j = segmentOf(i);
    const auto js = static_cast<std::size_t>(j);
    q3[static_cast<std::size_t>(i)].d = 1.0;
    chain(model, q3, j, j + 1, d.R[js], d.p[js], scratch);
    q3[static_cast<std::size_t>(i)].d = 0.0;
    for (int b = pcc.bodyBegin(j); b < pcc.bodyBegin(j + 1); ++b) {
      const auto bs = static_cast<std::size_t>(b);
      d.Jv.block<3, 1>(3 * b, i) = Eigen::Vector3d(scratch.x[bs][0].d, scratch.x[bs][1].d, scratch.x[bs][2].d);
      d.Jw.block<3, 1>(3 * b, i) = angular(scratch.R[bs]);
    }
    const Eigen::Vector3d ve(scratch.ps[js + 1][0].d, scratch.ps[js + 1][1].d, scratch.ps[js + 1][2].d);
    const Eigen::Vector3d we = angular(scratch.Rs[js + 1]);
    const Eigen::Vector3d& pe = d.p[js + 1];
    for (int b = pcc.bodyBegin(j + 1); b < B; ++b) {
      d.Jv.block<3, 1>(3 * b, i) = ve + we.cross(d.x[static_cast<std::size_t>(b)] - pe);
      d.Jw.block<3, 1>(3 * b, i) = we;
    }
    d.Jtip.col(i) = ve + we.cross(d.p.back() - pe);
  }
}

const Eigen::MatrixXd& strainRodMassMatrix(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q) {
  strainRodJacobians(model, d, q);
  // M = G^T G with G the Jacobians weighted by sqrt(m_b) and by the square root of I_b
  // (R_b diag(sqrt I) R_b^T): one symmetric rank update.
  const auto& bodies = model.pcc().bodies();
  const auto B = static_cast<Eigen::Index>(bodies.size());
  d.G.resize(6 * B, model.nq());
  for (Eigen::Index b = 0; b < B; ++b) {
    const auto bs = static_cast<std::size_t>(b);
    const Eigen::Matrix3d L = d.Rb[bs] * bodies[bs].inertia.cwiseSqrt().asDiagonal() * d.Rb[bs].transpose();
    d.G.middleRows(6 * b, 3) = std::sqrt(bodies[bs].mass) * d.Jv.middleRows(3 * b, 3);
    d.G.middleRows(6 * b + 3, 3).noalias() = L * d.Jw.middleRows(3 * b, 3);
  }
  d.M.setZero();
  d.M.selfadjointView<Eigen::Lower>().rankUpdate(d.G.transpose());
  d.M.triangularView<Eigen::StrictlyUpper>() = d.M.transpose();
  return d.M;
}

const Eigen::VectorXd& strainRodCoriolis(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q,
                                         Eigen::Ref<const Eigen::VectorXd> qd) {
  const std::size_t B = model.pcc().bodies().size();
  directional(model, d, q, qd, 0);
  const Directional& dir = d.scratch->dir;
  d.c.setZero();
  const auto& bodies = model.pcc().bodies();
  for (std::size_t b = 0; b < B; ++b) {
    const auto bi = static_cast<Eigen::Index>(3 * b);
    const Eigen::Matrix3d I = d.Rb[b] * bodies[b].inertia.asDiagonal() * d.Rb[b].transpose();
    d.c.noalias() += d.Jv.middleRows(bi, 3).transpose() * (bodies[b].mass * dir.a[b]);
    d.c.noalias() += d.Jw.middleRows(bi, 3).transpose() * (I * dir.al[b] + dir.w[b].cross(I * dir.w[b]));
  }
  return d.c;
}

namespace strain_rod_detail {
// K at the Jacobians already in d.
void potentialAtJacobians(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q,
                          const Eigen::Vector3d& tip_force) {
  d.K = model.stiffness().cwiseProduct(q);
  const auto& bodies = model.pcc().bodies();
  const Eigen::Vector3d& g = model.gravity();
  for (std::size_t b = 0; b < bodies.size(); ++b)
    d.K.noalias() -= d.Jv.middleRows(static_cast<Eigen::Index>(3 * b), 3).transpose() * (bodies[b].mass * g);
  d.K.noalias() -= d.Jtip.transpose() * tip_force;
}
}  // namespace strain_rod_detail

const Eigen::VectorXd& strainRodPotentialForces(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q,
                                                const Eigen::Vector3d& tip_force) {
  strainRodJacobians(model, d, q);
  potentialAtJacobians(model, d, q, tip_force);
  return d.K;
}

const Eigen::MatrixXd& strainRodStiffnessMatrix(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q,
                                                const Eigen::Vector3d& tip_force) {
  strainRodKinematics(model, d, q);
  const int n = model.nq();
  const std::size_t B = model.pcc().bodies().size();
  const auto& bodies = model.pcc().bodies();
  const Eigen::Vector3d& g = model.gravity();
  const Directional& dir = d.scratch->dir;
  // Second derivative of the load potential U_g = -sum m g . x_b - f . p_tip along t.
  const auto second = [&](const Eigen::VectorXd& t, int j0) {
    directional(model, d, q, t, j0);
    double s = -tip_force.dot(dir.tip_a);
    for (int b = model.pcc().bodyBegin(j0); b < static_cast<int>(B); ++b)
      s -= bodies[static_cast<std::size_t>(b)].mass * g.dot(dir.a[static_cast<std::size_t>(b)]);
    return s;
  };
  Eigen::VectorXd t = Eigen::VectorXd::Zero(n), diag(n);
  for (int i = 0; i < n; ++i) {
    t.setZero();
    t(i) = 1.0;
    diag(i) = second(t, segmentOf(i));
  }
  d.dK.setZero();
  for (int i = 0; i < n; ++i) {
    d.dK(i, i) = diag(i);
    for (int k = i + 1; k < n; ++k) {
      t.setZero();
      t(i) = t(k) = 1.0;
      const double hik = 0.5 * (second(t, segmentOf(i)) - diag(i) - diag(k));
      d.dK(i, k) = d.dK(k, i) = hik;
    }
  }
  d.dK.diagonal() += model.stiffness();
  return d.dK;
}

const Eigen::VectorXd& strainRodForwardDynamics(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q,
                                                Eigen::Ref<const Eigen::VectorXd> qd, Eigen::Ref<const Eigen::VectorXd> Q) {
  strainRodMassMatrix(model, d, q);  // kinematics and Jacobians at q
  strainRodCoriolis(model, d, q, qd);
  potentialAtJacobians(model, d, q, Eigen::Vector3d::Zero());
  d.qdd = Q - d.c - d.K - model.damping().cwiseProduct(qd);
  d.llt.compute(d.M);
  d.llt.solveInPlace(d.qdd);
  return d.qdd;
}

double strainRodKineticEnergy(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q,
                              Eigen::Ref<const Eigen::VectorXd> qd) {
  strainRodJacobians(model, d, q);
  const auto& bodies = model.pcc().bodies();
  double T = 0.0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto bi = static_cast<Eigen::Index>(3 * b);
    const Eigen::Vector3d v = d.Jv.middleRows(bi, 3) * qd, w = d.Jw.middleRows(bi, 3) * qd;
    const Eigen::Matrix3d I = d.Rb[b] * bodies[b].inertia.asDiagonal() * d.Rb[b].transpose();
    T += 0.5 * (bodies[b].mass * v.squaredNorm() + w.dot(I * w));
  }
  return T;
}

double strainRodPotentialEnergy(const StrainRodModel& model, StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q) {
  strainRodKinematics(model, d, q);
  double U = 0.5 * q.dot(model.stiffness().cwiseProduct(q));
  const auto& bodies = model.pcc().bodies();
  for (std::size_t b = 0; b < bodies.size(); ++b) U -= bodies[b].mass * model.gravity().dot(d.x[b]);
  return U;
}

Eigen::VectorXd strainRodCableLengths(const StrainRodModel& model, Eigen::Ref<const Eigen::VectorXd> q) {
  return model.cableRestLengths() + model.cableJacobian() * q;
}

void strainRodBackbonePoint(const StrainRodModel& model, const StrainRodData& d, Eigen::Ref<const Eigen::VectorXd> q, int k, double s,
                            Eigen::Vector3d& p, Eigen::Matrix3d& R) {
  const PccModel& pcc = model.pcc();
  const int first = pcc.firstSegment(k), n = pcc.firstSegment(k + 1) - first;
  const double h = pcc.segments()[static_cast<std::size_t>(first)].length;
  const int i = std::clamp(static_cast<int>(std::floor(s / h)), 0, n - 1);
  const int j = first + i;
  const auto js = static_cast<std::size_t>(j);
  const double sigma = std::clamp((s - i * h) / h, 0.0, 1.0);
  const detail::PlaneSinCos sc = detail::planeSinCos(pcc.segments()[js].plane_angle);
  const M3<double> Cz = {sc.c, -sc.s, 0.0, sc.s, sc.c, 0.0, 0.0, 0.0, 1.0}, CzT = {sc.c, sc.s, 0.0, -sc.s, sc.c, 0.0, 0.0, 0.0, 1.0};
  const M3<double> W = mul(fromEigen<double>(d.R[js]), Cz);
  M3<double> E{};
  V3<double> Ve3{};
  segmentMap(V3<double>{q(3 * j), q(3 * j + 1), q(3 * j + 2)}, sigma, h, E, Ve3);
  const V3<double> dx = mul(W, Ve3);
  p = d.p[js] + Eigen::Vector3d(dx[0], dx[1], dx[2]);
  const M3<double> Rm = mul(mul(W, E), CzT);
  R << Rm[0], Rm[1], Rm[2], Rm[3], Rm[4], Rm[5], Rm[6], Rm[7], Rm[8];
}

}  // namespace cdcr

// Cable routes through the sheets' holes (model/cable_route.hpp) in the cosserat model: routes
// that are the straight offsets change nothing; a converging route meets the rod's local moment
// balance exactly (no load but the cable: K u = -tau r x t at every point); the strain rod's
// cable map is the route's first order (its closed forms for a converging and a helical route),
// and both models agree on the twist a helical route gives at small tension; at the holes where
// a route bends, friction is the capstan of the kinks' angles.
#include "cdcr/model/cable_route.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cdcr/models/cosserat.hpp"
#include "cdcr/models/strain_rod.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/verification/verification.hpp"

namespace cdcr {
namespace cable_route_test {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;

// One module of the paper's robot without gravity, with n light sheets (evenly spaced, the last
// at the tip), as the cosserat model.
Robot module(int sheets) {
  Robot r = verification::uniformModule(ModelType::cosserat, 1);
  Module& m = r.modules[0];
  m.sheets.count = sheets;
  m.sheets.mass = 1e-3 * m.mass / sheets;
  m.sheets.inertia = {1e-9, 1e-9, 2e-9};
  r.model.mass_distribution = MassDistribution::sheets;  // the strain rod's segments get the sheets' rotary inertia
  return r;
}

std::vector<CosseratSection> sections(const Robot& r) { return moduleSections(r); }

// The route of cable 1_1 with hole i at x(s_i) e_x.
template <class X>
void routeAlongX(Robot& r, X x) {
  Module& m = r.modules[0];
  CableRoute rt;
  rt.cable = 0;
  for (const double s : sheetPositions(m)) rt.holes.emplace_back(x(s), 0.0);
  m.routes = {rt};
}

TEST(CableRoute, TheStraightRouteWrittenOutChangesNothing) {
  // The paper's robot (15 sheets a module), both modules bent and twisted under gravity, every
  // cable given its straight offset as a route: the same equilibrium, bit for bit.
  Robot plain = presets::dcmCdcr();
  plain.model.type = ModelType::cosserat;
  Robot routed = plain;
  for (int c = 0; c < routed.ncables(); ++c) {
    const Vector3d r = straightOffset(routed, c);
    for (int k = 0; k <= c / 2; ++k) {
      CableRoute rt;
      rt.cable = c;
      rt.holes.assign(static_cast<std::size_t>(routed.modules[static_cast<std::size_t>(k)].sheets.count), Vector2d(r.x(), r.y()));
      routed.modules[static_cast<std::size_t>(k)].routes.push_back(rt);
    }
  }
  routed.validate();
  for (int c = 0; c < routed.ncables(); ++c) EXPECT_TRUE(cablePath(routed, c).routed);
  const VectorXd F = (VectorXd(4) << 6.0, 0.0, 0.0, 9.0).finished();
  const CosseratStatics a = CosseratRod(plain, moduleSections(plain)).solve(F), b = CosseratRod(routed, moduleSections(routed)).solve(F);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(b.converged);
  EXPECT_EQ(a.tip, b.tip);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.twist, b.twist);
  EXPECT_GT(std::abs(a.twist[0]), 1e-6);  // a case where the out-of-plane terms matter
  // The strain rod's cable map and rest lengths: the same to rounding.
  Robot pr = plain, rr = routed;
  pr.model.segments = rr.model.segments = 3;
  const StrainRodModel sp(pr), sr(rr);
  EXPECT_LT((sp.cableJacobian() - sr.cableJacobian()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((sp.cableRestLengths() - sr.cableRestLengths()).cwiseAbs().maxCoeff(), 1e-15);
}

// Cable 1_1 converging from x0 at the base to x1 at the tip (holes on the line x0 + (x1 - x0) s/l;
// before the first hole the route keeps the first hole's offset). With no other load the rod
// carries no moment: for r = x e_x and u = kappa e_y the balance K u + tau r x t = 0 is the
// scalar E I kappa |a| = tau x (1 - kappa x), |a| = sqrt(x'^2 + (1 - kappa x)^2), at every point.
struct Converging {
  double l, x0, x1, s1;  // s1: the first hole
  double x(double s) const { return s <= s1 ? x0 + (x1 - x0) * s1 / l : x0 + (x1 - x0) * s / l; }
  double dx(double s) const { return s < s1 ? 0.0 : (x1 - x0) / l; }
};

double kappaOf(double EI, double tau, double x, double dx) {
  double k = tau * x / EI;
  for (int it = 0; it < 50; ++it) {  // Newton on f(k) = EI k |a| - tau x (1 - k x)
    const double c = 1 - k * x, a = std::sqrt(dx * dx + c * c);
    const double f = EI * k * a - tau * x * c, df = EI * a - EI * k * c * x / a + tau * x * x;
    const double step = f / df;
    k -= step;
    if (std::abs(step) < 1e-16 * (1 + std::abs(k))) break;
  }
  return k;
}

TEST(CableRoute, AConvergingRouteMeetsTheLocalMomentBalance) {
  Robot r = module(10);
  const Module& m = r.modules[0];
  const Converging route{m.length, 0.012, 0.004, m.length / 10};
  routeAlongX(r, [&](double s) { return route.x(s); });
  for (const double tau : {2.0, 20.0}) {
    const CosseratStatics st = CosseratRod(r, sections(r), CosseratOptions{400, 1e-12, 60}).solve(Eigen::Vector2d(tau, 0));
    ASSERT_TRUE(st.converged) << tau;
    // theta(l) and the tip from the balance, by Simpson's rule on every piece (kappa is smooth
    // between the holes): theta' = kappa, p' = (sin theta, 0, cos theta).
    double theta = 0, px = 0, pz = 0;
    const int sub = 2000;
    std::vector<double> cuts = {0.0};
    for (const double s : sheetPositions(m)) cuts.push_back(s);
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double h = (cuts[i + 1] - cuts[i]) / sub;
      const double d = route.dx(0.5 * (cuts[i] + cuts[i + 1]));
      const auto kap = [&](double s) { return kappaOf(m.bending_stiffness, tau, route.x(s), d); };
      for (int j = 0; j < sub; ++j) {  // Simpson's rule for theta at the half and the whole step, then for p
        const double s = cuts[i] + j * h;
        const double k0 = kap(s), k1 = kap(s + 0.25 * h), k2 = kap(s + 0.5 * h), k4 = kap(s + h);
        const double tm = theta + h / 12 * (k0 + 4 * k1 + k2), te = theta + h / 6 * (k0 + 4 * k2 + k4);
        px += h / 6 * (std::sin(theta) + 4 * std::sin(tm) + std::sin(te));
        pz += h / 6 * (std::cos(theta) + 4 * std::cos(tm) + std::cos(te));
        theta = te;
      }
    }
    EXPECT_NEAR(st.theta[0], theta, 1e-9 * std::abs(theta)) << tau;
    EXPECT_NEAR(st.tip.x(), px, 1e-9 * m.length) << tau;
    EXPECT_NEAR(st.tip.z(), pz, 1e-9 * m.length) << tau;
    EXPECT_NEAR(st.tip.y(), 0.0, 1e-12);
    // Not the straight cable's answer at the mean offset or at either end.
    EXPECT_GT(std::abs(theta - tau * route.x1 * m.length / m.bending_stiffness), 0.05 * theta);
  }
}

TEST(CableRoute, TheStrainRodsCableMapIsTheRoutesFirstOrder) {
  // Converging: dL/dtheta summed over the segments is -integral x / sqrt(1 + x'^2) ds, no
  // out-of-plane or torsion entry; the rest length is the route's length.
  Robot r = module(12);
  r.model.segments = 4;
  const Module& m = r.modules[0];
  const Converging cv{m.length, 0.012, 0.004, m.length / 12};
  routeAlongX(r, [&](double s) { return cv.x(s); });
  const StrainRodModel conv(r);
  const double g = (cv.x1 - cv.x0) / m.length, root = std::sqrt(1 + g * g);
  const double x_s1 = cv.x(cv.s1);
  const double expected = x_s1 * cv.s1 + 0.5 * (x_s1 + cv.x1) * (m.length - cv.s1) / root;
  double in_plane = 0, other = 0;
  for (int j = 0; j < 4; ++j) {
    const double h = conv.pcc().segments()[static_cast<std::size_t>(j)].length;
    in_plane += h * conv.cableJacobian()(0, 3 * j + 1);
    other = std::max({other, std::abs(conv.cableJacobian()(0, 3 * j)), std::abs(conv.cableJacobian()(0, 3 * j + 2))});
  }
  EXPECT_NEAR(in_plane, -expected, 1e-15);
  EXPECT_LT(other, 1e-18);
  EXPECT_NEAR(conv.cableRestLengths()[0], cv.s1 + (m.length - cv.s1) * root, 1e-15);
  // The antagonist keeps its straight map.
  for (int j = 0; j < 4; ++j) EXPECT_DOUBLE_EQ(conv.cableJacobian()(1, 3 * j + 1), 0.5 * m.cable_distance);

  // Helical: holes at radius rho turning by beta per sheet. On a piece from hole i to i+1,
  // (r x r')_z is (r_i x r_{i+1})_z / ds (r moves on the chord), so the torsion entries add up to
  // sum_i (r_i x r_{i+1})_z ds / sqrt(ds^2 + |r_{i+1} - r_i|^2) (the first piece from the base is
  // straight: none).
  Robot h = module(12);
  h.model.segments = 4;
  const double rho = 0.006, beta = 0.2;
  CableRoute rt;
  rt.cable = 0;
  for (int i = 0; i < 12; ++i) rt.holes.emplace_back(rho * std::cos(beta * i), rho * std::sin(beta * i));
  h.modules[0].routes = {rt};
  const StrainRodModel hel(h);
  const double ds = m.length / 12;
  double torsion = 0, sum = 0;
  for (int j = 0; j < 4; ++j) torsion += hel.pcc().segments()[static_cast<std::size_t>(j)].length * hel.cableJacobian()(0, 3 * j + 2);
  for (int i = 0; i + 1 < 12; ++i) {
    const Vector2d a = rt.holes[static_cast<std::size_t>(i)], b = rt.holes[static_cast<std::size_t>(i + 1)];
    sum += (a.x() * b.y() - a.y() * b.x()) * ds / std::sqrt(ds * ds + (b - a).squaredNorm());
  }
  EXPECT_GT(sum, 1e-6);
  EXPECT_NEAR(torsion, sum, 1e-18);
}

TEST(CableRoute, BothModelsTwistAlikeUnderAHelicalRouteAtSmallTension) {
  // The strain rod's equilibrium without gravity is K q = -J^T tau (its cable map is first
  // order in the strains); the Cosserat rod's twist per tension tends to the same as tau -> 0.
  Robot r = module(12);
  r.model.segments = 4;
  CableRoute rt;
  rt.cable = 0;
  for (int i = 0; i < 12; ++i) rt.holes.emplace_back(0.006 * std::cos(0.25 * i), 0.006 * std::sin(0.25 * i));
  r.modules[0].routes = {rt};
  const StrainRodModel rod(r);
  const VectorXd q = -(rod.cableJacobian().row(0).transpose().array() / rod.stiffness().array()).matrix();  // per newton
  double twist_per_newton = 0;
  for (int j = 0; j < 4; ++j) twist_per_newton += q[3 * j + 2];
  ASSERT_GT(std::abs(twist_per_newton), 1e-5);
  double previous = 0;
  for (const double tau : {0.04, 0.02, 0.01}) {
    const CosseratStatics st = CosseratRod(r, sections(r), CosseratOptions{240, 1e-13, 60}).solve(Eigen::Vector2d(tau, 0));
    ASSERT_TRUE(st.converged);
    const double err = std::abs(st.twist[0] / tau - twist_per_newton);
    EXPECT_LT(err, 0.02 * std::abs(twist_per_newton)) << tau;
    if (previous > 0) {
      EXPECT_NEAR(previous / err, 2.0, 0.2) << tau;  // the difference is of second order: halves with tau
    }
    previous = err;
  }
}

TEST(CableRoute, AtTheHolesWhereTheRouteBendsFrictionIsTheCapstanOfTheKinks) {
  // A zigzag route on a very stiff strip (the backbone barely bends): pulled from slack, the
  // tension reaching the anchor is T exp(-mu sum phi_i), phi_i the angle between the cable's
  // directions before and after hole i.
  Robot r = module(8);
  Module& m = r.modules[0];
  m.bending_stiffness *= 1e6;
  m.bending_stiffness_out *= 1e6;
  m.torsional_stiffness *= 1e6;
  const double mu = 0.3, T = 5.0;
  m.friction_coefficient = mu;
  routeAlongX(r, [&](double s) { return std::lround(s / (m.length / 8)) % 2 == 0 ? 0.004 : 0.008; });
  const std::vector<double> at = sheetPositions(m);
  const CablePath path = cablePath(r, 0);
  double angles = 0;
  for (std::size_t i = 0; i + 1 < at.size(); ++i) {  // the kinks at holes 1 .. n-1 (the last is the anchor)
    const double before = i == 0 ? 0.0 : path.slope(0.5 * (at[i - 1] + at[i])).x(), after = path.slope(0.5 * (at[i] + at[i + 1])).x();
    angles += std::abs(std::atan(after) - std::atan(before));
  }
  ASSERT_GT(angles, 0.5);
  const CosseratStatics st = CosseratRod(r, sections(r)).solve(Eigen::Vector2d(T, 0));
  ASSERT_TRUE(st.converged);
  EXPECT_NEAR(st.tension(st.tension.rows() - 1, 0), T * std::exp(-mu * angles), 1e-6 * T);
  // Without friction the tension is T all along.
  m.friction_coefficient = 0;
  const CosseratStatics free = CosseratRod(r, sections(r)).solve(Eigen::Vector2d(T, 0));
  EXPECT_EQ(free.tension(free.tension.rows() - 1, 0), T);
}

TEST(CableRoute, RoutesAreCheckedWithTheRobot) {
  const auto error = [](const Robot& r) {
    try {
      r.validate();
    } catch (const InvalidParameter& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  Robot r = presets::dcmCdcr();
  r.model.type = ModelType::cosserat;
  CableRoute rt;
  rt.cable = 2;
  rt.holes.assign(15, Vector2d(0, 0.005));
  r.modules[0].routes = {rt};
  EXPECT_EQ(error(r), "(accepted)");  // module 2's cable 2_1 through module 1's sheets
  Robot bad = r;
  bad.model.type = ModelType::pcc;
  EXPECT_NE(error(bad).find("modules[0].routes: cable routes need model: {type: cosserat}"), std::string::npos) << error(bad);
  bad = r;
  bad.modules[1].routes = {rt};
  bad.modules[1].routes[0].cable = 0;
  EXPECT_NE(error(bad).find("modules[1].routes: cable 1_1 does not pass through module 2"), std::string::npos) << error(bad);
  bad = r;
  bad.modules[0].routes[0].holes.pop_back();
  EXPECT_NE(error(bad).find("modules[0].routes.2_1: expected 15 holes (one per sheet, sheets.count), got 14"), std::string::npos)
      << error(bad);
  bad = r;
  bad.modules[0].routes[0].holes[3].y() = std::nan("");
  EXPECT_NE(error(bad).find("modules[0].routes.2_1[3][1]: must be finite [m], got nan"), std::string::npos) << error(bad);
  bad = r;
  bad.modules[0].routes.push_back(rt);
  EXPECT_NE(error(bad).find("modules[0].routes.2_1: given twice"), std::string::npos) << error(bad);
  bad = r;
  bad.modules[0].sheets = SheetSpec{};
  EXPECT_NE(error(bad).find("modules[0].routes: the holes are in the module's sheets, and it has none"), std::string::npos) << error(bad);
}

}  // namespace cable_route_test
}  // namespace cdcr

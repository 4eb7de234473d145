// The verification suite; the cases are described in docs/verification.md.
#include "cdcr/verification/verification.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cdcr/model/presets.hpp"
#include "cdcr/dynamics/modes.hpp"
#include "cdcr/models/cosserat.hpp"
#include "cdcr/models/pcc.hpp"
#include "cdcr/models/strain_rod.hpp"
#include <memory>
#include "cdcr/plant/plant.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr::verification {
namespace {

// Classical RK4 of y' = f(s, y) over [0, 1] in `steps` steps.
template <class F>
Eigen::Vector4d rk4(const F& f, Eigen::Vector4d y, int steps) {
  const double h = 1.0 / steps;
  double s = 0.0;
  for (int i = 0; i < steps; ++i, s += h) {
    const Eigen::Vector4d k1 = f(s, y), k2 = f(s + h / 2, y + h / 2 * k1), k3 = f(s + h / 2, y + h / 2 * k2), k4 = f(s + h, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return y;
}

// Bisection of a sign change of g on [a, b] to round-off.
template <class G>
double bisect(const G& g, double a, double b) {
  double ga = g(a);
  for (int i = 0; i < 200 && b - a > 1e-15 * std::max(1.0, std::abs(b)); ++i) {
    const double m = 0.5 * (a + b), gm = g(m);
    if ((gm < 0) == (ga < 0)) {
      a = m;
      ga = gm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

double relativeError(double computed, double reference) { return std::abs(computed - reference) / std::abs(reference); }

Check check(std::string name, ModelType type, int n, double computed, double reference, double error, double tolerance, std::string unit) {
  return makeCheck(std::move(name), type == ModelType::cc ? "cc" : "pcc", n, computed, reference, error, tolerance, std::move(unit));
}

}  // namespace

Check makeCheck(std::string name, std::string model, int segments, double computed, double reference, double error, double tolerance,
                std::string unit) {
  Check c;
  c.name = std::move(name);
  c.model = std::move(model);
  c.segments = segments;
  c.computed = computed;
  c.reference = reference;
  c.error = error;
  c.tolerance = tolerance;
  c.unit = std::move(unit);
  c.passed = tolerance <= 0.0 || error <= tolerance;
  return c;
}

double cantileverBeta(int r) {
  if (r < 1) throw std::invalid_argument(fmt::format("cantileverBeta: r must be >= 1, got {}", r));
  // cos x cosh x + 1 = 0; in the scaled form cos x + 1/cosh x = 0 (no overflow), Newton from
  // the asymptotic root (r - 1/2) pi, bracketed by bisection if Newton leaves the bracket.
  auto g = [](double x) { return std::cos(x) + 1.0 / std::cosh(x); };
  const double guess = (r - 0.5) * std::numbers::pi;
  const double a = guess - 0.5, b = guess + 0.5;
  if ((g(a) < 0) == (g(b) < 0)) throw std::logic_error("cantileverBeta: no sign change around the asymptotic root");
  return bisect(g, a, b);
}

Eigen::Vector2d elasticaTip(double alpha) {
  if (!(alpha > 0) || !std::isfinite(alpha))
    throw std::invalid_argument(fmt::format("elasticaTip: alpha must be finite and > 0, got {}", alpha));
  // y = (phi, kappa, x, z) in units of l, with EI = 1 and F = alpha.
  auto f = [alpha](double, const Eigen::Vector4d& y) {
    return Eigen::Vector4d(y(1), -alpha * std::cos(y(0)), std::sin(y(0)), std::cos(y(0)));
  };
  const int steps = 4000;
  auto tipMoment = [&](double kappa0) { return rk4(f, Eigen::Vector4d(0, kappa0, 0, 0), steps)(1); };
  // kappa(0) = alpha z_tip lies in (0, alpha]: kappa(1) < 0 at 0, >= 0 at alpha.
  const double k0 = bisect(tipMoment, 0.0, alpha);
  const Eigen::Vector4d y = rk4(f, Eigen::Vector4d(0, k0, 0, 0), steps);
  return {y(2), y(3)};
}

double greenhillCriticalLoad() {
  // y = (theta, theta', unused, unused); theta'' = -lambda (1 - s) theta.
  auto slopeAtTip = [](double lambda) {
    auto f = [lambda](double s, const Eigen::Vector4d& y) { return Eigen::Vector4d(y(1), -lambda * (1.0 - s) * y(0), 0, 0); };
    return rk4(f, Eigen::Vector4d(0, 1, 0, 0), 4000)(1);
  };
  double a = 0.5;
  const double ga = slopeAtTip(a);
  for (double b = 1.0; b < 100.0; b += 0.5) {
    if ((slopeAtTip(b) < 0) != (ga < 0)) return bisect(slopeAtTip, b - 0.5, b);
    a = b;
  }
  throw std::logic_error("greenhillCriticalLoad: no root below 100");
}

Robot uniformModule(ModelType type, int segments) {
  Robot paper = presets::dcmCdcr();
  Robot r;
  r.name = "verification-module";
  r.gravity = Eigen::Vector3d::Zero();
  Module m = paper.modules[0];
  m.inertia.setZero();
  m.damping = 0.0;
  m.sheets = SheetSpec{};
  r.modules = {m};
  r.model.type = type;
  r.model.segments = segments;
  r.model.mass_distribution = MassDistribution::uniform;
  return r;
}

std::vector<double> restFrequencies(const Robot& robot) {
  std::vector<double> f;
  for (const NaturalMode& m : naturalModes(robot)) f.push_back(m.omega_squared > 0 ? m.frequency : 0.0);
  return f;
}

namespace {

// The cases of runAll, in its order; each appends its checks to `out`.
void cantileverChecks(std::vector<Check>& out, bool quick) {
  const Robot base = uniformModule(ModelType::cc, 1);
  const Module& mod = base.modules[0];
  const double l = mod.length, EI = mod.bending_stiffness, mu = mod.mass / mod.length;

  // 1. Cantilever frequencies (no gravity, no rotary inertia) against Euler-Bernoulli.
  std::vector<double> ref;
  for (int r = 1; r <= 3; ++r) {
    const double b = cantileverBeta(r);
    ref.push_back(b * b / (2 * std::numbers::pi * l * l) * std::sqrt(EI / mu));
  }
  {
    const double f1 = restFrequencies(uniformModule(ModelType::cc, 1))[0];
    out.push_back(check("cantilever.f1", ModelType::cc, 1, f1, ref[0], relativeError(f1, ref[0]), 0.0, "Hz"));
  }
  const std::vector<int> ns = quick ? std::vector<int>{8, 16, 32} : std::vector<int>{4, 8, 16, 32, 64};
  for (int n : ns) {
    const std::vector<double> f = restFrequencies(uniformModule(ModelType::pcc, n));
    for (int r = 0; r < 3; ++r) {
      // f1 within 0.1 % at the finest resolution; the others are reported with their order.
      const bool finest = n == ns.back();
      const double tol = (r == 0 && finest) ? 1e-3 : 0.0;
      out.push_back(check(fmt::format("cantilever.f{}", r + 1), ModelType::pcc, n, f[static_cast<std::size_t>(r)],
                          ref[static_cast<std::size_t>(r)], relativeError(f[static_cast<std::size_t>(r)], ref[static_cast<std::size_t>(r)]),
                          tol, "Hz"));
    }
  }
}

void tipMomentChecks(std::vector<Check>& out) {
  const Robot base = uniformModule(ModelType::cc, 1);
  const Module& mod = base.modules[0];
  const double l = mod.length, EI = mod.bending_stiffness;

  // 2. Pure tip moment without gravity: theta = M l / (E I) exactly, at every resolution. The
  // moment is the cable pair's: a tension F on cable (1, 1) is the moment (d/2) F.
  for (int n : {1, 3, 16}) {
    const Robot r = uniformModule(ModelType::pcc, n);
    const std::unique_ptr<Plant> plant = makePlant(r);
    const double F = 5.0;
    Eigen::VectorXd tensions = Eigen::VectorXd::Zero(2);
    tensions(0) = F;
    const Eigen::VectorXd Q = plant->inputMatrix() * tensions;
    const Equilibrium eq = solveEquilibrium(*plant, Q, Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(plant->nq()));
    Eigen::VectorXd th(1);
    plant->moduleAngles(eq.q, th);
    const double theta = th(0);
    const double exact = 0.5 * mod.cable_distance * F * l / EI;
    out.push_back(check("tip_moment.theta", ModelType::pcc, n, theta, exact, relativeError(theta, exact), 1e-12, "rad"));
    if (!eq.converged) out.back().passed = false;
  }
}

void elasticaChecks(std::vector<Check>& out, bool quick) {
  const Robot base = uniformModule(ModelType::cc, 1);
  const Module& mod = base.modules[0];
  const double l = mod.length, EI = mod.bending_stiffness;

  // 3. Elastica under a dead tip force perpendicular to the axis (no gravity).
  const std::vector<double> alphas = quick ? std::vector<double>{0.25, 2.5} : std::vector<double>{0.25, 1.0, 2.5, 5.0, 10.0};
  const std::vector<int> ne = quick ? std::vector<int>{16, 64} : std::vector<int>{8, 16, 32, 64, 128};
  for (double alpha : alphas) {
    const Eigen::Vector2d exact = elasticaTip(alpha) * l;
    const double F = alpha * EI / (l * l);
    for (int n : ne) {
      const std::unique_ptr<Plant> plant = makePlant(uniformModule(ModelType::pcc, n));
      // Load continuation in ten steps along the physical branch.
      Eigen::VectorXd q = Eigen::VectorXd::Zero(plant->nq());
      Equilibrium eq;
      for (int s = 1; s <= 10; ++s) {
        eq = solveEquilibrium(*plant, Eigen::VectorXd::Zero(plant->nq()), Eigen::Vector3d(F * s / 10.0, 0, 0), q);
        if (!eq.converged) break;
        q = eq.q;
      }
      const Eigen::Vector3d tip = plant->tipPosition(eq.q);
      const double err = std::hypot(tip.x() - exact.x(), tip.z() - exact.y()) / l;
      const bool finest = n == ne.back();
      Check c = check(fmt::format("elastica.alpha={}.tip_x", alpha), ModelType::pcc, n, tip.x(), exact.x(), err, finest ? 1e-4 : 0.0, "m");
      if (!eq.converged) c.passed = false;
      out.push_back(c);
    }
  }
}

void greenhillChecks(std::vector<Check>& out, bool quick) {
  const Robot base = uniformModule(ModelType::cc, 1);
  const Module& mod = base.modules[0];
  const double l = mod.length, EI = mod.bending_stiffness, mu = mod.mass / mod.length;

  // 4. Greenhill: the upright heavy column buckles at w l^3 / (E I) = 7.837.
  const double lambda = greenhillCriticalLoad();
  const std::vector<int> ng = quick ? std::vector<int>{8, 16} : std::vector<int>{8, 16, 32, 64};
  for (int n : ng) {
    Robot r = uniformModule(ModelType::pcc, n);
    r.gravity = Eigen::Vector3d(0, 0, -1.0);
    const PccModel model(r);
    PccData d(model);
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
    const Eigen::MatrixXd dK1 = pccStiffnessMatrix(model, d, q);  // K_el + G at g = 1
    Eigen::MatrixXd Kel = Eigen::MatrixXd::Zero(model.nq(), model.nq());
    for (int j = 0; j < model.nq(); ++j) Kel(j, j) = model.segments()[static_cast<std::size_t>(j)].stiffness;
    // dK(g) = Kel + g G loses definiteness at g = 1 / max eig(-G v = mu Kel v).
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kel - dK1, Kel);
    const double g_crit = 1.0 / es.eigenvalues().maxCoeff();
    const double load = mu * g_crit * l * l * l / EI;
    out.push_back(check("greenhill.load", ModelType::pcc, n, load, lambda, relativeError(load, lambda), n == ng.back() ? 5e-3 : 0.0, "-"));
  }
}

void cosseratChecks(std::vector<Check>& out, bool quick) {
  const Robot base = uniformModule(ModelType::cc, 1);
  const Module& mod = base.modules[0];
  const double l = mod.length, EI = mod.bending_stiffness;

  // 5. The Cosserat rod's statics (its resolution: Runge-Kutta steps per module), with the
  // paper's strip (26 x 0.6 mm, Poisson's ratio 0.3).
  {
    const Robot r = uniformModule(ModelType::cc, 1);
    const std::vector<CosseratSection> sec{stripSection(r.modules[0], 0.026, 0.0006, 0.3)};
    const int steps = quick ? 60 : 200;
    const CosseratRod rod(r, sec, CosseratOptions{steps, 1e-12, 80});
    const auto cosserat = [&](std::string name, double computed, double reference, double error, double tol, std::string unit) {
      out.push_back(makeCheck(std::move(name), "cosserat", steps, computed, reference, error, tol, std::move(unit)));
    };
    const Eigen::VectorXd none = Eigen::VectorXd::Zero(2);
    const double M = 0.1, th = M * l / EI;
    const CosseratStatics bent = rod.solve(none, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, M, 0));
    cosserat("tip_moment.theta", bent.theta[0], th, relativeError(bent.theta[0], th), 1e-9, "rad");
    const double T = 0.1, twist = T * l / sec[0].torsional_stiffness;
    const CosseratStatics twisted = rod.solve(none, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, T));
    cosserat("tip_torque.twist", twisted.twist[0], twist, relativeError(twisted.twist[0], twist), 1e-10, "rad");
    const double F = 1e-2, defl = F * l * l * l / (3 * sec[0].bending_stiffness_out);
    const CosseratStatics side = rod.solve(none, Eigen::Vector3d(0, F, 0));
    cosserat("out_of_plane.tip_y", side.tip.y(), defl, relativeError(side.tip.y(), defl), 1e-5, "m");
    const Eigen::Vector2d exact = elasticaTip(10.0) * l;
    const CosseratStatics el = rod.solve(none, Eigen::Vector3d(10.0 * EI / (l * l), 0, 0));
    cosserat("elastica.alpha=10.tip_x", el.tip.x(), exact.x(), std::hypot(el.tip.x() - exact.x(), el.tip.z() - exact.y()) / l,
             el.converged ? 1e-6 : 0.0, "m");
    if (!el.converged) out.back().passed = false;

    // Cable friction (mu = 0.2, the cable of offset r = d/2 pulled by 10 N): without gravity the
    // rod carries no moment, E I u = tau r, and the capstan along the cable gives the tip angle
    // ln(1 + mu T r l / E I) / mu pulled from slack, -ln(1 - mu T r l / E I) / mu released to
    // 2 N (the cable slipping back all along).
    Robot rf = r;
    rf.modules[0].friction_coefficient = 0.2;
    const CosseratRod rough(rf, sec, CosseratOptions{steps, 1e-12, 80});
    const double mu = 0.2, a = mu * 0.5 * mod.cable_distance * l / EI;
    const CosseratStatics up = rough.solve(Eigen::Vector2d(10, 0));
    const double th_up = std::log1p(10 * a) / mu, th_down = -std::log1p(-2 * a) / mu;
    cosserat("friction.loading.theta", std::abs(up.theta[0]), th_up, relativeError(std::abs(up.theta[0]), th_up), up.converged ? 1e-8 : 0.0,
             "rad");
    const CosseratStatics down =
        rough.solve(Eigen::Vector2d(2, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), up.base_moment, &up.tension);
    cosserat("friction.unloading.theta", std::abs(down.theta[0]), th_down, relativeError(std::abs(down.theta[0]), th_down),
             down.converged ? 1e-8 : 0.0, "rad");
  }
}

// 6. The cosserat model's dynamics discretisation, the strain rod: its equilibrium under 6 N on
// module 2's cable (which also tilts module 1 out of its plane), against the shooting solution
// of the same robot (400 steps per module), at 2, 4 and 8 segments per module (second order).
void strainRodChecks(std::vector<Check>& out, bool quick) {
  Robot robot = presets::dcmCdcr();
  robot.model.type = ModelType::cosserat;
  Eigen::VectorXd F = Eigen::VectorXd::Zero(4);
  F(2) = 6.0;
  const CosseratStatics exact = CosseratRod(robot, moduleSections(robot), CosseratOptions{400, 1e-12, 60}).solve(F);
  const double L = robot.modules[0].length + robot.modules[1].length;
  const std::vector<int> ns = quick ? std::vector<int>{2, 4} : std::vector<int>{2, 4, 8};
  for (int n : ns) {
    robot.model.segments = n;
    const auto plant = makePlant(robot);
    const Equilibrium eq = solveEquilibrium(*plant, plant->inputMatrix() * F, Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(plant->nq()));
    const Eigen::Vector3d tip = plant->tipPosition(eq.q);
    out.push_back(makeCheck("strain_rod.cable_2_1.tip_y", "cosserat", n, tip.y(), exact.tip.y(), (tip - exact.tip).norm() / L,
                            n == 8 && exact.converged ? 1e-6 : 0.0, "m"));
    if (!eq.converged || !exact.converged) out.back().passed = false;
  }
}

// 7. The strain rod's cantilever frequencies out of the strip's plane and in torsion, and its
// Greenhill load: the uniform module of case 1 with the strip's three stiffnesses, no rotary
// inertia about the bending axes (Euler-Bernoulli) and the module's polar one about the tangent,
// I_z per length rho I_p = I_z / l (Saint-Venant torsion; a physical body has I_z <= I_x + I_y,
// so the in-plane bending axis carries I_z too, which leaves the out-of-plane and torsion
// families untouched). The continuum's modes:
//   out of the plane  f_r = beta_r^2 / (2 pi l^2) sqrt(E I_out / mu),
//   torsion           f_r = (2 r - 1) / (4 l) sqrt(G J / (rho I_p)).
// At the straight pose without gravity the three families (alpha, theta, psi) decouple; each mode
// is classified by the family that holds most of its shape.
enum class Family { OutOfPlane = 0, InPlane = 1, Torsion = 2 };

std::vector<double> familyFrequencies(const Robot& robot, Family family) {
  std::vector<double> f;
  for (const NaturalMode& m : naturalModes(robot)) {
    Eigen::Vector3d share = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < m.shape.size(); ++i) share(i % 3) += m.shape(i) * m.shape(i);
    Eigen::Index best = 0;
    share.maxCoeff(&best);
    if (best == static_cast<Eigen::Index>(family)) f.push_back(m.omega_squared > 0 ? m.frequency : 0.0);
  }
  return f;
}

Robot strainRodModule(int segments) {
  Robot r = uniformModule(ModelType::cosserat, segments);
  const Robot paper = presets::dcmCdcr();
  const double Iz = paper.modules[0].inertia.z();
  r.modules[0].inertia = Eigen::Vector3d(0, Iz, Iz);  // none about x (out of the plane); I_z <= I_x + I_y
  return r;
}

void strainRodModeChecks(std::vector<Check>& out, bool quick) {
  const Robot base = strainRodModule(1);
  const Module& mod = base.modules[0];
  const double l = mod.length, mu = mod.mass / l, EIo = mod.bending_stiffness_out, GJ = mod.torsional_stiffness;
  const double rhoIp = mod.inertia.z() / l;
  const double f_out = cantileverBeta(1) * cantileverBeta(1) / (2 * std::numbers::pi * l * l) * std::sqrt(EIo / mu);
  const double f_tor = 1.0 / (4 * l) * std::sqrt(GJ / rhoIp);
  const double lambda = greenhillCriticalLoad();
  const std::vector<int> ns = quick ? std::vector<int>{8, 16} : std::vector<int>{4, 8, 16};
  for (int n : ns) {
    const Robot r = strainRodModule(n);
    const bool finest = n == ns.back();
    const std::vector<double> fo = familyFrequencies(r, Family::OutOfPlane), ft = familyFrequencies(r, Family::Torsion);
    const double fo1 = fo.empty() ? 0.0 : fo[0], ft1 = ft.empty() ? 0.0 : ft[0];
    out.push_back(
        makeCheck("strain_rod.cantilever.f1_out", "cosserat", n, fo1, f_out, relativeError(fo1, f_out), finest ? 1e-3 : 0.0, "Hz"));
    out.push_back(makeCheck("strain_rod.torsion.f1", "cosserat", n, ft1, f_tor, relativeError(ft1, f_tor), finest ? 1e-3 : 0.0, "Hz"));

    // Greenhill: dK(g) = K_el + g G at the upright pose loses definiteness at the weak axis's load.
    Robot rg = r;
    rg.gravity = Eigen::Vector3d(0, 0, -1.0);
    const StrainRodModel model(rg);
    StrainRodData d(model);
    const Eigen::MatrixXd dK1 = strainRodStiffnessMatrix(model, d, Eigen::VectorXd::Zero(model.nq()));
    const Eigen::MatrixXd Kel = model.stiffness().asDiagonal();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kel - dK1, Kel);
    const double load = mu * (1.0 / es.eigenvalues().maxCoeff()) * l * l * l / mod.bending_stiffness;
    out.push_back(
        makeCheck("strain_rod.greenhill.load", "cosserat", n, load, lambda, relativeError(load, lambda), finest ? 5e-3 : 0.0, "-"));
  }
}

}  // namespace

std::vector<Check> runAll(bool quick) {
  std::vector<Check> out;
  cantileverChecks(out, quick);
  tipMomentChecks(out);
  elasticaChecks(out, quick);
  greenhillChecks(out, quick);
  cosseratChecks(out, quick);
  strainRodChecks(out, quick);
  strainRodModeChecks(out, quick);
  return out;
}

}  // namespace cdcr::verification

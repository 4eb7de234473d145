#include "cdcr/control/fractional.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "cdcr/model/robot.hpp"  // InvalidParameter

namespace cdcr {
namespace {

[[noreturn]] void fail(const std::string& field, double value, const std::string& rule) {
  throw InvalidParameter(fmt::format("{}: {}, got {}", field, rule, value));
}

void requireOrder(double alpha) {
  if (!std::isfinite(alpha) || !(alpha > -2.0 && alpha < 2.0) || alpha == 0.0)
    fail("alpha", alpha, "must be a finite number in (-2, 2) other than 0 (negative: integral of order -alpha) [-]");
}

void requirePositive(const char* field, double v, const char* unit) {
  if (!std::isfinite(v) || !(v > 0.0)) fail(field, v, fmt::format("must be a finite number > 0 [{}]", unit));
}

}  // namespace

// =====================================================================================
// Grunwald-Letnikov
// =====================================================================================

GrunwaldLetnikov::GrunwaldLetnikov(double alpha, double h, int memory) : alpha_(alpha), h_(h), scale_(0.0), memory_(memory) {
  requireOrder(alpha);
  requirePositive("h", h, "s");
  if (memory < 1 || memory > kMaxMemory) fail("memory", memory, fmt::format("must be an integer in [1, {}] [samples]", kMaxMemory));
  // h^-alpha; the integer orders exactly (pow need not be correctly rounded).
  scale_ = alpha == 1.0 ? 1.0 / h : alpha == -1.0 ? h : std::pow(h, -alpha);
  // w_j = (-1)^j binom(alpha, j) by the recurrence of Podlubny (1999), Ch. 7:
  // w_j = (1 - (alpha + 1)/j) w_{j-1}. For alpha = 1 the factor at j = 2 is exactly 0, for
  // alpha = -1 every factor is exactly 1.
  weights_.resize(static_cast<std::size_t>(memory));
  weights_[0] = 1.0;
  for (int j = 1; j < memory; ++j) weights_[j] = weights_[j - 1] * (1.0 - (alpha + 1.0) / j);
  // The FFT bands [s, min(2s, L)), s = kDirectLags 2^k < L (docs/fractional.md).
  direct_ = std::min(memory, kDirectLags);
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> band;
  for (long s = kDirectLags; s < memory; s *= 2) {
    band.assign(static_cast<std::size_t>(2 * s), 0.0);
    const long end = std::min(2 * s, static_cast<long>(memory));
    std::copy(weights_.begin() + s, weights_.begin() + end, band.begin());
    std::vector<std::complex<double>> spectrum(static_cast<std::size_t>(s + 1));
    fft.fwd(spectrum.data(), band.data(), 2 * s);
    for (std::complex<double>& c : spectrum) c /= static_cast<double>(2 * s);
    spectra_.push_back(std::move(spectrum));
  }
}

GrunwaldLetnikovState::GrunwaldLetnikovState(const GrunwaldLetnikov& op)
    : memory(op.memory()), recent(2 * static_cast<std::size_t>(op.directLags()), 0.0) {
  if (op.bands() == 0) return;
  const long s_max = static_cast<long>(GrunwaldLetnikov::kDirectLags) << (op.bands() - 1);
  past.assign(static_cast<std::size_t>(2 * s_max), 0.0);
  pending.assign(static_cast<std::size_t>(s_max), 0.0);
  block.assign(static_cast<std::size_t>(2 * s_max), 0.0);
  spectrum.assign(static_cast<std::size_t>(s_max + 1), 0.0);
  // Make the plans and scratch of every transform length now (the largest first, so that the
  // FFT's own scratch is sized once): step() then allocates nothing.
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  for (long s = s_max; s >= GrunwaldLetnikov::kDirectLags; s /= 2) {
    fft.fwd(spectrum.data(), block.data(), 2 * s);
    fft.inv(block.data(), spectrum.data(), 2 * s);
  }
  std::fill(block.begin(), block.end(), 0.0);
}

void GrunwaldLetnikovState::reset() {
  std::fill(recent.begin(), recent.end(), 0.0);
  std::fill(past.begin(), past.end(), 0.0);
  std::fill(pending.begin(), pending.end(), 0.0);
  head = 0;
  steps = 0;
}

namespace {

/// Band k's part of the outputs y_a .. y_{a+s-1}, s = kDirectLags 2^k, a a multiple of s:
/// c_i = sum_{j=s}^{2s-1} w_j x_{a+i-j}, which needs x_{a-2s+1} .. x_{a-1} only (all taken).
/// With u_t = x_{a-2s+t}, t = 0..2s-1, and v_r = w_{s+r}, r = 0..s-1, c_i = (v * u)_{s+i}: the
/// linear convolution's terms s .. 2s-1, which a cyclic one of length 2s leaves unaliased
/// (its terms 2s .. 3s-2 wrap onto 0 .. s-2). Adds c_i to pending[(a + i) mod s_max].
void addBand(GrunwaldLetnikovState& st, int k, long a, const std::vector<std::complex<double>>& V) {
  const long s = static_cast<long>(GrunwaldLetnikov::kDirectLags) << k, n = 2 * s;
  const long ring = static_cast<long>(st.past.size()), start = (a - n) & (ring - 1);
  // u: 2s samples from the ring (which holds zeros for the times before the first sample).
  const long first = std::min(n, ring - start);
  std::copy_n(st.past.begin() + start, first, st.block.begin());
  std::copy_n(st.past.begin(), n - first, st.block.begin() + first);
  st.fft.fwd(st.spectrum.data(), st.block.data(), n);
  Eigen::Map<Eigen::ArrayXcd>(st.spectrum.data(), s + 1) *= Eigen::Map<const Eigen::ArrayXcd>(V.data(), s + 1);
  st.fft.inv(st.block.data(), st.spectrum.data(), n);
  const long P = static_cast<long>(st.pending.size()), at = a & (P - 1);
  const long part = std::min(s, P - at);
  Eigen::Map<Eigen::ArrayXd>(st.pending.data() + at, part) += Eigen::Map<const Eigen::ArrayXd>(st.block.data() + s, part);
  Eigen::Map<Eigen::ArrayXd>(st.pending.data(), s - part) += Eigen::Map<const Eigen::ArrayXd>(st.block.data() + s + part, s - part);
}

}  // namespace

double step(const GrunwaldLetnikov& op, GrunwaldLetnikovState& state, double x) {
  if (state.memory != op.memory())
    throw std::invalid_argument(
        fmt::format("state: built for a memory of {} samples, used with an operator of {}", state.memory, op.memory()));
  const long n = state.steps;
  double far = 0.0;
  if (op.bands() > 0) {
    // Bands whose next block of outputs starts now (s_k divides n; s_{k+1} is a multiple of s_k).
    for (int k = 0; k < op.bands() && n > 0 && (n & ((static_cast<long>(GrunwaldLetnikov::kDirectLags) << k) - 1)) == 0; ++k)
      addBand(state, k, n, op.spectra_[static_cast<std::size_t>(k)]);
    state.past[static_cast<std::size_t>(n & static_cast<long>(state.past.size() - 1))] = x;
    double& p = state.pending[static_cast<std::size_t>(n & static_cast<long>(state.pending.size() - 1))];
    far = p;
    p = 0.0;
  }
  const int D = op.directLags();
  state.head = (state.head == 0 ? D : state.head) - 1;
  state.recent[state.head] = x;
  state.recent[state.head + D] = x;
  ++state.steps;
  // recent[head + j] = x_{n-j}: one contiguous dot product (Eigen vectorises it).
  const Eigen::Map<const Eigen::VectorXd> w(op.weights().data(), D), last(state.recent.data() + state.head, D);
  return op.scale() * (w.dot(last) + far);
}

// =====================================================================================
// Oustaloup
// =====================================================================================

std::string toString(OustaloupVariant v) { return v == OustaloupVariant::Classic ? "classic" : "refined"; }

OustaloupVariant parseOustaloupVariant(const std::string& name) {
  if (name == "classic") return OustaloupVariant::Classic;
  if (name == "refined") return OustaloupVariant::Refined;
  throw InvalidParameter(fmt::format("unknown Oustaloup variant '{}' (expected classic or refined)", name));
}

void OustaloupOptions::validate() const {
  requirePositive("omega_b", omega_b, "rad/s");
  if (!std::isfinite(omega_h) || !(omega_h > omega_b))
    fail("omega_h", omega_h, fmt::format("must be a finite number > omega_b = {} [rad/s]", omega_b));
  if (order < 1 || order > 50) fail("order", order, "must be an integer in [1, 50] [-]");
  if (variant != OustaloupVariant::Classic && variant != OustaloupVariant::Refined)
    fail("variant", static_cast<int>(variant), "must be classic or refined");
  requirePositive("b", b, "-");
  requirePositive("d", d, "-");
}

namespace {

/// Classic Oustaloup pairs for s^gamma, |gamma| < 1 (Oustaloup et al. 2000; Monje et al. 2010,
/// Ch. 12): zeros w'_k and poles w_k, k = -N..N. Returns the gain omega_h^gamma.
double classicPairs(double gamma, const OustaloupOptions& o, std::vector<FirstOrderFactor>& out) {
  const int N = o.order;
  const double r = o.omega_h / o.omega_b, m = 2.0 * N + 1.0;
  for (int k = -N; k <= N; ++k) {
    FirstOrderFactor f;
    f.zero = o.omega_b * std::pow(r, (k + N + 0.5 - 0.5 * gamma) / m);
    f.pole = o.omega_b * std::pow(r, (k + N + 0.5 + 0.5 * gamma) / m);
    out.push_back(f);
  }
  return std::pow(o.omega_h, gamma);
}

/// Refined filter for s^g, g in (0, 1) (Xue, Zhao & Chen 2006; FOMCON new_fod):
///   (d wh/b)^g (d s^2 + b wh s)/(d(1-g) s^2 + b wh s + d g) prod (s + w'_k)/(s + w_k)
/// = (d wh/b)^g/(1-g) * [s/(s + p2)] * [(s + b wh/d)/(s + p1)] * prod ...,
/// p1 > p2 > 0 the roots of the denominator. With divide_by_s the factor s/(s + p2) becomes
/// 1/(s + p2) = (1/p2) * p2/(s + p2). Returns the gain.
double refinedFactors(double g, const OustaloupOptions& o, bool divide_by_s, std::vector<FirstOrderFactor>& out) {
  const double qa = o.d * (1.0 - g), qb = o.b * o.omega_h, qc = o.d * g;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (!(disc >= 0.0))
    fail("omega_h", o.omega_h,
         fmt::format("the refined variant needs b omega_h >= 2 d sqrt(g (1 - g)) = {} for real poles (g = {}) [rad/s]",
                     2.0 * o.d * std::sqrt(g * (1.0 - g)), g));
  const double q = 0.5 * (qb + std::sqrt(disc));  // no cancellation: both terms > 0
  const double p1 = q / qa, p2 = qc / q;
  classicPairs(g, o, out);  // same w'_k, w_k as the classic filter; its gain is not used
  double gain = std::pow(o.d * o.omega_h / o.b, g) / (1.0 - g);
  FirstOrderFactor low;
  low.pole = p2;
  if (divide_by_s) {
    low.has_zero = false;
    gain /= p2;
  } else {
    low.zero = 0.0;
  }
  FirstOrderFactor high;
  high.zero = o.b * o.omega_h / o.d;
  high.pole = p1;
  out.push_back(low);
  out.push_back(high);
  return gain;
}

}  // namespace

Oustaloup::Oustaloup(double alpha, const OustaloupOptions& options) : alpha_(alpha), options_(options) {
  requireOrder(alpha);
  options.validate();
  const OustaloupOptions& o = options_;
  // Integer part n = sign(alpha) for |alpha| >= 1, realised band-limited: the classic formula
  // at order +-1, whose product telescopes to one pair.
  integer_part_ = alpha >= 1.0 ? 1 : alpha <= -1.0 ? -1 : 0;
  fractional_part_ = alpha - integer_part_;
  gain_ = 1.0;
  if (integer_part_ == 1) {
    factors_.push_back({o.omega_b, o.omega_h, true});
    gain_ = o.omega_h;
  } else if (integer_part_ == -1) {
    factors_.push_back({o.omega_h, o.omega_b, true});
    gain_ = 1.0 / o.omega_h;
  }
  const double g = fractional_part_;
  if (g == 0.0) return;
  if (o.variant == OustaloupVariant::Classic)
    gain_ *= classicPairs(g, o, factors_);
  else if (g > 0.0)
    gain_ *= refinedFactors(g, o, false, factors_);
  else
    gain_ *= refinedFactors(g + 1.0, o, true, factors_);  // s^g = s^-1 s^(g+1)
}

std::complex<double> idealFractionalResponse(double alpha, double omega) { return std::polar(std::pow(omega, alpha), alpha * M_PI / 2.0); }

std::complex<double> frequencyResponse(const Oustaloup& filter, double omega) {
  const std::complex<double> s(0.0, omega);
  std::complex<double> g = filter.gain();
  for (const FirstOrderFactor& f : filter.factors()) g *= (f.has_zero ? s + f.zero : f.pole) / (s + f.pole);
  return g;
}

// =====================================================================================
// State space
// =====================================================================================

void StateSpace::validate() const {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.size() != n || C.size() != n)
    throw std::invalid_argument(
        fmt::format("system: A is {}x{}, B has {} and C {} entries; expected n x n, n and n", A.rows(), A.cols(), B.size(), C.size()));
  if (!A.allFinite() || !B.allFinite() || !C.allFinite() || !std::isfinite(D))
    throw std::invalid_argument("system: A, B, C and D must be finite");
}

StateSpace realize(const Oustaloup& filter) {
  const auto& fs = filter.factors();
  const Eigen::Index n = static_cast<Eigen::Index>(fs.size());
  // State k is the factor's input filtered by g_k/(s + p_k), g_k = max(p_k, z_k) (see below).
  // Factors in decreasing g: every coupling A(k, j), j < k, is g_k (z_j - p_j)/g_j, bounded by
  // g_k, which is the row's own pole p_k for a lead factor, a few p_k for an Oustaloup lag and
  // only for the integer lag (g = omega_h, p = omega_b) far more: that one comes first, in row
  // 0, which has no coupling. A is then graded like its diagonal, its eigenvalues are as well
  // conditioned as the poles, and exp(A Ts) is accurate.
  auto g_of = [](const FirstOrderFactor& f) { return f.has_zero ? std::max(f.pole, f.zero) : f.pole; };
  std::vector<std::size_t> order(fs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return g_of(fs[a]) > g_of(fs[b]); });

  StateSpace sys;
  sys.A = Eigen::MatrixXd::Zero(n, n);
  sys.B = Eigen::VectorXd::Zero(n);
  // Input of the current factor as in_x . x + in_u u.
  Eigen::RowVectorXd in_x = Eigen::RowVectorXd::Zero(n);
  double in_u = 1.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const FirstOrderFactor& f = fs[order[static_cast<std::size_t>(k)]];
    // (s + z)/(s + p) = 1 + (z - p)/(s + p) with x_k = g/(s + p) in_k, g = max(p, z):
    // x_k' = -p x_k + g in_k and output in_k + ((z - p)/g) x_k, |(z - p)/g| < 1.
    // p/(s + p) alone: g = p, output x_k.
    const double g = g_of(f);
    sys.A.row(k) = g * in_x;
    sys.A(k, k) = -f.pole;
    sys.B(k) = g * in_u;
    if (f.has_zero) {
      in_x(k) += (f.zero - f.pole) / g;
    } else {
      in_x.setZero();
      in_x(k) = 1.0;
      in_u = 0.0;
    }
  }
  sys.C = filter.gain() * in_x;
  sys.D = filter.gain() * in_u;
  return sys;
}

std::complex<double> frequencyResponse(const StateSpace& system, double omega) {
  system.validate();
  using Cd = std::complex<double>;
  const Eigen::Index n = system.A.rows();
  if (n == 0) return system.D;
  Eigen::MatrixXcd M = -system.A.cast<Cd>();
  M.diagonal().array() += Cd(0.0, omega);
  const Eigen::VectorXcd b = system.B.cast<Cd>();
  const bool lower = system.A.isLowerTriangular(0.0);
  const Eigen::VectorXcd v =
      lower ? Eigen::VectorXcd(M.triangularView<Eigen::Lower>().solve(b)) : Eigen::VectorXcd(M.partialPivLu().solve(b));
  return (system.C.cast<Cd>() * v)(0) + system.D;
}

DiscreteStateSpace discretize(const StateSpace& system, double Ts, const DiscretizationOptions& options) {
  system.validate();
  requirePositive("Ts", Ts, "s");
  const Eigen::Index n = system.A.rows();
  DiscreteStateSpace d;
  d.Ts = Ts;
  if (options.method == Discretization::ZeroOrderHold) {
    // Van Loan: exp([A B; 0 0] Ts) = [Ad Bd; 0 1], Ad = exp(A Ts), Bd = int_0^Ts exp(A t) dt B.
    // Eigen's exp() is Higham's scaling-and-squaring Pade(13) method (SIAM J. Matrix Anal.
    // Appl. 26(4), 2005).
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
    M.topLeftCorner(n, n) = system.A * Ts;
    M.topRightCorner(n, 1) = system.B * Ts;
    const Eigen::MatrixXd E = M.exp();
    d.A = E.topLeftCorner(n, n);
    d.B = E.topRightCorner(n, 1);
    d.C = system.C;
    d.D = system.D;
  } else if (options.method == Discretization::Tustin) {
    const double w0 = options.prewarp;
    if (!std::isfinite(w0) || !(w0 >= 0.0) || !(w0 * Ts < M_PI))
      fail("prewarp", w0, fmt::format("must be a finite number in [0, pi/Ts) = [0, {}) [rad/s]", M_PI / Ts));
    // s = c (z - 1)/(z + 1). With R = (cI - A)^-1: Ad = R (cI + A), and in the balanced form
    // Bd = sqrt(2c) R B, Cd = sqrt(2c) C R, Dd = D + C R B (the balanced bilinear form, e.g.
    // Franklin, Powell & Workman, "Digital Control of Dynamic Systems"; derivation:
    // (sI - A)^-1 = (z + 1)(zI - Ad)^-1 R and (z + 1) I = (zI - Ad) + 2c R).
    const double c = w0 > 0.0 ? w0 / std::tan(0.5 * w0 * Ts) : 2.0 / Ts;
    Eigen::MatrixXd cI_minus_A = -system.A;
    cI_minus_A.diagonal().array() += c;
    const Eigen::MatrixXd R = cI_minus_A.partialPivLu().inverse();  // c > 0 and A stable: well conditioned
    Eigen::MatrixXd cI_plus_A = system.A;
    cI_plus_A.diagonal().array() += c;
    const double k = std::sqrt(2.0 * c);
    d.A = R * cI_plus_A;
    const Eigen::VectorXd RB = R * system.B;
    d.B = k * RB;
    d.C = k * (system.C * R);
    d.D = system.D + system.C.dot(RB);
  } else {
    fail("method", static_cast<int>(options.method), "must be zero_order_hold or tustin");
  }
  // Both maps keep a lower-triangular A lower triangular exactly; the pivoting LU inside them
  // can leave round-off above the diagonal, which is removed.
  d.lower_triangular = system.A.isLowerTriangular(0.0);
  if (d.lower_triangular) d.A.triangularView<Eigen::StrictlyUpper>().setZero();
  return d;
}

std::complex<double> frequencyResponse(const DiscreteStateSpace& system, double omega) {
  using Cd = std::complex<double>;
  const Eigen::Index n = system.A.rows();
  if (n == 0) return system.D;
  const Cd z = std::polar(1.0, omega * system.Ts);
  Eigen::MatrixXcd M = -system.A.cast<Cd>();
  M.diagonal().array() += z;
  const Eigen::VectorXcd v = M.partialPivLu().solve(system.B.cast<Cd>());
  return (system.C.cast<Cd>() * v)(0) + system.D;
}

DiscreteState::DiscreteState(const DiscreteStateSpace& system)
    : x(Eigen::VectorXd::Zero(system.A.rows())), next(Eigen::VectorXd::Zero(system.A.rows())) {}

void DiscreteState::reset() {
  x.setZero();
  next.setZero();
}

double step(const DiscreteStateSpace& system, DiscreteState& state, double u) {
  const Eigen::Index n = system.A.rows();
  if (state.x.size() != n || state.next.size() != n)
    throw std::invalid_argument(fmt::format("state: built for a system of {} states, used with one of {}", state.x.size(), n));
  const double* __restrict x = state.x.data();
  double* __restrict next = state.next.data();
  const double* __restrict a = system.A.data();
  const double* __restrict b = system.B.data();
  const double* __restrict c = system.C.data();
  // Row by row (A is row major); columns 0..i only when A is lower triangular. The rows are
  // independent sums, which the processor overlaps.
  const bool lower = system.lower_triangular;
  double y = system.D * u;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* __restrict row = a + i * n;
    const Eigen::Index last = lower ? i + 1 : n;
    double acc = b[i] * u;
    for (Eigen::Index j = 0; j < last; ++j) acc += row[j] * x[j];
    next[i] = acc;
    y += c[i] * x[i];
  }
  state.x.swap(state.next);
  return y;
}

}  // namespace cdcr

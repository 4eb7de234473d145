// Fractional-order operators D^alpha (alpha > 0: derivative, alpha < 0: integral I^lambda with
// lambda = -alpha), for the fractional-order PID of the paper's Eq. (17). SI units throughout:
// time in s, angular frequency in rad/s; an operator of order alpha applied to a signal in
// [u] gives [u s^-alpha].
//
// Two realisations, each split into an immutable description (built once, validated, shared by
// any number of runs) and a separate state that one run owns:
//
// 1. Grunwald-Letnikov (GL), discrete at step h (Podlubny, "Fractional Differential Equations",
//    1999: the GL definition Sec. 2.2, its numerical use and the weights' recurrence Ch. 7, the
//    short-memory principle and its error bound Sec. 7.3):
//        D^alpha x(t_n) ~ h^-alpha sum_{j=0}^{L-1} w_j x(t_{n-j}),
//        w_0 = 1,  w_j = w_{j-1} (1 - (alpha + 1)/j)  [= (-1)^j binom(alpha, j)].
//    The history before the first sample is zero, so the sum is the GL approximation of the
//    Riemann-Liouville operator with lower terminal at the first sample. With L at least the
//    number of samples taken ("full memory") it is the exact GL sum; with a smaller L it is the
//    short-memory approximation (only the last L h seconds are remembered). The short memory
//    suits derivatives (|w_j| ~ j^(-1-alpha)) but not integrals, whose weights decay like
//    j^(lambda-1): docs/fractional.md.
//    Evaluation (docs/fractional.md): the lags below kDirectLags by a direct dot product at
//    every step, the longer ones in bands [s, 2s), s = kDirectLags 2^k, each band's
//    contribution to the next s outputs by one FFT convolution every s steps (the inputs it
//    needs are all known by then). This is the same sum, not an approximation of it (to
//    round-off, tested against a long-double direct sum), at an amortised cost per step of
//    O(kDirectLags + log^2 L) instead of O(L): a memory of 100 000 samples costs about as
//    much per step as a direct sum over 2 000. No allocation in a step.
//    Special cases (exact): alpha = 1 gives w = (1, -1, 0, 0, ...), the backward difference
//    (x_n - x_{n-1})/h; alpha = -1 gives w_j = 1 for all j, the right-endpoint rectangle rule
//    h sum_j x_{n-j} (with short memory: the integral over a sliding window of L samples).
//
// 2. Oustaloup's recursive approximation of s^alpha over a band [omega_b, omega_h] by 2N+1
//    real zero/pole pairs (Oustaloup, Levron, Mathieu & Nanot, IEEE Trans. Circuits Syst. I
//    47(1), 2000; formula as in Monje et al., "Fractional-order Systems and Controls", 2010,
//    Ch. 12, and FOMCON's oustafod), and the refined ("modified") filter of Xue, Zhao & Chen (2006), "A modified
//    approximation method of fractional order system", IEEE ICMA, as implemented in Xue's FOTF
//    and Tepljakov's FOMCON toolboxes (`new_fod`). Realised as a continuous state-space system
//    (a cascade of first-order sections, see `realize`) and discretised at a sample time Ts
//    (zero-order hold by default, see `discretize`).
#pragma once

#include "cdcr/eigen_abi.hpp"  // the Eigen configuration check (before any other Eigen header)
#include <Eigen/Core>
#include <complex>
#include <unsupported/Eigen/FFT>
#include <string>
#include <vector>

namespace cdcr {

// =====================================================================================
// Grunwald-Letnikov
// =====================================================================================

/// Immutable description of a GL operator: order, step, memory, the precomputed weights and
/// the spectra of the weight bands that the fast evaluation convolves with.
class GrunwaldLetnikov {
 public:
  static constexpr int kMaxMemory = 10'000'000;  ///< largest memory accepted [samples]
  /// Lags summed directly at every step [samples]; longer lags go by FFT in bands
  /// [s, 2s), s = kDirectLags 2^k. A power of 2, chosen by cdcr_bench_fractional (a smaller
  /// value moves work into more, smaller FFTs; a larger one lengthens the direct sum).
  static constexpr int kDirectLags = 128;

  /// alpha in (-2, 2) without 0 [-]; h > 0 [s]; memory L in [1, kMaxMemory] [samples].
  /// Throws InvalidParameter (a std::invalid_argument) naming the bad field and its value.
  GrunwaldLetnikov(double alpha, double h, int memory);

  double alpha() const { return alpha_; }  ///< order alpha [-] (< 0: integral of order -alpha)
  double h() const { return h_; }          ///< sampling step [s]
  int memory() const { return memory_; }   ///< L: number of samples in the sum [samples]
  double scale() const { return scale_; }  ///< h^-alpha [s^-alpha]
  /// w_j, j = 0..L-1 [-]. Exact for alpha = +-1: (1, -1, 0, ...) and (1, 1, 1, ...).
  const std::vector<double>& weights() const { return weights_; }
  /// Lags summed directly, min(L, kDirectLags) [samples].
  int directLags() const { return direct_; }
  /// Number of FFT bands: band k covers the lags [s_k, min(2 s_k, L)), s_k = kDirectLags 2^k.
  int bands() const { return static_cast<int>(spectra_.size()); }

 private:
  friend struct GrunwaldLetnikovState;
  friend double step(const GrunwaldLetnikov&, struct GrunwaldLetnikovState&, double);
  double alpha_, h_, scale_;
  int memory_, direct_ = 0;
  std::vector<double> weights_;
  /// Band k: the real FFT of length 2 s_k of (w_{s_k}, ..., w_{min(2 s_k, L) - 1}, 0, ...),
  /// divided by 2 s_k (the inverse transform's normalisation): s_k + 1 bins.
  std::vector<std::vector<std::complex<double>>> spectra_;
};

/// One run's memory of a GL operator. Build it from the operator it will be used with; a
/// state may be reused for a new run after reset(). Copyable; not shared between threads.
struct GrunwaldLetnikovState {
  explicit GrunwaldLetnikovState(const GrunwaldLetnikov& op);
  /// Forgets the history (as if every earlier sample were 0) and the step count.
  void reset();

  int memory = 0;  ///< L of the operator the state was built for [samples]
  /// The last directLags() samples stored twice, at i and i + D, so they are always
  /// contiguous: recent[head + j] = x_{n-j}, j = 0..D-1 [signal units]. Size 2D.
  std::vector<double> recent;
  int head = 0;    ///< position of the newest sample in `recent`, in [0, D)
  long steps = 0;  ///< samples taken since construction or reset(); the sum is the exact
                   ///< (full-memory) GL sum while steps <= L
  /// With FFT bands: the last 2 s_max samples, x_m at past[m mod 2 s_max] (s_max = the largest
  /// band's start), and the FFT part of the coming outputs y_n, n = steps .. steps + s_max - 1,
  /// as far as it is summed yet, at pending[n mod s_max] [signal units]. Empty without bands.
  std::vector<double> past, pending;
  std::vector<double> block;                   ///< scratch: one band's input segment, then its output
  std::vector<std::complex<double>> spectrum;  ///< scratch: the segment's spectrum
  Eigen::FFT<double> fft;                      ///< FFT plans, made for every band length at construction
};

/// Takes the sample x(t_n), returns h^-alpha sum_{j=0}^{L-1} w_j x(t_{n-j}) [x units s^-alpha].
/// Amortised O(kDirectLags + log^2 L) per step (docs/fractional.md); every s_k-th step also
/// does band k's FFTs, so single steps vary in cost. Allocates nothing. Throws
/// std::invalid_argument if `state` was built for an operator of another memory length.
double step(const GrunwaldLetnikov& op, GrunwaldLetnikovState& state, double x);

// =====================================================================================
// Oustaloup
// =====================================================================================

enum class OustaloupVariant {
  Classic,  ///< Oustaloup et al. (2000): K prod (s + w'_k)/(s + w_k)
  Refined,  ///< Xue, Zhao & Chen (2006): extra second-order factor with weights b, d
};

/// "classic" / "refined" <-> enum; parseOustaloupVariant throws std::invalid_argument.
std::string toString(OustaloupVariant v);
OustaloupVariant parseOustaloupVariant(const std::string& name);

/// Band, order and variant of an Oustaloup approximation.
///
/// Defaults, chosen for this robot (docs/errata.md, 10): its closed loops reach thousands of rad/s
/// (module 2's PID pole near -4.5e3 s^-1, OPID near -2.2e4 s^-1, the FOPID's module-2
/// crossover a few 1e3 rad/s) and its slowest controller action, the integral, has a time
/// constant near 20 s (0.05 rad/s). The approximation is accurate only about two decades inside
/// its band (the error near an edge does not fall with N), so the band is [1e-3, 1e6] rad/s.
/// Measured for the classic filter with N = 5 (11 pairs over 9 decades), |alpha| < 1:
///     [0.1, 1e4] rad/s (2 decades inside)   <= 0.70 deg, <= 0.092 dB
///     [0.05, 1e4] rad/s                     <= 1.2 deg (at 0.05 rad/s)
///     [1e-2, 1e5] rad/s (1 decade inside)   <= 5.4 deg
///     the edge decades                      up to 43 deg and 2.8 dB (alpha = 0.95)
/// and for 1 < |alpha| < 2 (band-limited integer part) <= 1.02 deg, 0.092 dB on [0.1, 1e4] rad/s.
/// The band [1e-3, 1e5] would give the 0.7 deg only up to 1e3 rad/s (4 deg at 1e4 rad/s).
/// Cost of the wide band: the fastest pole is near 8e5 s^-1, which makes a continuous-time
/// simulation stiff (use an implicit integrator, or the sampled filter, which is exact and
/// stable at any Ts with the zero-order hold).
struct OustaloupOptions {
  double omega_b = 1e-3;  ///< lower band edge [rad/s]
  double omega_h = 1e6;   ///< upper band edge [rad/s]
  int order = 5;          ///< N: the fractional part uses 2N+1 zero/pole pairs [-]
  OustaloupVariant variant = OustaloupVariant::Classic;
  double b = 10.0;  ///< refined variant's weight b (Xue et al. 2006 recommend 10) [-]
  double d = 9.0;   ///< refined variant's weight d (Xue et al. 2006 recommend 9) [-]
  /// Throws InvalidParameter naming the bad option and its value.
  void validate() const;
};

/// One first-order factor of the zero-pole form, in corner frequencies [rad/s]:
/// (s + zero)/(s + pole) if has_zero, else pole/(s + pole) (unit DC gain; zero is unused).
struct FirstOrderFactor {
  double zero = 0.0;  ///< the factor's zero is at s = -zero (may be 0: a zero at the origin) [rad/s]
  double pole = 0.0;  ///< the factor's pole is at s = -pole, pole > 0 [rad/s]
  bool has_zero = true;
};

/// Immutable description of an Oustaloup approximation G(s) ~ s^alpha:
///     G(s) = gain * prod_k factor_k(s).
///
/// Integer part. For |alpha| < 1 the whole order is approximated at once. For 1 <= |alpha| < 2,
/// s^alpha = s^n s^gamma with n = sign(alpha) and gamma = alpha - n in (-1, 1); s^n is realised
/// band-limited on the same band, as the classic formula gives it at order +-1 (its product
/// telescopes to one pair):
///     s      ~ omega_h (s + omega_b)/(s + omega_h)       (lead: proper, unlike s),
///     s^-1   ~ (s + omega_h)/(omega_h (s + omega_b))     (lag: finite DC gain 1/omega_b,
///                                                          like every Oustaloup integral),
/// so the whole filter is proper, stable and has only negative real poles. A controller that
/// needs a true integrator (pole at 0) adds it outside this filter.
///
/// Fractional part s^gamma, classic (Oustaloup et al. 2000; k = -N..N, r = omega_h/omega_b):
///     K = omega_h^gamma,  w'_k = omega_b r^((k + N + 1/2 - gamma/2)/(2N+1)),
///     w_k = omega_b r^((k + N + 1/2 + gamma/2)/(2N+1)),  G = K prod (s + w'_k)/(s + w_k).
/// Refined, for gamma in (0, 1) (Xue et al. 2006; FOMCON new_fod):
///     G = (d omega_h/b)^gamma (d s^2 + b omega_h s)/(d(1-gamma) s^2 + b omega_h s + d gamma)
///         prod (s + w'_k)/(s + w_k)    (same w'_k, w_k).
///   It corrects the high edge (phase error there falls from ~35 to ~5 deg for gamma = 0.78)
///   at the price of a mid-band gain offset of (d/b)^gamma (-0.92 gamma dB with b = 10, d = 9)
///   and a zero at s = 0 (a washout below ~d gamma/(b omega_h) rad/s).
///   For gamma in (-1, 0) it is used as s^gamma = s^-1 s^(gamma+1), the 1/s cancelling the
///   refined filter's zero at the origin exactly (as FOMCON's oustapid builds I^lambda): below
///   the band such an integral keeps falling at -20 dB/decade (integral action down to the slow
///   pole ~d(1-lambda)/(b omega_h)) instead of levelling off at omega_b^-lambda; near the low
///   edge its phase error is then about (1 - lambda) 90 deg instead of lambda 90 deg (smaller
///   than the classic one for lambda > 1/2, larger for lambda < 1/2).
///   The refined variant needs real poles: b omega_h >= 2 d sqrt(g (1-g)), g the order it is
///   built for; with b = 10, d = 9 any omega_h >= 0.9 rad/s does.
///   Measured with the defaults: on the edge decade [omega_h/10, omega_h] the phase error is
///   2.8 to 50 times smaller than the classic filter's (e.g. 4.8 vs 32 deg for gamma = 0.712),
///   inside the band the magnitude error is the (d/b)^g offset (0.06 to 0.9 dB).
class Oustaloup {
 public:
  /// alpha in (-2, 2) without 0. Throws InvalidParameter naming the bad field and value.
  explicit Oustaloup(double alpha, const OustaloupOptions& options = {});

  double alpha() const { return alpha_; }  ///< order approximated [-]
  const OustaloupOptions& options() const { return options_; }
  int integerPart() const { return integer_part_; }           ///< n in {-1, 0, 1} [-]
  double fractionalPart() const { return fractional_part_; }  ///< gamma = alpha - n [-]
  double gain() const { return gain_; }                       ///< overall gain of the zero-pole form [s^alpha]
  const std::vector<FirstOrderFactor>& factors() const { return factors_; }
  int states() const { return static_cast<int>(factors_.size()); }  ///< realisation order

 private:
  double alpha_;
  OustaloupOptions options_;
  int integer_part_ = 0;
  double fractional_part_ = 0.0;
  double gain_ = 1.0;
  std::vector<FirstOrderFactor> factors_;
};

/// (j omega)^alpha = omega^alpha exp(j alpha pi/2), the operator being approximated.
std::complex<double> idealFractionalResponse(double alpha, double omega);

/// G(j omega) of the zero-pole form, omega >= 0 [rad/s].
std::complex<double> frequencyResponse(const Oustaloup& filter, double omega);

// =====================================================================================
// State-space realisations
// =====================================================================================

/// Continuous-time single-input single-output system x' = A x + B u, y = C x + D u.
struct StateSpace {
  Eigen::MatrixXd A;     ///< n x n [1/s]
  Eigen::VectorXd B;     ///< n [1/s]
  Eigen::RowVectorXd C;  ///< n [output units / state units]
  double D = 0.0;        ///< direct feedthrough [output units / input units]
  int states() const { return static_cast<int>(A.rows()); }
  /// Throws std::invalid_argument if the sizes disagree or an entry is not finite.
  void validate() const;
};

/// Cascade realisation of the Oustaloup filter, one state per factor, factor k fed by the
/// output of factor k-1. State k is the factor's input filtered by g_k/(s + p_k),
/// g_k = max(p_k, z_k): for a lead factor (z < p) the input low-passed with unit DC gain, for a
/// lag factor (z > p) with the lag's own DC gain z/p, so that each state is of the size of the
/// signal it stands for (none scaled by 1/pole, which would span 9 decades), and the factor's
/// output is in_k + ((z_k - p_k)/g_k) x_k, a coefficient of magnitude < 1 (p/(s + p) alone:
/// output x_k). Factors are ordered by decreasing g, which bounds every coupling A(k, j) by g_k.
/// A is lower triangular with -p_k on its diagonal: the poles are exactly those of the
/// zero-pole form, whatever the band's width. (A companion/polynomial form would need
/// coefficients spanning ~100 decades; a diagonal form needs residues that blow up when two
/// poles nearly coincide, as they do for |alpha| near 2.) The gain sits in C and D.
/// Accuracy: with a feedthrough D = G(inf), the small low-frequency gain of a derivative is
/// computed as D u + C x, a difference, so its relative error at w is about eps |D|/|G(jw)|,
/// eps (omega_h/w)^alpha; measured at omega_b with the default band: 5e-10 for alpha = 0.712,
/// 3e-8 for alpha = 1, 3e-3 for alpha = 1.5 (narrow the band for orders near 2). This holds
/// for any realisation with D != 0, not for the zero-pole product; integrals are not affected.
StateSpace realize(const Oustaloup& filter);

/// C (j omega I - A)^-1 B + D, omega >= 0 [rad/s]. Allocates (analysis and tests only).
std::complex<double> frequencyResponse(const StateSpace& system, double omega);

enum class Discretization {
  ZeroOrderHold,  ///< exact for a piecewise-constant input (step invariant), via exp([A B; 0 0] Ts)
  Tustin,         ///< bilinear s = c (z - 1)/(z + 1), c = 2/Ts or prewarped
};

/// Default zero-order hold: a sampled controller holds its input over each period, for which it
/// is exact; it maps every pole p to exp(-p Ts) in (0, 1), stable and non-oscillating at any Ts,
/// even for poles far above the Nyquist frequency (the default band ends at 1e6 rad/s, while
/// Ts = 1 ms gives pi/Ts = 3.1e3 rad/s). Tustin maps such a pole to z = (2 - p Ts)/(2 + p Ts),
/// close to -1: a sign-alternating ringing mode (z = -0.995 for p = 8e5 s^-1 at 1 ms). Tustin is
/// offered for comparison with MATLAB's c2d(..., 'tustin'), and when omega_h is below pi/Ts.
struct DiscretizationOptions {
  Discretization method = Discretization::ZeroOrderHold;
  /// Tustin only: frequency at which the discrete response equals the continuous one exactly
  /// (c = prewarp / tan(prewarp Ts/2)); 0 = no prewarping (c = 2/Ts). In [0, pi/Ts) [rad/s].
  double prewarp = 0.0;
};

/// Immutable discrete-time system x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k].
struct DiscreteStateSpace {
  /// n x n [-]; row major, the order in which step() reads it.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> A;
  Eigen::VectorXd B;     ///< n [state units / input units]
  Eigen::RowVectorXd C;  ///< n
  double D = 0.0;
  double Ts = 0.0;  ///< sample time [s]
  /// A is lower triangular (set by discretize when the continuous A is, as the Oustaloup
  /// cascade's is: exp(A Ts) and the bilinear map keep the structure); step() then skips the
  /// upper part.
  bool lower_triangular = false;
  int states() const { return static_cast<int>(A.rows()); }
};

/// Discretises a continuous system at sample time Ts > 0 [s]. Throws InvalidParameter naming
/// Ts or prewarp if out of range, std::invalid_argument if `system` is malformed.
DiscreteStateSpace discretize(const StateSpace& system, double Ts, const DiscretizationOptions& options = {});

/// H(exp(j omega Ts)) = C (z I - A)^-1 B + D, omega in [0, pi/Ts] [rad/s]. Allocates.
std::complex<double> frequencyResponse(const DiscreteStateSpace& system, double omega);

/// One run's state of a discrete system: x (initially 0) and scratch for the update.
struct DiscreteState {
  explicit DiscreteState(const DiscreteStateSpace& system);
  void reset();          ///< x = 0
  Eigen::VectorXd x;     ///< state x[k]
  Eigen::VectorXd next;  ///< scratch: x[k+1] before the swap
};

/// Takes u[k], returns y[k] = C x[k] + D u[k] and advances x to x[k+1]. O(n^2), n(n+1)/2
/// multiply-adds for a lower-triangular A (n = 11 for the default Oustaloup filter, 13 for the
/// refined one), allocates nothing. Throws std::invalid_argument if `state`
/// was built for a system of another size.
double step(const DiscreteStateSpace& system, DiscreteState& state, double u);

}  // namespace cdcr

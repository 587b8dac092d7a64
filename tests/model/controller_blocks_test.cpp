// Controller blocks: each block against its closed form, its state-space form
// against its own step(), anti-windup, the pd block against the listing's arithmetic, Jet
// derivatives against finite differences, the zero-power stability condition.
#include "amcd/model/controller_blocks.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <random>

#include "amcd/model/controller.hpp"

namespace amcd::blocks {
namespace {

using cd = std::complex<double>;
constexpr double kDt = 0.0005;                // the listing's DELT, s
constexpr double kRoundoff = 1e-12;           // relative, for two evaluations of one exact formula
constexpr double kTwoPi = 2.0 * kPi;

BlockDescription lead_lag(double zero, double pole, double gain) {
  BlockDescription b;
  b.kind = BlockKind::kLeadLag;
  b.lead_lag = {zero, pole, gain};
  return b;
}
BlockDescription low_pass(double f, int order, double zeta = 0.5) {
  BlockDescription b;
  b.kind = BlockKind::kLowPass;
  b.low_pass = {f, order, zeta};
  return b;
}
BlockDescription notch(double f0, double width, double depth) {
  BlockDescription b;
  b.kind = BlockKind::kNotch;
  b.notch.frequency = f0;
  b.notch.width = width;
  b.notch.depth = depth;
  return b;
}
BlockDescription scheduled_notch(double harmonic, double width, double depth) {
  BlockDescription b = notch(50.0, width, depth);
  b.notch.centre = NotchCentre::kSpinHarmonic;
  b.notch.harmonic = harmonic;
  return b;
}
BlockDescription pid(double kp, double ki, double kd, AntiWindup aw = AntiWindup::kClamping) {
  BlockDescription b;
  b.kind = BlockKind::kPid;
  b.pid.kp = kp;
  b.pid.ki = ki;
  b.pid.kd = kd;
  b.pid.anti_windup = aw;
  return b;
}
BlockDescription pd(double kp, double kd) {
  BlockDescription b;
  b.kind = BlockKind::kPd;
  b.pd = {kp, kd};
  return b;
}
BlockDescription synchronous(SynchronousTarget target, double harmonic, double gain, double phase) {
  BlockDescription b;
  b.kind = BlockKind::kSynchronous;
  b.synchronous.target = target;
  b.synchronous.harmonic = harmonic;
  b.synchronous.gain = gain;
  b.synchronous.phase = phase;
  b.synchronous.max_amplitude = 1e9;
  return b;
}

// Closed forms of the continuous prototypes at s = j*2*pi*f.
cd prototype_response(const BlockDescription& b, double f, double centre_hz = 0.0) {
  const cd s(0.0, kTwoPi * f);
  switch (b.kind) {
    case BlockKind::kLeadLag:
      return b.lead_lag.gain * (1.0 + s / (kTwoPi * b.lead_lag.zero)) / (1.0 + s / (kTwoPi * b.lead_lag.pole));
    case BlockKind::kLowPass: {
      const double wc = kTwoPi * b.low_pass.frequency;
      if (b.low_pass.order == 1) return 1.0 / (1.0 + s / wc);
      return wc * wc / (s * s + 2.0 * b.low_pass.damping * wc * s + wc * wc);
    }
    case BlockKind::kNotch: {
      const double f0 = centre_hz > 0.0 ? centre_hz : b.notch.frequency;
      const double w0 = kTwoPi * f0, zp = b.notch.width / (2.0 * f0), zz = zp * std::pow(10.0, -b.notch.depth / 20.0);
      return (s * s + 2.0 * zz * w0 * s + w0 * w0) / (s * s + 2.0 * zp * w0 * s + w0 * w0);
    }
    default:
      return 0.0;
  }
}

// The discrete transfer function from the block's coefficients, H(z) at z = exp(j*2*pi*f*dt).
cd coefficient_response(const DiscreteBlock& d, double f) {
  const cd zi = std::exp(cd(0.0, -kTwoPi * f * d.sample_period));  // z^-1
  return (d.b[0] + d.b[1] * zi + d.b[2] * zi * zi) / (1.0 + d.a[0] * zi + d.a[1] * zi * zi);
}

double prewarp_frequency(const BlockDescription& b) {  // Hz
  switch (b.kind) {
    case BlockKind::kLeadLag: return std::sqrt(std::abs(b.lead_lag.zero * b.lead_lag.pole));
    case BlockKind::kLowPass: return b.low_pass.frequency;
    case BlockKind::kNotch: return b.notch.frequency;
    default: return 0.0;
  }
}

// The bilinear map's warping: the discrete response at f is the prototype's at f_a.
double warped(double f, double prewarp_hz, double dt) {
  const double w = kTwoPi * prewarp_hz;
  const double k = w / std::tan(w * dt / 2.0);
  return k * std::tan(kPi * f * dt) / kTwoPi;
}

void expect_close(cd a, cd b, double tol, const std::string& what) {
  EXPECT_LE(std::abs(a - b), tol * std::max(1.0, std::abs(b))) << what << ": " << a << " vs " << b;
}

std::vector<BlockDescription> filters() {
  return {lead_lag(20.0, 200.0, 1.5), lead_lag(300.0, 30.0, 0.7), lead_lag(-40.0, 120.0, 2.0),
          low_pass(150.0, 1),         low_pass(250.0, 2, 0.3),    low_pass(800.0, 2, 0.9),
          notch(30.0, 6.0, 40.0),     notch(600.0, 50.0, 12.0),   notch(120.0, 10.0, INFINITY)};
}

TEST(ControllerBlocks, TustinWithPrewarpingMatchesThePrototypeAtThePrewarpFrequency) {
  for (const BlockDescription& b : filters()) {
    const DiscreteBlock d = discretize(b, kDt);
    const double fw = prewarp_frequency(b);
    const std::string what = std::string(block_kind_name(b.kind)) + " at " + std::to_string(fw) + " Hz";
    expect_close(coefficient_response(d, fw), prototype_response(b, fw), kRoundoff, what);
    // The state-space form gives the same response as the coefficients.
    expect_close(frequency_response(discrete_state_space(d), fw), prototype_response(b, fw), kRoundoff, what);
    // And the continuous prototype's state space the closed form.
    expect_close(frequency_response(continuous_state_space(b), fw), prototype_response(b, fw), kRoundoff,
                 what + " (continuous)");
  }
}

TEST(ControllerBlocks, TustinElsewhereFollowsTheBilinearWarpingFormula) {
  for (const BlockDescription& b : filters()) {
    const DiscreteBlock d = discretize(b, kDt);
    const double fw = prewarp_frequency(b);
    for (double f : {0.0, 1.0, 7.5, 55.0, 310.0, 720.0, 990.0}) {
      const std::string what = std::string(block_kind_name(b.kind)) + " at " + std::to_string(f) + " Hz";
      expect_close(coefficient_response(d, f), prototype_response(b, warped(f, fw, kDt)), kRoundoff, what);
      expect_close(frequency_response(continuous_state_space(b), f), prototype_response(b, f), kRoundoff, what);
    }
  }
}

TEST(ControllerBlocks, NotchDepthAndCentreAreExact) {
  const BlockDescription b = notch(45.0, 8.0, 30.0);
  const DiscreteBlock d = discretize(b, kDt);
  EXPECT_NEAR(20.0 * std::log10(std::abs(coefficient_response(d, 45.0))), -30.0, 1e-9);
  EXPECT_NEAR(std::abs(coefficient_response(d, 0.0)), 1.0, 1e-12);     // unit gain at DC
  EXPECT_NEAR(std::abs(coefficient_response(d, 1000.0)), 1.0, 1e-12);  // and at Nyquist
  // The scheduled notch at spin Omega puts the same depth exactly at n*Omega.
  BlockDescription s = scheduled_notch(2.0, 8.0, 30.0);
  const double spin = kTwoPi * 700.0 / 60.0;  // 700 rpm, rad/s
  const SisoStateSpace g = discrete_state_space(discretize(s, kDt), spin);
  EXPECT_NEAR(20.0 * std::log10(std::abs(frequency_response(g, 2.0 * 700.0 / 60.0))), -30.0, 1e-9);
}

// Step responses of the first-order Tustin filters: y[k] = H(1) + (b0 - H(1))*p^k, p = -a1.
TEST(ControllerBlocks, FirstOrderStepResponseHasItsClosedForm) {
  for (const BlockDescription& b : {lead_lag(20.0, 200.0, 1.5), lead_lag(300.0, 30.0, 0.7), low_pass(150.0, 1)}) {
    const DiscreteBlock d = discretize(b, kDt);
    const double dc = b.kind == BlockKind::kLeadLag ? b.lead_lag.gain : 1.0;
    // The bilinear map keeps the DC gain and maps the pole s = -wp to p = (K - wp)/(K + wp).
    const double wp = kTwoPi * (b.kind == BlockKind::kLeadLag ? b.lead_lag.pole : b.low_pass.frequency);
    const double k = kTwoPi * prewarp_frequency(b) / std::tan(kTwoPi * prewarp_frequency(b) * kDt / 2.0);
    const double p = (k - wp) / (k + wp);
    // b0 = H(z -> inf) = the prototype at s = K.
    const double b0 = b.kind == BlockKind::kLeadLag ? dc * (1.0 + k / (kTwoPi * b.lead_lag.zero)) / (1.0 + k / wp)
                                                    : 1.0 / (1.0 + k / wp);
    BlockState<double> s;
    BlockInputs<double> in;
    for (int n = 0; n < 200; ++n) {
      const double y = block_step(d, s, 1.0, in);
      EXPECT_NEAR(y, dc + (b0 - dc) * std::pow(p, n), 1e-12) << block_kind_name(b.kind) << " sample " << n;
    }
  }
  // Second order and the notch settle to their DC gain 1.
  for (const BlockDescription& b : {low_pass(250.0, 2, 0.3), notch(30.0, 6.0, 40.0)}) {
    const DiscreteBlock d = discretize(b, kDt);
    BlockState<double> s;
    BlockInputs<double> in;
    double y = 0.0;
    for (int n = 0; n < 20000; ++n) y = block_step(d, s, 1.0, in);
    EXPECT_NEAR(y, 1.0, 1e-9) << block_kind_name(b.kind);
  }
}

// One sample of a discrete state-space form: returns y = C x + D u and advances x to A x + B u.
double state_space_step(const SisoStateSpace& g, std::vector<double>& x, double u) {
  double y = g.d * u;
  for (int i = 0; i < g.states; ++i) y += g.c[i] * x[i];
  std::vector<double> next(g.states, 0.0);
  for (int i = 0; i < g.states; ++i) {
    next[i] = g.b[i] * u;
    for (int j = 0; j < g.states; ++j) next[i] += g.a[i * g.states + j] * x[j];
  }
  x = next;
  return y;
}

// Simulates the block's step() and its discrete state-space form side by side.
void expect_state_space_matches_step(const BlockDescription& b, double spin_rate, const std::string& what) {
  const DiscreteBlock d = discretize(b, kDt);
  const SisoStateSpace g = discrete_state_space(d, spin_rate);
  ASSERT_EQ(g.sample_period, kDt);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1e-3);
  BlockState<double> s;
  BlockInputs<double> in;
  in.spin_rate = spin_rate;
  std::vector<double> x(g.states, 0.0);
  double largest = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double u = noise(rng) + 2e-4 * std::sin(0.01 * k);
    in.rim_angle = spin_rate * kDt * k;
    const double y_step = block_step(d, s, u, in);
    const double y = state_space_step(g, x, u);
    largest = std::max(largest, std::abs(y_step));
    ASSERT_NEAR(y, y_step, 1e-9 * std::max(1.0, largest)) << what << " sample " << k;
  }
}

TEST(ControllerBlocks, StateSpaceFormReproducesStep) {
  for (const BlockDescription& b : filters()) expect_state_space_matches_step(b, 0.0, block_kind_name(b.kind));
  expect_state_space_matches_step(pd(5965.0, 20.2), 0.0, "pd");
  expect_state_space_matches_step(pid(5965.0, 3.0e4, 20.2), 0.0, "pid");
  const double spin = kTwoPi * 450.0 / 60.0;
  expect_state_space_matches_step(scheduled_notch(2.0, 4.0, 25.0), spin, "scheduled notch");
  expect_state_space_matches_step(synchronous(SynchronousTarget::kGapError, 2.0, 3.0e4, 0.4), spin,
                                  "synchronous gap_error");
  expect_state_space_matches_step(synchronous(SynchronousTarget::kCurrent, 3.0, 20.0, -0.3), spin,
                                  "synchronous current");
}

TEST(ControllerBlocks, ZeroPowerStateSpaceReproducesStep) {
  BlockDescription b;
  b.kind = BlockKind::kZeroPower;
  b.zero_power = {2e-3, -1.0, 1.0};
  const DiscreteBlock d = discretize(b, kDt);
  const SisoStateSpace g = discrete_state_space(d);
  BlockState<double> s;
  s.x[0] = 0.002;
  double x = 0.002;
  for (int k = 0; k < 100; ++k) {
    const double i = std::sin(0.1 * k);
    const double sp = zero_power_step(d.zero_power, kDt, s, i);
    const double y = g.c[0] * x + g.d * i;
    x = g.a[0] * x + g.b[0] * i;
    EXPECT_NEAR(sp, y, 1e-15);
  }
}

// A loop: notch -> (pd + synchronous in parallel) -> low pass, step() against loop_state_space().
TEST(ControllerBlocks, LoopCompositionStateSpaceReproducesLoopStep) {
  LoopDescription loop;
  loop.blocks = {notch(80.0, 10.0, 20.0), pd(5965.0, 20.2), synchronous(SynchronousTarget::kGapError, 2.0, 1e4, 0.2),
                 low_pass(400.0, 2, 0.7)};
  loop.blocks[2].parallel = true;
  const double spin = kTwoPi * 300.0 / 60.0;
  const DiscreteLoop d = discretize(loop, kDt);
  ASSERT_EQ(d.path_length, 4);
  const SisoStateSpace g = loop_state_space(loop, kDt, spin);
  ASSERT_EQ(g.states, 2 + 1 + 2 + 2);
  ASSERT_EQ(state_count(d), g.states);
  LoopState<double> s;
  BlockInputs<double> in;
  in.spin_rate = spin;
  std::vector<double> x(g.states, 0.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1e-4);
  for (int k = 0; k < 2000; ++k) {
    const double e = noise(rng);
    in.rim_angle = spin * kDt * k;
    const double u = loop_step(d, s, e, in);
    const double y = state_space_step(g, x, e);
    ASSERT_NEAR(u, y, 1e-9 * std::max(1.0, std::abs(u))) << "sample " << k;
  }
  // Its frequency response is the product and sum of the blocks' closed forms.
  const double f = 37.0;
  const cd zi = std::exp(cd(0.0, -kTwoPi * f * kDt));
  const cd pd_response = -5965.0 - 20.2 * (1.0 - zi) / kDt;
  const SisoStateSpace sync = discrete_state_space(discretize(loop.blocks[2], kDt), spin);
  const cd expected = coefficient_response(discretize(loop.blocks[0], kDt), f) *
                      (pd_response + frequency_response(sync, f)) *
                      coefficient_response(discretize(loop.blocks[3], kDt), f);
  expect_close(frequency_response(g, f), expected, 1e-10, "loop");
}

// Continuous compositions with the PD's ideal derivative on either side.
TEST(ControllerBlocks, ContinuousSeriesAndParallelWithDerivativeTerms) {
  const BlockDescription lp = low_pass(100.0, 2, 0.6), ll = lead_lag(10.0, 90.0, 2.0), p = pd(5965.0, 20.2);
  const SisoStateSpace gp = continuous_state_space(p);
  for (double f : {0.5, 13.0, 240.0}) {
    const cd s(0.0, kTwoPi * f);
    const cd pd_response = -5965.0 - 20.2 * s;
    expect_close(frequency_response(series(continuous_state_space(lp), gp), f), prototype_response(lp, f) * pd_response,
                 1e-11, "low_pass then pd");
    expect_close(frequency_response(series(gp, continuous_state_space(ll)), f), prototype_response(ll, f) * pd_response,
                 1e-11, "pd then lead_lag");
    expect_close(frequency_response(parallel(gp, continuous_state_space(ll)), f), prototype_response(ll, f) + pd_response,
                 1e-11, "pd + lead_lag");
  }
  EXPECT_THROW(series(gp, gp), std::invalid_argument);
}

// The synchronous block's continuous prototype and its discrete LTI equivalent agree with the
// closed forms H(s) = mu*(s cos(phi) + w sin(phi))/(s^2 + w^2) and the impulse-response sum.
TEST(ControllerBlocks, SynchronousPrototypeClosedForm) {
  const double spin = kTwoPi * 600.0 / 60.0, mu = 2.0e4, phi = 0.7;
  const BlockDescription b = synchronous(SynchronousTarget::kGapError, 2.0, mu, phi);
  const double w = 2.0 * spin;
  for (double f : {3.0, 55.0, 160.0}) {
    const cd s(0.0, kTwoPi * f);
    expect_close(frequency_response(continuous_state_space(b, spin), f),
                 mu * (s * std::cos(phi) + w * std::sin(phi)) / (s * s + w * w), 1e-12, "prototype");
  }
  // The step's impulse response is mu*dt*cos(a*n - phi), n >= 1.
  const DiscreteBlock d = discretize(b, kDt);
  BlockState<double> st;
  BlockInputs<double> in;
  in.spin_rate = spin;
  for (int n = 0; n < 500; ++n) {
    in.rim_angle = 0.3 + spin * kDt * n;  // any start angle
    const double y = block_step(d, st, n == 0 ? 1.0 : 0.0, in);
    const double expected = n == 0 ? 0.0 : mu * kDt * std::cos(w * kDt * n - phi);
    EXPECT_NEAR(y, expected, 1e-12 * mu * kDt) << "sample " << n;
  }
}

// n x rev gap error: a disturbance d = A cos(n*TH3 + psi) seen through a stiff loop e = d - y/kp
// is nulled by the adaptive feedforward with phase 0, and driven away with phase 180 deg (bounded).
TEST(ControllerBlocks, SynchronousCancelsTheHarmonicOfTheGapError) {
  const double kp = 5965.0, amplitude = 1e-4, spin = kTwoPi * 10.0;
  double final_weight = 0.0;
  auto run = [&](double phase, double bound, double& weight_peak) {
    BlockDescription b = synchronous(SynchronousTarget::kGapError, 2.0, 1.0e5, phase);
    b.synchronous.max_amplitude = bound;
    const DiscreteBlock d = discretize(b, kDt);
    BlockState<double> s;
    BlockInputs<double> in;
    in.spin_rate = spin;
    double y = 0.0, late_peak = 0.0;
    weight_peak = 0.0;
    for (int k = 0; k < 8000; ++k) {
      in.rim_angle = spin * kDt * k;
      const double e = amplitude * std::cos(2.0 * in.rim_angle + 0.9) - y / kp;
      y = block_step(d, s, e, in);
      weight_peak = std::max({weight_peak, std::abs(s.x[0]), std::abs(s.x[1])});
      final_weight = std::hypot(s.x[0], s.x[1]);
      if (k >= 7000) late_peak = std::max(late_peak, std::abs(e));
    }
    return late_peak;
  };
  double weights;
  EXPECT_LT(run(0.0, 1e9, weights), 1e-3 * amplitude);
  EXPECT_NEAR(final_weight, kp * amplitude, 1e-3 * kp * amplitude);  // the weights hold the cancelling current
  EXPECT_GT(run(kPi, 2.0, weights), amplitude);                 // wrong phase: it amplifies
  EXPECT_LE(weights, 2.0);                                      // but the weights stay bounded
}

// n x rev current (generalized notch on the sensor path): the block's output carries no n x rev.
TEST(ControllerBlocks, SynchronousRemovesTheHarmonicFromTheControllerInput) {
  const double spin = kTwoPi * 8.0, amplitude = 2e-4;
  const DiscreteBlock d = discretize(synchronous(SynchronousTarget::kCurrent, 3.0, 50.0, 0.0), kDt);
  BlockState<double> s;
  BlockInputs<double> in;
  in.spin_rate = spin;
  double c = 0.0, sn = 0.0;
  const int samples = 20000, window = 5000;  // the window spans 5000*dt*24 Hz = 60 periods
  for (int k = 0; k < samples; ++k) {
    in.rim_angle = spin * kDt * k;
    const double y = block_step(d, s, 1e-4 + amplitude * std::sin(3.0 * in.rim_angle + 0.4), in);
    if (k >= samples - window) {
      c += y * std::cos(3.0 * in.rim_angle) * 2.0 / window;
      sn += y * std::sin(3.0 * in.rim_angle) * 2.0 / window;
    }
  }
  EXPECT_LT(std::hypot(c, sn), 1e-3 * amplitude);
}

TEST(ControllerBlocks, AntiWindupKeepsTheCommandInsideTheLimits) {
  for (AntiWindup aw : {AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    const DiscreteBlock d = discretize(pid(5965.0, 2.0e5, 20.2, aw), kDt);
    BlockState<double> s;
    BlockInputs<double> in;
    in.command_min = -13.33;
    in.command_max = 13.33;
    // A large error held for 0.5 s saturates the command; the integral must not wind up.
    double u = 0.0;
    for (int k = 0; k < 1000; ++k) {
      u = block_step(d, s, -0.01, in);
      ASSERT_GE(u, in.command_min);
      ASSERT_LE(u, in.command_max);
    }
    EXPECT_EQ(u, in.command_max);
    // The integral is held near the limit, not at 1000 samples of -ki*dt*e.
    EXPECT_LT(std::abs(s.x[1]), 2.0 * 13.33 + 5965.0 * 0.01) << (aw == AntiWindup::kClamping ? "clamping" : "back");
    // When the error reverses the command leaves the limit at once (a wound-up integral would hold it).
    int samples_at_limit = 0;
    for (int k = 0; k < 200; ++k) {
      u = block_step(d, s, 1e-3, in);
      ASSERT_GE(u, in.command_min);
      ASSERT_LE(u, in.command_max);
      if (u == in.command_max) ++samples_at_limit;
    }
    EXPECT_LE(samples_at_limit, 1);
    // The supply's headroom narrows the range from one sample to the next.
    in.command_max = 2.0;
    in.command_min = -2.0;
    for (int k = 0; k < 50; ++k) {
      u = block_step(d, s, k % 2 ? 0.02 : -0.02, in);
      ASSERT_GE(u, -2.0);
      ASSERT_LE(u, 2.0);
    }
  }
}

// The pd block is the listing's controller arithmetic, bit for bit; so is a pid with ki = 0.
TEST(ControllerBlocks, PdIsTheListingControllerBitForBit) {
  ControllerParameters c;
  ControllerMemory memory;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> gap(-2e-5, 2e-5);
  std::array<BlockState<double>, 6> pd_state{}, pid_state{};
  const DiscreteBlock axial_pd = discretize(pd(c.axial_position_gain, c.axial_rate_gain), kDt);
  const DiscreteBlock radial_pd = discretize(pd(c.radial_position_gain, c.radial_rate_gain), kDt);
  const DiscreteBlock axial_pid = discretize(pid(c.axial_position_gain, 0.0, c.axial_rate_gain), kDt);
  const DiscreteBlock radial_pid = discretize(pid(c.radial_position_gain, 0.0, c.radial_rate_gain), kDt);
  BlockInputs<double> in;
  for (int k = 0; k < 500; ++k) {
    Gaps<double> g{};
    for (int st = 0; st < 3; ++st) {
      g.axial[st] = c.set_point[st] + gap(rng);
      g.radial[st] = gap(rng);
    }
    const ControllerOutput out = controller_sample(c, kDt, g, memory);
    ASSERT_LT(out.supply_current, c.supply_current_limit);  // no limit acted
    for (int ch = 0; ch < 6; ++ch) {
      const double error = ch < 3 ? g.axial[ch] - c.set_point[ch] : g.radial[ch - 3];
      const double u = block_step(ch < 3 ? axial_pd : radial_pd, pd_state[ch], error, in);
      const double v = block_step(ch < 3 ? axial_pid : radial_pid, pid_state[ch], error, in);
      ASSERT_EQ(u, out.current[ch]) << "channel " << ch << " sample " << k;
      ASSERT_EQ(v, out.current[ch]) << "pid channel " << ch << " sample " << k;
      ASSERT_EQ(pd_state[ch].x[0], memory.previous_error[ch]);
    }
  }
}

// Jet derivatives of step() against central differences, for every block and input.
template <class Step>
void expect_jet_matches_differences(Step step, const std::array<double, 5>& point, const std::string& what) {
  using J = ceres::Jet<double, 5>;
  std::array<J, 5> v;
  for (int i = 0; i < 5; ++i) v[i] = J(point[i], i);
  const std::array<J, 3> jet = step(v);
  for (int i = 0; i < 5; ++i) {
    const double h = 1e-6 * std::max(1e-3, std::abs(point[i]));
    std::array<double, 5> up = point, down = point;
    up[i] += h;
    down[i] -= h;
    const std::array<double, 3> fu = step(up), fd = step(down);
    for (int o = 0; o < 3; ++o) {
      const double fdiff = (fu[o] - fd[o]) / (2.0 * h);
      EXPECT_NEAR(jet[o].v[i], fdiff, 1e-6 * std::max(1.0, std::abs(fdiff)))
          << what << ": d output " << o << " / d input " << i;
    }
  }
}

TEST(ControllerBlocks, JetDerivativesOfStepMatchFiniteDifferences) {
  // Inputs: u, x0, x1, spin rate (rad/s), rim angle (rad); outputs: y, x0+, x1+.
  std::vector<std::pair<BlockDescription, std::string>> cases;
  for (const BlockDescription& b : filters()) cases.emplace_back(b, block_kind_name(b.kind));
  cases.emplace_back(pd(5965.0, 20.2), "pd");
  cases.emplace_back(pid(5965.0, 3e4, 20.2), "pid clamping");
  cases.emplace_back(pid(5965.0, 3e4, 20.2, AntiWindup::kBackCalculation), "pid back-calculation");
  cases.emplace_back(scheduled_notch(2.0, 5.0, 30.0), "scheduled notch");
  cases.emplace_back(synchronous(SynchronousTarget::kGapError, 2.0, 2e4, 0.3), "synchronous gap_error");
  cases.emplace_back(synchronous(SynchronousTarget::kCurrent, 3.0, 40.0, 0.3), "synchronous current");
  for (const auto& [b, name] : cases) {
    const DiscreteBlock d = discretize(b, kDt);
    auto step = [&d](const auto& v) {
      using T = std::decay_t<decltype(v[0])>;
      BlockState<T> s;
      s.x = {v[1], v[2]};
      BlockInputs<T> in;
      in.spin_rate = v[3];
      in.rim_angle = v[4];
      in.command_min = T(-13.33);
      in.command_max = T(13.33);
      const T y = block_step(d, s, v[0], in);
      return std::array<T, 3>{y, s.x[0], s.x[1]};
    };
    // Inside the limits, and (pid) with the output held at a limit.
    expect_jet_matches_differences(step, {3e-4, 1e-4, 0.5, 60.0, 0.8}, name);
    expect_jet_matches_differences(step, {-2e-3, 1e-3, 2.0, 90.0, 2.1}, name + " (pid saturated)");
  }
  BlockDescription zp;
  zp.kind = BlockKind::kZeroPower;
  zp.zero_power = {1e-3, 0.0, 0.01};
  auto zero_power = [&zp](const auto& v) {
    using T = std::decay_t<decltype(v[0])>;
    BlockState<T> s;
    s.x = {v[1], v[2]};
    const T sp = zero_power_step(zp.zero_power, kDt, s, v[0]);
    return std::array<T, 3>{sp, s.x[0], s.x[1]};
  };
  expect_jet_matches_differences(zero_power, {2.0, 0.004, 0.0, 0.0, 0.0}, "zero_power");
}

// The zero-power stability condition against the eigenvalues of the closed loop, states
// (x, x', set point): m x'' = kg x + ki i, sp' = gain i, and the PD on the error e = x - sp as the
// simulator's (its rate term sees sp move): i = -kp e - kd (x' - sp') = -(kp e + kd x')/(1 - kd gain).
double largest_real_part(double m, double kg, double ki, double kp, double kd, double gain) {
  const double beta = 1.0 / (1.0 - kd * gain);
  Eigen::Matrix3d a;
  a << 0.0, 1.0, 0.0,                                                       //
      (kg - ki * beta * kp) / m, -ki * beta * kd / m, ki * beta * kp / m,   //
      -gain * beta * kp, -gain * beta * kd, gain * beta * kp;
  return a.eigenvalues().real().maxCoeff();
}

TEST(ControllerBlocks, ZeroPowerStabilityConditionMatchesTheEigenvalues) {
  // The listing's axial station (the listing's figures): kg = 388 lb/in, ki = 2.93 lb/A, m = M/3.
  const double m = 1.54 / 3.0, kg = 388.0 * 12.0, ki = 2.93, kp = 5965.0, kd = 20.2;
  const double limit = zero_power_gain_limit(m, kg, ki, kp, kd);
  EXPECT_NEAR(limit, kd * (ki * kp - kg) / (m * kp * kp - kg * kd * kd), 1e-15);  // the Routh condition binds here
  EXPECT_GT(limit, 0.0);
  EXPECT_LT(largest_real_part(m, kg, ki, kp, kd, 0.99 * limit), 0.0);
  EXPECT_GT(largest_real_part(m, kg, ki, kp, kd, 1.01 * limit), 0.0);
  EXPECT_LT(largest_real_part(m, kg, ki, kp, kd, 0.1 * limit), 0.0);
  EXPECT_EQ(zero_power_gain_limit(m, 0.0, ki, kp, kd), 0.0);     // no bias: no zero-power gap
  EXPECT_EQ(zero_power_gain_limit(m, kg, ki, 100.0, kd), 0.0);  // PD loop itself unstable
}

// A station on its magnets: force kg*(x - x0) + ki*i about the zero-power gap x0; the PD and the
// zero-power block, run at dt, move the set point to x0 and the current to zero, inside the range.
TEST(ControllerBlocks, ZeroPowerLoopFindsTheZeroPowerGap) {
  const double m = 1.54 / 3.0, kg = 388.0 * 12.0, ki = 2.93, kp = 5965.0, kd = 20.2;
  const double x0 = 0.0465 / 12.0, start = 0.025 / 12.0;
  const double limit = zero_power_gain_limit(m, kg, ki, kp, kd);
  auto run = [&](double set_point_max, double& current) {
    BlockDescription z;
    z.kind = BlockKind::kZeroPower;
    z.zero_power = {0.2 * limit, 0.0, set_point_max};
    const DiscreteBlock zp = discretize(z, kDt);
    const DiscreteBlock ctrl = discretize(pd(kp, kd), kDt);
    BlockState<double> zs, cs;
    zs.x[0] = start;
    // Start at the PD's own equilibrium for the set point `start`.
    double x = (ki * kp * start - kg * x0) / (ki * kp - kg), v = 0.0;
    cs.x[0] = x - start;
    BlockInputs<double> in;
    const int sub = 20;
    for (int k = 0; k < static_cast<int>(20.0 / kDt); ++k) {
      current = block_step(ctrl, cs, x - zs.x[0], in);
      zero_power_step(zp.zero_power, kDt, zs, current);
      for (int j = 0; j < sub; ++j) {  // semi-implicit Euler, currents held
        v += (kg * (x - x0) + ki * current) / m * (kDt / sub);
        x += v * (kDt / sub);
      }
    }
    return zs.x[0];
  };
  double current = 0.0;
  const double sp = run(0.1 / 12.0, current);
  EXPECT_NEAR(sp, x0, 1e-4 * x0);
  EXPECT_LT(std::abs(current), 1e-3);
  // A range that ends short of the zero-power gap holds the set point at its bound.
  EXPECT_EQ(run(0.04 / 12.0, current), 0.04 / 12.0);
  EXPECT_GT(current, 0.1);
}

TEST(ControllerBlocks, ValidationNamesTheField) {
  const BlockCheckContext cx{kDt, 1000.0 / 60.0};
  std::string why;
  EXPECT_TRUE(IsValid(notch(30.0, 5.0, 40.0), cx, &why)) << why;
  EXPECT_FALSE(IsValid(notch(1200.0, 5.0, 40.0), cx, &why));
  EXPECT_NE(why.find("notch.frequency"), std::string::npos) << why;
  EXPECT_NE(why.find("Nyquist"), std::string::npos) << why;
  EXPECT_FALSE(IsValid(scheduled_notch(70.0, 5.0, 40.0), cx, &why));  // 70 x 16.7 rev/s > 1000 Hz
  EXPECT_NE(why.find("notch.harmonic"), std::string::npos) << why;
  EXPECT_FALSE(IsValid(lead_lag(10.0, -50.0, 1.0), cx, &why));
  EXPECT_NE(why.find("lead_lag.pole"), std::string::npos) << why;
  EXPECT_NE(why.find("unstable filter"), std::string::npos) << why;
  EXPECT_FALSE(IsValid(low_pass(100.0, 2, -0.2), cx, &why));
  EXPECT_NE(why.find("unstable filter"), std::string::npos) << why;
  EXPECT_FALSE(IsValid(low_pass(100.0, 3), cx, &why));
  EXPECT_NE(why.find("low_pass.order"), std::string::npos) << why;
  EXPECT_FALSE(IsValid(notch(30.0, 0.0, 40.0), cx, &why));
  EXPECT_NE(why.find("notch.width"), std::string::npos) << why;
  EXPECT_FALSE(IsValid(pid(5965.0, -1.0, 20.0), cx, &why));
  EXPECT_NE(why.find("pid.ki"), std::string::npos) << why;
  EXPECT_FALSE(IsValid(synchronous(SynchronousTarget::kGapError, 2.5, 1e4, 0.0), cx, &why));
  EXPECT_NE(why.find("synchronous.harmonic"), std::string::npos) << why;
  EXPECT_TRUE(IsValid(synchronous(SynchronousTarget::kGapError, 2.0, 1e4, 0.0), cx, &why)) << why;
  BlockDescription z;
  z.kind = BlockKind::kZeroPower;
  z.zero_power = {1e-3, 0.01, 0.005};
  EXPECT_FALSE(IsValid(z, cx, &why));
  EXPECT_NE(why.find("zero_power.set_point_min"), std::string::npos) << why;
  // Every filter of the tests is stable: its discrete poles lie inside the unit circle.
  for (const BlockDescription& b : filters()) EXPECT_TRUE(IsValid(b, cx, &why)) << why;
}

TEST(ControllerBlocks, ParametersByName) {
  ControllerDescription c = ControllerDescription::listing(5965.0, 20.2, 4212.0, 15.6);
  for (int k = 0; k < 3; ++k) c.loops[k].blocks.push_back(notch(30.0, 5.0, 40.0));
  std::string why;
  EXPECT_EQ(c.get("axial.pd.kp").value(), 5965.0);
  EXPECT_EQ(c.get("radial.pd.kd").value(), 15.6);
  EXPECT_FALSE(c.get("radial.notch.frequency").has_value());
  ASSERT_TRUE(c.set("axial.notch.frequency", 42.0, &why)) << why;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(c.loops[k].blocks[1].notch.frequency, 42.0);
  ASSERT_TRUE(c.set("axial.B.notch.frequency", 44.0, &why)) << why;
  EXPECT_EQ(c.loops[1].blocks[1].notch.frequency, 44.0);
  EXPECT_EQ(c.loops[2].blocks[1].notch.frequency, 42.0);
  EXPECT_EQ(c.get("axial.B.notch.frequency").value(), 44.0);
  EXPECT_FALSE(c.set("axial.pid.ki", 1.0, &why));
  EXPECT_NE(why.find("axial.notch.frequency"), std::string::npos) << why;  // lists the known names
  EXPECT_FALSE(c.set("sideways.pd.kp", 1.0, &why));
  const std::vector<std::string> names = c.parameter_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "axial.notch.depth"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "radial.C.pd.kp"), names.end());
  EXPECT_TRUE(c.IsValid({kDt, 0.0}, &why)) << why;
}

}  // namespace
}  // namespace amcd::blocks

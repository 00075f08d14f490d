// The delay the jerk limiter adds to the paper's shaping chain (the issue asks for at most 1 ms):
// the chain's v_d without a cap, on the Fig. 5 input (70 N at 0.4 Hz with 0.5 N of force noise)
// and the Fig. 6 input (140 N at 0.4 Hz), passed through a 40 m/s³ cap on x; the best-fit pure
// delay of the capped v against the uncapped v_d over the samples with |v| < 0.5 m/s.
// IAD_JERK_DUMP_DIR=dir writes each run to dir/<figure>_<chain>.csv (time, v_ref, v_capped).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "iad/core/jerk_limiter.hpp"
#include "iad/experiments/shaping.hpp"
#include "iad/io/config.hpp"

namespace iad {
namespace {

constexpr double kJerk = 40.0;  // m/s³

/// The shaping chain of configs/iad4.yaml with the force pre-processing, anti-windup and the
/// virtual limits off, as in the paper's Figs 5 and 6 (src/experiments/shaping_experiments.cpp).
ControllerParams<4> chain(SaturationShape shape, AccelerationLimitMode mode) {
  auto cfg = io::load_config(IAD_SOURCE_DIR "/configs/iad4.yaml");
  EXPECT_TRUE(cfg) << cfg.error().message;
  ControllerParams<4> p = cfg->controller;
  p.force.deadband.setZero();
  p.force.lowpass_hz.setZero();
  p.force.tare_samples = 0;
  p.force.bias.setZero();
  p.saturation.anti_windup = false;
  p.virtual_limits.enabled = false;
  p.saturation.shape = shape;
  p.acceleration.mode = mode;
  return p;
}

struct Fit {
  double delay{0.0};  ///< [s]
  double rms{0.0};    ///< RMS of v(t) - v_ref(t - delay) [m/s]
};

/// The d in [0, d_max] (steps of d_step) minimising the RMS of v(t) - v_ref(t - d), v_ref
/// linearly interpolated, over the samples with |v| < v_max (the same samples for every d).
Fit best_delay(const std::vector<double>& v, const std::vector<double>& ref, double period,
               double v_max = 0.5, double d_max = 0.1, double d_step = 5e-5) {
  const auto first = static_cast<std::size_t>(std::ceil(d_max / period)) + 1;
  Fit best{0.0, std::numeric_limits<double>::infinity()};
  const int n_d = static_cast<int>(std::lround(d_max / d_step));
  for (int i = 0; i <= n_d; ++i) {
    const double d = i * d_step;
    const double shift = d / period;
    double sum = 0.0;
    int count = 0;
    for (std::size_t k = first; k < v.size(); ++k) {
      if (!(std::fabs(v[k]) < v_max)) continue;
      const double s = static_cast<double>(k) - shift;
      const auto j = static_cast<std::size_t>(std::floor(s));
      const double f = s - static_cast<double>(j);
      // at a whole-period shift (d = 0 included) s is a sample: ref[j + 1] may be past the end
      const double r = f > 0.0 ? ref[j] + f * (ref[j + 1] - ref[j]) : ref[j];
      sum += (v[k] - r) * (v[k] - r);
      ++count;
    }
    const double rms = std::sqrt(sum / count);
    if (rms < best.rms) best = {d, rms};
  }
  return best;
}

struct Capped {
  std::vector<double> velocity;
  double jerk_max{0.0};
  int jerk_limited{0};  ///< periods where the jerk box was active
};

/// v_d through the jerk limiter: target v_d[k+1] gives v[k+1]; wide acceleration interval and
/// no velocity bound.
Capped cap(const std::vector<double>& vd, double period, double jerk = kJerk) {
  JerkLimiterParams<1> p;
  p.jerk_limit << jerk;
  auto lim = *JerkLimiter<1>::create(p, period);
  lim.reset(Vec<1>::Constant(vd[0]));
  Capped c;
  c.velocity.push_back(vd[0]);
  double a_prev = 0.0;
  for (std::size_t k = 0; k + 1 < vd.size(); ++k) {
    const auto out = lim.step(lim.make_input(Vec<1>::Constant(vd[k + 1])));
    EXPECT_FALSE(out.flags.invalid.any());
    c.velocity.push_back(out.velocity[0]);
    c.jerk_max = std::max(c.jerk_max, std::fabs(out.acceleration[0] - a_prev) / period);
    a_prev = out.acceleration[0];
    if (out.jerk_limited.any()) ++c.jerk_limited;
  }
  return c;
}

struct Row {
  const char* figure;
  const char* chain;
  SaturationShape shape;
  AccelerationLimitMode mode;
  experiments::ShapingInput input;
  bool required;  ///< the issue's 1 ms applies (the paper's final chain)
};

TEST(JerkLimiterDelay, AtMostOneMillisecondOnThePapersChainFigs5And6) {
  const experiments::ShapingInput fig5{0, 70.0, 0.4, 2.5, 0.5, 1};
  const experiments::ShapingInput fig6{0, 140.0, 0.4, 3.0, 0.0, 1};
  const Row rows[] = {
      {"fig5", "final", SaturationShape::Cubic, AccelerationLimitMode::Smooth, fig5, true},
      {"fig5", "basic", SaturationShape::Clamp, AccelerationLimitMode::Off, fig5, false},
      {"fig5", "cubic", SaturationShape::Cubic, AccelerationLimitMode::Off, fig5, false},
      {"fig6", "final", SaturationShape::Cubic, AccelerationLimitMode::Smooth, fig6, true},
      {"fig6", "basic", SaturationShape::None, AccelerationLimitMode::Basic, fig6, false},
      {"fig6", "smooth", SaturationShape::None, AccelerationLimitMode::Smooth, fig6, false},
  };
  const char* dump = std::getenv("IAD_JERK_DUMP_DIR");
  std::printf("[ delay    ] cap %.0f m/s^3 on x; fit over |v| < 0.5 m/s, d in [0, 100] ms\n",
              kJerk);
  std::printf("[ delay    ] %-5s %-7s %10s %10s %9s %10s %8s\n", "fig", "chain", "j_ref",
              "j_capped", "delay_ms", "rms_m/s", "capped");
  for (const Row& r : rows) {
    const auto params = chain(r.shape, r.mode);
    const auto run = experiments::run_shaping(params, r.input);
    ASSERT_TRUE(run) << run.error().message;
    const double period = params.period;
    const auto& vd = run->velocity_desired;
    const Capped c = cap(vd, period);
    const Fit fit = best_delay(c.velocity, vd, period);
    std::printf("[ delay    ] %-5s %-7s %10.1f %10.3f %9.2f %10.2e %7.1f%%\n", r.figure, r.chain,
                run->jerk_max, c.jerk_max, fit.delay * 1e3, fit.rms,
                100.0 * c.jerk_limited / static_cast<double>(vd.size() - 1));
    EXPECT_LE(c.jerk_max, kJerk * (1.0 + 1e-9)) << r.figure << " " << r.chain;
    if (r.required) {
      EXPECT_LE(fit.delay, 1e-3) << r.figure << " " << r.chain;
    }
    if (r.required) {
      // for information: a cap below the chain's own jerk, where the limiter works
      const Capped c20 = cap(vd, period, 20.0);
      const Fit f20 = best_delay(c20.velocity, vd, period);
      std::printf("[ delay    ] %-5s %-7s %10.1f %10.3f %9.2f %10.2e %7.1f%%  (cap 20 m/s^3)\n",
                  r.figure, r.chain, run->jerk_max, c20.jerk_max, f20.delay * 1e3, f20.rms,
                  100.0 * c20.jerk_limited / static_cast<double>(vd.size() - 1));
    }
    if (dump) {
      std::ofstream f(std::string(dump) + "/" + r.figure + "_" + r.chain + ".csv");
      f.precision(17);
      f << "time,v_ref,v_capped\n";
      for (std::size_t k = 0; k < vd.size(); ++k)
        f << run->time[k] << "," << vd[k] << "," << c.velocity[k] << "\n";
    }
  }
}

}  // namespace
}  // namespace iad

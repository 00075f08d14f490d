// iad::sim::coupled_loop, the linear model of the device and an arm
// (docs/safety.md#the-coupled-loop-linear), against a closed form and on the shipped config;
// tests/scripts/test_coupled_stability.py checks that scripts/coupled-stability agrees with it.
#include "iad/sim/coupled_stability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include "iad/io/config.hpp"
#include "shipped_config.hpp"

namespace {

using iad::ControllerType;

TEST(CoupledLoop, AnIdealLoopIsTheAdmittancePlusTheFeedbacksOwn) {
  // a rigid plant (its mode at 100 kHz), no delay or lag, no filter, the exact model, no force
  // feed-forward: Y = 1/(m s + c) + 1/(M s + f_v + K_f K_fb)
  auto c = iad::test::shipped_config().controller;
  auto d = iad::test::shipped_config().simulation->device;
  c.period = 1e-7;
  c.force.lowpass_hz.setZero();
  auto& ct = c.computed_torque;
  ct.beta_inertia.setOnes();
  ct.beta_friction.setOnes();
  ct.model_lowpass_hz.setZero();
  ct.force_feedforward = false;
  d.plant.command_delay = 0;
  auto& a = d.plant.axes[0];
  a.mode_frequency_hz = 1e5;
  a.current_time_constant = 0.0;
  c.model.mass[0] = a.mass;
  c.model.viscous[0] = a.viscous;
  for (double w : {0.01, 0.1, 1.0, 10.0, 100.0, 1000.0}) {
    const std::complex<double> s(0.0, w);
    const auto y = iad::sim::handle_admittance(c, d, 0, ControllerType::ComputedTorque, w);
    const auto closed =
        1.0 / (c.admittance.mass[0] * s + c.admittance.damping[0]) +
        1.0 / (a.mass * s + a.viscous + c.drive.force_constant[0] * ct.feedback_gain[0]);
    EXPECT_LT(std::abs(y - closed) / std::abs(closed), 1e-3) << "ω " << w;
    EXPECT_GT(y.real(), 0.0) << "passive, ω " << w;
  }
}

TEST(CoupledLoop, TheShippedLoopIsStableWithTheSubjectsArmsAndNotAtFiveKilonewtons) {
  const auto& cfg = iad::test::shipped_config();
  for (auto law : {ControllerType::ComputedTorque, ControllerType::Pid}) {
    for (int axis : {0, 1}) {
      const auto l =
          iad::sim::coupled_loop(cfg.controller, cfg.simulation->device, axis, law, 15.0, 2.0);
      ASSERT_TRUE(l) << l.error().message;
      std::printf("%s %s: min Re Y %.3g m/(N s) at %.2f Hz, unstable from %.0f N/m\n",
                  iad::to_string(law), axis == 0 ? "x" : "y", l->min_re_y, l->min_re_y_hz,
                  l->onset_stiffness);
      EXPECT_LT(l->min_re_y, 0.0) << "not passive at the paper's 36 kg";
      EXPECT_GT(l->onset_stiffness, 500.0);  // the figures' subjects: 300-800 N/m
      EXPECT_LT(l->onset_stiffness, 5000.0);
    }
  }
}

TEST(CoupledLoop, RefusesABadAxisLawOrArm) {
  const auto& cfg = iad::test::shipped_config();
  const auto& c = cfg.controller;
  const auto& d = cfg.simulation->device;
  EXPECT_FALSE(iad::sim::coupled_loop(c, d, 4, ControllerType::Pid, 15.0, 2.0));
  EXPECT_FALSE(iad::sim::coupled_loop(c, d, -1, ControllerType::Pid, 15.0, 2.0));
  EXPECT_FALSE(iad::sim::coupled_loop(c, d, 0, ControllerType::OpenLoop, 15.0, 2.0));
  EXPECT_FALSE(iad::sim::coupled_loop(c, d, 0, ControllerType::Pid, std::nan(""), 2.0));
  EXPECT_FALSE(iad::sim::coupled_loop(c, d, 0, ControllerType::Pid, 15.0, -1.0));
  EXPECT_FALSE(iad::sim::coupled_loop(c, d, 0, ControllerType::Pid, 15.0,
                                      std::numeric_limits<double>::infinity()));
}

}  // namespace

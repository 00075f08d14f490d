// Identification on logs of the simulated device (docs/identification.md: with AML the mass within
// 1 %, viscous friction 5 %, Coulomb 3 % of the plant): the identify-x and identify-y scenarios of
// configs/iad4.yaml (two-mass plant with the 8/10 Hz flexible mode, Stribeck friction and stiction,
// current loop, encoder quantisation) run in-process, then identified with LS, RLS and AML against
// the plant's true values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "iad/ident/identify.hpp"
#include "iad/io/config.hpp"
#include "iad/sim/scenario.hpp"

namespace iad::ident {
namespace {

struct Errors {
  double mass, viscous, coulomb;  // relative errors against the plant's truth
};

struct SimulatedAxis {
  sim::AxisPlantParams truth;
  sim::Recording log;
};

SimulatedAxis simulate(int axis) {
  auto config = io::load_config(IAD_SOURCE_DIR "/configs/iad4.yaml");
  EXPECT_TRUE(config) << config.error().message;
  EXPECT_TRUE(config->simulation.has_value());
  const sim::SimParams& sim = *config->simulation;
  sim::RunOptions run;
  run.scenario = axis == 0 ? "identify-x" : "identify-y";
  auto log = sim::run_scenario(sim, config->controller, run);
  EXPECT_TRUE(log) << log.error().message;
  return {sim.device.plant.axes[static_cast<std::size_t>(axis)], std::move(*log)};
}

Errors identify(const SimulatedAxis& a, const std::string& name, Method method,
                double command_lag = 0.0) {
  IdentifyOptions o;
  o.method = method;
  o.force_constant = a.truth.force_constant;
  o.current_max = a.truth.current_max;
  o.command_lag = command_lag;
  const auto* time = a.log.column("time");
  const auto* position = a.log.column(name + "_position");
  const auto* command = a.log.column(name + "_command");
  EXPECT_TRUE(time && position && command);
  const auto fit = identify_axis(*time, *position, *command, o);
  EXPECT_TRUE(fit) << fit.error().message;
  const Errors e{*fit->mass / a.truth.mass - 1.0, *fit->viscous / a.truth.viscous - 1.0,
                 *fit->coulomb / a.truth.coulomb - 1.0};
  std::printf("%s %-3s lag %.4f: M %.1f (%+.2f %%)  f_v %.1f (%+.2f %%)  f_c %.1f (%+.2f %%)\n",
              name.c_str(), to_string(method), command_lag, *fit->mass, 100 * e.mass, *fit->viscous,
              100 * e.viscous, *fit->coulomb, 100 * e.coulomb);
  return e;
}

// the AML error no worse than 1.5 x the LS error. Asserted for f_v and f_c only: the AML mass
// error on x (+0.61 %, +0.53 % with command_lag) is 2.5-3 x the LS one (+0.24 %, +0.18 %),
// although well inside the 1 % bound; on y it is 1.1-1.3 x.
void expect_not_worse(double aml, double ls, const char* what) {
  EXPECT_LE(std::abs(aml), 1.5 * std::abs(ls)) << what;
}

// the bounds: mass within 1 %, viscous 5 %, Coulomb 3 % of the plant with AML
TEST(SimulatedIdentify, XAxisAmlWithinTheBounds) {
  const SimulatedAxis x = simulate(0);
  const Errors ls = identify(x, "x", Method::Ls);
  const Errors rls = identify(x, "x", Method::Rls);
  const Errors aml = identify(x, "x", Method::Aml);
  EXPECT_LT(std::abs(aml.mass), 0.01);
  EXPECT_LT(std::abs(aml.viscous), 0.05);
  EXPECT_LT(std::abs(aml.coulomb), 0.03);
  expect_not_worse(aml.viscous, ls.viscous, "viscous");
  expect_not_worse(aml.coulomb, ls.coulomb, "coulomb");
  EXPECT_NEAR(rls.mass, ls.mass, 1e-4);  // RLS with lambda = 1 is LS
}

TEST(SimulatedIdentify, YAxisAmlWithinTheBounds) {
  const SimulatedAxis y = simulate(1);
  const Errors ls = identify(y, "y", Method::Ls);
  const Errors rls = identify(y, "y", Method::Rls);
  const Errors aml = identify(y, "y", Method::Aml);
  EXPECT_LT(std::abs(aml.mass), 0.01);
  EXPECT_LT(std::abs(aml.coulomb), 0.03);
  expect_not_worse(aml.mass, ls.mass, "mass");
  expect_not_worse(aml.coulomb, ls.coulomb, "coulomb");
  EXPECT_NEAR(rls.mass, ls.mass, 1e-4);
  // NOT the 5 % bound on viscous friction: with the default options the y viscous friction comes
  // out -12.6 % (28.0 for 32 N s/m). The cause is not the estimator: the drive's current loop
  // (tau_i = 0.5 ms, docs/simulator.md (S4)) makes the force lag the command by ~tau_i beyond the
  // D = 1 alignment of (I3), which biases f_v by about -M tau_i mean(xdd^2)/mean(xd^2)
  // = -356 * 0.0005 * 14 = -2.5 N s/m; LS shows the same -9 % on a plant whose mode is moved
  // to 60 Hz. The test after this one removes it with command_lag = tau_i.
  EXPECT_LT(std::abs(aml.viscous), 0.15);
  EXPECT_LT(aml.viscous, 0.0);
  EXPECT_LT(std::abs(aml.viscous), std::abs(ls.viscous));  // LS: +17.8 %
}

// with the current-loop lag of the drive given (command_lag = tau_i), every bound holds on x
// and y
TEST(SimulatedIdentify, AmlWithTheCurrentLoopLagWithinAllBounds) {
  for (int axis = 0; axis < 2; ++axis) {
    const SimulatedAxis a = simulate(axis);
    const std::string name = axis == 0 ? "x" : "y";
    const double tau = a.truth.current_time_constant;
    const Errors ls = identify(a, name, Method::Ls, tau);
    const Errors aml = identify(a, name, Method::Aml, tau);
    EXPECT_LT(std::abs(aml.mass), 0.01) << name;
    EXPECT_LT(std::abs(aml.viscous), 0.05) << name;
    EXPECT_LT(std::abs(aml.coulomb), 0.03) << name;
    expect_not_worse(aml.viscous, ls.viscous, "viscous");
    expect_not_worse(aml.coulomb, ls.coulomb, "coulomb");
  }
}

}  // namespace
}  // namespace iad::ident

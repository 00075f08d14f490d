#pragma once
/// The closed-loop tests' harness (tests/sim, built again by tests/mujoco with
/// IAD_ENGINE_MUJOCO): the device they run on, a recording's columns, whether it stopped, the
/// faults it latched, and the pushes those tests replay. Header-only; for tests that link
/// iad::sim (and iad::mujoco with IAD_ENGINE_MUJOCO).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "iad/sim/scenario.hpp"
#ifdef IAD_ENGINE_MUJOCO
#include "iad/mujoco/mujoco_plant.hpp"
#endif

namespace iad::test {

#ifdef IAD_ENGINE_MUJOCO
inline constexpr const char* kDevice = "mujoco";
#else
inline constexpr const char* kDevice = "sim";
#endif

/// The mechanics of the device the test runs on: MuJoCo's, or empty (the project's plant).
inline sim::EngineFactory engine() {
#ifdef IAD_ENGINE_MUJOCO
  return mujoco::engine_factory();
#else
  return {};
#endif
}

/// A column of the recording, by name; empty (and a test failure) when there is none.
inline const std::vector<double>& column(const sim::Recording& r, const std::string& name) {
  static const std::vector<double> empty;
  const auto* c = r.column(name);
  EXPECT_NE(c, nullptr) << name;
  return c ? *c : empty;
}

/// run_scenario on the test's device (engine()); a run that fails is a test failure, and an
/// empty recording.
inline sim::Recording run(const sim::SimParams& params, const ControllerParams<4>& controller,
                          sim::RunOptions o) {
  o.engine = engine();
  auto r = sim::run_scenario(params, controller, o);
  EXPECT_TRUE(r) << (r ? "" : r.error().message);
  return r ? std::move(*r) : sim::Recording{};
}

/// The force sensor's tare at enable [s] (controller.force.tare_samples periods): a test that
/// drives the controller itself starts its operator after it, at rest, as run_scenario does.
inline double tare_time(const ControllerParams<4>& p) {
  return static_cast<double>(p.force.tare_samples) * p.period;
}

/// True when any axis was stopped (its `<axis>_stop` column non-zero) at any row.
inline bool any_stop(const sim::Recording& r) {
  for (const char* a : {"x", "y", "z", "theta"}) {
    for (double s : column(r, std::string(a) + "_stop"))
      if (s != 0.0) return true;
  }
  return false;
}

/// A recording read by column name and by time.
struct Trace {
  sim::Recording rec;
  const std::vector<double>& operator[](const std::string& name) const { return column(rec, name); }
  /// The row at time t [s] (t = 0 the operator's start, after a recorded pre-roll), the last
  /// one beyond the end.
  std::size_t at(double t) const {
    const double t0 = -static_cast<double>(rec.pre_roll) * rec.period;
    return std::min(rec.rows() - 1,
                    static_cast<std::size_t>(std::max(0LL, std::llround((t - t0) / rec.period))));
  }
  /// The largest faults_latched (the bits of every fault latched), -1 when there is no row.
  double latched() const {
    const auto& f = (*this)["faults_latched"];
    return f.empty() ? -1.0 : *std::max_element(f.begin(), f.end());
  }
};

/// A push of `force` on `axis` from `from` seconds, `seconds` long in all, at period T.
inline std::vector<Vec<4>> push(int axis, double force, double from, double seconds,
                                double period = 0.002) {
  std::vector<Vec<4>> f(static_cast<std::size_t>(std::llround(seconds / period)), Vec<4>::Zero());
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (static_cast<double>(k) * period >= from) f[k][axis] = force;
  }
  return f;
}

}  // namespace iad::test

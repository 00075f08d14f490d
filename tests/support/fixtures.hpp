#pragma once
/// The fixtures the tests and the benchmarks share, one source for each fact:
///   - the paper's controller: iad::paper_controller_params(), configs/iad4.yaml's controller
///     section (tests/io/config_test.cpp compares the two key by key); a test that needs another
///     value edits that one field and says why;
///   - the ideal device around a controller (IdealRig, on iad::sim::IdealDevice): the frame
///     after a command is where the command puts it;
///   - a file read whole into a string.
/// Not RT code (IdealRig::step is, as the controller's step and the ideal device are).

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "iad/core/controller.hpp"
#include "iad/core/paper_params.hpp"
#include "iad/sim/ideal_device.hpp"

namespace iad::test {

/// The paper's controller (iad::paper_controller_params()) of controller type `type`.
inline ControllerParams<4> paper_params(ControllerType type = ControllerType::ComputedTorque) {
  ControllerParams<4> p = paper_controller_params();
  p.type = type;
  return p;
}

/// The middle of the paper's workspace: of its virtual limits (paper_controller_params()).
inline Vec<4> mid_workspace() {
  const ControllerParams<4> p = paper_controller_params();
  return 0.5 * (p.virtual_limits.lower + p.virtual_limits.upper);
}

/// The whole of a file; empty when it cannot be read.
std::string read_file(const std::filesystem::path& path);

/// The controller, or the end of the program with its error (a fixture that cannot be built is
/// no test).
template <int N>
Controller<N> make_controller(const ControllerParams<N>& p) {
  auto c = Controller<N>::create(p);
  if (!c) {
    std::fprintf(stderr, "fixture: the controller cannot be built: %s\n",
                 c.error().message.c_str());
    std::abort();
  }
  return std::move(*c);
}

/// A controller on the ideal device: step(force) applies the operator's force, reads the frame
/// of t_k = k T, steps the controller and moves the device where the command puts it (x = x_ref,
/// v = v_d, or v_d + T a_d with IdealVelocity::Planned). It starts enabled and tared: the
/// force sensor's tare (controller.force.tare_samples periods, nobody at the handle) is over.
template <int N>
struct IdealRig {
  IdealRig(const ControllerParams<N>& p, const Vec<N>& position,
           sim::IdealVelocity velocity = sim::IdealVelocity::Desired)
      : c(make_controller(p)), device(p.period, position, velocity) {
    for (int k = 0; k < p.force.tare_samples; ++k)
      step(Vec<N>::Zero());
  }

  /// One period under `force`; the command is also kept in `last`.
  CommandFrame<N> step(const Vec<N>& force) noexcept {
    device.apply_operator_force(force);
    last = c.step(device.read());
    device.write(last);
    device.advance();
    return last;
  }
  /// `seconds` of periods under a constant force; the last command.
  CommandFrame<N> run(const Vec<N>& force, double seconds) noexcept {
    const auto n = static_cast<long>(seconds / device.period());
    for (long k = 0; k < n; ++k)
      step(force);
    return last;
  }
  /// The frame the next step reads (to spoil or age it).
  SensorFrame<N>& frame() noexcept { return device.frame(); }

  Controller<N> c;
  sim::IdealDevice<N> device;
  CommandFrame<N> last;
};

}  // namespace iad::test

#pragma once
/// Helpers shared by the experiments that run the simulated IAD (Figs 2-3, 7-12, Table 1):
/// running a scenario from the context's config, reading columns, zero-phase filters and RMS.
/// Not RT code. Every function is pure or takes its inputs by value: experiments run in
/// parallel threads and share nothing mutable.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "iad/experiments/experiment.hpp"
#include "iad/ident/identify.hpp"
#include "iad/sim/scenario.hpp"

namespace iad::experiments {

/// The simulation section of the config, or an error naming the experiment.
Expected<const sim::SimParams*> simulation_params(const Context& ctx, std::string_view experiment);

struct SimRun {
  std::string scenario;
  std::optional<ControllerType> controller;
  std::optional<double> seconds;
  int subject{0};
  std::uint64_t seed{1};
  /// Overrides simulation.excitation.duration (identification runs; the excitation, not the
  /// plant).
  std::optional<double> excitation_duration;
  /// Overrides simulation.operators.back_and_forth (the operator, not the plant).
  std::optional<sim::BackAndForthParams> back_and_forth;
  /// The paper's experiments ran without virtual limits (its §5.3 describes them, its §7 does not
  /// use them): false turns them off for the run (and SLP with them).
  bool virtual_limits{true};
  /// controller.computed_torque.force_feedforward for the run: by default the paper's law (off),
  /// whatever the config ships (docs/reproduce.md#the-papers-law).
  std::optional<bool> force_feedforward;
  /// Overrides controller.variable_admittance.enabled (its settings stay the config's).
  std::optional<bool> variable_admittance;
};

/// Runs a scenario on the config's simulated device with the config's controller (the type
/// overridden when asked).
Expected<sim::Recording> simulate(const Context& ctx, std::string_view experiment,
                                  const SimRun& run);

/// The column of that name; an error naming it when absent.
Expected<std::span<const double>> column(const sim::Recording& r, std::string_view name);

/// Zero-phase low-pass (Hamming FIR of `taps`, applied forward-backward) at cutoff [Hz].
Expected<std::vector<double>> lowpass(std::span<const double> x, double cutoff_hz, double period,
                                      int taps = 251);
/// x minus its zero-phase low-pass at cutoff [Hz].
Expected<std::vector<double>> highpass(std::span<const double> x, double cutoff_hz, double period,
                                       int taps = 251);

/// RMS of x over [begin, end) (end clamped to the size); NaN when empty.
double rms(std::span<const double> x, std::size_t begin = 0, std::size_t end = SIZE_MAX);
double mean(std::span<const double> x);

/// 1 - ct/pid: the fraction by which computed torque lowers a figure (positive when better).
inline double reduction(double pid, double ct) {
  return 1.0 - ct / pid;
}

/// Identification of one axis on the simulated device: the identify-x/-y/-theta scenario,
/// then ident::identify_axis with AML and the config's force constant (docs/identification.md).
Expected<AxisIdentification> identify_simulated(const Context& ctx, std::string_view experiment,
                                                int axis);

/// A velocity-tracking run of one axis (docs/reproduce.md#figs-7-and-8-error-and-command-noise):
/// the desired and measured velocity, the velocity error v_d - v̂ low-passed at 5 Hz (zero phase:
/// removes the encoder quantum), the command and its part above 20 Hz (the command noise).
struct Tracking {
  std::vector<double> time, velocity_desired, velocity, error, command, command_noise;
  std::size_t begin{0};        ///< first sample after the transient
  double error_rms{0.0};       ///< RMS of error from begin [m/s]
  double noise_rms{0.0};       ///< RMS of command_noise from begin [A]
  double command_rms{0.0};     ///< RMS of command from begin [A]
  double stuck_fraction{0.0};  ///< fraction of samples from begin with |true drive v| < 2 mm/s
  double velocity_peak{0.0};   ///< max |v_d| from begin [m/s]
};
Expected<Tracking> track(const Context& ctx, std::string_view experiment, const SimRun& run,
                         int axis, double transient_s);

/// Short-to-long axis ratio of a planar path: sqrt(λ_min/λ_max) of the 2x2 covariance of the
/// points [begin, end) (docs/reproduce.md#fig-12-circles).
double axis_ratio(std::span<const double> x, std::span<const double> y, std::size_t begin,
                  std::size_t end);

}  // namespace iad::experiments

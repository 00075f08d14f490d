#pragma once
/// The multisine excitation (I21) (docs/identification.md#excitation), the one implementation: the
/// reference of the simulator's identification runs (sim::ExcitationController) and of the
/// synthetic identification records (ident).
///
/// RT-safe: at() is noexcept and allocation-free; create() is not.

#include <array>

#include "iad/core/expected.hpp"
#include "iad/core/validation.hpp"

namespace iad {

/// f_i [Hz] of (I21) (docs/identification.md#excitation).
inline constexpr std::array<double, 7> kMultisineFrequencies{0.07, 0.13, 0.23, 0.37,
                                                             0.55, 0.80, 1.10};

struct MultisineParams {
  /// f_i [Hz], > 0 (I21)
  std::array<double, 7> frequencies_hz{kMultisineFrequencies};
  /// phi_i [rad], fixed; another set gives a validation record with the same spectrum
  std::array<double, 7> phases{0.0, 2.2, 4.6, 1.1, 5.3, 3.4, 0.6};
  double duration{40.0};         ///< record length [s], > 2 fade
  double fade{2.0};              ///< linear fade-in and fade-out w(t) [s], >= 0
  double center{0.0};            ///< x_c [m or rad], mid-stroke
  double max_velocity{0.6};      ///< bound on max|xd_r| [m/s], > 0
  double max_acceleration{1.5};  ///< bound on max|xdd_r| [m/s^2], > 0
  double max_excursion{1.0};     ///< bound on max|x_r - x_c| [m], > 0 (X 1.0, Y 0.8)
  double period{0.002};          ///< grid on which the bounds are checked [s], > 0

  void validate(Validator& v) const;
};

/// One sample of the reference: position, velocity and acceleration.
struct ReferenceSample {
  double x{0.0}, xd{0.0}, xdd{0.0};
};

/// The multisine (I21):
/// <pre>
///   x_r(t) = x_c + s w(t) sum_i (1/f_i) sin(2 pi f_i t + phi_i)
/// </pre>
/// with w a linear fade-in over [0, fade] and fade-out over [duration - fade, duration] (0
/// outside), and s the largest scale with max|xd_r| <= max_velocity, max|xdd_r| <=
/// max_acceleration and max|x_r - x_c| <= max_excursion on the sampling grid. The derivatives are
/// analytic (xdd excludes the impulses of w' at the fade corners).
class Multisine {
 public:
  using Params = MultisineParams;
  static Expected<Multisine> create(const Params& params);

  /// The reference at time t [s] (0 outside [0, duration]). RT-safe.
  ReferenceSample at(double t) const noexcept;
  double scale() const noexcept { return scale_; }
  const Params& params() const noexcept { return params_; }

 private:
  explicit Multisine(const Params& params) : params_(params) {}
  ReferenceSample unscaled(double t) const noexcept;
  Params params_;
  double scale_{1.0};
};

}  // namespace iad

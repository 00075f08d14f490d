#pragma once
/// Excitation for identification (ALGORITHMS.md 2.7): the multisine reference of eq 30 and the
/// checks a record must pass before estimation.
///
/// Offline code.

#include <array>
#include <span>
#include <string>
#include <vector>

#include "iad/core/expected.hpp"
#include "iad/core/validation.hpp"

namespace iad::ident {

/// The default bound on kappa(Phi_n) (IdentifyOptions::max_condition_number).
inline constexpr double kMaxConditionNumber = 10.0;

struct MultisineParams {
  /// f_i [Hz], > 0 (eq 30)
  std::array<double, 7> frequencies_hz{0.07, 0.13, 0.23, 0.37, 0.55, 0.80, 1.10};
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

/// The multisine of eq 30:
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

/// Thresholds of the excitation checks (ALGORITHMS.md 2.7).
struct ExcitationCriteria {
  int min_sign_changes{20};       ///< velocity reversals, >= 0
  double v_dead{0.01};            ///< [m/s], >= 0
  double max_fraction_slow{0.2};  ///< fraction of samples with |xd| < v_dead must be below
  double current_max{30.0};       ///< |u| >= current_max counts as saturated [A]; 0 = off
  double max_condition_number{kMaxConditionNumber};  ///< kappa(Phi_n) must not exceed it
};

/// The outcome of the checks; ok() when every check passes.
struct ExcitationReport {
  int sign_changes{0};           ///< reversals: |xd| crossing from >= v_dead to <= -v_dead or back
  double fraction_slow{0.0};     ///< fraction of samples with |xd| < v_dead
  int saturated_samples{0};      ///< samples with |u| >= current_max
  double condition_number{0.0};  ///< kappa(Phi_n) as given
  bool enough_reversals{false};
  bool not_too_slow{false};
  bool no_saturation{false};
  bool well_conditioned{false};

  bool ok() const noexcept {
    return enough_reversals && not_too_slow && no_saturation && well_conditioned;
  }
  /// One message per failed check, e.g. "only 3 velocity sign changes (need >= 20)".
  std::vector<std::string> problems(const ExcitationCriteria& criteria) const;
};

/// Checks velocity xd and command u (equal sizes) of a record and the condition number of its
/// normalised regressor.
ExcitationReport check_excitation(std::span<const double> xd, std::span<const double> u,
                                  double condition_number, const ExcitationCriteria& criteria);

}  // namespace iad::ident

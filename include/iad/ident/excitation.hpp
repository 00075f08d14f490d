#pragma once
/// Excitation for identification (docs/identification.md#excitation): the multisine reference (I21)
/// (iad::Multisine) and the checks a record must pass before estimation.
///
/// Offline code.

#include <array>
#include <span>
#include <string>
#include <vector>

#include "iad/core/expected.hpp"
#include "iad/core/multisine.hpp"
#include "iad/core/validation.hpp"

namespace iad::ident {

/// The default bound on kappa(Phi_n) (IdentifyOptions::max_condition_number).
inline constexpr double kMaxConditionNumber = 10.0;

/// The multisine (I21) (core/multisine.hpp; the simulator's excitation uses the same one).
using iad::Multisine;
using iad::MultisineParams;
using iad::ReferenceSample;

/// Thresholds of the excitation checks (docs/identification.md#excitation).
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

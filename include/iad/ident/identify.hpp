#pragma once
/// Identification of one axis from a log (docs/identification.md): inertia, viscous and Coulomb
/// friction in command units, from time, position and command series.
///
/// Pipeline (docs/identification.md#the-pipeline-and-where-each-equation-lives): checks of the
/// record -> command alignment (I3) -> zero-phase FIR of position and aligned command (I4) ->
/// centred derivatives (I5) -> sample selection (edges, |xd| < v_dead, saturated command) ->
/// regressor and normalisation (I2), (I6) -> condition numbers (I7) -> LS, RLS or AML
/// (docs/identification.md#estimators) -> fit (I20). Offline code.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "iad/core/enum_names.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"
#include "iad/ident/excitation.hpp"
#include "iad/ident/signal.hpp"

namespace iad::ident {

enum class Method { Ls, Rls, Aml };

inline constexpr EnumName<Method> kMethodNames[] = {
    {Method::Ls, "ls"}, {Method::Rls, "rls"}, {Method::Aml, "aml"}};
constexpr std::span<const EnumName<Method>> enum_names(Method) noexcept {
  return kMethodNames;
}
constexpr const char* to_string(Method m) noexcept {
  return name_in(enum_names(m), m);
}

/// "ls", "rls" or "aml".
Expected<Method> parse_method(std::string_view name);

/// Options of identify_axis; defaults: docs/identification.md#options-and-defaults-identifyoptions.
struct IdentifyOptions {
  Method method{Method::Aml};                ///< estimator (AML is the paper's)
  int fir_taps{251};                         ///< N_h, odd, >= 3
  double cutoff_hz{10.0};                    ///< f_cut [Hz], in (0, 0.5/T)
  ZeroPhase zero_phase{ZeroPhase::Centred};  ///< centred (I4) or forward-backward
  int delay{1};                ///< D [samples], >= 0: command k acts on [t_{k+D}, t_{k+D+1})
  bool align_command{true};    ///< false: y = u as logged (D unused), e.g. measured current
  double command_lag{0.0};     ///< extra lag [s] of the applied force behind the aligned
                               ///< command, e.g. the drive's current-loop time constant; the
                               ///< regressand is delayed by it (linear interpolation), in
                               ///< [0, 0.05]; 0 = (I3) as is
  double v_dead{0.01};         ///< samples with |xd| < v_dead are excluded [m/s or rad/s], >= 0
  double current_max{30.0};    ///< |u| >= current_max is saturated, excluded [A]; 0 = no check
  double force_constant{0.0};  ///< K_f [N/A] for SI results; 0 = unknown
  double validation_fraction{0.0};  ///< last fraction of the used samples kept for validation,
                                    ///< in [0, 0.9)
  int min_samples{200};             ///< minimum estimation samples, >= 10
  double time_tolerance{0.01};      ///< relative tolerance on each time step, in (0, 0.5)
  /// kappa(Phi_n) above it flags ill_conditioned and warns: the excitation is too poor to trust
  /// the estimate. 10 is three times the largest value on the simulated identification logs
  /// (3.2 to 3.6, docs/identification.md#warnings); a one-sine excitation gives about 7, a
  /// triangle wave (constant speed, so f_v and f_c are nearly collinear) about 26.
  double max_condition_number{kMaxConditionNumber};
  double forgetting{1.0};    ///< RLS/AML lambda, in (0, 1]
  double p0{1e4};            ///< RLS/AML initial covariance (normalised units), > 0
  int passes{1};             ///< RLS/AML passes over the data, 1..10
  int aml_residual_lag{0};   ///< AML: spacing L of the MA lags [samples], 1..64; 0 = automatic,
                             ///< L = floor(1 / (4 cutoff_hz T)) (12 at 10 Hz, 2 ms)
  int min_sign_changes{20};  ///< excitation check (reported, not enforced)
  double max_fraction_slow{0.2};  ///< excitation check (reported, not enforced)

  void validate(Validator& v) const;
};

/// The identified model of one axis, as in the paper's Table 1.
struct AxisFit {
  Method method{Method::Aml};
  double inertia_A{0.0};                                              ///< m_I [A s^2/m]
  double viscous_A{0.0};                                              ///< f_vI [A s/m]
  double coulomb_A{0.0};                                              ///< f_cI [A]
  double inertia_A_std{0.0}, viscous_A_std{0.0}, coulomb_A_std{0.0};  ///< std devs, same units
  std::optional<double> mass;          ///< K_f m_I [kg] when K_f is known
  std::optional<double> viscous;       ///< K_f f_vI [N s/m]
  std::optional<double> coulomb;       ///< K_f f_cI [N]
  double condition_number{0.0};        ///< kappa(Phi_n) (I7)
  double condition_number_raw{0.0};    ///< kappa(Phi)
  bool ill_conditioned{false};         ///< condition_number > max_condition_number
  double fit_percent{0.0};             ///< (I20) on the estimation samples
  double fit_percent_validation{0.0};  ///< (I20) on the validation samples (NaN without)
  int samples_used{0};                 ///< estimation samples
  int samples_validation{0};           ///< validation samples
  ExcitationReport excitation;         ///< checks of docs/identification.md#excitation (reported)
  /// What makes the estimate untrustworthy (fit_warnings), one message each; empty when none.
  std::vector<std::string> warnings;
  Eigen::Matrix<double, 2, 1> noise_model{Eigen::Matrix<double, 2, 1>::Zero()};  ///< AML c_1, c_2
  int aml_residual_lag{0};  ///< AML: the spacing L of the MA lags used [samples]; 0 otherwise
  /// Paper Fig. 2 over the valid range (edges removed, every sample): time [s], the filtered
  /// aligned command [A] and the model phi^T theta [A].
  std::vector<double> time, command_filtered, command_model;

  Vec<3> theta() const { return {inertia_A, viscous_A, coulomb_A}; }
};

/// The warnings of a fit, one message each (no axis name), e.g. "mass m_I = -7.1 A s^2/m (M =
/// -356 kg) is not positive: physically impossible". Physically impossible results: m_I <= 0,
/// f_vI < 0, f_cI < 0 (with SI values when K_f is known). Excitation too poor to trust: the
/// condition number above options.max_condition_number, and every other failed check of
/// fit.excitation (reversals, slow samples, saturation). identify_axis stores them in
/// AxisFit::warnings.
std::vector<std::string> fit_warnings(const AxisFit& fit, const IdentifyOptions& options);

/// Why a log does not excite an axis at all, or nullopt when it does: the axis never moves
/// (|velocity| < v_dead on every sample) or moves without reversing, the checks identify_axis
/// fails on. A held axis of a one-axis identification log (iadctl simulate --scenario
/// identify-y) is such an axis; identifying every axis of a log skips them. Errors: those of
/// identify_axis on the record itself (sizes, non-finite values, time, options).
Expected<std::optional<std::string>> not_excited(std::span<const double> time,
                                                 std::span<const double> position,
                                                 std::span<const double> command,
                                                 const IdentifyOptions& options);

/// Identifies one axis. time [s] strictly increasing with a uniform step, position [m or rad],
/// command [A] (the command computed at each sample), equal sizes. Errors (ErrorCode::
/// InvalidArgument, the message naming the cause): invalid options, sizes differ, too few
/// samples, non-finite value (with its index), time not increasing or irregular (with the
/// index), the axis never moves, never reverses, too few usable samples, rank-deficient regressor.
Expected<AxisFit> identify_axis(std::span<const double> time, std::span<const double> position,
                                std::span<const double> command, const IdentifyOptions& options);

/// Fit (I20) of an identified model on another record (same preprocessing and selection).
Expected<double> validation_fit(const AxisFit& fit, std::span<const double> time,
                                std::span<const double> position, std::span<const double> command,
                                const IdentifyOptions& options);

}  // namespace iad::ident

#pragma once
/// Command limits: current clamp and rate limit per axis, the last stage before the drives
/// ((C38), docs/control_law.md#velocity-control).
///
/// <pre>
///   u_c[k] = clamp(u[k], -I_max, I_max)
///   u_cmd[k] = clamp(u_c[k], u_cmd[k-1] - r T, u_cmd[k-1] + r T)     (r = 0: no rate limit)
/// </pre>
/// A non-finite command is replaced by 0 (then rate-limited). Units: A, A/s. RT-safe.

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

/// The drive side of each axis.
template <int N>
struct DriveParams {
  Vec<N> force_constant{Vec<N>::Constant(50.0)};  ///< K_f [N/A or N·m/A], > 0 (docs/simulator.md)
  Vec<N> current_max{Vec<N>::Constant(30.0)};     ///< I_max [A], > 0 (assumed peak)
  Vec<N> current_rate_max{Vec<N>::Zero()};        ///< r [A/s], >= 0 (0: no rate limit)
  /// τ_i [s], the drive's current-loop time constant as its datasheet gives it, in [0, 0.1]:
  /// told to the identification (as K_f is), not used by the control law
  Vec<N> current_time_constant{Vec<N>::Zero()};

  void validate(Validator& v) const;
};

template <int N>
class CommandLimits {
 public:
  using Params = DriveParams<N>;
  struct Output {
    Vec<N> current;    ///< u_cmd [A]
    StageFlags flags;  ///< limited: clamp or rate limit active; invalid: non-finite command
  };

  static Expected<CommandLimits> create(const Params& params, double period);

  [[nodiscard]] Output step(const Vec<N>& current) noexcept;

  void reset(const Vec<N>& current = Vec<N>::Zero()) noexcept { previous_ = current; }
  const Vec<N>& previous() const noexcept { return previous_; }
  const Params& params() const noexcept { return params_; }

 private:
  CommandLimits(const Params& p, double period) : params_(p), period_(period) {}
  Params params_;
  double period_;
  Vec<N> previous_{Vec<N>::Zero()};
};

}  // namespace iad

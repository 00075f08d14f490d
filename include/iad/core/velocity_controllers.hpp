#pragma once
/// Velocity controllers that turn (v_d, a_d) into a motor current, per axis
/// (docs/control_law.md#velocity-control, docs/control_law.md#friction-compensation).
///
/// <pre>
///   open loop (eq. 9):   u = [M(q) a_d + C(q, v̂) v_d + g(q) + τ_f(v_d)] / K_f
///   PID (eq. 10):        u = K_P e + K_D (e[k] - e[k-1])/T + K_I T Σ e,   e = v_d - v̂ + v_c
///   computed torque:     u = LP2(u_ff - β_g g; f_ff) + β_g g + K_fb (v_d - v̂ + v_c) (C36)-(C37)
///                        u_ff = [β_m M a_d + β_c C v_d + β_g g + β_f τ_f(v_d) - ρ_h f_h] / K_f
///                        (ρ_h = 1 with force_feedforward, else 0: the paper's law)
/// </pre>
/// v_c is the virtual limits' hold correction (0 elsewhere). K_f [N/A] converts force to current.
/// The low-pass filters the model part only, never the feedback, and not the weight: g is no
/// noise, and a payload estimate that changes it acts at once (the same output while it is
/// constant). The PID integral is frozen
/// while the output is at the current limit and the error would push it further (anti-wind-up).
/// Units: v [m/s], a [m/s²], u [A]; gains in A·s/m. RT-safe: step() noexcept, no allocation.

#include <cstdint>
#include <variant>

#include "iad/core/dynamics_model.hpp"
#include "iad/core/enum_names.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/filters.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

enum class ControllerType : std::uint8_t { OpenLoop, Pid, ComputedTorque };

inline constexpr EnumName<ControllerType> kControllerTypeNames[] = {
    {ControllerType::OpenLoop, "openloop"},
    {ControllerType::Pid, "pid"},
    {ControllerType::ComputedTorque, "ct"}};
constexpr std::span<const EnumName<ControllerType>> enum_names(ControllerType) noexcept {
  return kControllerTypeNames;
}
constexpr const char* to_string(ControllerType e) noexcept {
  return name_in(enum_names(e), e);
}

/// What every velocity controller reads in one period.
template <int N>
struct VelocityControlInput {
  Vec<N> position{Vec<N>::Zero()};              ///< q [m]
  Vec<N> velocity{Vec<N>::Zero()};              ///< v̂, measured [m/s]
  Vec<N> velocity_desired{Vec<N>::Zero()};      ///< v_d[k] [m/s]
  Vec<N> acceleration_desired{Vec<N>::Zero()};  ///< a_d[k] [m/s²]
  Vec<N> velocity_correction{Vec<N>::Zero()};   ///< v_c, added to the feedback error [m/s]
  Vec<N> force{Vec<N>::Zero()};                 ///< f_h, the measured handle force [N]
};

template <int N>
struct VelocityControlOutput {
  Vec<N> current{Vec<N>::Zero()};      ///< u [A]
  Vec<N> feedforward{Vec<N>::Zero()};  ///< model part (after its low-pass) [A]
  StageFlags flags;                    ///< limited: integral frozen; invalid: non-finite input
};

/// The model's force for (q, v̂, v_d, a_d), term by term weighted by β, in amperes.
template <int N>
struct ModelWeights {
  Vec<N> inertia{Vec<N>::Ones()};
  Vec<N> coriolis{Vec<N>::Ones()};
  Vec<N> gravity{Vec<N>::Ones()};
  Vec<N> friction{Vec<N>::Ones()};
};

template <int N>
Vec<N> model_current(const DynamicsModel<N>& model, const VelocityControlInput<N>& in,
                     const ModelWeights<N>& w, const Vec<N>& force_constant) noexcept;

// ------------------------------------------------------------------------------------------
/// Open-loop inverse dynamics (paper eqs. 8-9): no feedback.
template <int N>
class OpenLoopController {
 public:
  static Expected<OpenLoopController> create(const Vec<N>& force_constant);
  [[nodiscard]] VelocityControlOutput<N> step(const DynamicsModel<N>& model,
                                              const VelocityControlInput<N>& in) noexcept;
  void reset(const DynamicsModel<N>&, const Vec<N>&) noexcept {}

 private:
  explicit OpenLoopController(const Vec<N>& kf) : force_constant_(kf) {}
  Vec<N> force_constant_;
};

// ------------------------------------------------------------------------------------------
template <int N>
struct PidParams {
  Vec<N> kp{Vec<N>::Constant(50.0)};  ///< K_P [A·s/m], >= 0 (paper §7.1: x 50, y 60)
  Vec<N> ki{Vec<N>::Zero()};          ///< K_I [A/m], >= 0 (paper: 0)
  Vec<N> kd{Vec<N>::Zero()};          ///< K_D [A·s²/m], >= 0 (paper: 0)
  bool gravity_feedforward{false};    ///< add g(q)/K_f (not in the paper; for a vertical axis)

  void validate(Validator& v) const;
};

template <int N>
class PidController {
 public:
  using Params = PidParams<N>;
  static Expected<PidController> create(const Params& params, const Vec<N>& force_constant,
                                        const Vec<N>& current_max, double period);
  [[nodiscard]] VelocityControlOutput<N> step(const DynamicsModel<N>& model,
                                              const VelocityControlInput<N>& in) noexcept;
  void reset(const DynamicsModel<N>& model, const Vec<N>& position) noexcept;
  const Vec<N>& integral() const noexcept { return integral_; }
  const Params& params() const noexcept { return params_; }

 private:
  PidController(const Params& p, const Vec<N>& kf, const Vec<N>& imax, double period)
      : params_(p), force_constant_(kf), current_max_(imax), period_(period) {}
  Params params_;
  Vec<N> force_constant_;
  Vec<N> current_max_;
  double period_;
  Vec<N> integral_{Vec<N>::Zero()};  // T Σ e
  Vec<N> error_prev_{Vec<N>::Zero()};
  bool fresh_{true};  // no previous error yet: no derivative kick
};

// ------------------------------------------------------------------------------------------
template <int N>
struct ComputedTorqueParams {
  Vec<N> feedback_gain{Vec<N>::Constant(40.0)};     ///< K_fb = m_I K_P [A·s/m], >= 0 (paper: 40)
  Vec<N> beta_inertia{Vec<N>::Constant(0.9)};       ///< β_m, in [0, 2] (paper §7.1: 0.9)
  Vec<N> beta_coriolis{Vec<N>::Ones()};             ///< β_c, in [0, 2]
  Vec<N> beta_gravity{Vec<N>::Ones()};              ///< β_g, in [0, 2]
  Vec<N> beta_friction{Vec<N>::Constant(0.9)};      ///< β_f, in [0, 2] (paper §7.1: 0.9)
  Vec<N> model_lowpass_hz{Vec<N>::Constant(10.0)};  ///< f_ff [Hz], 0: off (paper: "low-pass")
  /// Feed the measured handle force forward: u_ff -= f_h / K_f (not in the paper; the push
  /// then does not drive the device past v_d through the feedback's finite gain)
  bool force_feedforward{false};

  void validate(Validator& v, double period) const;
};

template <int N>
class ComputedTorqueController {
 public:
  using Params = ComputedTorqueParams<N>;
  static Expected<ComputedTorqueController> create(const Params& params,
                                                   const Vec<N>& force_constant, double period);
  [[nodiscard]] VelocityControlOutput<N> step(const DynamicsModel<N>& model,
                                              const VelocityControlInput<N>& in) noexcept;
  /// Sets the model low-pass to rest at the model current of standstill at q.
  void reset(const DynamicsModel<N>& model, const Vec<N>& position) noexcept;
  const Params& params() const noexcept { return params_; }

 private:
  ComputedTorqueController(const Params& p, const Vec<N>& kf, Lowpass2<N> lp);
  Vec<N> gravity_current(const DynamicsModel<N>& model, const Vec<N>& position) const noexcept;
  Params params_;
  Vec<N> force_constant_;
  ModelWeights<N> weights_;
  Lowpass2<N> lowpass_;
};

/// One of the three laws, chosen by the config's controller.type.
template <int N>
using VelocityController =
    std::variant<OpenLoopController<N>, PidController<N>, ComputedTorqueController<N>>;

/// The velocity controller of `type`, from its section's parameters; K_f and I_max from the
/// drive, T the period.
template <int N>
Expected<VelocityController<N>> create_velocity_controller(
    ControllerType type, const PidParams<N>& pid, const ComputedTorqueParams<N>& ct,
    const Vec<N>& force_constant, const Vec<N>& current_max, double period);

}  // namespace iad

#pragma once
/// Controller<N>: one control period of the admittance controller, as one explicit chain of
/// stages (docs/design.md#one-period-as-data; the equations: docs/control_law.md; the safety
/// functions: docs/safety.md):
///
/// <pre>
///   InputCheck                    the time, the accepted positions, v̂         → Measurement
///   ForceBias                     the sensor's bias out of the force (tare, tracking)
///   SafetyDetectors, SafeSpeed (SLS), SafePosition (SLP, SDI) → SafetyMonitor → SafeStop
///                                 the faults and the stop of each axis
///   ForceConditioning → VirtualLimits → VariableAdmittance, StabilityGuard → Admittance under the
///     AccelerationLimits → VelocitySaturation                   the target v*[k+1]
///   JerkLimiter                   the target on a free axis, a ramp to rest on a stopped one
///                                                                              → v_d, a_d
///   PayloadSupervisor             the model's payload, the standstill window on z
///   velocity controller (open loop, PID, computed torque) → LoadFeedback → CommandLimits
///                                                                              → the current
///   PowerStage                    STO, unmeasured axes, the current ramps, the brakes (SBC),
///                                 the drives' quick stop for an axis unmeasured too long
/// </pre>
/// Each stage owns its parameters and its state; what the chain carries from one period to
/// the next that no stage owns is ControllerState<N>. Every period it reports, per axis, which
/// stage limited and which saw invalid input. A frame that cannot be trusted (not finite,
/// frozen, backward, far ahead) measures nothing: the command ramps to the safe state (zero
/// current; the model's gravity and the brake on a weight-carrying axis) within
/// safety.invalid_frame_ramp_time, and never repeats. Nothing is enabled before every axis has
/// a valid position. RT-safe: step() is noexcept and never allocates, locks, throws or does I/O.

#include <cstdint>
#include <limits>
#include <memory>
#include <variant>

#include "iad/core/clone_ptr.hpp"
#include "iad/core/controller_params.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/frames.hpp"
#include "iad/core/safety_detectors.hpp"

namespace iad {

/// What the controller carries from one period to the next beside its stages.
template <int N>
struct ControllerState {
  bool enabled{false};           ///< enabled at the measured state (the first fully measured frame)
  std::uint32_t sequence{0};     ///< the last command frame's sequence number
  CommandFrame<N> last;          ///< the frame sent last period: v_d[k-1], a_d[k-1], u[k-1], safety
  AxisMask sos_violation;        ///< SafeStop's SOS violations last period, seen by the monitor
  AxisMask oscillation;          ///< StabilityGuard's failures last period, seen by the monitor
  bool reset_after_tare{false};  ///< reset_faults() retook a refused tare: it ends the reset
};

template <int N>
class Controller {
 public:
  using Params = ControllerParams<N>;

  /// Builds the controller with the decoupled-axes model of params.model.
  static Expected<Controller> create(const Params& params);
  /// Builds the controller around another dynamics model (params.model still gives the
  /// payload range and friction that the stop planning uses).
  static Expected<Controller> create(const Params& params, std::unique_ptr<DynamicsModel<N>> model);

  /// Copies clone the model: off the loop.
  Controller(const Controller&) = default;
  Controller& operator=(const Controller&) = default;
  Controller(Controller&&) noexcept = default;
  Controller& operator=(Controller&&) noexcept = default;

  /// Runs one control period. The first fresh frame with every position valid (and the first
  /// after reset()) enables the controller at the measured state: v_s = 0, filters at rest,
  /// x_ref = x; a braked axis is released once its drive holds the model's gravity.
  [[nodiscard]] CommandFrame<N> step(const SensorFrame<N>& frame) noexcept;

  /// The next measured frame re-enables the controller (latched faults and brakes stay).
  void reset() noexcept { st_.enabled = false; }

  /// The caller (the real-time loop) missed `missed` periods; the safety monitor counts them.
  void notify_overrun(int missed) noexcept { s_.monitor.notify_overrun(missed); }
  /// Clears latched safety faults unless a cause persists; true when cleared. Stopped axes
  /// then resume from the measured state (a braked one once its drive holds again). After a
  /// refused tare it takes the tare again and returns true: the faults are cleared when that
  /// tare ends accepted (force.tare_samples periods later), else stay latched.
  bool reset_faults() noexcept;
  /// Takes the live settings of `tuned`, a controller built by create() from this one's params
  /// with another `type`, `admittance` or `virtual_limits.enabled` (what `iadctl serve`
  /// changes while it runs), and keeps this one's state: v_s, x_ref, the faults, the stops. The
  /// stages that change are swapped (`tuned` gets the old ones, to be destroyed off the loop);
  /// a new velocity controller starts from `position`, as do the virtual limits turned on.
  /// RT-safe: swaps, no allocation.
  void adopt_tuning(Controller& tuned, const Vec<N>& position) noexcept;
  /// The safety part of the last command frame.
  const SafetyReport& safety() const noexcept { return st_.last.safety; }

  const Params& params() const noexcept { return params_; }
  const DynamicsModel<N>& model() const noexcept { return *model_; }
  const ControllerState<N>& state() const noexcept { return st_; }
  /// v_s, the admittance state.
  const Vec<N>& admittance_velocity() const noexcept { return s_.admittance.velocity(); }
  /// The variable admittance's damping c[k] of the last period (c_0 when it is off) [N·s/m].
  const Vec<N>& variable_damping() const noexcept { return s_.variable.damping(); }
  bool enabled() const noexcept { return st_.enabled; }

 private:
  /// The stages, in chain order, built by create().
  struct Stages {
    InputCheck<N> input;
    ForceBias<N> bias;
    SafetyDetectors<N> detectors;
    SafeSpeed<N> speed;
    SafePosition<N> position;
    SafetyMonitor<N> monitor;
    SafeStop<N> stop;
    ForceConditioning<N> force;
    VirtualLimits<N> limits;
    VariableAdmittance<N> variable;
    StabilityGuard<N> stability;
    Admittance<N> admittance;
    AccelerationLimits<N> acceleration;
    VelocitySaturation<N> saturation;
    JerkLimiter<N> jerk;
    PayloadSupervisor<N> payload;
    VelocityController<N> velocity;
    LoadFeedback<N> load;
    CommandLimits<N> command;
    PowerStage<N> power;
  };

  /// What the safety functions decided this period.
  struct Safety {
    SafetyDecision<N> decision;
    typename SafeStop<N>::Output stop;
    typename SafePosition<N>::Output limits;  // SLP, SDI
  };

  /// The paper's chain: the target v*[k+1] and what shaped it.
  struct Target {
    Vec<N> velocity;  // v*[k+1]: the saturated admittance state
    typename ForceConditioning<N>::Output force;
    typename VirtualLimits<N>::Output limits;
    typename AccelerationLimits<N>::Interval interval;
    typename Admittance<N>::Output admittance;
    StageFlags saturation;
  };

  /// v_d[k], a_d[k] and what the velocity controller needs beside them.
  struct Motion {
    Vec<N> velocity;        // v_d[k]
    Vec<N> acceleration;    // a_d[k]
    Vec<N> correction;      // v_c: the virtual limits' or SOS's position hold [m/s]
    Vec<N> force;           // the conditioned handle force, 0 where invalid [N]
    Vec<N> force_cancel;    // the gated-out force the drive cancels [N]
    AxisMask jerk_limited;  // the jerk limiter's output is not the target
  };

  Controller(const Params& p, std::unique_ptr<DynamicsModel<N>> model, Stages stages);

  void enable(const Measurement<N>& m) noexcept;
  void unbias(Measurement<N>& m) noexcept;
  /// A measurement that starts anew (an axis re-acquired, a re-based clock).
  void resync(const Measurement<N>& m) noexcept;
  /// The detectors on the measured state, the faults, the stop of each axis.
  Safety safety(const Measurement<N>& m, double dt) noexcept;
  /// The axes the operator drives: normal, measured, a hand on the handle, the brake open.
  AxisMask free_axes(const Measurement<N>& m, const Safety& sf) const noexcept;
  /// The paper's chain, from the handle force to the target v*[k+1].
  Target target(const Measurement<N>& m, const typename SafePosition<N>::Output& sdi) noexcept;
  /// The jerk limiter: v_d and a_d for this period, and the position holds.
  Motion motion(const Measurement<N>& m, const Safety& sf, AxisMask free,
                const Target& tg) noexcept;
  /// What limited and what was invalid, per axis, into out.
  void trace(const Measurement<N>& m, AxisMask free, const Target& tg, AxisMask jerk_limited,
             CommandFrame<N>& out) const noexcept;
  /// The payload online on the weight-carrying axis; the model and the detectors follow it.
  void supervise_payload(const Measurement<N>& m, const Vec<N>& force, double dt) noexcept;
  /// The velocity controller and the command limits: the current, into out.
  void command(const Measurement<N>& m, const Motion& mo, CommandFrame<N>& out) noexcept;
  /// STO, the current ramps of unpowered axes, SBC, the drives' quick stop (drive_current: the
  /// drives' own, NaN where unknown) and the report: the frame to send.
  void power(const Measurement<N>& m, const typename SafeStop<N>::Output& stop, double dt,
             CommandFrame<N>& out, const Vec<N>& drive_current) noexcept;
  /// A period that measured nothing: the command ramps to the safe state.
  CommandFrame<N> unmeasured(const Measurement<N>& m, double dt) noexcept;
  /// The current each axis falls back to without measurement: the model's gravity or 0.
  Vec<N> safe_current(const Vec<N>& position) const noexcept;

  static inline const Vec<N> kUnknown{Vec<N>::Constant(std::numeric_limits<double>::quiet_NaN())};

  Params params_;
  ClonePtr<DynamicsModel<N>> model_;
  Stages s_;
  ControllerState<N> st_;
};

}  // namespace iad

#pragma once
/// CiA 402 (IEC 61800-7-201) drive profile: the state machine's words, the drive's side of the
/// machine (for an emulated drive) and the master's enable sequence, without I/O
/// (docs/devices.md#cia-402). The PDO codec (cia402_pdo.hpp) carries the words over CAN frames.
///
/// Statusword 0x6041 (state = statusword & mask == value):
/// <pre>
///   Not ready to switch on   0x004F 0x0000     Switched on              0x006F 0x0023
///   Switch on disabled       0x004F 0x0040     Operation enabled        0x006F 0x0027
///   Ready to switch on       0x006F 0x0021     Quick stop active        0x006F 0x0007
///   Fault reaction active    0x004F 0x000F     Fault                    0x004F 0x0008
/// </pre>
/// Controlword 0x6040: shutdown 0x0006, switch on 0x0007, enable operation 0x000F, disable
/// voltage 0x0000, quick stop 0x0002, disable operation 0x0007, fault reset: bit 7 rising.
///
/// RT-safe: every member is noexcept and allocation-free.

#include <cstdint>

namespace iad::device::cia402 {

enum class State : std::uint8_t {
  NotReadyToSwitchOn,
  SwitchOnDisabled,
  ReadyToSwitchOn,
  SwitchedOn,
  OperationEnabled,
  QuickStopActive,
  FaultReactionActive,
  Fault,
  Unknown,  ///< a statusword that matches no state
};

const char* to_string(State s) noexcept;

/// The state a statusword reports.
State decode_state(std::uint16_t statusword) noexcept;

/// The statusword a drive in `s` reports: the state's bits, voltage enabled (bit 4) where the
/// power stage is on, and remote (bit 9).
std::uint16_t statusword_of(State s) noexcept;

namespace controlword {
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kDisableOperation = 0x0007;
inline constexpr std::uint16_t kFaultResetBit = 0x0080;
}  // namespace controlword

/// Modes of operation 0x6060.
enum class Mode : std::int8_t {
  CyclicSynchronousPosition = 8,
  CyclicSynchronousVelocity = 9,
  CyclicSynchronousTorque = 10,
};

/// Quick stop option code 0x605A: what the drive does on a quick stop (the two modelled here).
enum class QuickStopOption : std::int16_t {
  RampThenDisable = 2,  ///< slow down on the quick stop ramp, then Switch on disabled
  RampAndStay = 6,      ///< slow down on the quick stop ramp and stay in Quick stop active
};

/// Abort connection option code 0x6007: what the drive does when its master goes silent.
enum class AbortConnection : std::int16_t {
  NoAction = 0,
  Fault = 1,
  DisableVoltage = 2,
  QuickStop = 3,
};

/// The drive's side of the state machine (transitions 0 to 16), as a drive runs it: fed the
/// controlword each cycle and told of faults and of the end of a quick stop. Quick stop option
/// code 2 (quick-stop ramp, then Switch on disabled; no transition 16) or 6 (quick-stop ramp,
/// then the drive holds in Quick stop active until enable operation, transition 16, or disable
/// voltage, 12). Fault reset only on the rising edge of bit 7, in Fault.
class DriveStateMachine {
 public:
  /// Power-on: Not ready to switch on, then Switch on disabled at the first cycle.
  explicit DriveStateMachine(QuickStopOption quick_stop = QuickStopOption::RampThenDisable)
      : quick_stop_(quick_stop) {}

  /// One cycle with the master's controlword.
  void on_controlword(std::uint16_t cw) noexcept;
  /// The drive detected a fault (transition 13): Fault reaction active (its fault reaction,
  /// 0x605E, runs: the emulator ramps to rest) until on_fault_reaction_done().
  void on_fault() noexcept;
  /// The fault reaction is over (transition 14): Fault, torque off.
  void on_fault_reaction_done() noexcept;
  /// The quick-stop ramp has brought the motor to rest: option code 2, transition 12 (6: the
  /// drive stays in Quick stop active and holds).
  void on_quick_stop_done() noexcept;
  /// The master went silent: the reaction of `code` (0x6007).
  void on_abort_connection(AbortConnection code) noexcept;

  State state() const noexcept { return state_; }
  QuickStopOption quick_stop_option() const noexcept { return quick_stop_; }
  std::uint16_t statusword() const noexcept { return statusword_of(state_); }
  /// The power stage follows the torque target (Operation enabled).
  bool follows_target() const noexcept { return state_ == State::OperationEnabled; }
  /// The power stage holds torque: operation enabled, or ramping a quick stop or fault reaction.
  bool torque_on() const noexcept;

 private:
  QuickStopOption quick_stop_{QuickStopOption::RampThenDisable};
  State state_{State::NotReadyToSwitchOn};
  std::uint16_t last_cw_{0};
};

/// What the master wants of a drive.
enum class Request : std::uint8_t {
  Disable,    ///< Switch on disabled, no torque
  Enable,     ///< Operation enabled, following the target
  QuickStop,  ///< stop by the drive's quick-stop ramp (option code 6: and hold there)
};

/// The master's side: the controlword for each cycle from the drive's statusword, walking the
/// enable sequence (Switch on disabled -> shutdown -> Ready -> switch on -> Switched on ->
/// enable operation -> Operation enabled). Enable asked of a drive in Quick stop active sends
/// enable operation: transition 16 for option code 6 (the controller takes the axis back), and
/// nothing for option code 2 until its ramp ends in Switch on disabled, whence the sequence
/// goes on. A drive in Fault stays there: it is reset only when reset_fault() is called (the
/// rising edge of bit 7 is sent once), never automatically.
class DriveMaster {
 public:
  void request(Request r) noexcept { request_ = r; }
  Request requested() const noexcept { return request_; }
  /// Ask for one fault reset of a drive in Fault (sent as the next cycle's rising edge).
  void reset_fault() noexcept {
    reset_pending_ = true;
    reset_sent_ = false;
  }
  /// The controlword for this cycle, from the statusword just received.
  std::uint16_t controlword(std::uint16_t statusword) noexcept;
  /// The drive is in Operation enabled and follows the target.
  bool enabled() const noexcept { return last_state_ == State::OperationEnabled; }
  State drive_state() const noexcept { return last_state_; }

 private:
  Request request_{Request::Disable};
  bool reset_pending_{false};
  bool reset_sent_{false};
  State last_state_{State::Unknown};
};

}  // namespace iad::device::cia402

#include "iad/device/cia402.hpp"

namespace iad::device::cia402 {

const char* to_string(State s) noexcept {
  switch (s) {
    case State::NotReadyToSwitchOn:
      return "not-ready-to-switch-on";
    case State::SwitchOnDisabled:
      return "switch-on-disabled";
    case State::ReadyToSwitchOn:
      return "ready-to-switch-on";
    case State::SwitchedOn:
      return "switched-on";
    case State::OperationEnabled:
      return "operation-enabled";
    case State::QuickStopActive:
      return "quick-stop-active";
    case State::FaultReactionActive:
      return "fault-reaction-active";
    case State::Fault:
      return "fault";
    case State::Unknown:
      break;
  }
  return "unknown";
}

State decode_state(std::uint16_t sw) noexcept {
  // the 0x004F states first: they do not look at bit 5
  switch (sw & 0x004F) {
    case 0x0000:
      return State::NotReadyToSwitchOn;
    case 0x0040:
      return State::SwitchOnDisabled;
    case 0x000F:
      return State::FaultReactionActive;
    case 0x0008:
      return State::Fault;
    default:
      break;
  }
  switch (sw & 0x006F) {
    case 0x0021:
      return State::ReadyToSwitchOn;
    case 0x0023:
      return State::SwitchedOn;
    case 0x0027:
      return State::OperationEnabled;
    case 0x0007:
      return State::QuickStopActive;
    default:
      break;
  }
  return State::Unknown;
}

std::uint16_t statusword_of(State s) noexcept {
  constexpr std::uint16_t kVoltage = 0x0010, kRemote = 0x0200;
  switch (s) {
    case State::NotReadyToSwitchOn:
      return kRemote;
    case State::SwitchOnDisabled:
      return 0x0040 | kRemote;
    case State::ReadyToSwitchOn:
      return 0x0021 | kVoltage | kRemote;
    case State::SwitchedOn:
      return 0x0023 | kVoltage | kRemote;
    case State::OperationEnabled:
      return 0x0027 | kVoltage | kRemote;
    case State::QuickStopActive:
      return 0x0007 | kVoltage | kRemote;
    case State::FaultReactionActive:
      return 0x000F | kVoltage | kRemote;
    case State::Fault:
      return 0x0008 | kRemote;
    case State::Unknown:
      break;
  }
  return 0x0008 | kRemote;  // reported as Fault: never as a state that holds torque
}

bool DriveStateMachine::torque_on() const noexcept {
  return state_ == State::OperationEnabled || state_ == State::QuickStopActive ||
         state_ == State::FaultReactionActive;
}

void DriveStateMachine::on_controlword(std::uint16_t cw) noexcept {
  const bool reset_edge = (cw & 0x0080) != 0 && (last_cw_ & 0x0080) == 0;
  last_cw_ = cw;
  // the commands, by their masks (bits 7, 3, 2, 1, 0)
  const bool disable_voltage = (cw & 0x0082) == 0x0000;
  const bool quick_stop = (cw & 0x0086) == 0x0002;
  const bool shutdown = (cw & 0x0087) == 0x0006;
  const bool switch_on = (cw & 0x008F) == 0x0007;  // also: disable operation
  const bool enable = (cw & 0x008F) == 0x000F;
  switch (state_) {
    case State::NotReadyToSwitchOn:
      state_ = State::SwitchOnDisabled;  // 1: initialisation done
      break;
    case State::SwitchOnDisabled:
      if (shutdown) state_ = State::ReadyToSwitchOn;  // 2
      break;
    case State::ReadyToSwitchOn:
      if (disable_voltage || quick_stop) {
        state_ = State::SwitchOnDisabled;  // 7
      } else if (enable) {
        state_ = State::OperationEnabled;  // 3 + 4
      } else if (switch_on) {
        state_ = State::SwitchedOn;  // 3
      }
      break;
    case State::SwitchedOn:
      if (disable_voltage || quick_stop) {
        state_ = State::SwitchOnDisabled;  // 10
      } else if (shutdown) {
        state_ = State::ReadyToSwitchOn;  // 6
      } else if (enable) {
        state_ = State::OperationEnabled;  // 4
      }
      break;
    case State::OperationEnabled:
      if (disable_voltage) {
        state_ = State::SwitchOnDisabled;  // 9
      } else if (quick_stop) {
        state_ = State::QuickStopActive;  // 11
      } else if (shutdown) {
        state_ = State::ReadyToSwitchOn;  // 8
      } else if (switch_on) {
        state_ = State::SwitchedOn;  // 5
      }
      break;
    case State::QuickStopActive:
      if (disable_voltage) {
        state_ = State::SwitchOnDisabled;  // 12
      } else if (enable && quick_stop_ == QuickStopOption::RampAndStay) {
        state_ = State::OperationEnabled;  // 16 (option codes 5 to 8 only)
      }
      break;
    case State::FaultReactionActive:
      break;  // 14 comes when the reaction is over (on_fault_reaction_done)
    case State::Fault:
      if (reset_edge) state_ = State::SwitchOnDisabled;  // 15
      break;
    case State::Unknown:
      state_ = State::Fault;
      break;
  }
}

void DriveStateMachine::on_fault() noexcept {
  if (state_ != State::Fault) state_ = State::FaultReactionActive;  // 13
}

void DriveStateMachine::on_fault_reaction_done() noexcept {
  if (state_ == State::FaultReactionActive) state_ = State::Fault;  // 14
}

void DriveStateMachine::on_quick_stop_done() noexcept {
  if (state_ == State::QuickStopActive && quick_stop_ == QuickStopOption::RampThenDisable)
    state_ = State::SwitchOnDisabled;  // 12 (option code 6: it stays, holding)
}

void DriveStateMachine::on_abort_connection(AbortConnection code) noexcept {
  switch (code) {
    case AbortConnection::NoAction:
      break;
    case AbortConnection::Fault:
      on_fault();
      break;
    case AbortConnection::DisableVoltage:
      if (state_ != State::Fault && state_ != State::FaultReactionActive)
        state_ = State::SwitchOnDisabled;
      break;
    case AbortConnection::QuickStop:
      if (state_ == State::OperationEnabled) {
        state_ = State::QuickStopActive;
      } else if (state_ == State::ReadyToSwitchOn || state_ == State::SwitchedOn) {
        state_ = State::SwitchOnDisabled;
      }
      break;
  }
}

std::uint16_t DriveMaster::controlword(std::uint16_t statusword) noexcept {
  namespace cw = controlword;
  const State s = decode_state(statusword);
  last_state_ = s;
  if (s == State::Fault || s == State::FaultReactionActive) {
    // never an automatic reset: a rising edge of bit 7 only when asked, once
    if (s == State::Fault && reset_pending_ && !reset_sent_) {
      reset_sent_ = true;
      reset_pending_ = false;
      return cw::kFaultResetBit;
    }
    return cw::kDisableVoltage;  // bit 7 low: a later request makes a new edge
  }
  reset_pending_ = false;
  switch (request_) {
    case Request::Disable:
      return cw::kDisableVoltage;
    case Request::QuickStop:
      // in Operation enabled: transition 11; elsewhere quick stop disables (7, 10, 12)
      return cw::kQuickStop;
    case Request::Enable:
      switch (s) {
        case State::SwitchOnDisabled:
        case State::NotReadyToSwitchOn:
        case State::Unknown:
          return cw::kShutdown;  // 2
        case State::ReadyToSwitchOn:
          return cw::kSwitchOn;  // 3
        case State::SwitchedOn:
        case State::OperationEnabled:
          return cw::kEnableOperation;  // 4, then hold
        case State::QuickStopActive:
          // 16 (option code 6); option code 2 ignores it and ends its ramp in Switch on
          // disabled, whence the sequence goes on
          return cw::kEnableOperation;
        case State::FaultReactionActive:
        case State::Fault:
          break;
      }
      break;
  }
  return cw::kDisableVoltage;
}

}  // namespace iad::device::cia402

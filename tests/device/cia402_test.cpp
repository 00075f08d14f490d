// CiA 402: the statusword masks of the profile's table, the drive's transitions 0 to 16 by the
// controlwords the profile gives, the master's enable sequence against the drive's machine,
// no automatic fault reset; the PDO bytes written out by hand (CANopen: little-endian).
#include <gtest/gtest.h>

#include <vector>

#include "iad/device/cia402.hpp"
#include "iad/device/cia402_pdo.hpp"
#include "no_alloc.hpp"

namespace c4 = iad::device::cia402;
using c4::State;

namespace {

TEST(Cia402, StatuswordsDecodeByTheProfilesMasks) {
  const std::vector<std::pair<std::uint16_t, State>> table{
      {0x0000, State::NotReadyToSwitchOn},  {0x0040, State::SwitchOnDisabled},
      {0x0021, State::ReadyToSwitchOn},     {0x0023, State::SwitchedOn},
      {0x0027, State::OperationEnabled},    {0x0007, State::QuickStopActive},
      {0x000F, State::FaultReactionActive}, {0x0008, State::Fault}};
  for (const auto& [sw, state] : table) {
    EXPECT_EQ(c4::decode_state(sw), state) << std::hex << sw;
    // the bits the masks leave out change nothing (warning 7, remote 9, target reached 10, ...)
    EXPECT_EQ(c4::decode_state(static_cast<std::uint16_t>(sw | 0xFF80)), state) << std::hex << sw;
    EXPECT_EQ(c4::decode_state(c4::statusword_of(state)), state);
  }
  EXPECT_EQ(c4::decode_state(0x0237), State::OperationEnabled);  // a live drive's word
  EXPECT_EQ(c4::decode_state(0x0001), State::Unknown);
  // an unknown state is never reported as one that holds torque
  EXPECT_EQ(c4::decode_state(c4::statusword_of(State::Unknown)), State::Fault);
}

// the transitions, each by its controlword (docs/devices.md, the profile's numbering)
TEST(Cia402, TheDriveTakesEachTransitionOnItsControlword) {
  namespace cw = c4::controlword;
  const auto at = [](State s) {
    c4::DriveStateMachine d;
    d.on_controlword(0);  // 1: Switch on disabled
    if (s == State::SwitchOnDisabled) return d;
    d.on_controlword(cw::kShutdown);  // 2
    if (s == State::ReadyToSwitchOn) return d;
    d.on_controlword(cw::kSwitchOn);  // 3
    if (s == State::SwitchedOn) return d;
    d.on_controlword(cw::kEnableOperation);  // 4
    if (s == State::OperationEnabled) return d;
    d.on_controlword(cw::kQuickStop);  // 11
    return d;
  };
  struct Case {
    State from;
    std::uint16_t controlword;
    State to;
    int transition;
  };
  const Case cases[] = {
      {State::SwitchOnDisabled, cw::kShutdown, State::ReadyToSwitchOn, 2},
      {State::ReadyToSwitchOn, cw::kSwitchOn, State::SwitchedOn, 3},
      {State::SwitchedOn, cw::kEnableOperation, State::OperationEnabled, 4},
      {State::OperationEnabled, cw::kDisableOperation, State::SwitchedOn, 5},
      {State::SwitchedOn, cw::kShutdown, State::ReadyToSwitchOn, 6},
      {State::ReadyToSwitchOn, cw::kDisableVoltage, State::SwitchOnDisabled, 7},
      {State::ReadyToSwitchOn, cw::kQuickStop, State::SwitchOnDisabled, 7},
      {State::OperationEnabled, cw::kShutdown, State::ReadyToSwitchOn, 8},
      {State::OperationEnabled, cw::kDisableVoltage, State::SwitchOnDisabled, 9},
      {State::SwitchedOn, cw::kDisableVoltage, State::SwitchOnDisabled, 10},
      {State::SwitchedOn, cw::kQuickStop, State::SwitchOnDisabled, 10},
      {State::OperationEnabled, cw::kQuickStop, State::QuickStopActive, 11},
      {State::QuickStopActive, cw::kDisableVoltage, State::SwitchOnDisabled, 12},
      // option code 2: enable operation does not leave Quick stop active (no 16)
      {State::QuickStopActive, cw::kEnableOperation, State::QuickStopActive, 16},
  };
  for (const auto& c : cases) {
    auto d = at(c.from);
    ASSERT_EQ(d.state(), c.from) << c.transition;
    d.on_controlword(c.controlword);
    EXPECT_EQ(d.state(), c.to) << "transition " << c.transition;
  }
  auto d = at(State::QuickStopActive);
  EXPECT_TRUE(d.torque_on());  // the ramp holds torque
  d.on_quick_stop_done();      // 12
  EXPECT_EQ(d.state(), State::SwitchOnDisabled);
  EXPECT_FALSE(d.torque_on());
}

TEST(Cia402, TheMasterEnablesTheDriveInFourCycles) {
  c4::DriveStateMachine drive;
  c4::DriveMaster master;
  master.request(c4::Request::Enable);
  int cycles = 0;
  for (; cycles < 10 && !drive.follows_target(); ++cycles)
    drive.on_controlword(master.controlword(drive.statusword()));
  EXPECT_TRUE(drive.follows_target());
  EXPECT_EQ(cycles, 4);  // init, shutdown, switch on, enable operation
  (void)master.controlword(drive.statusword());
  EXPECT_TRUE(master.enabled());
  // quick stop requested: the ramp, then Switch on disabled
  master.request(c4::Request::QuickStop);
  drive.on_controlword(master.controlword(drive.statusword()));
  EXPECT_EQ(drive.state(), State::QuickStopActive);
  drive.on_quick_stop_done();
  drive.on_controlword(master.controlword(drive.statusword()));
  EXPECT_EQ(drive.state(), State::SwitchOnDisabled);
  master.request(c4::Request::Disable);
  drive.on_controlword(master.controlword(drive.statusword()));
  EXPECT_FALSE(drive.torque_on());
}

// quick stop option code 6 (0x605A): the ramp, then the drive stays in Quick stop active and
// holds; enable operation leaves it (transition 16), disable voltage too (12); the master's
// Enable asks for 16, and an option-2 drive ignores it until its ramp has ended in Switch on
// disabled, whence the enable sequence goes on
TEST(Cia402, OptionCodeSixStaysInQuickStopActiveUntilEnableOperation) {
  namespace cw = c4::controlword;
  c4::DriveStateMachine drive(c4::QuickStopOption::RampAndStay);
  EXPECT_EQ(drive.quick_stop_option(), c4::QuickStopOption::RampAndStay);
  c4::DriveMaster master;
  master.request(c4::Request::Enable);
  for (int k = 0; k < 5; ++k)
    drive.on_controlword(master.controlword(drive.statusword()));
  ASSERT_TRUE(drive.follows_target());
  master.request(c4::Request::QuickStop);
  drive.on_controlword(master.controlword(drive.statusword()));  // 11
  EXPECT_EQ(drive.state(), State::QuickStopActive);
  EXPECT_EQ(drive.statusword() & 0x006F, 0x0007);  // "Quick stop active"
  drive.on_quick_stop_done();                      // at rest: it stays, holding
  for (int k = 0; k < 5; ++k)
    drive.on_controlword(master.controlword(drive.statusword()));
  EXPECT_EQ(drive.state(), State::QuickStopActive);
  EXPECT_TRUE(drive.torque_on());
  EXPECT_FALSE(drive.follows_target()) << "the target torque is not followed";
  // taken back: enable operation, transition 16, in one cycle
  master.request(c4::Request::Enable);
  EXPECT_EQ(master.controlword(drive.statusword()), cw::kEnableOperation);
  drive.on_controlword(cw::kEnableOperation);
  EXPECT_EQ(drive.state(), State::OperationEnabled);
  EXPECT_TRUE(drive.follows_target());
  // 12 from Quick stop active with option code 6
  drive.on_controlword(cw::kQuickStop);
  ASSERT_EQ(drive.state(), State::QuickStopActive);
  drive.on_controlword(cw::kDisableVoltage);
  EXPECT_EQ(drive.state(), State::SwitchOnDisabled);

  // option code 2, asked to enable while it ramps: enable operation is ignored; once the ramp
  // ends in Switch on disabled the sequence walks it back to Operation enabled
  c4::DriveStateMachine two;
  c4::DriveMaster m2;
  m2.request(c4::Request::Enable);
  for (int k = 0; k < 5; ++k)
    two.on_controlword(m2.controlword(two.statusword()));
  two.on_controlword(cw::kQuickStop);
  ASSERT_EQ(two.state(), State::QuickStopActive);
  two.on_controlword(m2.controlword(two.statusword()));
  EXPECT_EQ(two.state(), State::QuickStopActive);
  two.on_quick_stop_done();
  EXPECT_EQ(two.state(), State::SwitchOnDisabled);
  int cycles = 0;
  for (; cycles < 10 && !two.follows_target(); ++cycles)
    two.on_controlword(m2.controlword(two.statusword()));
  EXPECT_TRUE(two.follows_target());
  EXPECT_EQ(cycles, 3);  // shutdown, switch on, enable operation
}

TEST(Cia402, AFaultIsResetOnlyWhenAskedByOneRisingEdge) {
  c4::DriveStateMachine drive;
  c4::DriveMaster master;
  master.request(c4::Request::Enable);
  for (int k = 0; k < 5; ++k)
    drive.on_controlword(master.controlword(drive.statusword()));
  ASSERT_TRUE(drive.follows_target());
  drive.on_fault();  // 13
  EXPECT_EQ(drive.state(), State::FaultReactionActive);
  for (int k = 0; k < 10; ++k)  // the reaction runs (its ramp) whatever the master sends
    drive.on_controlword(master.controlword(drive.statusword()));
  EXPECT_EQ(drive.state(), State::FaultReactionActive);
  EXPECT_TRUE(drive.torque_on()) << "the reaction's ramp has torque";
  drive.on_fault_reaction_done();  // 14
  // the master keeps asking for Enable; the drive stays in Fault: no automatic reset
  for (int k = 0; k < 100; ++k) {
    const std::uint16_t w = master.controlword(drive.statusword());
    EXPECT_EQ(w & c4::controlword::kFaultResetBit, 0) << k;
    drive.on_controlword(w);
  }
  EXPECT_EQ(drive.state(), State::Fault);
  EXPECT_FALSE(drive.torque_on());
  // asked once: one edge, Switch on disabled (15), then the enable sequence again
  master.reset_fault();
  int edges = 0;
  std::uint16_t previous = 0;
  for (int k = 0; k < 6; ++k) {
    const std::uint16_t w = master.controlword(drive.statusword());
    edges += (w & 0x80) && !(previous & 0x80) ? 1 : 0;
    previous = w;
    drive.on_controlword(w);
  }
  EXPECT_EQ(edges, 1);
  EXPECT_TRUE(drive.follows_target());
  // a cause that persists: the drive faults again; a second request makes a second edge
  drive.on_fault();
  drive.on_fault_reaction_done();
  drive.on_controlword(master.controlword(drive.statusword()));
  ASSERT_EQ(drive.state(), State::Fault);
  master.reset_fault();
  EXPECT_EQ(master.controlword(drive.statusword()), c4::controlword::kFaultResetBit);
}

TEST(Cia402, TheAbortConnectionOptionCodeSaysWhatASilentMasterCauses) {
  const auto enabled = [] {
    c4::DriveStateMachine d;
    c4::DriveMaster m;
    m.request(c4::Request::Enable);
    for (int k = 0; k < 5; ++k)
      d.on_controlword(m.controlword(d.statusword()));
    return d;
  };
  auto d = enabled();
  d.on_abort_connection(c4::AbortConnection::QuickStop);
  EXPECT_EQ(d.state(), State::QuickStopActive);
  d = enabled();
  d.on_abort_connection(c4::AbortConnection::Fault);
  EXPECT_EQ(d.state(), State::FaultReactionActive);
  d = enabled();
  d.on_abort_connection(c4::AbortConnection::DisableVoltage);
  EXPECT_EQ(d.state(), State::SwitchOnDisabled);
  d = enabled();
  d.on_abort_connection(c4::AbortConnection::NoAction);
  EXPECT_EQ(d.state(), State::OperationEnabled);
}

TEST(Cia402, PdosAreTheBytesOfTheLayout) {
  c4::DriveCommand c;
  c.controlword = 0x000F;
  c.mode = c4::Mode::CyclicSynchronousTorque;
  c.target_torque = -500;  // 0xFE0C
  c.torque_offset = 258;   // 0x0102
  c.target_velocity = -2;  // 0xFFFFFFFE
  c.velocity_offset = 0x01020304;
  const auto f = c4::encode_command(3, c);
  EXPECT_EQ(f[0].id, 0x203);
  EXPECT_EQ(f[0].length, 7);
  EXPECT_EQ(std::vector<std::uint8_t>(f[0].data.begin(), f[0].data.begin() + 7),
            (std::vector<std::uint8_t>{0x0F, 0x00, 0x0A, 0x0C, 0xFE, 0x02, 0x01}));
  EXPECT_EQ(f[1].id, 0x303);
  EXPECT_EQ(std::vector<std::uint8_t>(f[1].data.begin(), f[1].data.end()),
            (std::vector<std::uint8_t>{0xFE, 0xFF, 0xFF, 0xFF, 0x04, 0x03, 0x02, 0x01}));
  c4::DriveCommand back;
  EXPECT_TRUE(c4::apply_command_frame(f[0], back));
  EXPECT_TRUE(c4::apply_command_frame(f[1], back));
  EXPECT_EQ(back.controlword, 0x000F);
  EXPECT_EQ(back.mode, c4::Mode::CyclicSynchronousTorque);
  EXPECT_EQ(back.target_torque, -500);
  EXPECT_EQ(back.torque_offset, 258);
  EXPECT_EQ(back.target_velocity, -2);
  EXPECT_EQ(back.velocity_offset, 0x01020304);
  c4::DriveFeedback fb{0x0237, 10, -1000, -123456, 7890};
  const auto t = c4::encode_feedback(127, fb);
  EXPECT_EQ(t[0].id, 0x1FF);
  EXPECT_EQ(t[1].id, 0x2FF);
  c4::DriveFeedback fb2;
  EXPECT_TRUE(c4::apply_feedback_frame(t[0], fb2));
  EXPECT_TRUE(c4::apply_feedback_frame(t[1], fb2));
  EXPECT_EQ(fb2.statusword, 0x0237);
  EXPECT_EQ(fb2.torque_actual, -1000);
  EXPECT_EQ(fb2.position_actual, -123456);
  EXPECT_EQ(fb2.velocity_actual, 7890);
  // a command frame is not feedback, a short frame is refused, node 0 and 128 are no PDOs
  EXPECT_FALSE(c4::apply_feedback_frame(f[0], fb2));
  auto shorter = t[0];
  shorter.length = 4;
  EXPECT_FALSE(c4::apply_feedback_frame(shorter, fb2));
  EXPECT_FALSE(c4::pdo_id(0x180));  // node 0
  EXPECT_FALSE(c4::pdo_id(0x200));  // TPDO1 of node 128, RPDO1 of node 0: neither is a node
  EXPECT_FALSE(c4::pdo_id(0x800));  // above 11 bits
  ASSERT_TRUE(c4::pdo_id(0x181));
  EXPECT_EQ(c4::pdo_id(0x181)->function, c4::kTpdo1);
  EXPECT_EQ(c4::pdo_id(0x181)->node, 1);
  ASSERT_TRUE(c4::pdo_id(0x37F));
  EXPECT_EQ(c4::pdo_id(0x37F)->function, c4::kRpdo2);
  EXPECT_EQ(c4::pdo_id(0x37F)->node, 127);
}

TEST(Cia402, DatagramsCarryFramesOfSeveralNodesAndRefuseMalformedBytes) {
  std::vector<c4::CanFrame> frames;
  for (int node = 1; node <= 4; ++node) {
    const auto f =
        c4::encode_feedback(node, {0x0027, 10, static_cast<std::int16_t>(node), node, -node});
    frames.insert(frames.end(), f.begin(), f.end());
  }
  std::array<std::uint8_t, c4::kMaxDatagram> buf{};
  const std::size_t n = c4::encode_datagram(0xA1B2C3D4u, frames, buf);
  ASSERT_EQ(n, 8u + 8u * 11u);
  EXPECT_EQ(buf[0], 'I');
  EXPECT_EQ(buf[3], 8);
  EXPECT_EQ(buf[4], 0xA1);
  EXPECT_EQ(buf[7], 0xD4);
  EXPECT_EQ(buf[8], 0x01);  // COB-ID 0x181, big-endian
  EXPECT_EQ(buf[9], 0x81);
  std::array<c4::CanFrame, c4::kMaxFrames> out{};
  const auto d = c4::decode_datagram(std::span<const std::uint8_t>(buf.data(), n), out);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->sequence, 0xA1B2C3D4u);
  ASSERT_EQ(d->frames, 8u);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(out[k].id, frames[k].id);
    EXPECT_EQ(out[k].data, frames[k].data);
  }
  const auto bad = [&](std::size_t at, std::uint8_t value, std::size_t size) {
    auto b = buf;
    b[at] = value;
    return !c4::decode_datagram(std::span<const std::uint8_t>(b.data(), size), out);
  };
  EXPECT_TRUE(bad(0, 'X', n));      // magic
  EXPECT_TRUE(bad(2, 2, n));        // version
  EXPECT_TRUE(bad(3, 9, n));        // count against the size
  EXPECT_TRUE(bad(3, 0, 8));        // no frames
  EXPECT_TRUE(bad(10, 9, n));       // a length above 8
  EXPECT_TRUE(bad(8, 0x08, n));     // a COB-ID above 11 bits
  EXPECT_TRUE(bad(0, 'I', n - 1));  // cut
  EXPECT_EQ(c4::encode_datagram(1, {}, buf), 0u);
  EXPECT_EQ(c4::encode_datagram(1, frames, std::span<std::uint8_t>(buf.data(), 20)), 0u);
}

TEST(Cia402, TheCodecAndTheMachinesAllocateNothing) {
  c4::DriveStateMachine drive;
  c4::DriveMaster master;
  master.request(c4::Request::Enable);
  std::array<std::uint8_t, c4::kMaxDatagram> buf{};
  std::array<c4::CanFrame, c4::kMaxFrames> out{};
  c4::DriveCommand cmd;
  const std::size_t before = iad::test::allocations_so_far();
  for (int k = 0; k < 1000; ++k) {
    cmd.controlword = master.controlword(drive.statusword());
    const auto frames = c4::encode_command(5, cmd);
    const std::size_t n = c4::encode_datagram(static_cast<std::uint32_t>(k), frames, buf);
    const auto d = c4::decode_datagram(std::span<const std::uint8_t>(buf.data(), n), out);
    c4::DriveCommand seen;
    for (std::size_t j = 0; d && j < d->frames; ++j)
      (void)c4::apply_command_frame(out[j], seen);
    drive.on_controlword(seen.controlword);
  }
  EXPECT_EQ(iad::test::allocations_so_far(), before);
  EXPECT_TRUE(drive.follows_target());
}

}  // namespace

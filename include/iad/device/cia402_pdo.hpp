#pragma once
/// The CiA 402 process data of one drive in CAN frames (CANopen, CiA 301: little-endian data,
/// default COB-IDs), and the UDP datagram that carries CAN frames of several nodes on one
/// endpoint. No I/O: the SocketCAN and UDP transports move these bytes.
///
/// <pre>
///   RPDO1 0x200+node  controlword u16 | modes of operation i8 | target torque i16 (‰ of rated)
///                     | torque offset i16 (‰)                                       7 bytes
///   RPDO2 0x300+node  target velocity i32 (counts/s) | velocity offset i32          8 bytes
///   TPDO1 0x180+node  statusword u16 | modes display i8 | torque actual i16 (‰)     5 bytes
///   TPDO2 0x280+node  position actual i32 (counts) | velocity actual i32 (counts/s) 8 bytes
///
///   UDP datagram:  'I' 'C' | version 1 | frame count n (1..32) | sequence u32 (big-endian)
///                  | n x (COB-ID u16 big-endian | length u8 | 8 data bytes)
/// </pre>
/// The UDP framing is this project's (CAN over UDP has no standard; docs/devices.md): an 8-byte
/// header with a sequence, then 11 bytes per frame.
///
/// RT-safe: every function is noexcept and allocation-free.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "iad/device/cia402.hpp"

namespace iad::device::cia402 {

struct CanFrame {
  std::uint16_t id{0};     ///< 11-bit COB-ID
  std::uint8_t length{0};  ///< 0..8
  std::array<std::uint8_t, 8> data{};
};

inline constexpr std::uint16_t kTpdo1 = 0x180, kTpdo2 = 0x280, kRpdo1 = 0x200, kRpdo2 = 0x300;
inline constexpr int kMaxNode = 127;
/// CiA 301's NMT (COB-ID 0: command specifier, node; 0 for every node) and SYNC (0x080, no data).
inline constexpr std::uint16_t kNmt = 0x000, kSync = 0x080;
inline constexpr std::uint8_t kNmtStart = 0x01, kNmtStop = 0x02, kNmtPreOperational = 0x80;

/// NMT "start remote node" for `node` (0: all): a drive out of boot-up sends PDOs only once
/// Operational.
constexpr CanFrame nmt_frame(std::uint8_t command, int node) noexcept {
  CanFrame f;
  f.id = kNmt;
  f.length = 2;
  f.data[0] = command;
  f.data[1] = static_cast<std::uint8_t>(node);
  return f;
}
/// SYNC: drives in a cyclic synchronous mode take their RPDOs and send their TPDOs on it.
constexpr CanFrame sync_frame() noexcept {
  CanFrame f;
  f.id = kSync;
  return f;
}

/// Master to drive.
struct DriveCommand {
  std::uint16_t controlword{0};
  Mode mode{Mode::CyclicSynchronousTorque};
  std::int16_t target_torque{0};    ///< ‰ of the rated torque
  std::int16_t torque_offset{0};    ///< ‰ (CSV: the feed-forward torque)
  std::int32_t target_velocity{0};  ///< CSV [counts/s]
  std::int32_t velocity_offset{0};  ///< [counts/s]
};

/// Drive to master.
struct DriveFeedback {
  std::uint16_t statusword{0};
  std::int8_t mode_display{0};
  std::int16_t torque_actual{0};    ///< ‰
  std::int32_t position_actual{0};  ///< counts
  std::int32_t velocity_actual{0};  ///< counts/s
};

/// RPDO1 and RPDO2 of `node` (1..127).
std::array<CanFrame, 2> encode_command(int node, const DriveCommand& c) noexcept;
/// TPDO1 and TPDO2 of `node`.
std::array<CanFrame, 2> encode_feedback(int node, const DriveFeedback& f) noexcept;

/// Which node and PDO a frame is: nullopt for a COB-ID that is no PDO of 1..127.
struct PdoId {
  std::uint16_t function{0};  ///< kTpdo1, kTpdo2, kRpdo1 or kRpdo2
  int node{0};
};
std::optional<PdoId> pdo_id(std::uint16_t cob_id) noexcept;

/// Applies a received RPDO frame to `c` (the master's command as the drive sees it); false when
/// the frame is not an RPDO1/2 of a node or its length is short.
bool apply_command_frame(const CanFrame& frame, DriveCommand& c) noexcept;
/// Applies a received TPDO frame to `f`; false when it is not a TPDO1/2 or is short.
bool apply_feedback_frame(const CanFrame& frame, DriveFeedback& f) noexcept;

inline constexpr std::size_t kDatagramHeader = 8, kFrameBytes = 11, kMaxFrames = 32;
inline constexpr std::size_t kMaxDatagram = kDatagramHeader + kMaxFrames * kFrameBytes;

/// Writes frames into `out` (at least kDatagramHeader + n * kFrameBytes bytes); returns the
/// datagram's size, 0 when n is 0, above kMaxFrames, or `out` is too small.
std::size_t encode_datagram(std::uint32_t sequence, std::span<const CanFrame> frames,
                            std::span<std::uint8_t> out) noexcept;

/// A datagram's frames into `out`: the number of frames, or nullopt when the bytes are not a
/// datagram (magic, version, count, size, a length above 8, a COB-ID above 11 bits).
struct Datagram {
  std::uint32_t sequence{0};
  std::size_t frames{0};
};
std::optional<Datagram> decode_datagram(std::span<const std::uint8_t> bytes,
                                        std::span<CanFrame> out) noexcept;

}  // namespace iad::device::cia402

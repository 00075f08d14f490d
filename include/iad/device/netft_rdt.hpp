#pragma once
/// ATI Net F/T, Raw Data Transfer (RDT) over UDP: the packets, without I/O
/// (docs/devices.md#ati-net-ft-raw-data-transfer; ATI's Net F/T manual, "RDT interface"). The UDP
/// client and the emulator sit on these.
///
/// <pre>
///   request (8 bytes, big-endian):  uint16 header 0x1234 | uint16 command | uint32 sample count
///   record (36 bytes, big-endian):  uint32 rdt_sequence | uint32 ft_sequence | uint32 status |
///                                   int32 Fx Fy Fz Tx Ty Tz (counts)
/// </pre>
/// Sample count 0 streams until a stop request. Force = counts / counts_per_force, torque =
/// counts / counts_per_torque (the sensor's calibration). Status 0 is healthy.
///
/// RT-safe: every function is noexcept and allocation-free.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace iad::device::rdt {

inline constexpr std::uint16_t kHeader = 0x1234;
inline constexpr std::uint16_t kDefaultPort = 49152;
inline constexpr std::size_t kRequestSize = 8;
inline constexpr std::size_t kRecordSize = 36;

enum class Command : std::uint16_t {
  StopStreaming = 0x0000,
  StartRealTime = 0x0002,  ///< start real-time (high-speed) streaming
  StartBuffered = 0x0003,  ///< start buffered streaming
  SetBias = 0x0042,        ///< set the software bias (tare) to the current reading
};

struct Request {
  Command command{Command::StopStreaming};
  std::uint32_t sample_count{0};  ///< 0: until stopped
};

struct Record {
  std::uint32_t rdt_sequence{0};         ///< counts every RDT record sent
  std::uint32_t ft_sequence{0};          ///< counts every sample the sensor took
  std::uint32_t status{0};               ///< 0: healthy; any bit set: the sensor reports a problem
  std::array<std::int32_t, 6> counts{};  ///< Fx, Fy, Fz, Tx, Ty, Tz
};

/// The calibration's counts per unit; both > 0 and finite (valid()).
struct Scale {
  double counts_per_force{1e6};   ///< counts per N
  double counts_per_torque{1e6};  ///< counts per N·m
  bool valid() const noexcept;
};

std::array<std::uint8_t, kRequestSize> encode_request(const Request& r) noexcept;
/// A request from the bytes of one datagram: nullopt unless 8 bytes with the header and a
/// known command.
std::optional<Request> decode_request(std::span<const std::uint8_t> bytes) noexcept;

std::array<std::uint8_t, kRecordSize> encode_record(const Record& r) noexcept;
/// A record from the bytes of one datagram: nullopt unless exactly 36 bytes.
std::optional<Record> decode_record(std::span<const std::uint8_t> bytes) noexcept;

/// Fx, Fy, Fz [N], Tx, Ty, Tz [N·m] of a record.
std::array<double, 6> wrench(const Record& r, const Scale& s) noexcept;

/// What a received rdt_sequence says about the link: modulo 2^32, so it wraps.
struct SequenceCheck {
  bool accept{false};        ///< newer than every record before: use it
  bool held{false};          ///< too far ahead to believe alone: kept until the next record
  bool late{false};          ///< older, and it fills a gap counted lost before (not a duplicate)
  bool superseded{false};    ///< a held record this one continued: the jump was real (stale)
  bool refuted{false};       ///< a held record the stream did not continue: a corrupt sequence
  std::uint32_t missing{0};  ///< records lost between the last accepted one and this
};

/// Counts lost, duplicated and reordered records of one stream from their rdt_sequence.
///
/// A record ahead by less than 2^31 is newer: it is accepted, and the records skipped are lost.
/// One that is not newer is stale: a duplicate, or late; a late one within 64 of the newest
/// that fills a gap takes it back from `lost` (reordering loses nothing). RDT has no checksum,
/// so a flipped sequence bit looks like a jump ahead: with a `jump_max`, a record that skips
/// more than jump_max records is held, not accepted, until the next record says which it was:
/// one that continues it (skipping at most jump_max after it) confirms the jump (the held record
/// is then stale, superseded), one that continues the last accepted record refutes it. Without
/// the hold a single corrupt sequence would make every true record after it look late.
class SequenceTracker {
 public:
  static constexpr std::uint32_t kNoHold = 0xFFFFFFFFu;
  /// jump_max: the records a jump may skip and still be accepted at once (kNoHold: any).
  explicit SequenceTracker(std::uint32_t jump_max = kNoHold) noexcept : jump_max_(jump_max) {}
  /// A record arrived: see the class comment.
  SequenceCheck observe(std::uint32_t sequence) noexcept;
  std::uint64_t received() const noexcept { return received_; }
  std::uint64_t accepted() const noexcept { return accepted_; }
  std::uint64_t lost() const noexcept { return lost_; }        ///< gaps no late record filled
  std::uint64_t stale() const noexcept { return stale_; }      ///< duplicates, late, superseded
  std::uint64_t refuted() const noexcept { return refuted_; }  ///< held jumps not continued
  /// A record is held (waiting for the next to confirm or refute its jump).
  bool holding() const noexcept { return held_; }
  /// Forget the stream (a restart of streaming may start from any sequence); keeps jump_max.
  void reset() noexcept { *this = SequenceTracker{jump_max_}; }

 private:
  void advance(std::uint32_t ahead) noexcept;  // last_ += ahead, the gap marked unseen
  std::uint32_t jump_max_;
  bool started_{false};
  std::uint32_t last_{0};
  std::uint64_t seen_{0};  // bit i: record last_ - i was received (before the stream: set)
  bool held_{false};
  std::uint32_t held_sequence_{0};
  std::uint64_t received_{0}, accepted_{0}, lost_{0}, stale_{0}, refuted_{0};
};

}  // namespace iad::device::rdt

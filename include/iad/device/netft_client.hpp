#pragma once
/// The Net F/T sensor over RDT (UDP): a non-blocking force source for the real-time loop.
///
/// poll() drains the socket each period and keeps the newest record that the sequence accepts
/// (a lost, duplicated or late record is counted, never used; a far jump waits for the next
/// record to confirm it), whose status is 0 and whose forces are plausible: within force_max,
/// and within rate_max of the last accepted record for the time between them. RDT has no
/// checksum: these are what catch a corrupted record. It resends the start request while no
/// record arrives (UDP may lose it). force() maps the newest wrench to the device's axes: f = A w,
/// w = (Fx, Fy, Fz, Tx, Ty, Tz) in N and N·m, A from the config (default x <- Fx, y <- Fy, z <- Fz,
/// theta <- Tz).
///
/// RT-safe after create(): poll() and the accessors are noexcept and allocation-free; the
/// socket is non-blocking.

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "iad/core/expected.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"
#include "iad/device/netft_rdt.hpp"

namespace iad::device {

/// What a link has seen (the loop's clock for ages).
struct LinkHealth {
  std::uint64_t received{0};    ///< datagrams read
  std::uint64_t accepted{0};    ///< records used
  std::uint64_t lost{0};        ///< sequence gaps (that no late record filled)
  std::uint64_t stale{0};       ///< duplicated or late records (superseded ones held)
  std::uint64_t malformed{0};   ///< datagrams of the wrong size
  std::uint64_t bad_status{0};  ///< records whose status word was not 0
  /// records beyond the plausible range or rate, and sequence jumps the stream did not continue
  std::uint64_t implausible{0};
  std::uint64_t restarts{0};  ///< start requests sent
};

struct NetftParams {
  std::string host{"127.0.0.1"};
  int port{rdt::kDefaultPort};
  rdt::Scale scale{};  ///< counts per N and per N·m (the sensor's calibration)
  /// Device axes from the sensor's wrench (4 x 6): the axis mapping and a rotation (C1).
  Eigen::Matrix<double, 4, 6> axes{(Eigen::Matrix<double, 4, 6>() << 1, 0, 0, 0, 0, 0, 0, 1, 0, 0,
                                    0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1)
                                       .finished()};
  double force_max{2000.0};  ///< |F| above it [N, N·m per component] is implausible
  /// The sensor's RDT output rate (its `comrdtrate`) [Hz]: records d apart in the sequence were
  /// sampled d / record_rate apart. The rate check's time: arrival times would not do, a
  /// delayed burst arrives all at once.
  double record_rate{1000.0};
  /// A component that differs from the last accepted record's by more than rate_max dt +
  /// step_noise (dt: the sample time between them) is implausible [N/s, N·m/s; N, N·m]. A
  /// person's push on the handle rises to a few hundred N in no less than about 0.05 s, some
  /// 4e3 N/s at most; 1e4 N/s leaves a factor of 2.5. step_noise covers the sensor's noise: the
  /// emulator's σ 0.3 N makes two records differ by σ 0.42 N, 2 N is 4.7 of those, and at 1 kHz
  /// the rate term adds 10 N per record. A corrupt high byte of a force (2^24 counts: 16.8 N at
  /// 1e6 counts per N) is caught between consecutive records; a flip of a lower bit (8.4 N and
  /// less) passes, RDT has no checksum. A true step faster than rate_max is used ΔF / rate_max
  /// late (the bound grows with the time since the last accepted record: 100 N after 10 ms);
  /// one above rate_max input.force_age_max (200 N) is seen as a silent sensor: the stop.
  double rate_max{1e4};
  double step_noise{2.0};
  /// A record that skips more than this many is held until the next record confirms the jump
  /// (rdt::SequenceTracker): a flipped low bit of the sequence within it (2^3 = 8) costs at
  /// most 8 records' time, a higher one is refuted.
  int jump_max{8};
  double restart_after{0.05};  ///< resend the start request after this long without a record [s]
  void validate(Validator& v) const;
};

class NetftClient {
 public:
  /// Opens the socket and sends the start request. Errors: bad params, a socket error, a host
  /// that does not resolve.
  static Expected<NetftClient> create(const NetftParams& params, double now);
  NetftClient(NetftClient&& other) noexcept;
  NetftClient& operator=(NetftClient&&) = delete;
  NetftClient(const NetftClient&) = delete;
  ~NetftClient();  ///< sends the stop request, closes the socket

  /// Reads every datagram that arrived. RT-safe.
  void poll(double now) noexcept;
  /// A record has been accepted since create().
  bool has_sample() const noexcept { return has_sample_; }
  /// The newest accepted wrench in the device's axes [N, N·m]; zero before the first.
  const Vec<4>& force() const noexcept { return force_; }
  /// The raw newest wrench (Fx, Fy, Fz, Tx, Ty, Tz) [N, N·m].
  const std::array<double, 6>& wrench() const noexcept { return wrench_; }
  /// Seconds since the newest accepted record arrived (infinite before the first).
  double sample_age(double now) const noexcept;
  const LinkHealth& health() const noexcept { return health_; }
  /// Sends the set-bias request (the sensor tares itself).
  void bias() noexcept;

 private:
  NetftClient(const NetftParams& p, int fd) : params_(p), fd_(fd) {}
  void send(rdt::Command c) noexcept;
  NetftParams params_;
  int fd_{-1};
  rdt::SequenceTracker sequence_;
  LinkHealth health_;
  bool has_sample_{false};
  bool has_reference_{false};            // a record accepted in this stream: the rate's reference
  std::uint32_t reference_sequence_{0};  // its rdt_sequence
  double newest_{0.0};
  double last_start_{0.0};
  double drained_at_{-1.0};  // when a poll last found the socket empty (-1: never)
  std::array<double, 6> wrench_{};
  Vec<4> force_{Vec<4>::Zero()};
};

}  // namespace iad::device

#pragma once
/// A real device for the real-time loop: the Net F/T force sensor and four CiA 402 drives,
/// composed into a Device<4>. read() drains both links (non-blocking), stamps the frame with
/// the loop's clock and each sample with its age (since the kernel received it): the controller
/// decides what is too old (input.force_age_max: force-silent, while the encoders still measure,
/// so SS2 and SOS stay possible; (missed_periods_max + 3/2) periods for a position: invalid).
/// Silent drives act by themselves, as their abort connection option (0x6007) says. A drive
/// in Fault (or Fault reaction active), or one that left Operation enabled while asked to stay
/// there, is the frame's drive_fault (the controller's drive-fault) until it is enabled again;
/// a drive in Fault is reset only by reset_drive_faults(), never by itself.
/// write() sends the current to the drives (CST), asking them to stay enabled; an axis the
/// controller has braked and taken the current from (SBC, then STO) is disabled, so that its
/// drive's holding brake holds it; an axis the controller hands to its drive's quick stop
/// (CommandFrame::quick_stop) is sent the quick stop command (its drive configured with quick
/// stop option code 6, 0x605A: it ramps to rest on its own encoder and holds in Quick stop
/// active), and enable operation again when the controller takes it back (transition 16).
/// read() reports each drive's current from its torque actual value.
/// Between bring_up() and the loop's first read() a thread of the device keeps sending the
/// bring-up's command every period: the loop's real-time setup (mlockall, its threads' stacks)
/// can take longer than the drives' communication watchdog, which would stop them.
///
/// RT-safe: read() and write() are noexcept and allocation-free; the first read() takes the
/// drives over from that thread (a priority-inheriting lock, once; it waits at most for one send).

#include <pthread.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "iad/core/device.hpp"
#include "iad/device/cia402_drives.hpp"
#include "iad/device/netft_client.hpp"

namespace iad::device {

/// The ages of one link's newest sample at each read(), in 0.1 ms bins up to 50 ms.
class AgeHistogram {
 public:
  static constexpr int kBins = 500;
  static constexpr double kBin = 1e-4;  ///< [s]
  void add(double age) noexcept;
  std::uint64_t count() const noexcept { return count_; }
  /// The q-quantile [s] (the upper edge of its bin; infinite when it is beyond 50 ms).
  double quantile(double q) const noexcept;
  double max() const noexcept { return max_; }

 private:
  std::array<std::uint64_t, kBins + 1> bins_{};  // the last: beyond the range
  std::uint64_t count_{0};
  double max_{0.0};
};

class HardwareDevice final : public Device<4> {
 public:
  HardwareDevice(NetftClient sensor, Cia402Drives drives, double period);
  ~HardwareDevice() override;
  HardwareDevice(const HardwareDevice&) = delete;
  HardwareDevice& operator=(const HardwareDevice&) = delete;

  /// Before the loop: polls both links and walks the drives to Operation enabled, sending
  /// `hold` [A] (z's weight) meanwhile; false when they are not up within `limit` seconds.
  /// Once they are up, `hold` goes on every period (the keeper thread) until the first read().
  bool bring_up(const Vec<4>& hold, double limit);
  /// After the loop: the drives disabled (their brakes engage).
  void shut_down();
  /// Whether the keeper thread still sends the bring-up's command (until the first read()).
  bool keeping() const noexcept { return !handed_over_.load(std::memory_order_acquire); }
  /// Asks every drive in Fault for one fault reset (the operator's request; never automatic).
  void reset_drive_faults() noexcept { drives_.reset_faults(); }

  SensorFrame<4> read() noexcept override;
  void write(const CommandFrame<4>& command) noexcept override;
  double period() const noexcept override { return period_; }

  const NetftClient& sensor() const noexcept { return sensor_; }
  const Cia402Drives& drives() const noexcept { return drives_; }
  /// Frames read that brought no new force sample, no new feedback of some drive.
  std::uint64_t frames_without_new_force() const noexcept { return no_force_; }
  std::uint64_t frames_without_new_position() const noexcept { return no_position_; }
  /// The age of the newest force sample, and of the oldest drive's newest feedback, per read.
  const AgeHistogram& force_age() const noexcept { return force_age_; }
  const AgeHistogram& position_age() const noexcept { return position_age_; }

 private:
  double now() const noexcept;
  void keep(Vec<4> hold);     // the keeper thread's loop
  void hand_over() noexcept;  // the caller has the drives: the keeper stops
  NetftClient sensor_;
  Cia402Drives drives_;
  double period_;
  std::chrono::steady_clock::time_point start_{std::chrono::steady_clock::now()};
  std::uint64_t no_force_{0}, no_position_{0};
  std::uint64_t last_force_{0}, last_feedback_{0};  // the links' accepted counts at the last read
  AgeHistogram force_age_, position_age_;
  std::array<cia402::Request, 4> request_{};  // the last write's
  AxisMask was_enabled_, dropped_;
  // the keeper: sends under keeper_mutex_ (priority-inheriting: a real-time loop waiting for it
  // lends it its priority) while handed_over_ is false
  pthread_mutex_t keeper_mutex_;
  std::atomic<bool> handed_over_{true};
  std::thread keeper_;
};

}  // namespace iad::device

#include "iad/device/hardware_device.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace iad::device {

void AgeHistogram::add(double age) noexcept {
  ++count_;
  if (!(age >= 0.0)) age = 0.0;
  if (age > max_) max_ = age;
  const double b = age / kBin;
  bins_[b < kBins ? static_cast<std::size_t>(b) : std::size_t{kBins}] += 1;
}

double AgeHistogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  const auto want = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= want && seen > 0) return std::min((static_cast<double>(b) + 1.0) * kBin, max_);
  }
  return std::numeric_limits<double>::infinity();
}

HardwareDevice::HardwareDevice(NetftClient sensor, Cia402Drives drives, double period)
    : sensor_(std::move(sensor)), drives_(std::move(drives)), period_(period) {
  pthread_mutexattr_t a;
  pthread_mutexattr_init(&a);
  pthread_mutexattr_setprotocol(&a, PTHREAD_PRIO_INHERIT);
  pthread_mutex_init(&keeper_mutex_, &a);
  pthread_mutexattr_destroy(&a);
}

HardwareDevice::~HardwareDevice() {
  hand_over();
  if (keeper_.joinable()) keeper_.join();
  pthread_mutex_destroy(&keeper_mutex_);
}

void HardwareDevice::keep(Vec<4> hold) {
  auto next = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(period_));
  for (;;) {
    pthread_mutex_lock(&keeper_mutex_);
    const bool mine = !handed_over_.load(std::memory_order_acquire);
    if (mine) {
      const double t = now();
      drives_.poll(t);
      drives_.send(hold, cia402::Request::Enable, t);
    }
    pthread_mutex_unlock(&keeper_mutex_);
    if (!mine) return;
    next += period;
    std::this_thread::sleep_until(next);
  }
}

void HardwareDevice::hand_over() noexcept {
  if (handed_over_.load(std::memory_order_acquire)) return;  // every period but the first
  pthread_mutex_lock(&keeper_mutex_);
  handed_over_.store(true, std::memory_order_release);
  pthread_mutex_unlock(&keeper_mutex_);
}

double HardwareDevice::now() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool HardwareDevice::bring_up(const Vec<4>& hold, double limit) {
  hand_over();  // a keeper of an earlier bring-up
  if (keeper_.joinable()) keeper_.join();
  const double t0 = now();
  double started = -1.0;
  while (now() - t0 < limit) {
    const double t = now();
    if (t - started >= 0.25) {  // NMT start, again while they are not up (a frame may be lost)
      drives_.start_nodes();
      started = t;
    }
    sensor_.poll(t);
    drives_.poll(t);
    if (drives_.enabled() && sensor_.has_sample()) {
      // the bring-up's command goes on until the loop's first read()
      drives_.send(hold, cia402::Request::Enable, t);
      handed_over_.store(false, std::memory_order_release);
      keeper_ = std::thread([this, hold] { keep(hold); });
      return true;
    }
    drives_.send(hold, cia402::Request::Enable, t);
    std::this_thread::sleep_for(std::chrono::duration<double>(period_));
  }
  return false;
}

void HardwareDevice::shut_down() {
  hand_over();
  if (keeper_.joinable()) keeper_.join();
  for (int k = 0; k < 5; ++k) {
    const double t = now();
    drives_.poll(t);
    drives_.send(Vec<4>::Zero(), cia402::Request::Disable, t);
    std::this_thread::sleep_for(std::chrono::duration<double>(period_));
  }
}

SensorFrame<4> HardwareDevice::read() noexcept {
  hand_over();
  const double t = now();
  sensor_.poll(t);
  drives_.poll(t);
  SensorFrame<4> f;
  f.time = t;
  // every sample with its age: the controller decides what is too old (no sample yet: never)
  if (sensor_.has_sample()) {
    f.force = sensor_.force();
    f.force_age = sensor_.sample_age(t);
    force_age_.add(f.force_age);
  } else {
    f.force.setConstant(std::numeric_limits<double>::quiet_NaN());
    f.force_age = std::numeric_limits<double>::infinity();
  }
  if (sensor_.health().accepted == last_force_) ++no_force_;
  last_force_ = sensor_.health().accepted;
  f.position = drives_.position();
  f.velocity = drives_.velocity();
  f.has_velocity = true;
  f.current = drives_.current();  // torque actual: where a quick stop is taken back from
  f.has_current = true;
  double oldest = 0.0;
  for (int i = 0; i < 4; ++i) {
    f.position_age[i] = drives_.feedback_age(i, t);  // infinite before the first
    oldest = std::max(oldest, f.position_age[i]);
  }
  if (std::isfinite(oldest)) position_age_.add(oldest);
  // a drive that faulted, or left Operation enabled unasked, until it is enabled again
  for (int i = 0; i < 4; ++i) {
    const auto st = drives_.state(i);
    const std::uint32_t bit = 1u << i;
    if (st == cia402::State::Fault || st == cia402::State::FaultReactionActive) {
      dropped_.bits |= bit;
    } else if (st == cia402::State::OperationEnabled ||
               request_[static_cast<std::size_t>(i)] != cia402::Request::Enable) {
      dropped_.bits &= ~bit;  // enabled again, or out of Fault while the master keeps it out
    } else if (was_enabled_.test(i) &&
               request_[static_cast<std::size_t>(i)] == cia402::Request::Enable) {
      dropped_.bits |= bit;
    }
    was_enabled_.bits =
        st == cia402::State::OperationEnabled ? was_enabled_.bits | bit : was_enabled_.bits & ~bit;
  }
  f.drive_fault = dropped_;
  if (drives_.health().accepted == last_feedback_) ++no_position_;
  last_feedback_ = drives_.health().accepted;
  return f;
}

void HardwareDevice::write(const CommandFrame<4>& command) noexcept {
  hand_over();
  // an axis in STO, or whose brake the controller engaged and whose current it has removed
  // (SBC, then STO), is disabled: no torque is left on (in CSV the drive's own velocity loop
  // would make some), and a holding brake takes the load. CSV's target velocity is 0 where the
  // controller does not measure the axis (its v_d is the last one, not a command). An axis
  // handed to its drive's quick stop gets the quick stop command (STO overrides it)
  std::array<cia402::Request, 4> request{};
  Vec<4> velocity = command.velocity_desired;
  for (int i = 0; i < 4; ++i) {
    const bool off =
        command.safety.torque_off.test(i) || (command.brake.test(i) && command.current[i] == 0.0);
    request[static_cast<std::size_t>(i)] = off                          ? cia402::Request::Disable
                                           : command.quick_stop.test(i) ? cia402::Request::QuickStop
                                                                        : cia402::Request::Enable;
    if (off || command.safety.unmeasured.test(i)) velocity[i] = 0.0;
  }
  request_ = request;
  drives_.send(command.current, velocity, request, now());
}

}  // namespace iad::device

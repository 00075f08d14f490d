// RtLoop: period count, telemetry, overruns, realtime reporting, no allocation in the loop.
// Timing assertions are structural (counts, orderings, bounds that hold on a loaded machine).
#include <gtest/gtest.h>

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "iad/core/log_schema.hpp"
#include "iad/rt/rt_loop.hpp"
#include "no_alloc.hpp"

namespace {

/// A one-axis device: a unit mass moved by the operator force, time advancing per period.
/// Its read() can sleep once, at a given read, to make that period overrun.
class FakeDevice final : public iad::Device<1> {
 public:
  explicit FakeDevice(double period) : period_(period) {}

  iad::SensorFrame<1> read() noexcept override {
    if (reads_ == slow_read_) {
      const timespec ts{0, slow_ns_};
      nanosleep(&ts, nullptr);
    }
    ++reads_;
    iad::SensorFrame<1> f;
    f.time = time_;
    f.force[0] = force_;
    f.position[0] = position_;
    return f;
  }
  void write(const iad::CommandFrame<1>& command) noexcept override {
    last_current_ = command.current[0];
    ++writes_;
  }
  double period() const noexcept override { return period_; }

  /// Moves time on by one period; the force is a slow ramp so the telemetry is not constant.
  void advance() noexcept {
    time_ += period_;
    force_ = 10.0 * std::sin(time_);
    position_ += 1e-4 * force_;
    ++advances_;
  }
  void sleep_at_read(long read, long ns) {
    slow_read_ = read;
    slow_ns_ = ns;
  }

  long reads_{0};
  long writes_{0};
  long advances_{0};
  double last_current_{0.0};

 private:
  double period_;
  double time_{0.0};
  double force_{0.0};
  double position_{0.5};
  long slow_read_{-1};
  long slow_ns_{0};
};

iad::Controller<1> make_controller() {
  iad::ControllerParams<1> p;
  p.period = 0.002;
  p.type = iad::ControllerType::Pid;
  auto c = iad::Controller<1>::create(p);
  EXPECT_TRUE(c.has_value()) << c.error().message;
  return std::move(*c);
}

iad::rt::RtLoop<1> make_loop(const iad::rt::LoopOptions& options) {
  auto loop = iad::rt::RtLoop<1>::create(options);
  EXPECT_TRUE(loop.has_value()) << loop.error().message;
  return std::move(*loop);
}

std::size_t thread_allocations() noexcept {
  return iad::test::allocations_so_far();
}

}  // namespace

TEST(RtLoop, SimulatedTimeRunsExactlyTheRequestedPeriodsWithCompleteOrderedTelemetry) {
  constexpr std::int64_t kPeriods = 30000;  // more than the ring holds: the writer must keep up
  FakeDevice device(0.002);
  auto controller = make_controller();
  iad::rt::LoopOptions options;
  options.periods = kPeriods;
  options.simulated_time = true;
  auto loop = make_loop(options);

  std::vector<iad::rt::TelemetryRecord<1>> records;
  records.reserve(kPeriods);
  iad::rt::LoopHooks<1> hooks;
  hooks.advance = [&device] { device.advance(); };
  hooks.consumer = [&records](const iad::rt::TelemetryRecord<1>& r) { records.push_back(r); };
  const auto report = loop.run(controller, device, hooks);
  ASSERT_TRUE(report.has_value()) << report.error().message;

  EXPECT_EQ(report->periods_requested, kPeriods);
  EXPECT_EQ(report->periods_run, kPeriods);
  EXPECT_EQ(report->overruns, 0);
  EXPECT_EQ(report->periods_missed, 0);
  EXPECT_EQ(report->telemetry_records, static_cast<std::uint64_t>(kPeriods));
  EXPECT_EQ(report->telemetry_dropped, 0u);
  EXPECT_EQ(report->jitter.count, 0u);  // no sleeping, no jitter
  EXPECT_EQ(report->step.count, static_cast<std::uint64_t>(kPeriods));
  EXPECT_EQ(device.reads_, kPeriods);
  EXPECT_EQ(device.writes_, kPeriods);
  EXPECT_EQ(device.advances_, kPeriods);

  ASSERT_EQ(records.size(), static_cast<std::size_t>(kPeriods));
  for (std::size_t k = 0; k < records.size(); ++k) {
    ASSERT_EQ(records[k].period, static_cast<std::int64_t>(k));
    ASSERT_NEAR(records[k].time, 0.002 * static_cast<double>(k), 1e-9);
    ASSERT_NEAR(records[k].loop_time, 0.002 * static_cast<double>(k), 1e-12);
    ASSERT_EQ(records[k].wake_latency, 0.0);
  }
  // the record carries the frame the device gave and the command the device got
  EXPECT_DOUBLE_EQ(records.back().current[0], device.last_current_);
  EXPECT_NEAR(records[1000].force[0], 10.0 * std::sin(2.0), 1e-9);
}

TEST(RtLoop, LoopThreadDoesNotAllocateInThePeriodicPart) {
  FakeDevice device(0.001);
  auto controller = make_controller();
  for (const bool simulated : {true, false}) {
    iad::rt::LoopOptions options;
    options.periods = simulated ? 20000 : 50;
    options.simulated_time = simulated;
    auto loop = make_loop(options);
    iad::rt::LoopHooks<1> hooks;
    hooks.advance = [&device] { device.advance(); };
    hooks.allocation_probe = thread_allocations;
    std::size_t consumed = 0;
    hooks.consumer = [&consumed](const iad::rt::TelemetryRecord<1>&) { ++consumed; };
    const auto report = loop.run(controller, device, hooks);
    ASSERT_TRUE(report.has_value());
    EXPECT_EQ(report->loop_allocations, 0) << (simulated ? "simulated time" : "real time");
    EXPECT_EQ(consumed, report->telemetry_records);
  }
  if (!iad::test::counts_malloc()) GTEST_SKIP() << "only operator new is counted here";
}

TEST(RtLoop, AllocationProbeSeesAnAllocatingHook) {
  // the measurement above is honest: the same probe counts an allocation made by a hook
  if (!iad::test::counts_malloc()) GTEST_SKIP() << "malloc is not interposed here";
  FakeDevice device(0.002);
  auto controller = make_controller();
  iad::rt::LoopOptions options;
  options.periods = 100;
  options.simulated_time = true;
  auto loop = make_loop(options);
  iad::rt::LoopHooks<1> hooks;
  hooks.advance = [&device] {
    device.advance();
    void* volatile p = std::malloc(16);
    std::free(p);
  };
  hooks.allocation_probe = thread_allocations;
  const auto report = loop.run(controller, device, hooks);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->loop_allocations, 100);
}

TEST(RtLoop, WithoutAProbeTheAllocationCountIsMarkedUnmeasured) {
  FakeDevice device(0.002);
  auto controller = make_controller();
  iad::rt::LoopOptions options;
  options.periods = 10;
  options.simulated_time = true;
  auto loop = make_loop(options);
  const auto report = loop.run(controller, device);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->loop_allocations, -1);
  EXPECT_EQ(report->telemetry_records, 10u);  // popped even without a consumer
}

TEST(RtLoop, RealTimeRunsForTheRequestedDurationAtThePeriod) {
  FakeDevice device(0.002);
  auto controller = make_controller();
  iad::rt::LoopOptions options;
  options.duration = 0.2;
  options.realtime = true;  // SCHED_FIFO where granted: then a loaded machine misses few periods
  options.priority = 10;
  auto loop = make_loop(options);
  std::vector<iad::rt::TelemetryRecord<1>> records;
  records.reserve(200);
  iad::rt::LoopHooks<1> hooks;
  hooks.advance = [&device] { device.advance(); };
  hooks.consumer = [&records](const iad::rt::TelemetryRecord<1>& r) { records.push_back(r); };
  const auto report = loop.run(controller, device, hooks);
  ASSERT_TRUE(report.has_value());

  EXPECT_DOUBLE_EQ(report->period, 0.002);  // the device's period
  EXPECT_EQ(report->periods_requested, 100);
  // every deadline is either executed or skipped by an overrun
  EXPECT_EQ(report->periods_run + report->periods_missed, 100);
  // a loaded machine may skip some; not half, under SCHED_FIFO not a tenth
  EXPECT_GE(report->periods_run, report->realtime.fifo_granted ? 90 : 50)
      << report->overruns << " overruns";
  // the last executed deadline is at least 99 periods after the first, one period after start
  EXPECT_GE(report->elapsed, 0.199);
  EXPECT_LT(report->elapsed, 5.0);
  EXPECT_EQ(report->jitter.count, static_cast<std::uint64_t>(report->periods_run));
  EXPECT_EQ(report->step.count, static_cast<std::uint64_t>(report->periods_run));
  for (const auto& t : {report->jitter, report->step}) {
    EXPECT_TRUE(std::isfinite(t.mean_ns));
    EXPECT_GE(t.min_ns, 0);  // an absolute sleep never wakes before its deadline
    EXPECT_LE(t.min_ns, t.p50_ns);
    EXPECT_LE(t.p50_ns, t.p99_ns);
    EXPECT_LE(t.p99_ns, t.max_ns);
  }
  EXPECT_EQ(report->telemetry_records + report->telemetry_dropped,
            static_cast<std::uint64_t>(report->periods_run));
  ASSERT_EQ(records.size(), report->telemetry_records);
  for (std::size_t k = 1; k < records.size(); ++k) {
    EXPECT_GT(records[k].period, records[k - 1].period);
    EXPECT_GE(records[k].wake_latency, 0.0);
  }
}

TEST(RtLoop, SlowReadOverrunsSkipsToTheNextDeadlineAndReportsThroughTheHook) {
  FakeDevice device(0.002);
  device.sleep_at_read(10, 5'000'000);  // 5 ms in the 11th period's read
  auto controller = make_controller();
  iad::rt::LoopOptions options;
  // 0.4 s, so that periods are left after it even when a loaded machine holds the loop up for
  // longer; SCHED_FIFO where granted
  options.periods = 200;
  options.realtime = true;
  options.priority = 10;
  auto loop = make_loop(options);

  struct Overruns {
    int calls{0};
    long missed{0};
    int first_missed{0};
  } seen;
  std::vector<iad::rt::TelemetryRecord<1>> records;
  records.reserve(256);
  iad::rt::LoopHooks<1> hooks;
  hooks.advance = [&device] { device.advance(); };
  hooks.on_overrun = [&seen](int missed) {
    if (seen.calls++ == 0) seen.first_missed = missed;
    seen.missed += missed;
  };
  hooks.consumer = [&records](const iad::rt::TelemetryRecord<1>& r) { records.push_back(r); };
  const auto report = loop.run(controller, device, hooks);
  ASSERT_TRUE(report.has_value());

  EXPECT_GE(report->overruns, 1);
  EXPECT_EQ(seen.calls, report->overruns);         // each overrun reached the hook once
  EXPECT_GE(seen.missed, report->periods_missed);  // equal unless the last period overran
  EXPECT_EQ(report->periods_run + report->periods_missed, 200);
  EXPECT_GE(report->step.max_ns, 5'000'000);
  // the slow read (the 11th; one record per read) ended >= 5 ms after its deadline d_k, so
  // >= 3 ms after d_{k+1}: d_{k+1} and d_{k+2} are skipped
  ASSERT_EQ(records.size(), static_cast<std::size_t>(report->periods_run));
  ASSERT_GE(records.size(), 12u);
  EXPECT_GE(records[11].period, records[10].period + 3);
  EXPECT_GE(seen.first_missed, 1);
}

TEST(RtLoop, RealtimeRequestIsReportedConsistentlyGrantedOrNot) {
  FakeDevice device(0.002);
  auto controller = make_controller();
  iad::rt::LoopOptions options;
  options.duration = 0.03;
  options.realtime = true;
  options.priority = 10;
  auto loop = make_loop(options);
  int policy_in_loop = -1;
  iad::rt::LoopHooks<1> hooks;
  hooks.advance = [&device, &policy_in_loop] {
    device.advance();
    policy_in_loop = sched_getscheduler(0);
  };
  const int policy_before = sched_getscheduler(0);
  const auto report = loop.run(controller, device, hooks);
  ASSERT_TRUE(report.has_value());  // never fails because of the realtime request

  const auto& rt = report->realtime;
  EXPECT_TRUE(rt.requested);
  EXPECT_EQ(rt.fifo_priority, 10);
  // what the report says is what the loop thread had
  EXPECT_EQ(rt.fifo_granted, policy_in_loop == SCHED_FIFO);
  if (rt.fifo_granted) {
    EXPECT_EQ(rt.fifo_message, "granted");
  } else {
    EXPECT_NE(rt.fifo_message.find("SCHED_FIFO"), std::string::npos) << rt.fifo_message;
  }
  if (rt.memory_locked) {
    EXPECT_EQ(rt.memory_message, "granted");
  } else {
    EXPECT_NE(rt.memory_message.find("mlockall"), std::string::npos) << rt.memory_message;
  }
  // the caller's thread is untouched
  EXPECT_EQ(sched_getscheduler(0), policy_before);
  const std::string text = iad::rt::format_report(*report);
  std::cout << text;
  EXPECT_NE(text.find(rt.fifo_granted ? "SCHED_FIFO 10 granted" : "SCHED_FIFO 10 NOT granted"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(rt.memory_locked ? "mlockall granted" : "mlockall NOT granted"),
            std::string::npos)
      << text;
}

TEST(RtLoop, RealtimeIsNotAppliedInSimulatedTimeNorWhenNotRequested) {
  FakeDevice device(0.002);
  auto controller = make_controller();
  for (const bool requested : {false, true}) {
    iad::rt::LoopOptions options;
    options.periods = 5;
    options.simulated_time = true;
    options.realtime = requested;
    auto loop = make_loop(options);
    const auto report = loop.run(controller, device);
    ASSERT_TRUE(report.has_value());
    EXPECT_FALSE(report->realtime.fifo_granted);
    EXPECT_FALSE(report->realtime.memory_locked);
    EXPECT_EQ(report->realtime.fifo_message,
              requested ? "not applied: simulated time" : "not requested");
  }
}

TEST(RtLoop, PeriodOverrideWinsOverTheDevice) {
  FakeDevice device(0.002);
  auto controller = make_controller();
  iad::rt::LoopOptions options;
  options.period = 0.001;
  options.duration = 0.05;
  options.simulated_time = true;
  auto loop = make_loop(options);
  const auto report = loop.run(controller, device);
  ASSERT_TRUE(report.has_value());
  EXPECT_DOUBLE_EQ(report->period, 0.001);
  EXPECT_EQ(report->periods_run, 50);
}

TEST(RtLoop, RejectsBadOptionsWithTheKey) {
  const auto error_of = [](iad::rt::LoopOptions o) {
    auto loop = iad::rt::RtLoop<1>::create(o);
    return loop.has_value() ? std::string() : loop.error().message;
  };
  iad::rt::LoopOptions ok;
  ok.duration = 1.0;
  EXPECT_EQ(error_of(ok), "");
  auto o = ok;
  o.period = -0.002;
  EXPECT_NE(error_of(o).find("period"), std::string::npos);
  o = ok;
  o.duration = 0.0;
  EXPECT_NE(error_of(o).find("duration"), std::string::npos);
  o = ok;
  o.priority = 0;
  EXPECT_NE(error_of(o).find("priority"), std::string::npos);
  o = ok;
  o.duration = std::nan("");
  EXPECT_NE(error_of(o).find("duration"), std::string::npos);
}

TEST(RtLoop, RunFailsForADeviceWithoutAUsablePeriod) {
  FakeDevice device(0.0);
  auto controller = make_controller();
  iad::rt::LoopOptions options;
  options.periods = 3;
  auto loop = make_loop(options);
  const auto report = loop.run(controller, device);
  ASSERT_FALSE(report.has_value());
  EXPECT_NE(report.error().message.find("period"), std::string::npos);
  EXPECT_EQ(device.reads_, 0);
}

TEST(RtLoop, RequestStopEndsTheRunEarly) {
  FakeDevice device(0.002);
  auto controller = make_controller();
  iad::rt::LoopOptions options;
  options.periods = 1'000'000'000;
  options.simulated_time = true;
  auto loop = make_loop(options);
  iad::rt::LoopHooks<1> hooks;
  hooks.advance = [&device] { device.advance(); };
  hooks.consumer = [&loop](const iad::rt::TelemetryRecord<1>& r) {
    if (r.period == 2000) loop.request_stop();
  };
  const auto report = loop.run(controller, device, hooks);
  ASSERT_TRUE(report.has_value());
  EXPECT_TRUE(report->stopped_early);
  EXPECT_GT(report->periods_run, 2000);
  EXPECT_LT(report->periods_run, 1'000'000'000);
  EXPECT_EQ(report->telemetry_records, static_cast<std::uint64_t>(report->periods_run));
}

TEST(RtLoop, ThrowingConsumerIsReportedAndTheRunCompletes) {
  FakeDevice device(0.002);
  auto controller = make_controller();
  iad::rt::LoopOptions options;
  options.periods = 100;
  options.simulated_time = true;
  auto loop = make_loop(options);
  int calls = 0;
  iad::rt::LoopHooks<1> hooks;
  hooks.advance = [&device] { device.advance(); };
  hooks.consumer = [&calls](const iad::rt::TelemetryRecord<1>&) {
    if (++calls == 5) throw std::runtime_error("disk full");
  };
  const auto report = loop.run(controller, device, hooks);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->periods_run, 100);
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(report->consumer_error, "disk full");
  EXPECT_NE(iad::rt::format_report(*report).find("disk full"), std::string::npos);
}

TEST(RtLoop, ReportTextNamesEveryFigure) {
  iad::rt::RunReport r;
  r.period = 0.002;
  r.periods_requested = 100;
  r.periods_run = 98;
  r.overruns = 1;
  r.periods_missed = 2;
  r.jitter.count = 98;
  r.jitter.p50_ns = 50'000;
  r.jitter.p99_ns = 120'000;
  r.jitter.max_ns = 300'000;
  r.telemetry_records = 98;
  const std::string text = iad::rt::format_report(r);
  for (const char* want :
       {"98 of 100 periods at 2.000 ms (real time)", "overruns 1 (2 periods missed)",
        "p50      50.0", "p99     120.0", "max     300.0", "step    not measured",
        "realtime: not requested", "98 records, 0 dropped"}) {
    EXPECT_NE(text.find(want), std::string::npos) << want << "\n" << text;
  }
}

TEST(Telemetry, ARecordCarriesTheFaultsAndTheBrakes) {
  iad::SensorFrame<4> in;
  in.time = 1.5;
  iad::CommandFrame<4> out;
  out.safety.mode = iad::SafetyMode::Stopping;
  out.safety.active.add(iad::Fault::Standstill);
  out.safety.latched.add(iad::Fault::Standstill);
  out.safety.latched.add(iad::Fault::EncoderJump);
  out.brake.set(2);
  out.current = iad::Vec<4>(1, 2, 3, 4);
  const auto r = iad::rt::make_record<4>(7, 0.014, 0.0, in, out);
  EXPECT_EQ(r.period, 7);
  EXPECT_EQ(r.time, 1.5);
  EXPECT_EQ(r.current[2], 3.0);
  EXPECT_EQ(r.safety_mode, iad::SafetyMode::Stopping);
  EXPECT_EQ(r.faults_active, 1u << static_cast<unsigned>(iad::Fault::Standstill));
  EXPECT_EQ(r.faults_latched, (1u << static_cast<unsigned>(iad::Fault::Standstill)) |
                                  (1u << static_cast<unsigned>(iad::Fault::EncoderJump)));
  EXPECT_EQ(r.brake, 1u << 2);
}

// fill_log_row writes the log schema's sensor and controller columns, each value under its name
TEST(Telemetry, ALogRowHasEveryColumnUnderItsName) {
  iad::SensorFrame<4> in;
  in.time = 2.5;
  in.force = iad::Vec<4>(11, 12, 13, 14);
  in.position = iad::Vec<4>(21, 22, 23, 24);
  iad::CommandFrame<4> out;
  out.velocity_desired = iad::Vec<4>(31, 32, 33, 34);
  out.current = iad::Vec<4>(41, 42, 43, 44);
  out.brake.set(2);
  out.safety.latched.add(iad::Fault::EncoderJump);
  out.payload_estimate = 51.5;
  const auto r = iad::rt::make_record<4>(3, 0.006, 0.0, in, out);
  const auto names = iad::log_schema::log_columns(
      {iad::log_schema::Source::Sensor, iad::log_schema::Source::Controller});
  std::vector<double> row(names.size() + 1, -999.0);
  iad::rt::fill_log_row(r, row.data());
  EXPECT_EQ(row.back(), -999.0) << "no value beyond the columns";
  const auto at = [&](const std::string& n) {
    const auto it = std::find(names.begin(), names.end(), n);
    EXPECT_NE(it, names.end()) << n;
    return row[static_cast<std::size_t>(it - names.begin())];
  };
  EXPECT_EQ(at("time"), 2.5);
  EXPECT_EQ(at("y_force"), 12.0);
  EXPECT_EQ(at("theta_position"), 24.0);
  EXPECT_EQ(at("z_velocity_desired"), 33.0);
  EXPECT_EQ(at("x_command"), 41.0);
  EXPECT_EQ(at("z_brake_command"), 1.0);
  EXPECT_EQ(at("x_brake_command"), 0.0);
  EXPECT_EQ(at("faults_latched"),
            static_cast<double>(1u << static_cast<unsigned>(iad::Fault::EncoderJump)));
  EXPECT_EQ(at("payload_estimate"), 51.5);
  for (double v : std::vector<double>(row.begin(), row.end() - 1))
    EXPECT_NE(v, -999.0) << "every column written";
}

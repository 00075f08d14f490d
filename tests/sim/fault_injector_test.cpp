// The fault stage on the simulated device: each kind corrupts what it says and nothing else, the
// payload events add up to the plant's maximum, and the stage does not allocate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "iad/sim/faults.hpp"
#include "iad/sim/scenario.hpp"
#include "no_alloc.hpp"

namespace iad::sim {
namespace {

constexpr double kPeriod = 0.002;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// what the controller would have received and what the device read, period by period
struct Frames {
  std::vector<double> time;  // true t_k
  std::vector<SensorFrame<4>> clean, received;
};

// drives the device with a varying operator force and passes every frame through the stage
Frames through(const std::vector<FaultEvent>& events, double seconds = 1.5) {
  auto dev = SimulatedDevice::create(SimulatedDeviceParams{}, 5);
  EXPECT_TRUE(dev);
  auto inj = FaultInjector::create(events, kPeriod);
  EXPECT_TRUE(inj) << (inj ? "" : inj.error().message);
  Frames f;
  const auto n = static_cast<std::size_t>(std::llround(seconds / kPeriod));
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * kPeriod;
    inj->begin_period(t);
    dev->apply_operator_force(Vec<4>(20.0 * std::sin(3.0 * t), 10.0, -5.0 * t, 1.0));
    SensorFrame<4> frame = dev->read();
    f.time.push_back(t);
    f.clean.push_back(frame);
    inj->apply_to_frame(frame);
    inj->delivered(frame);
    f.received.push_back(frame);
    dev->write(CommandFrame<4>{});
    dev->advance();
  }
  return f;
}

FaultEvent spec(const std::string& s) {
  auto e = parse_fault(s);
  EXPECT_TRUE(e) << s;
  return e ? *e : FaultEvent{};
}

// the index of the first period at or after t
std::size_t at(const Frames& f, double t) {
  std::size_t k = 0;
  while (k < f.time.size() && f.time[k] < t)
    ++k;
  return k;
}

void expect_same(const SensorFrame<4>& a, const SensorFrame<4>& b, const std::string& what) {
  EXPECT_EQ(a.time, b.time) << what;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a.force[i], b.force[i]) << what << " force " << i;
    EXPECT_EQ(a.position[i], b.position[i]) << what << " position " << i;
  }
}

Recording run(const std::vector<std::string>& faults, double seconds = 1.5) {
  RunOptions o;
  o.scenario = "sine";
  o.seconds = seconds;
  o.seed = 3;
  for (const std::string& s : faults)
    o.faults.push_back(spec(s));
  const SimParams sim;
  auto r =
      run_scenario(sim, matched_controller_params(sim.device, ControllerType::ComputedTorque), o);
  EXPECT_TRUE(r) << (r ? "" : r.error().message);
  return r ? *r : Recording{};
}

const std::vector<double>& col(const Recording& r, const std::string& name) {
  static const std::vector<double> empty;
  const std::vector<double>* c = r.column(name);
  EXPECT_NE(c, nullptr) << name;
  return c ? *c : empty;
}

std::size_t row_at(const Recording& r, double t) {
  const std::vector<double>& time = col(r, "time");
  std::size_t k = 0;
  while (k < time.size() && time[k] < t)
    ++k;
  return k;
}

}  // namespace

TEST(FaultInjector, EncoderGlitchOffsetsItsAxisPositionAndNothingElse) {
  const Frames f = through({spec("encoder-glitch@1/y=0.05")});
  const std::size_t k1 = at(f, 1.0);
  ASSERT_LT(k1, f.time.size());
  for (std::size_t k = 0; k < f.time.size(); ++k) {
    SensorFrame<4> expected = f.clean[k];
    if (k >= k1) expected.position[1] += 0.05;
    expect_same(f.received[k], expected, "t=" + std::to_string(f.time[k]));
  }
  EXPECT_NEAR(f.received[k1].position[1] - f.clean[k1].position[1], 0.05, 1e-15);
}

TEST(FaultInjector, SpikeSetsItsAxisForceForItsDuration) {
  const Frames f = through({spec("spike@1/z=800")});  // 0.01 s: five periods
  const std::size_t k1 = at(f, 1.0);
  for (std::size_t k = 0; k < f.time.size(); ++k) {
    SensorFrame<4> expected = f.clean[k];
    if (f.time[k] >= 1.0 && f.time[k] < 1.0 + 0.01) expected.force[2] = 800.0;
    expect_same(f.received[k], expected, "t=" + std::to_string(f.time[k]));
  }
  for (std::size_t k = k1; k < k1 + 5; ++k)
    EXPECT_EQ(f.received[k].force[2], 800.0);
  EXPECT_NE(f.received[k1 + 6].force[2], 800.0);
}

TEST(FaultInjector, StuckForceOnOneAxisFreezesOnlyThatAxis) {
  const Frames f = through({spec("stuck-force@1/x")});
  const std::size_t k1 = at(f, 1.0);
  bool varied = false;
  for (std::size_t k = 0; k < f.time.size(); ++k) {
    SensorFrame<4> expected = f.clean[k];
    if (k >= k1) expected.force[0] = f.clean[k1].force[0];
    varied = varied || f.clean[k].force[0] != f.clean[k1].force[0];
    expect_same(f.received[k], expected, "t=" + std::to_string(f.time[k]));
  }
  EXPECT_TRUE(varied) << "the true x force must change for the test to mean anything";
}

TEST(FaultInjector, CurrentLimitWeakensItsAxisDriveOrEveryDrive) {
  FaultEvent e;
  e.kind = FaultKind::CurrentLimit;
  e.start = 0.0;
  e.duration = -1.0;
  for (int axis : {1, FaultEvent::kEveryAxis}) {
    e.axis = axis;
    auto inj = FaultInjector::create(std::vector<FaultEvent>{e}, kPeriod);
    ASSERT_TRUE(inj);
    inj->begin_period(0.0);
    CommandFrame<4> c;
    c.current = Vec<4>(10.0, 10.0, 10.0, 10.0);
    inj->apply_to_command(c);
    for (int i = 0; i < 4; ++i) {
      const bool weak = axis == FaultEvent::kEveryAxis || i == axis;
      EXPECT_DOUBLE_EQ(c.current[i], weak ? 3.0 : 10.0) << axis << " " << i;
    }
  }
}

TEST(FaultInjector, StuckForceWithoutAxisFreezesEveryAxis) {
  const Frames f = through({spec("stuck-force@1:0.2")});
  const std::size_t k1 = at(f, 1.0), k2 = at(f, 1.2);
  for (std::size_t k = 0; k < f.time.size(); ++k) {
    SensorFrame<4> expected = f.clean[k];
    if (k >= k1 && k < k2) expected.force = f.clean[k1].force;
    expect_same(f.received[k], expected, "t=" + std::to_string(f.time[k]));
  }
}

TEST(FaultInjector, AggregateEventsGetTheKindsDefaults) {
  const Frames f = through({{FaultKind::EncoderGlitch, 1.0, -1.0}});
  const std::size_t k1 = at(f, 1.0);
  SensorFrame<4> expected = f.clean[k1];
  expected.position[0] += 0.1;
  expect_same(f.received[k1], expected, "glitch");
}

TEST(FaultInjector, PayloadAddAddsAndCapsAtThePlantMaximum) {
  auto inj = FaultInjector::create(
      std::vector<FaultEvent>{spec("payload-add@1=20"), spec("payload-add@2=200")}, kPeriod);
  ASSERT_TRUE(inj);
  inj->begin_period(0.5);
  EXPECT_FALSE(inj->payload_change(0.0));
  inj->begin_period(1.0);
  EXPECT_EQ(inj->payload_change(0.0), 20.0);
  inj->begin_period(1.5);
  EXPECT_FALSE(inj->payload_change(20.0)) << "once each";
  inj->begin_period(2.0);
  EXPECT_EQ(inj->payload_change(20.0), PlantParams::kPayloadMax);
  // two due in the same period apply in order
  inj = FaultInjector::create(
      std::vector<FaultEvent>{spec("payload-drop@1"), spec("payload-add@1=30"),
                              spec("payload-add@1=5")},
      kPeriod);
  ASSERT_TRUE(inj);
  inj->begin_period(1.2);
  EXPECT_EQ(inj->payload_change(100.0), 35.0);
}

TEST(FaultInjector, PayloadColumnShowsTheAddedPayloadCapped) {
  const Recording r = run({"payload-add@1=20", "payload-add@2=200"}, 3.0);
  const std::vector<double>& payload = col(r, "payload");
  const std::size_t k1 = row_at(r, 1.0), k2 = row_at(r, 2.0);
  ASSERT_LT(k2, payload.size());
  for (std::size_t k = 0; k < payload.size(); ++k) {
    const double expected = k < k1 ? 0.0 : (k < k2 ? 20.0 : PlantParams::kPayloadMax);
    ASSERT_EQ(payload[k], expected) << "t=" << col(r, "time")[k];
  }
}

TEST(FaultInjector, InARunTheFrameDiffersOnlyWhereTheFaultActs) {
  const Recording clean = run({});
  struct Case {
    const char* fault;
    const char* column;  // the one frame column that changes at 1 s
    double value;        // its value there; NaN: the clean value plus `offset`
    double offset;
  };
  for (const Case c : {Case{"encoder-glitch@1/y=0.05", "y_position", kNan, 0.05},
                       Case{"spike@1/z=800", "z_force", 800.0, 0.0},
                       Case{"stuck-force@1/x", "x_force", kNan, 0.0}}) {
    const Recording r = run({c.fault});
    const std::size_t k1 = row_at(r, 1.0);
    ASSERT_EQ(k1, row_at(clean, 1.0));
    // before the fault, the runs are the same
    for (std::size_t j = 0; j < r.names.size(); ++j) {
      for (std::size_t k = 0; k < k1; ++k) {
        ASSERT_EQ(r.columns[j][k], clean.columns[j][k]) << c.fault << " " << r.names[j];
      }
    }
    // at the fault's first period, the frame differs in that column only
    for (const char* a : {"x", "y", "z", "theta"}) {
      for (const char* what : {"_force", "_position"}) {
        const std::string name = std::string(a) + what;
        const double got = col(r, name)[k1], was = col(clean, name)[k1];
        if (name != c.column) {
          EXPECT_EQ(got, was) << c.fault << " " << name;
        } else if (std::isnan(c.value)) {
          EXPECT_NEAR(got - was, c.offset, 1e-12) << c.fault << " " << name;
        } else {
          EXPECT_EQ(got, c.value) << c.fault << " " << name;
        }
      }
    }
  }
  // a stuck x force keeps its value of the first period
  const Recording r = run({"stuck-force@1/x"});
  const std::vector<double>& fx = col(r, "x_force");
  const std::size_t k1 = row_at(r, 1.0);
  for (std::size_t k = k1; k < fx.size(); ++k)
    ASSERT_EQ(fx[k], fx[k1]);
}

TEST(FaultInjector, TimeJumpPutsOneFrameAheadByDefault) {
  const Frames f = through({spec("time-jump@1=0.5")});
  const std::size_t k1 = at(f, 1.0);
  for (std::size_t k = 0; k < f.time.size(); ++k) {
    SensorFrame<4> expected = f.clean[k];
    if (k == k1) expected.time = f.time[k] + 0.5;
    expect_same(f.received[k], expected, "t=" + std::to_string(f.time[k]));
  }
  // with a duration every frame in it is ahead; 1 s by default
  const Frames g = through({spec("time-jump@1:0.1")});
  for (std::size_t k = 0; k < g.time.size(); ++k) {
    const bool in = g.time[k] >= 1.0 && g.time[k] < 1.1;
    EXPECT_EQ(g.received[k].time, g.time[k] + (in ? 1.0 : 0.0)) << "t=" << g.time[k];
  }
}

TEST(FaultInjector, TimeReverseGoesOnePeriodBackEachFrame) {
  const Frames f = through({spec("time-reverse@1")});
  const std::size_t k1 = at(f, 1.0);
  ASSERT_GT(k1, 0u);
  for (std::size_t k = 0; k < f.time.size(); ++k) {
    SensorFrame<4> expected = f.clean[k];
    if (k == k1) expected.time = f.time[k1 - 1] - kPeriod;  // one period before the previous
    expect_same(f.received[k], expected, "t=" + std::to_string(f.time[k]));
  }
  EXPECT_LT(f.received[k1].time, f.received[k1 - 1].time);
  // over a duration: one more period back each frame, then the true time again
  const Frames g = through({spec("time-reverse@1:0.01")});
  for (std::size_t k = k1; k < k1 + 5; ++k) {
    const double back = static_cast<double>(k - k1 + 1);
    EXPECT_NEAR(g.received[k].time, g.time[k1 - 1] - back * kPeriod, 1e-12) << k - k1;
    EXPECT_LT(g.received[k].time, g.received[k - 1].time);
  }
  EXPECT_EQ(g.received[k1 + 6].time, g.time[k1 + 6]);
  // in the first period there is no previous frame: t_0 - T stands in for it
  const Frames h = through({spec("time-reverse@0")}, 0.01);
  EXPECT_EQ(h.received[0].time, -2.0 * kPeriod);
  EXPECT_EQ(h.received[1].time, h.time[1]);
}

TEST(FaultInjector, TheControllerGetsTheCorruptedTimeTheLogKeepsTheTrueOne) {
  const Recording clean = run({});
  for (const char* fault : {"time-jump@1=0.5", "time-reverse@1"}) {
    const Recording r = run({fault});
    const std::size_t k1 = row_at(r, 1.0);
    EXPECT_EQ(col(r, "time"), col(clean, "time")) << fault << ": the true time";
    const std::vector<double>& status = col(r, "status");
    const std::vector<double>& mode = col(r, "safety_mode");
    EXPECT_GE(status[k1 - 1], 0.0) << fault;
    // the corrupted frame is refused (a latched time fault); the true frames after it are
    // measured again, and the device is brought to rest from its measured state
    EXPECT_LT(status[k1], 0.0) << fault;
    EXPECT_EQ(status[k1 + 1], static_cast<int>(Status::Fault)) << fault;
    EXPECT_EQ(mode[k1 + 1], static_cast<int>(iad::SafetyMode::Stopping)) << fault;
    EXPECT_EQ(col(r, "x_velocity")[k1 + 2] != 0.0, true) << fault << ": measured again";
  }
}

TEST(FaultInjector, RefusesEventsItCannotApply) {
  const auto refused = [](FaultEvent e, const std::string& expected) {
    const auto inj = FaultInjector::create(std::vector<FaultEvent>{e}, kPeriod);
    ASSERT_FALSE(inj) << expected;
    EXPECT_NE(inj.error().message.find(expected), std::string::npos) << inj.error().message;
  };
  refused({FaultKind::Nan, -1.0, 0.1}, "start must be >= 0 s");
  refused({FaultKind::Nan, kNan, 0.1}, "start must be >= 0 s");
  refused({FaultKind::Nan, kInf, 0.1}, "start must be >= 0 s");
  refused({FaultKind::Nan, 1.0, kNan}, "duration must be a number");
  refused({FaultKind::Dropout, 1.0, 0.1, 0}, "takes no axis");
  refused({FaultKind::Spike, 1.0, 0.1, 4}, "axis must be 0 (x) to 3 (theta)");
  refused({FaultKind::Spike, 1.0, 0.1, FaultEvent::kEveryAxis}, "axis must be 0 (x) to 3");
  refused({FaultKind::Nan, 1.0, 0.1, FaultEvent::kDefaultAxis, 2.0}, "takes no value");
  refused({FaultKind::EncoderGlitch, 1.0, -1.0, 0, kInf}, "value must be a finite number");
  refused({FaultKind::PayloadAdd, 1.0, -1.0, FaultEvent::kDefaultAxis, -1.0},
          "value must be a finite number > 0 kg");
  EXPECT_TRUE(FaultInjector::create(
      std::vector<FaultEvent>{{FaultKind::StuckForce, 1.0, -1.0, FaultEvent::kEveryAxis}},
      kPeriod));
  EXPECT_TRUE(FaultInjector::create(std::vector<FaultEvent>{}, kPeriod));
  EXPECT_FALSE(FaultInjector::create(std::vector<FaultEvent>{}, 0.0));
  EXPECT_FALSE(FaultInjector::create(std::vector<FaultEvent>{}, kNan));
}

TEST(FaultInjector, RunnerReportsABadEventAsInvalidArgument) {
  RunOptions o;
  o.seconds = 0.1;
  o.faults.push_back({FaultKind::Spike, 1.0, 0.1, 7});
  const SimParams sim;
  const auto r =
      run_scenario(sim, matched_controller_params(sim.device, ControllerType::ComputedTorque), o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find("fault 0 (spike at 1 s)"), std::string::npos)
      << r.error().message;
}

TEST(FaultInjector, CurrentLimitScalesItsAxisCommandWhileItActs) {
  const auto events = std::vector<FaultEvent>{*parse_fault("current-limit@1:2/z=0.25"),
                                              *parse_fault("current-limit@2:2")};
  auto inj = FaultInjector::create(events, kPeriod);
  ASSERT_TRUE(inj);
  const auto command_at = [&](double t) {
    CommandFrame<4> c;
    c.current = Vec<4>(1.0, 2.0, 4.0, 8.0);
    inj->begin_period(t);
    inj->apply_to_command(c);
    return c.current;
  };
  EXPECT_EQ(command_at(0.0), Vec<4>(1.0, 2.0, 4.0, 8.0));
  EXPECT_EQ(command_at(1.0), Vec<4>(1.0, 2.0, 1.0, 8.0));  // z alone at 25 %
  EXPECT_EQ(command_at(2.0), Vec<4>(0.3, 0.6, 0.3, 2.4));  // and every drive at 30 %
  EXPECT_EQ(command_at(3.0), Vec<4>(0.3, 0.6, 1.2, 2.4));  // z's event is over
  EXPECT_EQ(command_at(4.0), Vec<4>(1.0, 2.0, 4.0, 8.0));
}

TEST(FaultInjector, DoesNotAllocate) {
  std::vector<FaultEvent> events;
  for (const FaultKindInfo& i : list_fault_kinds())
    events.push_back(with_defaults({i.kind, 0.01, -1.0}));
  auto inj = FaultInjector::create(events, kPeriod);
  ASSERT_TRUE(inj);
  SensorFrame<4> frame;
  CommandFrame<4> command;
  const auto period = [&](double t) {
    inj->begin_period(t);
    (void)inj->payload_change(10.0);
    frame.time = t;
    inj->apply_to_frame(frame);
    if (!inj->skips_controller()) inj->delivered(frame);
    inj->apply_to_command(command);
  };
  period(0.0);  // warm up
  test::AllocationCounter counter;
  for (int k = 1; k < 100; ++k)
    period(k * kPeriod);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace iad::sim

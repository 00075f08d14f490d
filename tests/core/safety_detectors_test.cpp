// SafetyDetectors' standstill window set from outside (the payload estimate's confidence): a
// travel the widened window allows raises nothing, the same travel beyond the base window
// does; rearm_standstill measures it anew from there. One axis sinking at 0.1 m/s while its
// command is standstill: 1 mm per 5 periods of 2 ms (hand-computed).
#include <gtest/gtest.h>

#include "iad/core/safety_detectors.hpp"

namespace {

constexpr double kT = 0.002;

struct Axis {
  iad::SafetyDetectors<1> detectors;
  int periods{0};
  // one period sinking at 0.1 m/s; true if the standstill alarm is raised
  bool sink() {
    iad::Measurement<1> m;
    m.measured.set(0);
    m.accepted.set(0);
    m.velocity[0] = -0.1;
    m.force[0] = 5.0;
    iad::CommandFrame<1> last;  // v_d = 0: a commanded standstill
    iad::SafetyObservation<1> obs;
    detectors.observe(m, last, kT, obs);
    ++periods;
    return obs.standstill_moved.test(0);
  }
};

Axis make() {
  iad::SafetyParams<1> p;
  p.standstill_window[0] = 0.02;
  p.standstill_velocity[0] = 0.005;
  auto d = iad::SafetyDetectors<1>::create(p, iad::Vec<1>::Constant(30.0));
  EXPECT_TRUE(d) << d.error().message;
  return Axis{*d};
}

int periods_to_alarm(Axis& a) {
  for (int k = 0; k < 1000; ++k) {
    if (a.sink()) return k + 1;
  }
  return -1;
}

}  // namespace

TEST(SafetyDetectors, TheStandstillAlarmIsRaisedBeyondTheWindow) {
  Axis a = make();
  EXPECT_EQ(periods_to_alarm(a), 101) << "20 mm at 0.2 mm a period: the 101st is beyond";
}

TEST(SafetyDetectors, AWidenedWindowAllowsMoreAndARearmStartsAgain) {
  Axis a = make();
  a.detectors.set_standstill_window(0, 0.035);
  for (int k = 0; k < 150; ++k)
    EXPECT_FALSE(a.sink()) << k;  // 30 mm, within 35
  a.detectors.rearm_standstill(0);
  a.detectors.set_standstill_window(0, 0.02);
  EXPECT_EQ(periods_to_alarm(a), 101) << "measured anew from the rearm, at the base window";
}

TEST(SafetyDetectors, ANarrowedWindowRaisesTheAlarmOnTheTravelAlreadyMade) {
  Axis a = make();
  a.detectors.set_standstill_window(0, 0.035);
  for (int k = 0; k < 150; ++k)
    ASSERT_FALSE(a.sink());
  a.detectors.set_standstill_window(0, 0.02);  // back to the base without a rearm
  EXPECT_TRUE(a.sink()) << "30.2 mm is beyond 20 mm";
}

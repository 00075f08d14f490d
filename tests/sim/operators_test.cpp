// Operator models, intended motions and the identification excitation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "iad/core/admittance.hpp"
#include "iad/sim/excitation.hpp"
#include "iad/sim/operators.hpp"
#include "no_alloc.hpp"

namespace iad::sim {
namespace {

constexpr double kT = 0.002;
constexpr double kPi = std::numbers::pi;

PlantState at(double t, double x = 0.0, double y = 0.0, double vx = 0.0, double vy = 0.0) {
  PlantState s;
  s.time = t;
  s.axes[0].structure_position = x;
  s.axes[1].structure_position = y;
  s.axes[0].structure_velocity = vx;
  s.axes[1].structure_velocity = vy;
  return s;
}

TEST(MinimumJerk, GoesFromZeroToOneWithZeroEndRates) {
  EXPECT_EQ(minimum_jerk(0.0), 0.0);
  EXPECT_EQ(minimum_jerk(1.0), 1.0);
  EXPECT_DOUBLE_EQ(minimum_jerk(0.5), 0.5);
  EXPECT_EQ(minimum_jerk_rate(0.0), 0.0);
  EXPECT_EQ(minimum_jerk_rate(1.0), 0.0);
  EXPECT_DOUBLE_EQ(minimum_jerk_rate(0.5), 1.875);  // peak speed 1.875 L / D
  EXPECT_EQ(minimum_jerk_curvature(0.0), 0.0);
  EXPECT_EQ(minimum_jerk_curvature(1.0), 0.0);
  for (double t = 0.05; t < 1.0; t += 0.05) {
    const double fd = (minimum_jerk(t + 1e-6) - minimum_jerk(t - 1e-6)) / 2e-6;
    EXPECT_NEAR(minimum_jerk_rate(t), fd, 1e-6);
    const double fd2 = (minimum_jerk_rate(t + 1e-6) - minimum_jerk_rate(t - 1e-6)) / 2e-6;
    EXPECT_NEAR(minimum_jerk_curvature(t), fd2, 1e-6);
  }
}

TEST(PolylineMotion, VisitsEveryVertexWithVelocityConsistentWithPosition) {
  const std::vector<Point2> maze = maze_centreline();
  auto m = polyline_motion(maze, 0.03, 0.3, 0.5, kT);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  const Point2 end = maze.back() - maze.front();
  EXPECT_NEAR((m->position.back() - end).norm(), 0.0, 1e-15);
  for (const Point2& v : maze) {
    double nearest = 1.0;
    for (const Point2& p : m->position)
      nearest = std::min(nearest, (p - (v - maze[0])).norm());
    EXPECT_LT(nearest, 1e-6);
  }
  ASSERT_EQ(m->acceleration.size(), m->position.size());
  for (std::size_t k = 1; k + 1 < m->position.size(); ++k) {
    const Point2 fd = (m->position[k + 1] - m->position[k - 1]) / (2.0 * kT);
    ASSERT_LT((fd - m->velocity[k]).norm(), 2e-3) << k;
    // the acceleration is the velocity's rate, except across a corner's kink in p̈
    const Point2 fd2 = (m->velocity[k + 1] - m->velocity[k - 1]) / (2.0 * kT);
    ASSERT_LT((fd2 - m->acceleration[k]).norm(), 0.02) << k;
  }
  // the duration is the sum of segment times, at the mean speed
  double length = 0.0;
  for (std::size_t s = 0; s + 1 < maze.size(); ++s)
    length += (maze[s + 1] - maze[s]).norm();
  EXPECT_GE(m->duration(), length / 0.03 + 0.5);
}

TEST(CircleMotion, StaysOnTheCircleAndReturnsToTheStart) {
  auto m = circle_motion(0.25, 3.0, 2, 1.0, 0.0, kT);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  const Point2 centre(-0.25, 0.0);
  double angle = 0.0;
  for (std::size_t k = 0; k < m->position.size(); ++k) {
    ASSERT_NEAR((m->position[k] - centre).norm(), 0.25, 1e-12);
    if (k > 0) {
      const Point2 a = m->position[k - 1] - centre, b = m->position[k] - centre;
      angle += std::atan2(a[0] * b[1] - a[1] * b[0], a.dot(b));
    }
  }
  EXPECT_NEAR(angle, 4.0 * kPi, 1e-3);
  EXPECT_LT(m->position.back().norm(), 1e-9);
  // full speed between the ramps: r ω
  const std::size_t mid = m->position.size() / 2;
  EXPECT_NEAR(m->velocity[mid].norm(), 0.25 * 2.0 * kPi / 3.0, 1e-9);
  // centripetal there: r ω², and everywhere the velocity's rate
  EXPECT_NEAR(m->acceleration[mid].norm(), 0.25 * std::pow(2.0 * kPi / 3.0, 2), 1e-9);
  ASSERT_EQ(m->acceleration.size(), m->position.size());
  for (std::size_t k = 1; k + 1 < m->position.size(); ++k) {
    const Point2 fd = (m->velocity[k + 1] - m->velocity[k - 1]) / (2.0 * kT);
    ASSERT_LT((fd - m->acceleration[k]).norm(), 1e-3) << k;
  }
  EXPECT_NEAR(m->duration(), 2 * 3.0 + 1.0, 2 * kT);
}

// the pen path through points [cm], sampled every 0.1 mm, in metres
std::pair<std::vector<double>, std::vector<double>> pen(const std::vector<Point2>& cm) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i + 1 < cm.size(); ++i) {
    const Point2 a = 0.01 * cm[i], b = 0.01 * cm[i + 1];
    const auto n = static_cast<int>(std::ceil((b - a).norm() / 1e-4));
    for (int k = 0; k < n; ++k) {
      const Point2 p = a + (b - a) * (static_cast<double>(k) / n);
      x.push_back(p[0]);
      y.push_back(p[1]);
    }
  }
  x.push_back(0.01 * cm.back()[0]);
  y.push_back(0.01 * cm.back()[1]);
  return {x, y};
}

TEST(MazeOvershoot, IsTheLengthOfThePenPathOutsideTheCorridor) {
  const std::vector<Point2> maze = maze_centreline();
  const double w = kMazeCorridorWidth;
  // on the centreline: nothing outside
  std::vector<Point2> cm;
  for (const Point2& p : maze)
    cm.push_back(100.0 * p);
  auto [x, y] = pen(cm);
  EXPECT_NEAR(length_outside_corridor(maze, w, x, y), 0.0, 1e-12);
  // 1 cm past the first corner and back: 2 × (1 − 0.45) cm outside; the square corner keeps
  // the diagonal into it inside (0.4 cm off in x and y: 0.57 cm from the vertex)
  auto [x1, y1] = pen({{0, 0}, {7, 0}, {6, 0}, {6.4, 0.4}, {6, 1.5}});
  EXPECT_NEAR(length_outside_corridor(maze, w, x1, y1), 0.011, 2e-4);
  // 1 cm to the side of the first lane for 2 cm of it: 2 cm outside, plus the ways out and in
  // beyond the 0.45 cm half-width
  auto [x2, y2] = pen({{0, 0}, {2, 0}, {2, -1}, {4, -1}, {4, 0}, {6, 0}});
  EXPECT_NEAR(length_outside_corridor(maze, w, x2, y2), 0.02 + 2 * 0.0055, 2e-4);
  // a cut through the wall from the first lane into the second: outside from the wall on, until
  // the pen is back in the corridor it is following
  auto [x3, y3] = pen({{0, 0}, {3, 0}, {3, 1.5}, {6, 1.5}});
  const double in_lane = 0.01 * (5.55 - 3.0);  // along the second lane until the corner's square
  EXPECT_NEAR(length_outside_corridor(maze, w, x3, y3), 0.0105 + in_lane, 2e-4);
  // a path with fewer than two points has no length
  EXPECT_EQ(length_outside_corridor(maze, w, std::vector<double>{0.0}, std::vector<double>{0.0}),
            0.0);
}

TEST(Subjects, AreDrawnInTheirRangesAndIndependentOfTheRunSeed) {
  const HumanParams h;
  std::vector<double> k;
  for (int i = 0; i < 6; ++i) {
    const SubjectParams s = draw_subject(h, i);
    EXPECT_GE(s.stiffness, h.stiffness_min);
    EXPECT_LT(s.stiffness, h.stiffness_max);
    EXPECT_GE(s.damping, h.damping_min);
    EXPECT_LT(s.damping, h.damping_max);
    EXPECT_GE(s.mass, h.mass_min);
    EXPECT_LT(s.mass, h.mass_max);
    EXPECT_GE(s.delay, h.delay_min);
    EXPECT_LT(s.delay, h.delay_max);
    EXPECT_GE(s.correction_stiffness, h.correction_min * s.stiffness);
    EXPECT_LT(s.correction_stiffness, h.correction_max * s.stiffness);
    EXPECT_GE(s.correction_damping, h.correction_damping_min);
    EXPECT_LT(s.correction_damping, h.correction_damping_max);
    EXPECT_GE(s.feedforward, h.feedforward_min);
    EXPECT_LT(s.feedforward, h.feedforward_max);
    EXPECT_EQ(s.stiffness, draw_subject(h, i).stiffness);
    Validator v;
    s.validate(v);
    EXPECT_TRUE(v.ok()) << i;
    k.push_back(s.stiffness);
  }
  std::sort(k.begin(), k.end());
  EXPECT_EQ(std::unique(k.begin(), k.end()), k.end());  // six different people
}

TEST(HumanParams, RejectsInvertedOrOutOfRangeArmRanges) {
  for (auto bad :
       {+[](HumanParams& h) { h.mass_min = 3.0; },  // above mass_max
        +[](HumanParams& h) { h.mass_max = 25.0; }, +[](HumanParams& h) { h.correction_max = 1.5; },
        +[](HumanParams& h) { h.correction_damping_min = 90.0; },
        +[](HumanParams& h) { h.feedforward_min = -0.1; },
        +[](HumanParams& h) { h.stiffness_min = 900.0; }}) {
    HumanParams h;
    bad(h);
    Validator v;
    h.validate(v);
    EXPECT_FALSE(v.ok());
  }
  Validator v;
  HumanParams{}.validate(v);
  EXPECT_TRUE(v.ok());
}

// a subject without noise standing still at the origin
SubjectParams quiet_subject() {
  SubjectParams s;
  s.noise = 0.0;
  s.delay = 0.1;  // 50 periods
  return s;
}

IntendedMotion rest(std::size_t samples = 1) {
  IntendedMotion m;
  m.period = kT;
  m.position.assign(samples, Point2::Zero());
  m.velocity.assign(samples, Point2::Zero());
  m.acceleration.assign(samples, Point2::Zero());
  return m;
}

TEST(PathFollowingHuman, IntrinsicStiffnessActsInTheSamePeriodAndTheCorrectionAfterTheDelay) {
  const SubjectParams s = quiet_subject();
  auto h = PathFollowingHuman::create(s, rest(), {}, 1);
  ASSERT_TRUE(h.has_value()) << h.error().message;
  // at the intended point, at rest: no force
  EXPECT_EQ(h->force(at(0.0)), Vec<4>::Zero());
  // the handle steps 1 cm in x at period 1: the arm's stiffness answers in that same period,
  // the voluntary correction 50 periods later
  for (int k = 1; k <= 60; ++k) {
    const Vec<4> f = h->force(at(k * kT, 0.01, 0.0));
    if (k < 1 + 50) {
      EXPECT_NEAR(f[0], -s.stiffness * 0.01, 1e-12) << k;
    } else {
      EXPECT_NEAR(f[0], -(s.stiffness + s.correction_stiffness) * 0.01, 1e-12) << k;
    }
    EXPECT_EQ(f[1], 0.0);
    EXPECT_EQ(f[2], 0.0);
  }
}

TEST(PathFollowingHuman, ArmMassAndDampingResistTheHandlesMotionAtOnce) {
  const SubjectParams s = quiet_subject();
  auto h = PathFollowingHuman::create(s, rest(), {}, 1);
  ASSERT_TRUE(h.has_value());
  (void)h->force(at(0.0));
  // the handle's velocity steps to 0.1 m/s in y: the arm's mass resists the acceleration
  // (0.1 m/s in one period) and its damping the velocity, in the same period
  const Vec<4> f1 = h->force(at(kT, 0.0, 0.0, 0.0, 0.1));
  EXPECT_NEAR(f1[1], -s.mass * 0.1 / kT - s.damping * 0.1, 1e-9);
  // then at constant velocity only the damping
  const Vec<4> f2 = h->force(at(2 * kT, 0.0, 0.0, 0.0, 0.1));
  EXPECT_NEAR(f2[1], -s.damping * 0.1, 1e-9);
  EXPECT_EQ(f1[0], 0.0);
}

TEST(PathFollowingHuman, FeedsTheLearnedLoadForwardAlongTheIntendedMotion) {
  SubjectParams s = quiet_subject();
  s.feedforward = 0.8;
  // intended: 0.05 m/s in x from the start, the handle exactly on it
  IntendedMotion m = rest(100);
  for (std::size_t k = 0; k < 100; ++k) {
    m.position[k] = Point2(0.05 * static_cast<double>(k) * kT, 0.0);
    m.velocity[k] = Point2(0.05, 0.0);
  }
  LearnedLoad load;
  load.mass = Point2(36.0, 36.0);
  load.damping = Point2(60.0, 50.0);
  auto h = PathFollowingHuman::create(s, m, load, 1);
  ASSERT_TRUE(h.has_value());
  for (int k = 0; k < 100; ++k) {
    const Vec<4> f = h->force(at(k * kT, 0.05 * k * kT, 0.0, 0.05, 0.0));
    // no error and no acceleration: only α c_L ṗ_int
    EXPECT_NEAR(f[0], 0.8 * 60.0 * 0.05, 1e-9) << k;
    EXPECT_NEAR(f[1], 0.0, 1e-12);
  }
}

TEST(PathFollowingHuman, RejectsALoadOrMotionItCannotUse) {
  LearnedLoad load;
  load.mass = Point2(-1.0, 36.0);
  EXPECT_FALSE(PathFollowingHuman::create(SubjectParams{}, rest(), load, 1));
  IntendedMotion m = rest(3);
  m.acceleration.pop_back();
  EXPECT_FALSE(PathFollowingHuman::create(SubjectParams{}, m, {}, 1));
  SubjectParams s;
  s.mass = -1.0;
  EXPECT_FALSE(PathFollowingHuman::create(s, rest(), {}, 1));
}

TEST(PathFollowingHuman, NeuromotorNoiseHasItsStandardDeviationAndSeed) {
  SubjectParams s;
  s.noise = 1.5;
  auto a = PathFollowingHuman::create(s, rest(), {}, 5);
  auto b = PathFollowingHuman::create(s, rest(), {}, 5);
  auto c = PathFollowingHuman::create(s, rest(), {}, 6);
  ASSERT_TRUE(a && b && c);
  double sum2 = 0.0;
  const int n = 200000;
  bool differs = false;
  for (int k = 0; k < n; ++k) {
    const Vec<4> fa = a->force(at(k * kT));
    EXPECT_EQ(fa, b->force(at(k * kT)));
    differs = differs || fa != c->force(at(k * kT));
    sum2 += fa[0] * fa[0];
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(std::sqrt(sum2 / n), 1.5, 0.05);
}

TEST(PathFollowingHuman, ForceDoesNotAllocate) {
  auto motion = circle_motion(0.2, 3.0, 1, 0.5, 0.5, kT);
  ASSERT_TRUE(motion.has_value());
  LearnedLoad load;
  load.mass = Point2(36.0, 36.0);
  load.damping = Point2(60.0, 60.0);
  auto h = PathFollowingHuman::create(SubjectParams{}, *motion, load, 1);
  ASSERT_TRUE(h.has_value());
  (void)h->force(at(0.0));
  test::AllocationCounter counter;
  double sum = 0.0;
  for (int k = 1; k < 1000; ++k)
    sum += h->force(at(k * kT, 0.001 * k, 0.0, 0.5))[0];
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

// One x-y handle rendering the paper's admittance exactly (m = 36 kg, c = 60 N·s/m; a device
// whose velocity loop is perfect), pushed by a subject who wants it at rest at the start point.
// Released 1 cm off in x; returns |x| over the first and the last 2 s of 20 s.
std::pair<double, double> released_on_the_admittance(const SubjectParams& s) {
  AdmittanceParams<2> ap;
  ap.mass = Vec<2>::Constant(36.0);
  ap.damping = Vec<2>::Constant(60.0);
  auto adm = Admittance<2>::create(ap, kT);
  auto h = PathFollowingHuman::create(s, rest(), {}, 1);
  EXPECT_TRUE(adm && h);
  if (!adm || !h) return {0.0, 0.0};
  Vec<2> p = Vec<2>::Zero();
  Vec<2> v = Vec<2>::Zero();
  (void)h->force(at(0.0));  // the start point is the intention
  p[0] = 0.01;
  double first = 0.0, last = 0.0;
  const int n = 10000;
  for (int k = 1; k <= n; ++k) {
    const Vec<4> f = h->force(at(k * kT, p[0], p[1], v[0], v[1]));
    v = adm->step(Vec<2>(f[0], f[1])).velocity;
    p += kT * v;
    if (k <= 1000) first = std::max(first, std::fabs(p[0]));
    if (k > n - 1000) last = std::max(last, std::fabs(p[0]));
  }
  return {first, last};
}

TEST(PathFollowingHuman, ArmIsStableOnThePapersAdmittanceOverTheConfiguredRanges) {
  // every corner of the ranges of HumanParams (= configs/iad4.yaml), 300 to 800 N/m
  const HumanParams r;
  for (int corner = 0; corner < 64; ++corner) {
    auto pick = [&](int bit, double lo, double hi) { return (corner >> bit) & 1 ? hi : lo; };
    SubjectParams s;
    s.noise = 0.0;
    s.stiffness = pick(0, r.stiffness_min, r.stiffness_max);
    s.damping = pick(1, r.damping_min, r.damping_max);
    s.mass = pick(2, r.mass_min, r.mass_max);
    s.delay = pick(3, r.delay_min, r.delay_max);
    s.correction_stiffness = pick(4, r.correction_min, r.correction_max) * s.stiffness;
    s.correction_damping = pick(5, r.correction_damping_min, r.correction_damping_max);
    const auto [first, last] = released_on_the_admittance(s);
    EXPECT_GT(first, 0.009) << corner;
    EXPECT_LT(last, 1e-3 * first) << "corner " << corner << ": K_a " << s.stiffness;
  }
}

TEST(PathFollowingHuman, TheFullyDelayedHandImpedanceAt800NPerMIsNotStable) {
  // the operator model before the arm (docs/reproduce.md#figs-10-and-11-the-maze): the whole
  // impedance delayed,
  // f = K_h (p_int − p(t − τ_h)) + B_h (ṗ_int − ṗ(t − τ_h)), K_h 800 N/m, B_h 60, τ_h 0.15 s
  SubjectParams old;
  old.noise = 0.0;
  old.stiffness = 0.0;
  old.damping = 0.0;
  old.mass = 0.0;
  old.delay = 0.15;
  old.correction_stiffness = 800.0;
  old.correction_damping = 60.0;
  const auto [first_old, last_old] = released_on_the_admittance(old);
  EXPECT_GT(last_old, first_old);  // the error grows
  // the arm with the same 800 N/m acting without delay, and a weaker delayed correction
  SubjectParams arm = old;
  arm.stiffness = 800.0;
  arm.damping = 40.0;
  arm.mass = 1.5;
  arm.correction_stiffness = 0.35 * 800.0;
  const auto [first_arm, last_arm] = released_on_the_admittance(arm);
  EXPECT_LT(last_arm, 1e-3 * first_arm);  // the error decays
}

TEST(RotatingForce, HasConstantMagnitudeAndTurnsOncePerPeriod) {
  RotatingForceParams p;
  p.amplitude = 30.0;
  p.period = 2.0;
  auto op = RotatingForce::create(p);
  ASSERT_TRUE(op.has_value());
  for (double t : {0.0, 0.3, 1.1, 1.9}) {
    const Vec<4> f = op->force(at(t));
    EXPECT_NEAR(std::hypot(f[0], f[1]), 30.0, 1e-12);
    EXPECT_NEAR(std::atan2(f[1], f[0]), std::remainder(kPi * t, 2.0 * kPi), 1e-12);
  }
  p.ramp_time = 1.0;
  auto ramped = RotatingForce::create(p);
  EXPECT_NEAR(ramped->force(at(0.5)).head<2>().norm(), 15.0, 1e-12);
}

TEST(SineForce, IsTheConfiguredSinePerAxis) {
  SineForceParams p;
  p.amplitude = Vec<4>(70.0, 10.0, 0.0, 2.0);
  p.frequency_hz = Vec<4>(0.4, 1.0, 0.0, 0.5);
  auto op = SineForce::create(p);
  ASSERT_TRUE(op.has_value());
  const Vec<4> f = op->force(at(0.3));
  EXPECT_DOUBLE_EQ(f[0], 70.0 * std::sin(2.0 * kPi * 0.4 * 0.3));
  EXPECT_DOUBLE_EQ(f[1], 10.0 * std::sin(2.0 * kPi * 0.3));
  EXPECT_EQ(f[2], 0.0);
  p.amplitude[0] = -1.0;
  EXPECT_FALSE(SineForce::create(p).has_value());
}

TEST(ReplayForce, PlaysSamplesInOrderThenZero) {
  std::vector<Vec<4>> samples{Vec<4>(1, 2, 3, 4), Vec<4>(5, 6, 7, 8)};
  auto op = ReplayForce::create(samples, kT);
  ASSERT_TRUE(op.has_value());
  EXPECT_EQ(op->force(at(0.0)), samples[0]);
  EXPECT_EQ(op->force(at(kT)), samples[1]);
  EXPECT_EQ(op->force(at(2 * kT)), Vec<4>::Zero());
  samples[1][2] = std::nan("");
  EXPECT_FALSE(ReplayForce::create(samples, kT).has_value());
}

TEST(Multisine, IsScaledToItsBindingBoundAndFadesInAndOut) {
  const ExcitationParams p;
  for (int axis = 0; axis < 4; ++axis) {
    auto m = Multisine::create(p, axis, kT);
    ASSERT_TRUE(m.has_value()) << m.error().message;
    double x = 0, v = 0, a = 0;
    for (int k = 0; k <= 20000; ++k) {
      const Multisine::Sample s = m->sample(k * kT);
      x = std::max(x, std::fabs(s.position));
      v = std::max(v, std::fabs(s.velocity));
      a = std::max(a, std::fabs(s.acceleration));
    }
    const double r =
        std::max({x / p.stroke_max[axis], v / p.velocity_max[axis], a / p.acceleration_max[axis]});
    EXPECT_NEAR(r, 1.0, 1e-12) << axis;
    EXPECT_EQ(m->sample(0.0).position, 0.0);
    EXPECT_NEAR(m->sample(p.duration).position, 0.0, 1e-12);
    // the velocity is the derivative of the position
    for (double t : {1.0, 7.3, 20.0, 39.0}) {
      const double fd = (m->sample(t + 1e-6).position - m->sample(t - 1e-6).position) / 2e-6;
      EXPECT_NEAR(m->sample(t).velocity, fd, 1e-6 * std::max(1.0, std::fabs(fd)));
    }
  }
}

// the simulator's reference is the multisine of core (one implementation of (I21))
TEST(Multisine, IsTheCoreMultisineWithTheAxisBoundsAndSeededPhases) {
  const ExcitationParams p;
  const auto sim = *Multisine::create(p, 1, kT);
  iad::MultisineParams m;
  m.phases = sim.phases();
  m.duration = p.duration;
  m.fade = p.fade;
  m.max_velocity = p.velocity_max[1];
  m.max_acceleration = p.acceleration_max[1];
  m.max_excursion = p.stroke_max[1];
  m.period = kT;
  const auto core = *iad::Multisine::create(m);
  EXPECT_EQ(sim.scale(), core.scale());
  for (double t : {0.0, 0.5, 3.3, 17.0, 39.5, 41.0}) {
    EXPECT_EQ(sim.sample(t).position, core.at(t).x) << t;
    EXPECT_EQ(sim.sample(t).velocity, core.at(t).xd) << t;
    EXPECT_EQ(sim.sample(t).acceleration, core.at(t).xdd) << t;
  }
  EXPECT_EQ(kExcitationFrequencies, iad::MultisineParams{}.frequencies_hz);
}

}  // namespace
}  // namespace iad::sim

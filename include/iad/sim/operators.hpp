#pragma once
/// Operator models: the force a person (or a test rig) applies to the handle, per period,
/// from the device's true state (docs/simulator.md#operators; what each experiment uses:
/// docs/reproduce.md#how-each-experiment-is-reproduced).
///
/// <pre>
///   sine:        f_i(t) = A_i sin(2π f_i t + φ_i)                         (paper Figs 5-9)
///   rotating:    f = A w(t) [cos 2πt/P, sin 2πt/P, 0, 0],  w: linear ramp-in        (Fig. 12)
///   replay:      f(t_k) = recorded sample k (0 after the end)
///   human:       f = α (m_L p̈_int + c_L ṗ_int)                  learned feed-forward of the load
///                  + m_a (p̈_int − p̈) + B_a ė + K_a e              the arm: mass, intrinsic B, K
///                  + K_v e(t − τ_h) + B_v ė(t − τ_h) + n(t)        delayed voluntary correction
///                e = p_int − p: intended minus true handle (pen) position, structure side;
///                n: neuromotor noise, white noise through a 1st-order low-pass at f_n,
///                stationary standard deviation σ_h                             (Figs 10-12)
/// </pre>
/// The arm's intrinsic stiffness and damping (muscle visco-elasticity) and its mass act on the
/// handle's true state without delay; only the brain's correction of the error it perceives is
/// delayed (Hogan 1985; Tee et al. 2010;
/// docs/simulator.md#the-simulated-person-pathfollowinghuman). p̈ is the backward difference of
/// the handle velocity between successive force() calls.
/// The intended point p_int moves along a path with minimum-jerk timing
/// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ per straight segment (the hand stops at each corner), or around a
/// circle with a minimum-jerk spin-up and spin-down. Paths are relative to the handle position
/// when the operator first acts. Subjects differ by parameter sets drawn from seeded ranges.
/// RT-safe: force() is noexcept and allocation-free; construction allocates.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "iad/core/expected.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"
#include "iad/sim/random.hpp"
#include "iad/sim/simulated_device.hpp"

namespace iad::sim {

using Point2 = Eigen::Vector2d;

class Operator {
 public:
  virtual ~Operator() = default;
  /// The force over the period starting at s.time, from the true state s [N, N·m per axis].
  virtual Vec<4> force(const PlantState& s) noexcept = 0;
};

// ------------------------------------------------------------------------------------------
struct SineForceParams {
  Vec<4> amplitude{70.0, 0.0, 0.0, 0.0};       ///< A [N or N·m], in [0, 1000] (Fig. 5: 70 N on x)
  Vec<4> frequency_hz{Vec<4>::Constant(0.4)};  ///< f [Hz], in [0, 50] (0.4 Hz)
  Vec<4> phase{Vec<4>::Zero()};                ///< φ [rad], finite

  void validate(Validator& v) const;
};

class SineForce final : public Operator {
 public:
  static Expected<SineForce> create(const SineForceParams& params);
  Vec<4> force(const PlantState& s) noexcept override;

 private:
  explicit SineForce(const SineForceParams& p) : params_(p) {}
  SineForceParams params_;
};

// ------------------------------------------------------------------------------------------
struct RotatingForceParams {
  double amplitude{35.0};  ///< A [N], in [0, 500] (30-40 N: docs/reproduce.md#fig-12-circles)
  double period{3.0};      ///< P [s], in [0.2, 60] (2-4 s: docs/reproduce.md#fig-12-circles)
  double ramp_time{0.0};   ///< linear ramp-in of A [s], in [0, 60]
  bool clockwise{false};   ///< direction seen from above (+z)

  void validate(Validator& v) const;
};

class RotatingForce final : public Operator {
 public:
  static Expected<RotatingForce> create(const RotatingForceParams& params);
  Vec<4> force(const PlantState& s) noexcept override;

 private:
  explicit RotatingForce(const RotatingForceParams& p) : params_(p) {}
  RotatingForceParams params_;
};

// ------------------------------------------------------------------------------------------
/// A pick and place (not in the paper): the operator carries the device from where it starts to a
/// point in the xy plane, holds it there (where a payload is attached: `--fault payload-add@S=KG`),
/// lifts z, carries it back, lowers z, and holds. The hand follows the intended path p_int with
/// minimum-jerk timing per leg (x and y together, then z alone), pushing
///
/// <pre>
///   f = m_L p̈_int + c_L ṗ_int + K (p_int − p) + B (ṗ_int − ṗ)     on x, y, z
/// </pre>
/// with m_L, c_L the admittance it has learned (the controller's), p the handle (structure
/// side). It does not lift the payload: the device carries it. No delay, no noise.
struct PickPlaceParams {
  double x{0.8}, y{0.4};    ///< the point, from the start [m], |.| <= 3
  double lift{0.15};        ///< z's lift there [m], in [0, 0.5]
  double speed{0.3};        ///< mean speed of a leg [m/s], in (0, 2]
  double hold{2.0};         ///< the hold at the point and at the end [s], in [0, 60]
  double stiffness{400.0};  ///< K [N/m], in [0, 1e4]
  double damping{60.0};     ///< B [N·s/m], in [0, 1e4]

  void validate(Validator& v) const;
};

class PickPlace final : public Operator {
 public:
  /// m_L, c_L: the admittance the operator has learned (x, y, z); period T [s].
  static Expected<PickPlace> create(const PickPlaceParams& params, const Vec<3>& mass,
                                    const Vec<3>& damping, double period);
  Vec<4> force(const PlantState& s) noexcept override;
  double duration() const noexcept { return static_cast<double>(position_.size()) * period_; }
  /// When the hold at the point starts and ends [s] (a payload is attached in between).
  double hold_start() const noexcept { return hold_start_; }
  double hold_end() const noexcept { return hold_start_ + params_.hold; }
  /// The intended point at the last force() call, from the start [m].
  const Vec<3>& intended() const noexcept { return intended_; }

 private:
  PickPlace(const PickPlaceParams& p, const Vec<3>& mass, const Vec<3>& damping, double period);
  PickPlaceParams params_;
  Vec<3> mass_, damping_;
  double period_;
  double hold_start_{0.0};
  std::vector<Vec<3>> position_, velocity_, acceleration_;  // p_int[k] and its derivatives
  bool started_{false};
  Vec<3> origin_{Vec<3>::Zero()};
  Vec<3> intended_{Vec<3>::Zero()};
};

// ------------------------------------------------------------------------------------------
/// Replays a force sequence sampled at the control period (the lead's CSV reader fills it).
class ReplayForce final : public Operator {
 public:
  /// samples[k] acts over [kT, (k+1)T); every entry must be finite.
  static Expected<ReplayForce> create(std::vector<Vec<4>> samples, double period);
  Vec<4> force(const PlantState& s) noexcept override;
  std::size_t size() const noexcept { return samples_.size(); }

 private:
  ReplayForce(std::vector<Vec<4>> samples, double period)
      : samples_(std::move(samples)), period_(period) {}
  std::vector<Vec<4>> samples_;
  double period_;
};

// ------------------------------------------------------------------------------------------
/// The intended motion of the hand, sampled at the control period (relative to its start).
struct IntendedMotion {
  double period{0.002};
  std::vector<Point2> position;      ///< p_int[k] [m]
  std::vector<Point2> velocity;      ///< ṗ_int[k] [m/s]
  std::vector<Point2> acceleration;  ///< p̈_int[k] [m/s²]
  double duration() const noexcept { return static_cast<double>(position.size()) * period; }
};

/// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its derivatives ds/dτ, d²s/dτ², τ clamped to [0, 1].
double minimum_jerk(double tau) noexcept;
double minimum_jerk_rate(double tau) noexcept;
double minimum_jerk_curvature(double tau) noexcept;

/// Straight segments between vertices, each with minimum-jerk timing over
/// max(min_segment_time, length / speed), then `hold` seconds at the last vertex.
Expected<IntendedMotion> polyline_motion(const std::vector<Point2>& vertices, double speed,
                                         double min_segment_time, double hold, double period);

/// `revolutions` counter-clockwise circles of radius r through the start point (centre at
/// start − (r, 0)), at period P per revolution, with minimum-jerk spin-up and spin-down of
/// `spin` seconds each, then `hold` seconds at rest.
Expected<IntendedMotion> circle_motion(double radius, double revolution_period, int revolutions,
                                       double spin, double hold, double period);

/// Centreline of the drawing maze (paper Fig. 11, redrawn): a serpentine of 1.5 cm lanes in a
/// 7 cm × 6 cm field, corridor 0.9 cm, start at (0, 0) [m].
std::vector<Point2> maze_centreline();
inline constexpr double kMazeCorridorWidth = 0.009;  ///< [m] (paper Fig. 11)

/// The paper's overshoot distance (Fig. 10: "the total length of the curve outside the maze")
/// of the pen path (x[k], y[k]) [m], in the centreline's coordinates. The corridor of segment i
/// is the rectangle of `width` around it, extended by width/2 past both ends (square corners).
/// The pen follows the maze in order: it is on segment i (from 0) until it enters segment
/// i + 1's rectangle, and inside while in segment i − 1's, i's or i + 1's; a cut through a wall
/// into another lane is outside. A step x[k−1] → x[k] counts when its midpoint is outside.
double length_outside_corridor(const std::vector<Point2>& centreline, double width,
                               std::span<const double> x, std::span<const double> y);

/// One virtual subject's arm (docs/simulator.md#the-simulated-person-pathfollowinghuman; the
/// sources of the values are in configs/iad4.yaml).
struct SubjectParams {
  double stiffness{500.0};             ///< K_a, intrinsic stiffness [N/m], in [0, 5000]
  double damping{25.0};                ///< B_a, intrinsic damping [N·s/m], in [0, 1000]
  double mass{1.5};                    ///< m_a, hand and arm at the handle [kg], in [0, 20]
  double delay{0.14};                  ///< τ_h of the voluntary correction [s], in [0, 1]
  double correction_stiffness{175.0};  ///< K_v [N/m], in [0, 5000]
  double correction_damping{60.0};     ///< B_v [N·s/m], in [0, 1000]
  double feedforward{0.75};            ///< α, the learned fraction of the load, in [0, 1.5]
  double noise{0.5};                   ///< σ_h of the neuromotor noise [N], in [0, 50]
  double noise_bandwidth_hz{5.0};      ///< f_n [Hz], in (0, 100]
  double speed{0.03};                  ///< mean speed along a maze segment [m/s], in (0, 2]

  void validate(Validator& v) const;
};

/// Ranges from which subjects are drawn, and the task geometry
/// (docs/simulator.md#the-simulated-person-pathfollowinghuman).
struct HumanParams {
  double stiffness_min{300.0}, stiffness_max{800.0};                  ///< K_a range [N/m] (300-800)
  double damping_min{15.0}, damping_max{40.0};                        ///< B_a range [N·s/m]
  double mass_min{1.0}, mass_max{2.0};                                ///< m_a range [kg]
  double delay_min{0.12}, delay_max{0.16};                            ///< τ_h range [s] (≈ 0.15)
  double correction_min{0.2}, correction_max{0.5};                    ///< g = K_v/K_a range
  double correction_damping_min{40.0}, correction_damping_max{80.0};  ///< B_v range [N·s/m]
  double feedforward_min{0.6}, feedforward_max{0.9};                  ///< α range
  double noise_min{0.3}, noise_max{1.0};                              ///< σ_h range [N]
  double speed_min{0.02}, speed_max{0.04};                            ///< maze speed range [m/s]
  double noise_bandwidth_hz{5.0};                                     ///< f_n [Hz]
  double min_segment_time{0.3};      ///< shortest maze segment [s], in (0, 10]
  double circle_radius{0.25};        ///< [m], in (0, 2]
  double circle_period{4.0};         ///< one revolution [s], in [0.5, 60] (2-4 s, Fig. 12)
  int circle_revolutions{4};         ///< in [1, 100]
  double circle_spin{1.0};           ///< spin-up and spin-down time [s], in [0, 10]
  double hold{1.0};                  ///< rest at the end of a task [s], in [0, 60]
  std::uint64_t subject_seed{1207};  ///< base seed of the subject draws

  void validate(Validator& v) const;
};

/// Subject `index` (0, 1, ...): uniform draws in the ranges, from subject_seed and index only,
/// so a subject is the same person whatever the run's seed; K_v = g K_a with a draw of g.
SubjectParams draw_subject(const HumanParams& params, int index) noexcept;

/// The load a subject has learned to expect at the handle, per axis x, y: in the tasks, the
/// admittance the device renders (m, c), which the subjects practised before the task.
struct LearnedLoad {
  Point2 mass{Point2::Zero()};     ///< m_L [kg], >= 0
  Point2 damping{Point2::Zero()};  ///< c_L [N·s/m], >= 0
};

/// A neuromechanical arm following an intended motion in the x-y plane (axes 0, 1).
class PathFollowingHuman final : public Operator {
 public:
  /// noise_seed seeds the neuromotor noise; period T [s] as the motion's.
  static Expected<PathFollowingHuman> create(const SubjectParams& subject, IntendedMotion motion,
                                             const LearnedLoad& load, std::uint64_t noise_seed);
  Vec<4> force(const PlantState& s) noexcept override;
  const SubjectParams& subject() const noexcept { return subject_; }
  const IntendedMotion& motion() const noexcept { return motion_; }
  /// The intended point at the last force() call, in device coordinates [m].
  const Point2& intended() const noexcept { return intended_; }

 private:
  PathFollowingHuman(const SubjectParams& s, IntendedMotion m, const LearnedLoad& load,
                     std::uint64_t seed);
  SubjectParams subject_;
  IntendedMotion motion_;
  LearnedLoad load_;
  Rng rng_;
  std::vector<Point2> past_error_;  // ring of the perceived errors e, ė of the last τ_h
  std::vector<Point2> past_error_rate_;
  std::size_t head_{0};
  bool started_{false};
  double last_time_{0.0};
  Point2 last_velocity_{Point2::Zero()};
  Point2 acceleration_{Point2::Zero()};
  Point2 origin_{Point2::Zero()};
  Point2 intended_{Point2::Zero()};
  Point2 noise_{Point2::Zero()};
  double noise_pole_{0.0};
  double noise_gain_{0.0};
};

}  // namespace iad::sim

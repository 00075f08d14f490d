#pragma once
/// Identification excitation (docs/identification.md#excitation): a multisine position reference
/// tracked by a PD loop on one axis, the other axes held in position, no human in the loop.
///
/// <pre>
///   x_r(t) = x_c + s w(t) Σ_{i=1..7} (1/f_i) sin(2π f_i t + ϕ_i)                    (I21)
///   f_i = {0.07, 0.13, 0.23, 0.37, 0.55, 0.80, 1.10} Hz, w: linear fade-in/out over t_f
///   s = the largest scale with max|ẋ_r| <= v_max, max|ẍ_r| <= a_max, max|x_r − x_c| <= d_max
///   u = K_v (ẋ_r − v̂) + K_x (x_r − x) + u_hold,   v̂ = (x[k] − x[k−1]) / T
///   u_cmd = clamp(u, ±I_max)
/// </pre>
/// x_c is the axis position at the first step; held axes track x_r = x_c, ẋ_r = 0. u_hold is
/// the static current of the nominal plant against gravity (z). ϕ_i are fixed pseudo-random
/// phases drawn from phase_seed. Units per axis: m or rad, A.
/// RT-safe: step() and sample() are noexcept and allocation-free.

#include <array>
#include <cstdint>

#include "iad/core/expected.hpp"
#include "iad/core/frames.hpp"
#include "iad/core/multisine.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad::sim {

struct ExcitationParams {
  double duration{40.0};                        ///< [s], in [5, 3600] (40 s, paper Fig. 2)
  double fade{2.0};                             ///< t_f [s], in [0, duration / 2) (2 s)
  Vec<4> velocity_max{0.6, 0.6, 0.3, 1.0};      ///< v_max [m/s, rad/s], > 0 (0.6 on x, y)
  Vec<4> acceleration_max{1.5, 1.5, 1.0, 2.0};  ///< a_max [m/s², rad/s²], > 0 (1.5 on x, y)
  Vec<4> stroke_max{1.0, 0.8, 0.2, 0.8};        ///< d_max [m, rad], > 0 (x 1.0, y 0.8)
  Vec<4> kv{50.0, 50.0, 12.5, 30.0};            ///< K_v [A·s/m], >= 0 (50 on x, y)
  Vec<4> kx{250.0, 250.0, 62.5, 150.0};         ///< K_x [A/m], >= 0 (250 on x, y)
  std::uint64_t phase_seed{2012};               ///< seed of the phases ϕ_i

  void validate(Validator& v) const;
};

/// f_i of (I21) (the multisine's, core/multisine.hpp).
inline constexpr std::array<double, 7> kExcitationFrequencies = kMultisineFrequencies;

/// The reference (I21) of one axis, relative to x_c: iad::Multisine (the one implementation)
/// with this axis's bounds and the phases drawn from phase_seed.
class Multisine {
 public:
  struct Sample {
    double position{0.0};      ///< x_r − x_c
    double velocity{0.0};      ///< ẋ_r
    double acceleration{0.0};  ///< ẍ_r
  };
  /// Scaled for `axis` (its bounds in params) by sampling the unscaled signal at `period`.
  static Expected<Multisine> create(const ExcitationParams& params, int axis, double period);
  Sample sample(double t) const noexcept;
  double scale() const noexcept { return signal_.scale(); }
  const std::array<double, 7>& phases() const noexcept { return signal_.params().phases; }

 private:
  explicit Multisine(iad::Multisine signal) : signal_(signal) {}
  iad::Multisine signal_;
};

class ExcitationController {
 public:
  /// `axis` in [0, 4); force constants and current limits per axis; hold current u_hold [A].
  static Expected<ExcitationController> create(const ExcitationParams& params, int axis,
                                               const Vec<4>& current_max,
                                               const Vec<4>& hold_current, double period);

  /// One period, as a controller: current, v_d = ẋ_r, a_d = ẍ_r, x_ref = x_r, v̂.
  [[nodiscard]] CommandFrame<4> step(const SensorFrame<4>& frame) noexcept;
  const Multisine& reference() const noexcept { return reference_; }
  int axis() const noexcept { return axis_; }

 private:
  ExcitationController(const ExcitationParams& p, int axis, Multisine ref, const Vec<4>& imax,
                       const Vec<4>& hold, double period);
  ExcitationParams params_;
  int axis_;
  Multisine reference_;
  Vec<4> current_max_;
  Vec<4> hold_current_;
  double period_;
  bool started_{false};
  double start_time_{0.0};
  Vec<4> centre_{Vec<4>::Zero()};
  Vec<4> previous_{Vec<4>::Zero()};
};

}  // namespace iad::sim

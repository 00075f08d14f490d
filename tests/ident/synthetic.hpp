#pragma once
// Synthetic identification records with known truth, for the ident tests.
#include <cmath>
#include <vector>

#include "iad/core/types.hpp"
#include "iad/ident/excitation.hpp"

namespace iad::ident::test {

struct Truth {
  double m{10.14}, fv{7.38}, fc{1.84};  // paper Table 1, X axis, A units
};

struct Record {
  std::vector<double> time, position, command;
};

inline constexpr double kT = 0.002;

// docs/identification.md#accuracy: x from the multisine (I21), xd and xdd by central
// differences (I5) of x,
// u = m xdd + fv xd + fc sign(xd) (I1), no delay
inline Record algebraic_record(const Truth& p, const MultisineParams& ms = {}) {
  const Multisine sig = *Multisine::create(ms);
  const auto n = static_cast<std::size_t>(std::lround(ms.duration / kT)) + 1;
  Record r;
  for (std::size_t k = 0; k < n; ++k) {
    r.time.push_back(static_cast<double>(k) * kT);
    r.position.push_back(sig.at(static_cast<double>(k) * kT).x);
  }
  std::vector<double> xd(n, 0.0), xdd(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k)
    xd[k] = (r.position[k + 1] - r.position[k - 1]) / (2 * kT);
  for (std::size_t k = 1; k + 1 < n; ++k)
    xdd[k] = (xd[k + 1] - xd[k - 1]) / (2 * kT);
  for (std::size_t k = 0; k < n; ++k)
    r.command.push_back(p.m * xdd[k] + p.fv * xd[k] + p.fc * sign(xd[k]));
  return r;
}

// Exact integration of m xdd + fv xd + fc sign(xd) = u + d over one period with u + d held
// constant (zero-order hold), with sticking at xd = 0 when |u + d| <= fc.
inline void integrate_exact(const Truth& p, double force, double dt, double& x, double& v) {
  const double tau = p.m / p.fv;
  double left = dt;
  for (int guard = 0; guard < 4 && left > 0.0; ++guard) {
    double s = sign(v);
    if (s == 0.0) {
      if (std::abs(force) <= p.fc) return;  // stuck
      s = sign(force);
    }
    const double v_inf = (force - p.fc * s) / p.fv;
    // time to reach v = 0 when heading there
    double t_end = left;
    bool stops = false;
    if (v_inf * s < 0.0) {
      const double t0 = tau * std::log((v - v_inf) / (0.0 - v_inf));
      if (t0 >= 0.0 && t0 < left) {
        t_end = t0;
        stops = true;
      }
    }
    const double e = std::exp(-t_end / tau);
    x += v_inf * t_end + (v - v_inf) * tau * (1.0 - e);
    v = stops ? 0.0 : v_inf + (v - v_inf) * e;
    left -= t_end;
  }
}

// Closed-loop record: the plant integrated exactly under zero-order hold, the command computed
// at k acting on [t_{k+1}, t_{k+2}) (D = 1), tracking the multisine with feed-forward and the
// loop of docs/identification.md#excitation; `disturbance[k]` (optional) is added to the plant
// input on period k.
inline Record plant_record(const Truth& p, const MultisineParams& ms = {},
                           const std::vector<double>& disturbance = {}) {
  const Multisine sig = *Multisine::create(ms);
  const auto n = static_cast<std::size_t>(std::lround(ms.duration / kT)) + 1;
  Record r;
  double x = sig.at(0.0).x, v = 0.0, x_prev = x, u_applied = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * kT;
    const double v_hat = k == 0 ? 0.0 : (x - x_prev) / kT;
    const ReferenceSample ff = sig.at(t + 1.5 * kT);
    const ReferenceSample ref = sig.at(t);
    const double u = p.m * ff.xdd + p.fv * ff.xd + p.fc * sign(ff.xd) + 50.0 * (ref.xd - v_hat) +
                     250.0 * (ref.x - x);
    r.time.push_back(t);
    r.position.push_back(x);
    r.command.push_back(u);
    x_prev = x;
    const double d = k < disturbance.size() ? disturbance[k] : 0.0;
    integrate_exact(p, u_applied + d, kT, x, v);
    u_applied = u;
  }
  return r;
}

}  // namespace iad::ident::test

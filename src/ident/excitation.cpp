#include "iad/ident/excitation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace iad::ident {

std::vector<std::string> ExcitationReport::problems(const ExcitationCriteria& c) const {
  std::vector<std::string> out;
  if (!enough_reversals) {
    out.push_back("only " + std::to_string(sign_changes) +
                  " velocity sign changes (need >= " + std::to_string(c.min_sign_changes) + ")");
  }
  if (!not_too_slow) {
    out.push_back(format_number(100.0 * fraction_slow) +
                  " % of samples below v_dead = " + format_number(c.v_dead) + " (need < " +
                  format_number(100.0 * c.max_fraction_slow) + " %)");
  }
  if (!no_saturation) {
    out.push_back(std::to_string(saturated_samples) + " samples with the command saturated at " +
                  format_number(c.current_max));
  }
  if (!well_conditioned) {
    out.push_back("condition number " + format_number(condition_number) + " > " +
                  format_number(c.max_condition_number) +
                  ": the excitation is too poor to trust the estimate (speed and acceleration "
                  "must vary independently, as with the multisine of the identify scenarios)");
  }
  return out;
}

ExcitationReport check_excitation(std::span<const double> xd, std::span<const double> u,
                                  double condition_number, const ExcitationCriteria& c) {
  ExcitationReport r;
  // reversals with a hysteresis of +-v_dead, so noise near zero is not counted
  int last = 0;
  std::size_t slow = 0;
  for (const double v : xd) {
    if (std::abs(v) < c.v_dead) ++slow;
    const int s = v >= c.v_dead && v > 0.0 ? 1 : (v <= -c.v_dead && v < 0.0 ? -1 : 0);
    if (s != 0) {
      if (last != 0 && s != last) ++r.sign_changes;
      last = s;
    }
  }
  r.fraction_slow = xd.empty() ? 1.0 : static_cast<double>(slow) / static_cast<double>(xd.size());
  if (c.current_max > 0.0) {
    for (const double i : u) {
      if (std::abs(i) >= c.current_max) ++r.saturated_samples;
    }
  }
  r.condition_number = condition_number;
  r.enough_reversals = r.sign_changes >= c.min_sign_changes;
  r.not_too_slow = r.fraction_slow < c.max_fraction_slow;
  r.no_saturation = r.saturated_samples == 0;
  r.well_conditioned = condition_number <= c.max_condition_number;
  return r;
}

}  // namespace iad::ident

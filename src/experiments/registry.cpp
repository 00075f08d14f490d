#include "experiments_internal.hpp"

namespace iad::experiments {

const std::vector<Experiment>& all_experiments() {
  static const std::vector<Experiment> list = {
      {"fig4", "velocity saturation curves: none, basic, cubic, quintic (paper Fig. 4)", run_fig4},
      {"fig5", "sine force through admittance and velocity saturation: jerk (paper Fig. 5)",
       run_fig5},
      {"fig6", "sine force with asymmetric acceleration limits: jerk (paper Fig. 6)", run_fig6},
  };
  return list;
}

}  // namespace iad::experiments

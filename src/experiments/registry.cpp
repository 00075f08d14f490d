#include "experiments_internal.hpp"

namespace iad::experiments {

const std::vector<Experiment>& all_experiments() {
  static const std::vector<Experiment> list = {
      {"table1", "identification of x and y, AML, beside the plant's truth (paper Table 1)",
       run_table1},
      {"fig2", "identification command, measured and reconstructed (paper Fig. 2)", run_fig2},
      {"fig3", "open-loop (eq. 9) velocity tracking under an operator on x and y (paper Fig. 3)",
       run_fig3},
      {"fig4", "velocity saturation curves: none, basic, cubic, quintic (paper Fig. 4)", run_fig4},
      {"fig5", "sine force through admittance and velocity saturation: jerk (paper Fig. 5)",
       run_fig5},
      {"fig6", "sine force with asymmetric acceleration limits: jerk (paper Fig. 6)", run_fig6},
      {"fig7_8",
       "back-and-forth on x and y, PID against computed torque: error and noise (paper Figs 7, 8)",
       run_fig7_8},
      {"mismatch",
       "not in the paper: Figs 7/8's error reduction against the model's mass and friction "
       "mismatch with the plant",
       run_mismatch},
      {"fig9", "low-velocity tracking on y, PID against computed torque (paper Fig. 9)", run_fig9},
      {"fig10",
       "maze drawing task, six simulated subjects, PID against computed torque (paper Figs 10, "
       "11)",
       run_fig10},
      {"fig12",
       "circles, short-to-long axis ratio per subject, PID against computed torque "
       "(paper Fig. 12)",
       run_fig12},
      {"safety",
       "not in the paper: one stop of each kind, its distance and time beside the config's "
       "(docs/safety.md)",
       run_safety},
      {"variable_admittance",
       "not in the paper: constant against variable admittance damping (the operator's "
       "intent) on the maze and the circles: effort, overshoot, time, axis ratio",
       run_variable_admittance},
      {"payload",
       "not in the paper: the payload online on the pick and place, 20, 60, 113 kg attached: z's "
       "motion, the estimate's error and time, and 60 kg with the estimate off",
       run_payload},
  };
  return list;
}

}  // namespace iad::experiments

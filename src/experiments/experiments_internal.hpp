#pragma once
/// The experiments' entry points, registered in registry.cpp.
#include "iad/experiments/experiment.hpp"

namespace iad::experiments {
Expected<Result> run_table1(const Context& ctx);
Expected<Result> run_fig2(const Context& ctx);
Expected<Result> run_fig3(const Context& ctx);
Expected<Result> run_fig4(const Context& ctx);
Expected<Result> run_fig5(const Context& ctx);
Expected<Result> run_fig6(const Context& ctx);
Expected<Result> run_fig7_8(const Context& ctx);
Expected<Result> run_mismatch(const Context& ctx);
Expected<Result> run_fig9(const Context& ctx);
Expected<Result> run_fig10(const Context& ctx);
Expected<Result> run_fig12(const Context& ctx);
Expected<Result> run_safety(const Context& ctx);
Expected<Result> run_variable_admittance(const Context& ctx);
Expected<Result> run_payload(const Context& ctx);
}  // namespace iad::experiments

#pragma once
/// The experiments' entry points, registered in registry.cpp.
#include "iad/experiments/experiment.hpp"

namespace iad::experiments {
Expected<Result> run_fig4(const Context& ctx);
Expected<Result> run_fig5(const Context& ctx);
Expected<Result> run_fig6(const Context& ctx);
}  // namespace iad::experiments

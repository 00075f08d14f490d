#pragma once
/// How a command of iadctl plugs in: one file `cmd_<name>.cpp` per command registers itself
/// with a static `Register`; main() builds the CLI from the registry. A command's setup adds
/// its options to its subcommand and returns the function that runs it (its exit code).
///
/// Exit codes (ARCHITECTURE.md): 0 success, 1 the run failed, 2 bad usage, config or input.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace iadctl {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

using Runner = std::function<int()>;
using Setup = std::function<Runner(CLI::App& sub)>;

struct CommandInfo {
  std::string name;
  std::string description;
  Setup setup;
};

std::vector<CommandInfo>& registry();

/// A numeric flag's range: lo < v <= hi (open_lo) or lo <= v <= hi; NaN and infinities are
/// never in range. Prints "iadctl CMD: FLAG must be in (lo, hi] UNIT (got v)" and returns false
/// otherwise.
bool flag_in_range(const char* command, const char* flag, double v, double lo, double hi,
                   const char* unit, bool open_lo = true);

struct Register {
  Register(std::string name, std::string description, Setup setup) {
    registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace iadctl

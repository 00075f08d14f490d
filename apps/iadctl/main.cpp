/// iadctl: the command-line tool. Parses, calls one library function, maps errors to exit codes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "command.hpp"

namespace iadctl {
std::vector<CommandInfo>& registry() {
  static std::vector<CommandInfo> commands;
  return commands;
}

int exit_code(const iad::Error& error) noexcept {
  switch (error.code) {
    case iad::ErrorCode::InvalidArgument:
    case iad::ErrorCode::ParseError:
      return kExitBadInput;
    case iad::ErrorCode::IoError:
    case iad::ErrorCode::RunFailed:
      return kExitFailed;
  }
  return kExitFailed;
}

int fail(const char* command, const iad::Error& error) {
  std::fprintf(stderr, "iadctl %s: %s\n", command, error.message.c_str());
  return exit_code(error);
}

int bad_input(const char* command, const iad::Error& error) {
  std::fprintf(stderr, "iadctl %s: %s\n", command, error.message.c_str());
  return kExitBadInput;
}

int bad_config(const iad::Error& error) {
  std::fprintf(stderr, "%s\n", error.message.c_str());
  return kExitBadInput;
}

bool flag_in_range(const char* command, const char* flag, double v, double lo, double hi,
                   const char* unit, bool open_lo) {
  if (std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi) return true;
  std::fprintf(stderr, "iadctl %s: %s must be in %s%g, %g] %s (got %g)\n", command, flag,
               open_lo ? "(" : "[", lo, hi, unit, v);
  return false;
}
}  // namespace iadctl

int main(int argc, char** argv) {
  CLI::App app{"iadctl: admittance control of intelligent assist devices"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "iadctl 0.1.0");
  auto& commands = iadctl::registry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::vector<std::pair<CLI::App*, iadctl::Runner>> runners;
  for (auto& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    runners.emplace_back(sub, c.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // an unknown command: say so, and name the commands
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string names;
      for (const auto& c : commands)
        names += (names.empty() ? "" : ", ") + c.name;
      std::fprintf(stderr, "iadctl: unknown command '%s' (commands: %s; iadctl --help)\n", argv[1],
                   names.c_str());
      return iadctl::kExitBadInput;
    }
    app.exit(e);
    return iadctl::kExitBadInput;
  }
  for (auto& [sub, run] : runners) {
    if (sub->parsed()) {
      try {
        return run();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "iadctl %s: %s\n", sub->get_name().c_str(), e.what());
        return iadctl::kExitFailed;
      }
    }
  }
  return iadctl::kExitBadInput;
}

/// iadctl replay LOG.csv --config FILE --out OUT.csv: the controller over a recorded sensor log.
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "iad/io/config.hpp"
#include "iad/io/files.hpp"
#include "iad/io/replay.hpp"

namespace {

struct Options {
  std::string log;
  std::string config;
  std::string out;
};

int run(const Options& o) {
  const std::vector<std::filesystem::path> inputs{o.log, o.config};
  if (auto c = iad::io::check_output(o.out, inputs); !c) {
    std::fprintf(stderr, "iadctl replay: --out %s\n", c.error().message.c_str());
    return iadctl::kExitBadInput;
  }
  const auto config = iad::io::load_config(o.config);
  if (!config) {
    std::fprintf(stderr, "%s\n", config.error().message.c_str());
    return iadctl::kExitBadInput;
  }
  iad::io::ReadOptions read;
  read.required = iad::io::replay_required_columns();
  read.period = config->controller.period;
  const auto log = iad::io::read_log(o.log, read);
  if (!log) {
    std::fprintf(stderr, "iadctl replay: %s\n", log.error().message.c_str());
    return iadctl::kExitBadInput;
  }
  iad::SafetyOutcome safety;
  const auto out = iad::io::replay(*log, config->controller, &safety);
  if (!out) {
    std::fprintf(stderr, "iadctl replay: %s\n", out.error().message.c_str());
    return iadctl::kExitFailed;
  }
  if (auto w = iad::io::write_log(o.out, *out); !w) {
    std::fprintf(stderr, "iadctl replay: %s\n", w.error().message.c_str());
    return iadctl::kExitFailed;
  }
  std::printf("replayed %zu periods of %s -> %s\n", out->rows(), o.log.c_str(), o.out.c_str());
  // no plant here: the functions ran on the logged encoder columns, what they would have done
  const std::vector<std::string_view> names(iad::kIadAxisNames.begin(), iad::kIadAxisNames.end());
  std::fputs(safety.summary(names).c_str(), stdout);
  return iadctl::kExitOk;
}

const iadctl::Register reg{"replay", "run the controller over a recorded sensor log, offline",
                           [](CLI::App& sub) -> iadctl::Runner {
                             auto o = std::make_shared<Options>();
                             sub.add_option("LOG", o->log,
                                            "sensor log: time, A_force, A_position [, A_velocity]")
                                 ->required();
                             sub.add_option("--config", o->config, "the YAML config")->required();
                             sub.add_option("--out", o->out, "output CSV")->required();
                             return [=] { return run(*o); };
                           }};

}  // namespace

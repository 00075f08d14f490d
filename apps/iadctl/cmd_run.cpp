/// iadctl run --config FILE [--device sim] [--realtime] [--seconds S] [--seed N] --out LOG.csv
/// The controller drives a device in the real-time loop at its period, with the safety
/// monitor; telemetry goes to the log through the lock-free ring; prints timing statistics.
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "iad/io/config.hpp"
#include "iad/io/csv_log.hpp"
#include "iad/io/files.hpp"
#include "iad/rt/rt_loop.hpp"
#include "iad/rt/run_report.hpp"
#include "iad/sim/operators.hpp"
#include "iad/sim/simulated_device.hpp"

namespace {

struct Options {
  std::string config{"configs/iad4.yaml"};
  std::string device{"sim"};
  bool realtime{false};
  double seconds{5.0};
  std::uint64_t seed{1};
  std::string out;
};

int run(const Options& o) {
  if (o.device != "sim") {
    std::fprintf(stderr, "iadctl run: --device must be sim (the only device this build has)\n");
    return iadctl::kExitBadInput;
  }
  if (o.out.empty()) {
    std::fprintf(stderr, "iadctl run: --out LOG.csv is required\n");
    return iadctl::kExitBadInput;
  }
  const std::vector<std::filesystem::path> inputs{o.config};
  if (auto c = iad::io::check_output(o.out, inputs); !c) {
    std::fprintf(stderr, "iadctl run: --out %s\n", c.error().message.c_str());
    return iadctl::kExitBadInput;
  }
  const auto config = iad::io::load_config(o.config);
  if (!config) {
    std::fprintf(stderr, "%s\n", config.error().message.c_str());
    return iadctl::kExitBadInput;
  }
  if (!config->simulation) {
    std::fprintf(stderr, "iadctl run: %s has no 'simulation' section for --device sim\n",
                 o.config.c_str());
    return iadctl::kExitBadInput;
  }
  auto controller = iad::Controller<4>::create(config->controller);
  auto device = iad::sim::SimulatedDevice::create(config->simulation->device, o.seed);
  auto op = iad::sim::SineForce::create(config->simulation->operators.sine);
  iad::rt::LoopOptions lo;
  lo.duration = o.seconds;
  lo.realtime = o.realtime;
  auto loop = iad::rt::RtLoop<4>::create(lo);
  for (const iad::Error* e :
       {controller ? nullptr : &controller.error(), device ? nullptr : &device.error(),
        op ? nullptr : &op.error(), loop ? nullptr : &loop.error()}) {
    if (e != nullptr) {
      std::fprintf(stderr, "iadctl run: %s\n", e->message.c_str());
      return iadctl::kExitBadInput;
    }
  }
  std::vector<std::string> names{"time"};
  for (const auto a : iad::kIadAxisNames) {
    for (const char* f :
         {"force", "position", "velocity", "velocity_desired", "acceleration_desired", "command"}) {
      names.push_back(iad::io::axis_column(a, f));
    }
  }
  for (const auto a : iad::kIadAxisNames)
    names.push_back(iad::io::axis_column(a, "brake_command"));
  names.push_back("status");
  names.push_back("safety_mode");
  names.push_back("faults_active");  // bit i: iad::Fault i (docs/safety.md)
  names.push_back("faults_latched");
  auto log = iad::io::LogWriter::open(o.out, names);
  if (!log) {
    std::fprintf(stderr, "iadctl run: %s\n", log.error().message.c_str());
    return iadctl::kExitFailed;
  }

  iad::sim::SimulatedDevice& dev = *device;
  iad::sim::SineForce& oper = *op;
  iad::Controller<4>& ctl = *controller;
  iad::io::LogWriter& writer = *log;
  std::vector<double> row(names.size());
  iad::rt::LoopHooks<4> hooks;
  hooks.advance = [&dev, &oper] { dev.advance(oper.force(dev.state())); };
  hooks.on_overrun = [&ctl](int missed) { ctl.notify_overrun(missed); };
  hooks.consumer = [&writer, &row](const iad::rt::TelemetryRecord<4>& r) {  // writer thread
    std::size_t j = 0;
    row[j++] = r.time;
    for (std::size_t i = 0; i < 4; ++i) {
      row[j++] = r.force[i];
      row[j++] = r.position[i];
      row[j++] = r.velocity_measured[i];
      row[j++] = r.velocity_desired[i];
      row[j++] = r.acceleration_desired[i];
      row[j++] = r.current[i];
    }
    for (int i = 0; i < 4; ++i)
      row[j++] = (r.brake >> i) & 1u;
    row[j++] = static_cast<double>(static_cast<int>(r.status));
    row[j++] = static_cast<double>(static_cast<int>(r.safety_mode));
    row[j++] = r.faults_active;
    row[j] = r.faults_latched;
    writer.row(row);
  };
  const auto report = loop->run(ctl, dev, hooks);
  if (!report) {
    std::fprintf(stderr, "iadctl run: %s\n", report.error().message.c_str());
    return iadctl::kExitFailed;
  }
  if (auto c = writer.close(); !c) {
    std::fprintf(stderr, "iadctl run: %s\n", c.error().message.c_str());
    return iadctl::kExitFailed;
  }
  std::fputs(iad::rt::format_report(*report).c_str(), stdout);
  std::printf("safety: %s%s%s\nlog: %s\n", iad::to_string(ctl.safety().mode),
              ctl.safety().any_latched() ? ", first fault " : "",
              ctl.safety().any_latched() ? iad::to_string(ctl.safety().first) : "", o.out.c_str());
  return iadctl::kExitOk;
}

const iadctl::Register reg{
    "run", "drive a device with the controller in the real-time loop and print timing statistics",
    [](CLI::App& sub) -> iadctl::Runner {
      auto o = std::make_shared<Options>();
      sub.add_option("--config", o->config, "the YAML config")->capture_default_str();
      sub.add_option("--device", o->device, "the device: sim")->capture_default_str();
      sub.add_flag("--realtime", o->realtime,
                   "ask for SCHED_FIFO and mlockall (says if not granted)");
      sub.add_option("--seconds", o->seconds, "duration [s]")->capture_default_str();
      sub.add_option("--seed", o->seed, "seed of the simulated sensors")->capture_default_str();
      sub.add_option("--out", o->out, "the log to write (CSV)");
      return [=] { return run(*o); };
    }};

}  // namespace

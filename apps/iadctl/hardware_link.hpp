#pragma once
// The real device of `iadctl run --device hw` and `iadctl serve --device hw`: an ATI Net F/T
// sensor over RDT and CiA 402 drives over UDP or SocketCAN, at the config's `hardware:` addresses
// unless the flags say otherwise (docs/devices.md), brought up with z holding its weight.
#ifdef IAD_HAVE_DEVICE
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "command.hpp"
#include "iad/device/hardware_device.hpp"
#include "iad/io/config.hpp"

namespace iadctl {

/// kExitOk with `hw` brought up and `hw_links` its two addresses; otherwise the exit code,
/// after saying why on stderr (as `iadctl CMD: ...`).
inline int open_hardware(const char* cmd, const iad::io::Config& config,
                         const std::string& config_path, const std::string& sensor,
                         const std::string& drives, std::optional<iad::device::HardwareDevice>& hw,
                         std::string& hw_links) {
  // the section's values, the flags over them
  if (!config.hardware && (sensor.empty() || drives.empty())) {
    std::fprintf(stderr,
                 "iadctl %s: --device hw needs --sensor and --drives, or a 'hardware' section "
                 "in %s (docs/devices.md)\n",
                 cmd, config_path.c_str());
    return kExitBadInput;
  }
  const iad::io::HardwareConfig hc = config.hardware.value_or(iad::io::HardwareConfig{});
  const auto sensor_at =
      iad::io::parse_link_address(sensor.empty() ? hc.sensor : sensor, {"netft"});
  const auto drives_at = iad::io::parse_link_address(drives.empty() ? hc.drives : drives,
                                                     {"cia402+udp", "cia402+socketcan"});
  hw_links = (sensor.empty() ? hc.sensor : sensor) + " " + (drives.empty() ? hc.drives : drives);
  iad::device::NetftParams sp;
  sp.host = sensor_at->host;
  sp.port = sensor_at->port;
  sp.scale = {hc.counts_per_force, hc.counts_per_torque};
  sp.axes = hc.axis_map();
  sp.record_rate = hc.sensor_rate;
  sp.force_max = config.controller.input.force_max.maxCoeff();
  auto client = iad::device::NetftClient::create(sp, 0.0);
  const auto& drive = config.controller.drive;
  iad::device::Cia402DriveParams dp;
  dp.nodes = hc.nodes;
  dp.counts_per_unit = hc.counts_per_unit;
  dp.mode = hc.drive_mode == iad::io::DriveMode::Csv
                ? iad::device::cia402::Mode::CyclicSynchronousVelocity
                : iad::device::cia402::Mode::CyclicSynchronousTorque;
  dp.force_constant = drive.force_constant;
  for (int i = 0; i < 4; ++i) {
    dp.rated_torque[i] = hc.rated_torque[i] > 0.0 ? hc.rated_torque[i]
                                                  : drive.force_constant[i] * drive.current_max[i];
  }
  iad::Expected<std::unique_ptr<iad::device::CanTransport>> transport =
      iad::unexpected(iad::ErrorCode::InvalidArgument, "no transport");
  if (drives_at->scheme == "cia402+socketcan") {
    auto t = iad::device::SocketCanTransport::create(drives_at->host);
    if (t)
      transport = std::unique_ptr<iad::device::CanTransport>(std::move(*t));
    else
      transport = iad::unexpected(t.error());
  } else {
    auto t = iad::device::UdpCanTransport::create(drives_at->host, drives_at->port);
    if (t)
      transport = std::unique_ptr<iad::device::CanTransport>(std::move(*t));
    else
      transport = iad::unexpected(t.error());
  }
  if (!transport) {
    std::fprintf(stderr, "iadctl %s: %s\n", cmd, transport.error().message.c_str());
    return exit_code(transport.error());
  }
  auto drive_set = iad::device::Cia402Drives::create(dp, std::move(*transport));
  for (const iad::Error* e :
       {client ? nullptr : &client.error(), drive_set ? nullptr : &drive_set.error()}) {
    if (e != nullptr) {
      std::fprintf(stderr, "iadctl %s: %s\n", cmd, e->message.c_str());
      return exit_code(*e);
    }
  }
  hw.emplace(std::move(*client), std::move(*drive_set), config.controller.period);
  // z holds its weight while the drives come up
  const auto& m = config.controller.model;
  iad::Vec<4> hold = iad::Vec<4>::Zero();
  for (int i = 0; i < 4; ++i)
    hold[i] = m.mass[i] * m.gravity[i] / drive.force_constant[i];
  if (!hw->bring_up(hold, hc.bring_up_time)) {
    std::fprintf(stderr,
                 "iadctl %s: the device did not come up in %g s: sensor %s, drives %s (x %s)\n",
                 cmd, hc.bring_up_time, hw->sensor().has_sample() ? "streaming" : "silent",
                 hw->drives().enabled() ? "enabled" : "not enabled",
                 iad::device::cia402::to_string(hw->drives().state(0)));
    hw->shut_down();
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace iadctl
#endif

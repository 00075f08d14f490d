// Not a figure of the paper: one stop of each kind on the simulated device (docs/safety.md).
// The operator pushes x at 150 N toward +x (the device near v_sat), the fault comes at 1.5 s;
// for each kind: when the stop began, when the device (its drive side) was at rest, how far it
// went, beside the distance the config implies (ControllerParams::stopping_distance). Computed
// torque, the shipped config.
#include <cmath>

#include "experiments_internal.hpp"
#include "iad/core/safe_stop.hpp"
#include "iad/sim/faults.hpp"
#include "iad/sim/scenario.hpp"

namespace iad::experiments {

namespace {

struct Case {
  const char* name;          ///< metrics key
  const char* fault;         ///< --fault spec ("" none)
  double push;               ///< x push [N]
  const char* what;          ///< the function that acts, for the report
  bool estimate_off{false};  ///< the payload estimate off (it carries an added payload)
  bool paper_law{false};     ///< computed torque without the force feed-forward
};

constexpr double kFaultAt = 1.5;

constexpr Case kCases[] = {
    {"force_invalid", "spike@1.5", 150.0, "force-invalid: SS2 (x), SS1 with the brake (z)"},
    {"force_stuck", "stuck-force@1.5", 150.0, "force-stuck after force_stuck_time: SS2"},
    {"encoder_jump", "encoder-glitch@1.5", 150.0, "encoder-jump: SS2 from the re-acquired state"},
    {"stale_frame", "dropout@1.5:0.1", 150.0,
     "frames frozen 0.1 s: the drives' quick stop after quick_stop_time; SS2 latched"},
    {"time_jump", "time-jump@1.5", 150.0, "one frame 1 s ahead: SS2"},
    {"overrun", "overrun@1.5", 150.0, "25 missed periods: SS2"},
    {"weak_drive", "current-limit@1.5", 150.0, "30 % of the current: following error, SS2"},
    {"payload", "payload-add@1.5", 150.0,
     "113 kg unmodelled (the payload estimate off): z standstill, SS1 with the brake", true},
    {"estop", "estop@1.5", 150.0, "the emergency stop: SS1, STO once at rest"},
    {"enabling", "enabling-release@1.5", 150.0, "the enabling input let go: SS2, not latched"},
    {"hands_off", "release@1.5", 150.0, "the operator lets go: hands-off ramp, not latched"},
    {"speed_limit", "", 449.0,
     "SLS: the paper's law (no force feed-forward) lets a 449 N push drive the device past 1.1 "
     "v_sat: SS2",
     false, true},
    {"lost_axis", "dropout@1.5:5", 150.0,
     "frames frozen to the end: the drives' quick stop after quick_stop_time, then they hold"},
};

}  // namespace

Expected<Result> run_safety(const Context& ctx) {
  if (!ctx.config.simulation) {
    return unexpected(ErrorCode::InvalidArgument, "safety: the config has no simulation section");
  }
  Result r;
  const ControllerParams<4>& cp = ctx.config.controller;
  const double t = cp.period;
  const double seconds = kFaultAt + 3.0;
  const auto n = static_cast<std::size_t>(std::llround(seconds / t));
  std::vector<std::string> columns{"time"};
  for (const Case& c : kCases)
    columns.push_back(std::string(c.name) + "_velocity");
  io::LogTable table("safety", columns);
  std::vector<std::vector<double>> velocity;

  for (const Case& c : kCases) {
    sim::RunOptions o;
    o.scenario = "replay";
    o.controller = ControllerType::ComputedTorque;
    o.seed = ctx.seed;
    o.engine = ctx.engine;
    o.replay_force.assign(n, Vec<4>::Zero());
    for (std::size_t k = 0; k < n; ++k) {
      if (static_cast<double>(k) * t >= 0.2) o.replay_force[k][0] = c.push;
    }
    if (std::string_view(c.fault).size() > 0) {
      auto e = sim::parse_fault(c.fault);
      if (!e) return unexpected(e.error());
      o.faults.push_back(*e);
    }
    ControllerParams<4> cc = cp;
    if (c.estimate_off) cc.payload_estimation.enabled = false;
    if (c.paper_law) cc.computed_torque.force_feedforward = false;
    auto rec = sim::run_scenario(*ctx.config.simulation, cc, o);
    if (!rec) return unexpected(rec.error());
    const auto& time = *rec->column("time");
    const auto& v = *rec->column("x_drive_velocity");
    const auto& xd = *rec->column("x_drive_position");
    const auto& ad = *rec->column("x_acceleration_desired");
    const auto& mode = *rec->column("safety_mode");
    const auto& zd = *rec->column("z_drive_position");
    const auto& zb = *rec->column("z_brake");
    // the stop begins: an axis leaves normal (or hands-off begins, for a release)
    const std::size_t k_fault = c.fault[0] != '\0' ? static_cast<std::size_t>(kFaultAt / t) : 0;
    std::size_t k_stop = n;
    for (std::size_t k = k_fault; k < n && k_stop == n; ++k) {
      bool stopping = mode[k] == static_cast<double>(SafetyMode::HandsOff) &&
                      std::string_view(c.name) == "hands_off";
      for (const char* a : {"x", "y", "z", "theta"})
        stopping = stopping || (*rec->column(std::string(a) + "_stop"))[k] != 0.0;
      if (stopping) k_stop = k;
    }
    if (k_stop == n) {
      return unexpected(ErrorCode::RunFailed, std::string("safety: ") + c.name + ": no stop");
    }
    // measured again (frames or encoder): the stop acts from here
    std::size_t k_measured = k_stop;
    while (k_measured + 1 < n && !std::isfinite((*rec->column("x_velocity"))[k_measured])) {
      ++k_measured;
    }
    // at rest: the measured speed at or below standstill_velocity from here to the end
    std::size_t k_rest = n - 1;
    while (k_rest > k_stop && std::fabs(v[k_rest - 1]) <= cp.safety.standstill_velocity[0]) {
      --k_rest;
    }
    // up to the end of the stop: STO by the config (an emergency stop's SS1), or the run's
    const auto& stop_x = *rec->column("x_stop");
    std::size_t k_end = n;
    for (std::size_t k = k_stop; k < n && k_end == n; ++k) {
      if (stop_x[k] == static_cast<double>(AxisStop::TorqueOff)) k_end = k;
    }
    if (k_end < n) {
      k_rest = k_end;
      while (k_rest > k_stop && std::fabs(v[k_rest - 1]) <= cp.safety.standstill_velocity[0]) {
        --k_rest;
      }
    }
    double travel = 0.0;
    for (std::size_t k = k_stop; k < k_end; ++k)
      travel = std::max(travel, std::fabs(xd[k] - xd[k_stop]));
    const double v_stop = std::fabs(v[k_stop]);
    const double computed = cp.stopping_distance(0, v_stop, ad[k_stop]);
    const double with_push = cp.stopping_distance(0, v_stop, ad[k_stop], c.push);
    const std::string key = c.name;
    r.metrics.set(key + ".fault", std::string(c.fault));
    r.metrics.set(key + ".function", std::string(c.what));
    r.metrics.set(key + ".detection_time", time[k_stop] - time[k_fault]);
    r.metrics.set(key + ".rest_time", time[k_rest] - time[k_fault]);
    r.metrics.set(key + ".speed_at_stop", v_stop);
    r.metrics.set(key + ".distance", travel);
    r.metrics.set(key + ".distance_computed", computed);
    r.metrics.set(key + ".distance_computed_push", with_push);
    double z_moved = 0.0;
    double z_brake = -1.0;
    for (std::size_t k = k_fault; k < n; ++k) {
      z_moved = std::max(z_moved, std::fabs(zd[k] - zd[k_fault]));
      if (z_brake < 0.0 && zb[k] == 1.0) z_brake = time[k] - time[k_fault];
    }
    r.metrics.set(key + ".z_moved", z_moved);
    r.metrics.set(key + ".z_brake_after", z_brake);
    if (k_end < n) {
      // after x's STO (an emergency stop's SS1): the push moves the unpowered axis
      r.metrics.set(key + ".after_sto_distance", xd[n - 1] - xd[k_end]);
      r.metrics.set(key + ".after_sto_time", time[n - 1] - time[k_end]);
      r.metrics.set(key + ".after_sto_speed", v[n - 1]);
    }
    // the velocity around the stop's first period, from 0.3 s before to 2 s after
    std::vector<double> around;
    for (long j = -150; j <= 1000; ++j) {
      const long k = static_cast<long>(k_stop) + j;
      around.push_back(k >= 0 && k < static_cast<long>(n) ? v[static_cast<std::size_t>(k)]
                                                          : std::nan(""));
    }
    velocity.push_back(std::move(around));
  }
  for (std::size_t k = 0; k < velocity.front().size(); ++k) {
    std::vector<double> row{(static_cast<double>(k) - 150.0) * t};
    for (const auto& v : velocity)
      row.push_back(v[k]);
    table.add_row(row);
  }
  r.series.emplace_back("safety", std::move(table));
  r.notes.push_back(
      "Not in the paper: one stop of each kind (docs/safety.md). Computed torque; the operator "
      "pushes x at 150 N (449 N for SLS) from 0.2 s; the fault at 1.5 s. distance: the drive "
      "side's travel from the stop's first period; distance_computed: "
      "ControllerParams::stopping_distance at the speed and acceleration of that period, "
      "without and with the push (the ramp's deceleration less it); a blind or weakened "
      "device goes further. An emergency stop's travel ends with its STO (the push then moves "
      "the unpowered axis, as configured: after_sto_distance in after_sto_time, at "
      "after_sto_speed at the end). lost_axis: the frames never come back; the drives stop "
      "and hold x on their own encoders (docs/safety.md#the-drives-quick-stop).");
  return r;
}

}  // namespace iad::experiments

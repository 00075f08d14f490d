#include "iad/device/cia402_drives.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace iad::device {

void Cia402DriveParams::validate(Validator& v) const {
  for (std::size_t i = 0; i < 4; ++i) {
    v.check(nodes[i] >= 1 && nodes[i] <= cia402::kMaxNode, "nodes", "must be in [1, 127]");
    for (std::size_t j = 0; j < i; ++j)
      v.check(nodes[i] != nodes[j], "nodes", "must differ");
  }
  v.positive("force_constant", force_constant);
  v.positive("rated_torque", rated_torque);
  v.positive("counts_per_unit", counts_per_unit);
  v.check(mode == cia402::Mode::CyclicSynchronousTorque ||
              mode == cia402::Mode::CyclicSynchronousVelocity,
          "mode", "must be CST (10) or CSV (9)");
}

Expected<Cia402Drives> Cia402Drives::create(const Cia402DriveParams& params,
                                            std::unique_ptr<CanTransport> transport) {
  Validator v;
  params.validate(v);
  v.check(transport != nullptr, "transport", "is missing");
  if (!v.ok()) return unexpected(v.to_error("cia402"));
  return Cia402Drives(params, std::move(transport));
}

void Cia402Drives::poll(double now) noexcept {
  std::array<cia402::CanFrame, 64> frames{};
  std::array<double, 64> ages{};
  for (int round = 0; round < 64; ++round) {  // 4096 frames at most: a backlog of 0.5 s
    const std::size_t n = transport_->receive(frames, ages);
    for (std::size_t f = 0; f < n; ++f) {
      // it came after the last poll that took everything: a wall-clock step (the stamps'
      // clock) cannot make it older than that
      if (drained_at_ >= 0.0) ages[f] = std::min(ages[f], now - drained_at_ + 1e-3);
      const auto id = cia402::pdo_id(frames[f].id);
      if (!id) continue;
      for (std::size_t a = 0; a < 4; ++a) {
        // the position's age from TPDO2, which carries it (TPDO1 is the statusword and
        // torque: a drive whose TPDO2 stopped must not look freshly measured)
        if (params_.nodes[a] == id->node && cia402::apply_feedback_frame(frames[f], feedback_[a]) &&
            id->function == cia402::kTpdo2) {
          seen_[a] = true;
          arrived_[a] = now - ages[f];  // when the kernel received it
        }
      }
    }
    if (n < frames.size()) {
      drained_at_ = now;
      break;
    }
  }
}

void Cia402Drives::send(const Vec<4>& current, const Vec<4>& velocity,
                        const std::array<cia402::Request, 4>& request, double /*now*/) noexcept {
  std::array<cia402::CanFrame, 9> frames{};
  frames[8] = cia402::sync_frame();  // after every node's RPDOs
  for (std::size_t a = 0; a < 4; ++a) {
    const int i = static_cast<int>(a);
    masters_[a].request(request[a]);
    cia402::DriveCommand c;
    c.controlword = masters_[a].controlword(feedback_[a].statusword);
    c.mode = params_.mode;
    const double u = std::isfinite(current[i]) ? current[i] : 0.0;
    const double permille = 1000.0 * params_.force_constant[i] * u / params_.rated_torque[i];
    const auto torque =
        static_cast<std::int16_t>(std::lround(std::clamp(permille, -32767.0, 32767.0)));
    if (params_.mode == cia402::Mode::CyclicSynchronousVelocity) {
      const double v = std::isfinite(velocity[i]) ? velocity[i] : 0.0;
      const double counts = std::clamp(v * params_.counts_per_unit[i], -2.0e9, 2.0e9);
      c.target_velocity = static_cast<std::int32_t>(std::lround(counts));
      c.torque_offset = torque;  // the controller's current: the drive's feed-forward
    } else {
      c.target_torque = torque;
    }
    const auto f = cia402::encode_command(params_.nodes[a], c);
    frames[2 * a] = f[0];
    frames[2 * a + 1] = f[1];
  }
  transport_->send(frames);
}

void Cia402Drives::start_nodes() noexcept {
  std::array<cia402::CanFrame, 4> frames{};
  for (std::size_t a = 0; a < 4; ++a)
    frames[a] = cia402::nmt_frame(cia402::kNmtStart, params_.nodes[a]);
  transport_->send(frames);
}

void Cia402Drives::reset_faults() noexcept {
  for (auto& m : masters_)
    m.reset_fault();
}

double Cia402Drives::feedback_age(int axis, double now) const noexcept {
  const auto a = static_cast<std::size_t>(axis);
  return seen_[a] ? now - arrived_[a] : std::numeric_limits<double>::infinity();
}

Vec<4> Cia402Drives::position() const noexcept {
  Vec<4> p;
  for (int i = 0; i < 4; ++i)
    p[i] = feedback_[static_cast<std::size_t>(i)].position_actual / params_.counts_per_unit[i];
  return p;
}

Vec<4> Cia402Drives::velocity() const noexcept {
  Vec<4> v;
  for (int i = 0; i < 4; ++i)
    v[i] = feedback_[static_cast<std::size_t>(i)].velocity_actual / params_.counts_per_unit[i];
  return v;
}

Vec<4> Cia402Drives::current() const noexcept {
  Vec<4> u;
  for (int i = 0; i < 4; ++i) {
    const double torque =
        feedback_[static_cast<std::size_t>(i)].torque_actual * params_.rated_torque[i] / 1000.0;
    u[i] = torque / params_.force_constant[i];
  }
  return u;
}

cia402::State Cia402Drives::state(int axis) const noexcept {
  return cia402::decode_state(feedback_[static_cast<std::size_t>(axis)].statusword);
}

bool Cia402Drives::enabled() const noexcept {
  for (const auto& f : feedback_) {
    if (cia402::decode_state(f.statusword) != cia402::State::OperationEnabled) return false;
  }
  return true;
}

}  // namespace iad::device

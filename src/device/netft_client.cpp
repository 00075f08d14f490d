#include "iad/device/netft_client.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

#include "iad/core/validation.hpp"
#include "udp_socket.hpp"

namespace iad::device {

void NetftParams::validate(Validator& v) const {
  v.check(!host.empty(), "host", "must not be empty");
  v.check(port >= 1 && port <= 65535, "port", "must be in [1, 65535]");
  v.check(scale.valid(), "counts_per_force", "counts per force and torque must be > 0 and finite");
  v.check(axes.allFinite(), "axes", "must be finite");
  v.check(std::isfinite(force_max) && force_max > 0.0, "force_max", "must be > 0");
  v.in_range("record_rate", record_rate, 1.0, 1e5);
  v.check(std::isfinite(rate_max) && rate_max > 0.0, "rate_max", "must be > 0");
  v.check(std::isfinite(step_noise) && step_noise >= 0.0, "step_noise", "must be >= 0");
  v.check(jump_max >= 0 && jump_max <= 1000000, "jump_max", "must be in [0, 1e6]");
  v.in_range("restart_after", restart_after, 0.001, 10.0);
}

Expected<NetftClient> NetftClient::create(const NetftParams& params, double now) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("netft"));
  auto fd = connected_udp_socket("netft", params.host, params.port);
  if (!fd) return unexpected(fd.error());
  NetftClient c(params, *fd);
  c.sequence_ = rdt::SequenceTracker(static_cast<std::uint32_t>(params.jump_max));
  c.send(rdt::Command::StartRealTime);
  c.last_start_ = now;
  return c;
}

NetftClient::NetftClient(NetftClient&& o) noexcept
    : params_(std::move(o.params_)),
      fd_(o.fd_),
      sequence_(o.sequence_),
      health_(o.health_),
      has_sample_(o.has_sample_),
      has_reference_(o.has_reference_),
      reference_sequence_(o.reference_sequence_),
      newest_(o.newest_),
      last_start_(o.last_start_),
      drained_at_(o.drained_at_),
      wrench_(o.wrench_),
      force_(o.force_) {
  o.fd_ = -1;
}

NetftClient::~NetftClient() {
  if (fd_ >= 0) {
    send(rdt::Command::StopStreaming);
    close(fd_);
  }
}

void NetftClient::send(rdt::Command c) noexcept {
  const auto req = rdt::encode_request({c, 0});
  (void)::send(fd_, req.data(), req.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (c == rdt::Command::StartRealTime) ++health_.restarts;
}

void NetftClient::bias() noexcept {
  send(rdt::Command::SetBias);
}

double NetftClient::sample_age(double now) const noexcept {
  return has_sample_ ? now - newest_ : std::numeric_limits<double>::infinity();
}

void NetftClient::poll(double now) noexcept {
  std::array<std::uint8_t, 64> buf{};
  for (int k = 0; k < 1024; ++k) {  // bounded: a flood cannot hold the loop
    double age = 0.0;
    const ssize_t n = receive_aged(fd_, buf, age);
    if (n < 0) {  // EAGAIN: drained (ECONNREFUSED: nobody there yet)
      drained_at_ = now;
      break;
    }
    // it came after the last poll that found the socket empty: a wall-clock step (the
    // stamps' clock) cannot make it older than that
    if (drained_at_ >= 0.0) age = std::min(age, now - drained_at_ + 1e-3);
    ++health_.received;
    const auto r = rdt::decode_record(std::span<const std::uint8_t>(buf.data(), std::size_t(n)));
    if (!r) {
      ++health_.malformed;
      continue;
    }
    const auto seq = sequence_.observe(r->rdt_sequence);
    if (seq.superseded) ++health_.stale;     // a held record the stream confirmed, never used
    if (seq.refuted) ++health_.implausible;  // a held jump the stream did not continue
    if (!seq.accept) {
      if (!seq.held) ++health_.stale;
      if (seq.late && health_.lost > 0) --health_.lost;  // it filled a gap: not lost
      continue;
    }
    health_.lost += seq.missing;
    if (r->status != 0) {
      ++health_.bad_status;
      continue;
    }
    const auto w = rdt::wrench(*r, params_.scale);
    bool plausible = true;
    for (double c : w)
      plausible = plausible && std::isfinite(c) && std::fabs(c) <= params_.force_max;
    if (plausible && has_reference_) {
      // the sample time since the last accepted record, from the sequence (modulo 2^32)
      const double dt =
          static_cast<double>(r->rdt_sequence - reference_sequence_) / params_.record_rate;
      const double bound = params_.rate_max * dt + params_.step_noise;
      for (std::size_t i = 0; i < 6; ++i)
        plausible = plausible && std::fabs(w[i] - wrench_[i]) <= bound;
    }
    if (!plausible) {
      ++health_.implausible;
      continue;
    }
    wrench_ = w;
    has_reference_ = true;
    reference_sequence_ = r->rdt_sequence;
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> wv(wrench_.data());
    force_ = params_.axes * wv;
    newest_ = now - age;  // when the kernel received it
    has_sample_ = true;
    ++health_.accepted;
  }
  // no record for a while: the start request may have been lost, or the sensor restarted
  const double quiet = has_sample_ ? now - newest_ : now - last_start_;
  if (quiet > params_.restart_after && now - last_start_ > params_.restart_after) {
    send(rdt::Command::StartRealTime);
    last_start_ = now;
    sequence_.reset();       // a restarted stream may begin anywhere
    has_reference_ = false;  // and its first record has no previous one
  }
}

}  // namespace iad::device

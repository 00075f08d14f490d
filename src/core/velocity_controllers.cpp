#include "iad/core/velocity_controllers.hpp"

#include <cmath>

namespace iad {

namespace {
// replaces non-finite entries by zero and flags them
template <int N>
Vec<N> sanitized(const Vec<N>& v, StageFlags& flags) noexcept {
  Vec<N> out = v;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(v[i])) {
      out[i] = 0.0;
      flags.invalid.set(i);
    }
  }
  return out;
}

template <int N>
VelocityControlInput<N> sanitized(const VelocityControlInput<N>& in, StageFlags& flags) noexcept {
  VelocityControlInput<N> s;
  s.position = sanitized<N>(in.position, flags);
  s.velocity = sanitized<N>(in.velocity, flags);
  s.velocity_desired = sanitized<N>(in.velocity_desired, flags);
  s.acceleration_desired = sanitized<N>(in.acceleration_desired, flags);
  s.velocity_correction = sanitized<N>(in.velocity_correction, flags);
  s.force = sanitized<N>(in.force, flags);
  return s;
}

// the feedback error; an axis whose measured velocity is invalid gets no feedback
template <int N>
Vec<N> feedback_error(const VelocityControlInput<N>& raw, const VelocityControlInput<N>& in) {
  Vec<N> e = in.velocity_desired - in.velocity + in.velocity_correction;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(raw.velocity[i])) e[i] = 0.0;
  }
  return e;
}
}  // namespace

template <int N>
Vec<N> model_current(const DynamicsModel<N>& model, const VelocityControlInput<N>& in,
                     const ModelWeights<N>& w, const Vec<N>& force_constant) noexcept {
  const Vec<N> inertia = model.inertia_force(in.position, in.acceleration_desired);
  const Vec<N> coriolis = model.coriolis(in.position, in.velocity, in.velocity_desired);
  const Vec<N> gravity = model.gravity(in.position);
  const Vec<N> friction = model.friction(in.velocity_desired);
  const Vec<N> force = w.inertia.cwiseProduct(inertia) + w.coriolis.cwiseProduct(coriolis) +
                       w.gravity.cwiseProduct(gravity) + w.friction.cwiseProduct(friction);
  return force.cwiseQuotient(force_constant);
}

// ------------------------------------------------------------------------------------------
namespace {
template <int N>
void validate_force_constant(Validator& v, const Vec<N>& kf) {
  v.positive("drive.force_constant", kf);
}
}  // namespace

template <int N>
Expected<OpenLoopController<N>> OpenLoopController<N>::create(const Vec<N>& force_constant) {
  Validator v;
  validate_force_constant<N>(v, force_constant);
  if (!v.ok()) return unexpected(v.to_error("open-loop controller"));
  return OpenLoopController(force_constant);
}

template <int N>
VelocityControlOutput<N> OpenLoopController<N>::step(const DynamicsModel<N>& model,
                                                     const VelocityControlInput<N>& raw) noexcept {
  VelocityControlOutput<N> out;
  const VelocityControlInput<N> in = sanitized(raw, out.flags);
  out.feedforward = model_current(model, in, ModelWeights<N>{}, force_constant_);
  out.current = out.feedforward;
  return out;
}

// ------------------------------------------------------------------------------------------
template <int N>
void PidParams<N>::validate(Validator& v) const {
  v.non_negative("kp", kp);
  v.non_negative("ki", ki);
  v.non_negative("kd", kd);
}

template <int N>
Expected<PidController<N>> PidController<N>::create(const Params& params,
                                                    const Vec<N>& force_constant,
                                                    const Vec<N>& current_max, double period) {
  Validator v;
  params.validate(v);
  validate_force_constant<N>(v, force_constant);
  v.positive("drive.current_max", current_max);
  v.positive("period", period);
  if (!v.ok()) return unexpected(v.to_error("PID controller"));
  return PidController(params, force_constant, current_max, period);
}

template <int N>
void PidController<N>::reset(const DynamicsModel<N>&, const Vec<N>&) noexcept {
  integral_.setZero();
  error_prev_.setZero();
  fresh_ = true;
}

template <int N>
VelocityControlOutput<N> PidController<N>::step(const DynamicsModel<N>& model,
                                                const VelocityControlInput<N>& raw) noexcept {
  VelocityControlOutput<N> out;
  const VelocityControlInput<N> in = sanitized(raw, out.flags);
  const Vec<N> e = feedback_error(raw, in);
  if (params_.gravity_feedforward) {
    out.feedforward = model.gravity(in.position).cwiseQuotient(force_constant_);
  }
  for (int i = 0; i < N; ++i) {
    const double de = fresh_ ? 0.0 : (e[i] - error_prev_[i]) / period_;
    const double pd = params_.kp[i] * e[i] + params_.kd[i] * de + out.feedforward[i];
    // conditional integration: freeze while saturated and the error pushes further out
    const double candidate = integral_[i] + period_ * e[i];
    double u = pd + params_.ki[i] * candidate;
    if (params_.ki[i] > 0.0 && std::fabs(u) > current_max_[i] && u * e[i] > 0.0) {
      u = pd + params_.ki[i] * integral_[i];
      out.flags.limited.set(i);
    } else {
      integral_[i] = candidate;
    }
    out.current[i] = u;
  }
  error_prev_ = e;
  fresh_ = false;
  return out;
}

// ------------------------------------------------------------------------------------------
template <int N>
void ComputedTorqueParams<N>::validate(Validator& v, double period) const {
  v.non_negative("feedback_gain", feedback_gain);
  v.in_range("beta_inertia", beta_inertia, 0.0, 2.0);
  v.in_range("beta_coriolis", beta_coriolis, 0.0, 2.0);
  v.in_range("beta_gravity", beta_gravity, 0.0, 2.0);
  v.in_range("beta_friction", beta_friction, 0.0, 2.0);
  v.cutoff("model_lowpass_hz", model_lowpass_hz, period);
}

template <int N>
ComputedTorqueController<N>::ComputedTorqueController(const Params& p, const Vec<N>& kf,
                                                      Lowpass2<N> lp)
    : params_(p), force_constant_(kf), lowpass_(lp) {
  weights_.inertia = p.beta_inertia;
  weights_.coriolis = p.beta_coriolis;
  weights_.gravity = p.beta_gravity;
  weights_.friction = p.beta_friction;
}

template <int N>
Expected<ComputedTorqueController<N>> ComputedTorqueController<N>::create(
    const Params& params, const Vec<N>& force_constant, double period) {
  Validator v;
  v.positive("period", period);
  if (v.ok()) params.validate(v, period);
  validate_force_constant<N>(v, force_constant);
  if (!v.ok()) return unexpected(v.to_error("computed-torque controller"));
  auto lp = Lowpass2<N>::create(params.model_lowpass_hz, period);
  if (!lp) return unexpected(lp.error());
  return ComputedTorqueController(params, force_constant, *lp);
}

template <int N>
void ComputedTorqueController<N>::reset(const DynamicsModel<N>& model,
                                        const Vec<N>& position) noexcept {
  VelocityControlInput<N> rest;
  rest.position = position;
  lowpass_.reset(model_current(model, rest, weights_, force_constant_) -
                 gravity_current(model, position));
}

template <int N>
Vec<N> ComputedTorqueController<N>::gravity_current(const DynamicsModel<N>& model,
                                                    const Vec<N>& position) const noexcept {
  return weights_.gravity.cwiseProduct(model.gravity(position)).cwiseQuotient(force_constant_);
}

template <int N>
VelocityControlOutput<N> ComputedTorqueController<N>::step(
    const DynamicsModel<N>& model, const VelocityControlInput<N>& raw) noexcept {
  VelocityControlOutput<N> out;
  const VelocityControlInput<N> in = sanitized(raw, out.flags);
  const Vec<N> e = feedback_error(raw, in);
  Vec<N> model_part = model_current(model, in, weights_, force_constant_);
  if (params_.force_feedforward) model_part -= in.force.cwiseQuotient(force_constant_);
  // the weight is no noise: it bypasses the low-pass, so a payload estimate acts at once
  const Vec<N> gravity = gravity_current(model, in.position);
  out.feedforward = lowpass_.step(model_part - gravity) + gravity;
  out.current = out.feedforward + params_.feedback_gain.cwiseProduct(e);
  return out;
}

template <int N>
Expected<VelocityController<N>> create_velocity_controller(
    ControllerType type, const PidParams<N>& pid, const ComputedTorqueParams<N>& ct,
    const Vec<N>& force_constant, const Vec<N>& current_max, double period) {
  switch (type) {
    case ControllerType::OpenLoop: {
      auto c = OpenLoopController<N>::create(force_constant);
      if (!c) return unexpected(c.error());
      return VelocityController<N>(std::move(*c));
    }
    case ControllerType::Pid: {
      auto c = PidController<N>::create(pid, force_constant, current_max, period);
      if (!c) return unexpected(c.error());
      return VelocityController<N>(std::move(*c));
    }
    case ControllerType::ComputedTorque: {
      auto c = ComputedTorqueController<N>::create(ct, force_constant, period);
      if (!c) return unexpected(c.error());
      return VelocityController<N>(std::move(*c));
    }
  }
  return unexpected(ErrorCode::InvalidArgument, "controller: unknown type");
}

#define IAD_INSTANTIATE(N)                                                                  \
  template Expected<VelocityController<N>> create_velocity_controller<N>(                   \
      ControllerType, const PidParams<N>&, const ComputedTorqueParams<N>&, const Vec<N>&,   \
      const Vec<N>&, double);                                                               \
  template Vec<N> model_current<N>(const DynamicsModel<N>&, const VelocityControlInput<N>&, \
                                   const ModelWeights<N>&, const Vec<N>&) noexcept;         \
  template class OpenLoopController<N>;                                                     \
  template struct PidParams<N>;                                                             \
  template class PidController<N>;                                                          \
  template struct ComputedTorqueParams<N>;                                                  \
  template class ComputedTorqueController<N>;
IAD_FOR_EACH_AXES(IAD_INSTANTIATE)
#undef IAD_INSTANTIATE

}  // namespace iad

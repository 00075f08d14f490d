#include "iad/mujoco/mujoco_plant.hpp"

#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <sstream>

#include "iad/core/types.hpp"

namespace iad::mujoco {

namespace {

constexpr const char* kAxes[4] = {"x", "y", "z", "theta"};

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The masses of the chain: per axis, its drive body, its flexible body, and what the flexible
/// joint carries beyond its own body (the rest of the chain), at zero payload.
struct Chain {
  std::array<double, 4> drive{}, flex{}, carried{}, stiffness{}, damping{}, sref{};
  double head_mass{0.0};
  double payload_radius{0.0};
};

Expected<Chain> chain_of(const sim::PlantParams& p) {
  const auto& a = p.axes;
  Chain c;
  const double mx = a[0].mass, my = a[1].mass, mz = a[2].mass, jt = a[3].mass;
  if (!(mx > my && my > mz && mz > 0.0)) {
    return unexpected(ErrorCode::InvalidArgument,
                      "mujoco: the serial chain needs M_x > M_y > M_z > 0 (the x bridge carries "
                      "y, which carries z): got " +
                          num(mx) + ", " + num(my) + ", " + num(mz) + " kg");
  }
  c.head_mass = kHeadMassFraction * mz;
  // each axis's own mass, split by the drive fraction; the flexible joint carries the rest
  const std::array<double, 3> own{mx - my, my - mz, mz - c.head_mass};
  const std::array<double, 3> moving{mx, my, mz};
  for (int i = 0; i < 3; ++i) {
    c.drive[i] = a[i].drive_fraction * own[i];
    c.flex[i] = own[i] - c.drive[i];
    c.carried[i] = moving[i] - c.drive[i];  // the flexible body and the chain beyond it
  }
  // the head: inertia J_θ about z, split the same way; its mass rides on z
  c.drive[3] = a[3].drive_fraction * jt;  // [kg·m²]
  c.flex[3] = jt - c.drive[3];
  c.carried[3] = c.flex[3];
  for (int i = 0; i < 4; ++i) {
    // the spring for the mode at zero payload, between the drive and what it carries
    const double m1 = c.drive[i], m2 = c.carried[i];
    const double mu = m1 * m2 / (m1 + m2);
    const double w = 2.0 * std::numbers::pi * a[i].mode_frequency_hz;
    c.stiffness[i] = w * w * mu;
    c.damping[i] = 2.0 * a[i].mode_damping_ratio * w * mu;
    // the spring's rest length holds the carried weight, so that x_1 = x_2 at rest
    c.sref[i] = a[i].gravity * m2 / c.stiffness[i];
  }
  c.payload_radius = std::sqrt(std::max(0.0, a[3].payload_inertia));
  return c;
}

std::string inertial(double mass, double izz) {
  // slide joints do not see rotational inertia; a small positive one keeps the compiler happy
  // (a head of inertia izz about z: a disc, Ixx = Iyy = Izz / 2, so that A + B >= C holds)
  const double z = izz > 0.0 ? izz : 1e-3;
  const double xy = izz > 0.0 ? 0.5 * izz : 1e-3;
  return "<inertial pos='0 0 0' mass='" + num(mass) + "' diaginertia='" + num(xy) + " " + num(xy) +
         " " + num(z) + "'/>";
}

class MujocoEngine final : public sim::PlantEngine {
 public:
  ~MujocoEngine() override {
    if (d_ != nullptr) mj_deleteData(d_);
    if (m_ != nullptr) mj_deleteModel(m_);
  }

  static Expected<std::unique_ptr<sim::PlantEngine>> create(const sim::SimulatedDeviceParams& p,
                                                            int substeps) {
    if (substeps < 1 || substeps > 1000) {
      return unexpected(ErrorCode::InvalidArgument, "mujoco: substeps must be in [1, 1000]");
    }
    auto xml = mjcf_model(p, substeps);
    if (!xml) return unexpected(xml.error());
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* file = "iad4.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml->size())) != 0) {
      return unexpected(ErrorCode::RunFailed, "mujoco: cannot hold the model in memory");
    }
    const int f = mj_findFileVFS(vfs.get(), file);
    std::memcpy(vfs->filedata[f], xml->data(), xml->size());
    char error[1000] = "";
    mjModel* m = mj_loadXML(file, vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    if (m == nullptr) {
      return unexpected(ErrorCode::InvalidArgument, std::string("mujoco: the model: ") + error);
    }
    std::unique_ptr<MujocoEngine> e(new MujocoEngine(p, substeps, m));
    return std::unique_ptr<sim::PlantEngine>(std::move(e));
  }

  void advance(const std::array<double, 4>& current_reference,
               const std::array<double, 4>& operator_force,
               int /*device substeps*/) noexcept override {
    advance_brakes();
    // the operator's force at the handle (the head's flexible body), in the world frame
    mjtNum* xf = d_->xfrc_applied + 6 * handle_;
    xf[0] = operator_force[0];
    xf[1] = operator_force[1];
    xf[2] = operator_force[2];
    xf[5] = operator_force[3];
    for (int n = 0; n < substeps_; ++n) {
      for (int i = 0; i < 4; ++i) {
        // the drive's current loop (66), exact for a constant reference over the substep
        const double r = current_reference[static_cast<std::size_t>(i)];
        current_[i] = r + (current_[i] - r) * decay_[i];
        d_->qfrc_applied[drive_dof_[i]] = force_constant_[i] * current_[i];
      }
      mj_step(m_, d_);
    }
  }

  sim::AxisState state(int i) const noexcept override {
    sim::AxisState s;
    const double q1 = d_->qpos[drive_q_[i]], q2 = d_->qpos[flex_q_[i]];
    const double v1 = d_->qvel[drive_dof_[i]], v2 = d_->qvel[flex_dof_[i]];
    s.drive_position = origin_[i] + q1;
    s.drive_velocity = v1;
    s.structure_position = origin_[i] + q1 + q2;
    s.structure_velocity = v1 + v2;
    s.current = current_[i];
    s.stuck = v1 == 0.0;
    s.brake_engaged = brake_engaged_[i];
    return s;
  }

  void command_brake(int i, bool engage) noexcept override {
    if (brake_force_[i] <= 0.0) return;
    if (engage != brake_commanded_[i]) brake_timer_[i] = 0.0;
    brake_commanded_[i] = engage;
  }

  void set_payload(double payload) noexcept override {
    if (!(payload >= 0.0) || !std::isfinite(payload)) return;
    payload_ = payload;
    m_->body_mass[payload_body_] = std::max(payload, kMinMass);
    mj_setConst(m_, d_);
  }

  double hold_current(int i) const noexcept override {
    const double g = gravity_[i];
    return g * (moving_mass_[i] + payload_) / force_constant_[i];
  }

  std::string_view name() const noexcept override { return "mujoco"; }

 private:
  static constexpr double kMinMass = 1e-6;

  MujocoEngine(const sim::SimulatedDeviceParams& p, int substeps, mjModel* m)
      : m_(m), substeps_(substeps) {
    d_ = mj_makeData(m_);
    const double h = p.period / substeps;
    for (int i = 0; i < 4; ++i) {
      const auto& a = p.plant.axes[static_cast<std::size_t>(i)];
      const int jd = mj_name2id(m_, mjOBJ_JOINT, (std::string(kAxes[i]) + "_drive").c_str());
      const int jf = mj_name2id(m_, mjOBJ_JOINT, (std::string(kAxes[i]) + "_flex").c_str());
      drive_dof_[i] = m_->jnt_dofadr[jd];
      flex_dof_[i] = m_->jnt_dofadr[jf];
      drive_q_[i] = m_->jnt_qposadr[jd];
      flex_q_[i] = m_->jnt_qposadr[jf];
      origin_[i] = a.initial_position;
      force_constant_[i] = a.force_constant;
      decay_[i] = a.current_time_constant > 0.0 ? std::exp(-h / a.current_time_constant) : 0.0;
      coulomb_[i] = a.coulomb;
      brake_force_[i] = a.brake_force;
      brake_delay_[i] = a.brake_delay;
      gravity_[i] = a.gravity;
      moving_mass_[i] = a.mass;
    }
    handle_ = mj_name2id(m_, mjOBJ_BODY, "handle");
    payload_body_ = mj_name2id(m_, mjOBJ_BODY, "payload");
    period_ = p.period;
    set_payload(p.plant.payload);
    // at power-up: an axis with a brake rests on it without current; the others hold
    for (int i = 0; i < 4; ++i) {
      if (brake_force_[i] > 0.0) {
        brake_engaged_[i] = brake_commanded_[i] = true;
        current_[i] = 0.0;
      } else {
        current_[i] = hold_current(i);
      }
      apply_brake(i);
    }
    mj_forward(m_, d_);
  }

  void apply_brake(int i) noexcept {
    m_->dof_frictionloss[drive_dof_[i]] = coulomb_[i] + (brake_engaged_[i] ? brake_force_[i] : 0.0);
  }

  void advance_brakes() noexcept {
    for (int i = 0; i < 4; ++i) {
      if (brake_commanded_[i] == brake_engaged_[i]) continue;
      // as the project's plant: it acts from the first period at least brake_delay after
      if (brake_timer_[i] >= brake_delay_[i] - 1e-12) {
        brake_engaged_[i] = brake_commanded_[i];
        apply_brake(i);
      } else {
        brake_timer_[i] += period_;
      }
    }
  }

  mjModel* m_{nullptr};
  mjData* d_{nullptr};
  int substeps_{1};
  double period_{0.002};
  int handle_{0}, payload_body_{0};
  double payload_{0.0};
  std::array<int, 4> drive_dof_{}, flex_dof_{}, drive_q_{}, flex_q_{};
  std::array<double, 4> origin_{}, force_constant_{}, decay_{}, coulomb_{}, brake_force_{},
      brake_delay_{}, gravity_{}, moving_mass_{}, current_{}, brake_timer_{};
  std::array<bool, 4> brake_engaged_{}, brake_commanded_{};
};

}  // namespace

Expected<std::string> mjcf_model(const sim::SimulatedDeviceParams& params, int substeps) {
  auto c = chain_of(params.plant);
  if (!c) return unexpected(c.error());
  const auto& a = params.plant.axes;
  const double h = params.period / substeps;
  std::ostringstream x;
  x << "<mujoco model='iad4'>\n"
    << "  <!-- generated by iadctl from the config's simulation.device.plant section -->\n"
    << "  <compiler angle='radian' inertiafromgeom='false'/>\n"
    << "  <option timestep='" << num(h) << "' gravity='0 0 " << num(-a[2].gravity)
    << "' integrator='Euler'>\n"
    << "    <flag contact='disable'/>\n"
    << "  </option>\n"
    << "  <worldbody>\n";
  const char* axis_dir[4] = {"1 0 0", "0 1 0", "0 0 1", "0 0 1"};
  std::string indent = "    ";
  for (int i = 0; i < 4; ++i) {
    const bool hinge = i == 3;
    const char* type = hinge ? "hinge" : "slide";
    const double m_drive = hinge ? c->head_mass * a[3].drive_fraction : c->drive[i];
    const double m_flex = hinge ? c->head_mass - m_drive : c->flex[i];
    const double izz_drive = hinge ? c->drive[3] : 0.0;
    const double izz_flex = hinge ? c->flex[3] : 0.0;
    x << indent << "<body name='" << kAxes[i] << "_drive_body'>\n"
      << indent << "  <joint name='" << kAxes[i] << "_drive' type='" << type << "' axis='"
      << axis_dir[i] << "' damping='" << num(a[i].viscous) << "' frictionloss='"
      << num(a[i].coulomb) << "'/>\n"
      << indent << "  " << inertial(m_drive, izz_drive) << "\n"
      << indent << "  <body name='" << (hinge ? "handle" : std::string(kAxes[i]) + "_structure")
      << "'>\n"
      << indent << "    <joint name='" << kAxes[i] << "_flex' type='" << type << "' axis='"
      << axis_dir[i] << "' stiffness='" << num(c->stiffness[i]) << "' damping='"
      << num(c->damping[i]) << "' springref='" << num(c->sref[i]) << "'/>\n"
      << indent << "    " << inertial(m_flex, izz_flex) << "\n";
    indent += "    ";
  }
  x << indent << "<body name='payload' pos='" << num(c->payload_radius) << " 0 0'>\n"
    << indent << "  <inertial pos='0 0 0' mass='1e-6' diaginertia='1e-9 1e-9 1e-9'/>\n"
    << indent << "</body>\n";
  for (int i = 3; i >= 0; --i) {
    indent.resize(indent.size() - 4);
    x << indent << "  </body>\n" << indent << "</body>\n";
  }
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

Expected<std::unique_ptr<sim::PlantEngine>> make_engine(const sim::SimulatedDeviceParams& params,
                                                        int substeps) {
  return MujocoEngine::create(params, substeps);
}

sim::EngineFactory engine_factory(int substeps) {
  return [substeps](const sim::SimulatedDeviceParams& p) { return make_engine(p, substeps); };
}

std::string version() {
  return mj_versionString();
}

}  // namespace iad::mujoco

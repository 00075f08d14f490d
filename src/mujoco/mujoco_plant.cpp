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

/// The masses of the chain, per axis: its drive body, its flexible body, and what its flexible
/// joint carries (its flexible body and the chain beyond it), at zero payload. The order is
/// x drive, y drive, x flex, y flex, z drive, z flex, θ drive, θ flex (the head, the handle):
/// the flexible modes of x and y are the sway of the column below both carriages, z's its
/// axial mode, θ's the head's torsion.
struct Chain {
  std::array<double, 4> drive{}, flex{}, carried{}, stiffness{}, damping{}, sref{};
  double head_mass{0.0};
  double payload_radius{0.0};
};

constexpr double kMinBody = 1.0;  // [kg] the lightest flexible body of x or y

Expected<Chain> chain_of(const sim::PlantParams& p) {
  const auto& a = p.axes;
  Chain c;
  const double mx = a[0].mass, my = a[1].mass, mz = a[2].mass, jt = a[3].mass;
  const auto rho = [&a](int i) { return a[static_cast<std::size_t>(i)].drive_fraction; };
  c.head_mass = kHeadMassFraction * mz;
  // z: its flexible joint carries (1 - ρ) M_z (at least the head); the head rides on it
  c.carried[2] = std::max((1.0 - rho(2)) * mz, c.head_mass + kMinBody);
  c.flex[2] = c.carried[2] - c.head_mass;
  c.drive[2] = mz - c.carried[2];
  // y and x: the column sways; each flexible joint carries (1 - ρ) M, at least the column
  c.flex[1] = std::max(kMinBody, (1.0 - rho(1)) * my - mz);
  c.carried[1] = c.flex[1] + mz;
  c.flex[0] = std::max(kMinBody, (1.0 - rho(0)) * mx - c.carried[1]);
  c.carried[0] = c.flex[0] + c.carried[1];
  c.drive[0] = mx - my;
  c.drive[1] = my - mz - c.flex[0] - c.flex[1];
  if (!(c.drive[0] > 0.0 && c.drive[1] > 0.0 && c.drive[2] > 0.0)) {
    return unexpected(ErrorCode::InvalidArgument,
                      "mujoco: the serial chain needs M_x > M_y > M_z > 0 with room for the "
                      "carriages (the x bridge carries y, which carries z): got " +
                          num(mx) + ", " + num(my) + ", " + num(mz) + " kg");
  }
  // the head: inertia J_θ about z, split by ρ between its drive and its flexible body
  c.drive[3] = rho(3) * jt;  // [kg·m²]
  c.flex[3] = jt - c.drive[3];
  c.carried[3] = c.flex[3];
  const std::array<double, 4> moving{mx, my, mz, jt};
  for (int i = 0; i < 4; ++i) {
    // the spring for the mode at zero payload, between the drive side and what it carries
    const double m2 = c.carried[i], m1 = moving[i] - m2;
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
    if (m->nq != 8 || m->nv != 8) {
      mj_deleteModel(m);
      return unexpected(ErrorCode::InvalidArgument, "mujoco: the model has not 8 joints");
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
        // the drive's current loop (S4), exact for a constant reference over the substep: the
        // force is the current's mean over the substep (its value at either end would lead or
        // lag it by about h/2, which biases an identified f_v by M h/2 mean(ẍ²)/mean(ẋ²))
        const double r = current_reference[static_cast<std::size_t>(i)];
        const double mean = r + (current_[i] - r) * mean_factor_[i];
        current_[i] = r + (current_[i] - r) * decay_[i];
        d_->qfrc_applied[drive_dof_[i]] = force_constant_[i] * mean;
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
    // mj_setConst recomputes the model's constants from qpos0 and leaves mjData there: the
    // state is kept and put back (the device does not jump when a payload is attached)
    for (int j = 0; j < m_->nq; ++j)
      saved_qpos_[static_cast<std::size_t>(j)] = d_->qpos[j];
    for (int j = 0; j < m_->nv; ++j)
      saved_qvel_[static_cast<std::size_t>(j)] = d_->qvel[j];
    mj_setConst(m_, d_);
    for (int j = 0; j < m_->nq; ++j)
      d_->qpos[j] = saved_qpos_[static_cast<std::size_t>(j)];
    for (int j = 0; j < m_->nv; ++j)
      d_->qvel[j] = saved_qvel_[static_cast<std::size_t>(j)];
    mj_forward(m_, d_);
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
      // (1/h) ∫ e^{-t/τ} dt over the substep
      mean_factor_[i] =
          a.current_time_constant > 0.0 ? a.current_time_constant / h * (1.0 - decay_[i]) : 0.0;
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
    // at power-up the device rests in its static equilibrium, as the project's plant: the
    // flexible joint of a vertical axis carries the payload's weight beside the one its rest
    // length holds
    for (int i = 0; i < 4; ++i) {
      const int jf = mj_name2id(m_, mjOBJ_JOINT, (std::string(kAxes[i]) + "_flex").c_str());
      const double k = m_->jnt_stiffness[jf];
      if (gravity_[i] != 0.0 && k > 0.0) d_->qpos[flex_q_[i]] -= gravity_[i] * payload_ / k;
    }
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
  std::array<double, 4> origin_{}, force_constant_{}, decay_{}, mean_factor_{}, coulomb_{},
      brake_force_{}, brake_delay_{}, gravity_{}, moving_mass_{}, current_{}, brake_timer_{};
  std::array<bool, 4> brake_engaged_{}, brake_commanded_{};
  std::array<mjtNum, 8> saved_qpos_{}, saved_qvel_{};  // the chain's 8 joints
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
  int open = 0;
  // one body with one joint, nested in the one before
  const auto body = [&](const std::string& name, const std::string& joint, int i, bool drive,
                        double mass, double izz) {
    const char* type = i == 3 ? "hinge" : "slide";
    x << indent << "<body name='" << name << "'>\n"
      << indent << "  <joint name='" << joint << "' type='" << type << "' axis='" << axis_dir[i]
      << "'";
    if (drive) {
      x << " damping='" << num(a[i].viscous) << "' frictionloss='" << num(a[i].coulomb)
        << "' solreffriction='" << num(2.0 * h) << " 1' solimpfriction='0.99 0.999 0.001'";
    } else {
      x << " stiffness='" << num(c->stiffness[i]) << "' damping='" << num(c->damping[i])
        << "' springref='" << num(c->sref[i]) << "'";
    }
    x << "/>\n" << indent << "  " << inertial(mass, izz) << "\n";
    indent += "  ";
    ++open;
  };
  body("x_drive_body", "x_drive", 0, true, c->drive[0], 0.0);
  body("y_drive_body", "y_drive", 1, true, c->drive[1], 0.0);
  body("x_structure", "x_flex", 0, false, c->flex[0], 0.0);
  body("y_structure", "y_flex", 1, false, c->flex[1], 0.0);
  body("z_drive_body", "z_drive", 2, true, c->drive[2], 0.0);
  body("z_structure", "z_flex", 2, false, c->flex[2], 0.0);
  const double head_drive = c->head_mass * a[3].drive_fraction;
  body("theta_drive_body", "theta_drive", 3, true, head_drive, c->drive[3]);
  body("handle", "theta_flex", 3, false, c->head_mass - head_drive, c->flex[3]);
  x << indent << "<body name='payload' pos='" << num(c->payload_radius) << " 0 0'>\n"
    << indent << "  <inertial pos='0 0 0' mass='1e-6' diaginertia='1e-9 1e-9 1e-9'/>\n"
    << indent << "</body>\n";
  for (; open > 0; --open) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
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
